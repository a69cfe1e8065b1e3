"""Forms of the validation, sweep, calibration and FASTSim import pages; every error is reported
on the field at fault (a logged drive's bad line on the file field, a parameter the vehicle
lacks on that parameter's field)."""

from __future__ import annotations

import math

from django import forms
from django.core.exceptions import ValidationError

import simcore
from evstudy.projects import access
from evstudy.projects.forms import ProjectChoiceMixin, scope, with_project
from simcore.logdata import LogDataError, parse_log_csv
from simcore.parameters import CALIBRATION_PARAMETERS, SWEEP_PARAMETERS, resolve
from simcore.sweep import SENSES
from tradestudy.choices import STRATEGY_FORM_CHOICES, TEST_CHOICES
from tradestudy.models import Architecture, Sweep

MAX_UPLOAD_BYTES = 20 * 1024 * 1024
STRATEGY_OR_SPEC = [("", "the spec's own"), *STRATEGY_FORM_CHOICES]
REGEN_OR_SPEC = [("", "the spec's own"), ("on", "on"), ("off", "off")]
SENSE_CHOICES = [(s, s) for s in SENSES]


def parameter_choices(whitelist: tuple[str, ...]) -> list[tuple[str, str]]:
    """The whitelist with each drive-unit parameter spelled out per axle."""
    out = []
    for path in whitelist:
        if path.startswith("drive_units[*]."):
            rest = path.removeprefix("drive_units[*].")
            out += [(f"drive_units[{axle}].{rest}", f"{axle} unit: {rest}") for axle in AXLES]
        else:
            out.append((path, path))
    return out


AXLES = ("front", "rear")


def regen_value(raw: str) -> bool | None:
    return {"on": True, "off": False}.get(raw or "")


def read_text(upload, field_label: str = "file") -> str:
    """The text of an uploaded file (UTF-8, a BOM allowed)."""
    if upload.size > MAX_UPLOAD_BYTES:
        raise ValidationError(f"larger than {MAX_UPLOAD_BYTES // 2**20} MiB")
    try:
        text = upload.read().decode("utf-8-sig")
    except UnicodeDecodeError:
        raise ValidationError(f"the {field_label} must be UTF-8 text") from None
    if "\x00" in text:
        raise ValidationError(f"the {field_label} must not contain NUL characters")
    return text


def parse_log_upload(upload, name: str = ""):
    """The uploaded CSV as a LoggedDrive; ValidationError saying the line at fault."""
    text = read_text(upload)
    try:
        return parse_log_csv(text, name=name or upload.name or "log")
    except LogDataError as exc:
        raise ValidationError(str(exc)) from None


def _architectures():
    return Architecture.objects.order_by("name").select_related("project")


class ArchitectureJobForm(forms.Form):
    """A form that submits a job on an architecture: it offers the architectures of the
    projects where the user is an editor; one of a project where the user is a viewer is
    refused with a 403 (PermissionDenied out of is_valid())."""

    action = "submitting it"

    def __init__(self, *args, user, **kwargs):
        super().__init__(*args, **kwargs)
        self.user = user
        scope(self.fields["architecture"], user, label=with_project(str, user))

    def clean_architecture(self):
        architecture = self.cleaned_data["architecture"]
        access.require_object(self.user, architecture, access.WRITE, self.action)
        return architecture


class ValidationForm(ArchitectureJobForm):
    action = "validating it"

    architecture = forms.ModelChoiceField(queryset=_architectures())
    file = forms.FileField(
        label="Logged drive (CSV)",
        help_text="time_s, speed_mps or speed_mph, optional grade, and any of motor_torque_nm, "
        "motor_torque_front_nm, motor_torque_rear_nm, battery_current_a, battery_voltage_v, soc",
    )
    name = forms.CharField(required=False, max_length=200, help_text="blank: the file's name")
    strategy = forms.ChoiceField(choices=STRATEGY_OR_SPEC, required=False)
    regen = forms.ChoiceField(choices=REGEN_OR_SPEC, required=False, label="Regen")
    resample_s = forms.FloatField(
        required=False, label="Resample step (s)", help_text="blank: the log's own time base"
    )

    def clean_file(self):
        upload = self.cleaned_data["file"]
        self.logged_drive = parse_log_upload(upload, self.data.get("name", ""))
        return upload

    def clean_resample_s(self):
        value = self.cleaned_data.get("resample_s")
        if value is not None and not (math.isfinite(value) and value > 0):
            raise ValidationError("must be a number > 0")
        return value


class AttachValidationForm(forms.Form):
    """A test case of the validation's project (evidence stays within its project)."""

    test_case = forms.ModelChoiceField(queryset=None, label="Test case")
    note = forms.CharField(required=False, max_length=500)

    def __init__(self, *args, project_id, **kwargs):
        from requirements_db.choices import VALIDATION_METRICS
        from requirements_db.models import TestCase

        super().__init__(*args, **kwargs)
        self.fields["test_case"].queryset = TestCase.objects.filter(
            metric__in=VALIDATION_METRICS, leg__project_id=project_id
        ).order_by("identifier")
        self.fields["test_case"].label_from_instance = lambda case: (
            f"{case.identifier}: {case.criterion_text}"
        )
        self.fields["test_case"].help_text = "test cases judging a validation figure"


def _axis_fields(n: int, required: bool) -> dict:
    """A swept parameter and its range (start, stop, num) or values, named ``*_<n>``."""
    return {
        f"parameter_{n}": forms.ChoiceField(
            choices=([] if required else [("", "none")]) + parameter_choices(SWEEP_PARAMETERS),
            required=required,
            label=f"Parameter {n}",
        ),
        f"start_{n}": forms.FloatField(required=False, label="start"),
        f"stop_{n}": forms.FloatField(required=False, label="stop"),
        f"num_{n}": forms.IntegerField(required=False, min_value=1, max_value=1000, label="num"),
        f"values_{n}": forms.CharField(
            required=False, label="or values", help_text="comma separated, instead of a range"
        ),
    }


class SweepForm(ArchitectureJobForm):
    action = "sweeping it"

    name = forms.CharField(max_length=200)
    architecture = forms.ModelChoiceField(queryset=_architectures())
    parameter_1, start_1, stop_1, num_1, values_1 = _axis_fields(1, True).values()
    parameter_2, start_2, stop_2, num_2, values_2 = _axis_fields(2, False).values()
    tests = forms.MultipleChoiceField(choices=TEST_CHOICES, widget=forms.CheckboxSelectMultiple)
    strategy = forms.ChoiceField(choices=STRATEGY_OR_SPEC, required=False)
    regen = forms.ChoiceField(choices=REGEN_OR_SPEC, required=False, label="Regen")
    objective_1 = forms.CharField(
        required=False,
        initial="ivm60_s",
        label="Objective 1",
        help_text="a figure, optionally with its test (udds.mpge)",
    )
    sense_1 = forms.ChoiceField(choices=SENSE_CHOICES, initial="min", label="sense")
    objective_2 = forms.CharField(required=False, initial="range_adjusted_mi", label="Objective 2")
    sense_2 = forms.ChoiceField(choices=SENSE_CHOICES, initial="max", label="sense")
    description = forms.CharField(
        required=False, widget=forms.Textarea(attrs={"rows": 2}), max_length=2000
    )

    def clean_name(self):
        name = self.cleaned_data["name"].strip()
        if Sweep.objects.filter(name=name).exists():
            raise ValidationError("a sweep with this name already exists")
        return name

    def _axis(self, n: int, document: dict | None) -> dict | None:
        data = self.cleaned_data
        path = data.get(f"parameter_{n}")
        if not path:
            return None
        raw = (data.get(f"values_{n}") or "").strip()
        bounds = [data.get(f"{k}_{n}") for k in ("start", "stop", "num")]
        if raw:
            try:
                values = [float(v) for v in raw.replace(";", ",").split(",") if v.strip()]
            except ValueError:
                self.add_error(f"values_{n}", "numbers separated by commas")
                return None
            if not values or not all(map(math.isfinite, values)):
                self.add_error(f"values_{n}", "numbers separated by commas")
                return None
            axis = {"path": path, "values": values}
        elif all(v is not None for v in bounds):
            axis = {"path": path, "start": bounds[0], "stop": bounds[1], "num": bounds[2]}
        else:
            for k, v in zip(("start", "stop", "num"), bounds):
                if v is None:
                    self.add_error(f"{k}_{n}", "give start, stop and num, or values")
            return None
        if document is not None:
            try:
                resolve(path, document, SWEEP_PARAMETERS)
            except simcore.SimcoreInputError as exc:
                self.add_error(f"parameter_{n}", str(exc))
                return None
        return axis

    def clean(self):
        cleaned = super().clean()
        architecture = cleaned.get("architecture")
        document = architecture.to_spec() if architecture is not None else None
        axes = [self._axis(1, document), self._axis(2, document)]
        if cleaned.get("parameter_2") and cleaned.get("parameter_2") == cleaned.get("parameter_1"):
            self.add_error("parameter_2", "choose a parameter other than parameter 1")
        cleaned["parameters"] = [a for a in axes if a is not None]
        objectives = []
        for n in (1, 2):
            figure = (cleaned.get(f"objective_{n}") or "").strip()
            if figure:
                objectives.append([figure, cleaned.get(f"sense_{n}") or "min"])
        if len(objectives) == 1:
            missing = "objective_2" if cleaned.get("objective_1") else "objective_1"
            self.add_error(missing, "give two objectives for a Pareto front, or none")
        cleaned["objectives"] = objectives or None
        cleaned["regen"] = regen_value(cleaned.get("regen"))
        return cleaned


class CalibrationForm(ArchitectureJobForm):
    action = "calibrating it"

    architecture = forms.ModelChoiceField(queryset=_architectures())
    parameters = forms.MultipleChoiceField(
        choices=parameter_choices(CALIBRATION_PARAMETERS),
        widget=forms.CheckboxSelectMultiple,
        help_text="the parameters to fit",
    )
    bounds = forms.CharField(
        required=False,
        widget=forms.Textarea(attrs={"rows": 3}),
        help_text="one a line: parameter lower upper (e.g. body.drag_coefficient 0.2 0.4); "
        "blank: simcore's defaults",
    )
    log = forms.FileField(
        required=False,
        label="Logged drive (CSV)",
        help_text="a target: the logged signals; or give measured results below",
    )
    strategy = forms.ChoiceField(choices=STRATEGY_OR_SPEC, required=False)
    regen = forms.ChoiceField(choices=REGEN_OR_SPEC, required=False, label="Regen")
    max_nfev = forms.IntegerField(
        initial=60, min_value=1, max_value=500, label="Most residual evaluations"
    )
    name = forms.CharField(
        required=False,
        max_length=200,
        help_text="of the calibrated architecture; blank: '<name> (calibrated <date>)'",
    )

    def clean_log(self):
        upload = self.cleaned_data.get("log")
        self.logged_drive = parse_log_upload(upload) if upload else None
        return upload

    def clean_bounds(self):
        out = {}
        for number, line in enumerate((self.cleaned_data.get("bounds") or "").splitlines(), 1):
            cells = line.replace(",", " ").replace(":", " ").split()
            if not cells:
                continue
            try:
                if len(cells) != 3:
                    raise ValueError
                out[cells[0]] = [float(cells[1]), float(cells[2])]
            except ValueError:
                raise ValidationError(
                    f"line {number}: give a parameter and two numbers (lower upper)"
                ) from None
        return out or None

    def clean_name(self):
        return self.cleaned_data.get("name", "").strip()

    def clean(self):
        cleaned = super().clean()
        cleaned["regen"] = regen_value(cleaned.get("regen"))
        name, architecture = cleaned.get("name"), cleaned.get("architecture")
        if name and architecture is not None:
            taken = Architecture.objects.filter(project_id=architecture.project_id, name=name)
            if taken.exists():
                self.add_error("name", "an architecture with this name already exists here")
        return cleaned


class MeasuredTargetForm(forms.Form):
    test = forms.ChoiceField(
        choices=[("", "-")] + [c for c in TEST_CHOICES if c[0] != "all"], required=False
    )
    metric = forms.CharField(required=False, max_length=100, help_text="e.g. mpge")
    value = forms.FloatField(required=False)
    sigma = forms.FloatField(required=False, min_value=0)

    def clean(self):
        cleaned = super().clean()
        given = [k for k in ("test", "metric", "value") if cleaned.get(k) not in (None, "")]
        if given and len(given) < 3:
            for key in ("test", "metric", "value"):
                if key not in given and not self.has_error(key):
                    self.add_error(key, "give the test, metric and value")
        return cleaned

    def target(self) -> dict | None:
        data = self.cleaned_data
        if not data.get("test"):
            return None
        out = {"test": data["test"], "metric": data["metric"].strip(), "value": data["value"]}
        if data.get("sigma"):
            out["sigma"] = data["sigma"]
        return out


MeasuredTargetFormSet = forms.formset_factory(MeasuredTargetForm, extra=3, max_num=20)


class FastsimImportForm(ProjectChoiceMixin, forms.Form):
    file = forms.FileField(label="FASTSim 3 vehicle (YAML)")
    name = forms.CharField(required=False, max_length=200, help_text="blank: the file's name")

    def __init__(self, *args, user, **kwargs):
        super().__init__(*args, **kwargs)
        self.setup_project(user)
        # the new-architecture page holds this form and ArchitectureForm: ids of their own
        self.auto_id = "id_fastsim_%s"

    def clean(self):
        cleaned = super().clean()
        self.clean_project_choice()
        return cleaned

    def clean_file(self):
        from simcore.fastsim_import import parse_fastsim_yaml

        upload = self.cleaned_data["file"]
        text = read_text(upload)
        try:
            self.document = parse_fastsim_yaml(text, source=upload.name or "")
        except simcore.SimcoreInputError as exc:
            raise ValidationError(str(exc)) from None
        return upload

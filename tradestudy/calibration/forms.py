"""The forms of a new calibration and of its measured targets."""

from __future__ import annotations

from django import forms
from django.core.exceptions import ValidationError

from simcore.parameters import CALIBRATION_PARAMETERS
from simcore.procedures import metric_keys
from tradestudy.calibration.services import MAX_NFEV_LIMIT
from tradestudy.choices import TEST_CHOICES
from tradestudy.formatting import figure_heading
from tradestudy.forms import (
    REGEN_OR_SPEC,
    ArchitectureJobForm,
    architecture_queryset,
    parameter_choices,
    parse_log_upload,
    regen_value,
    strategy_field,
)
from tradestudy.models import Architecture


class CalibrationForm(ArchitectureJobForm):
    action = "calibrating it"

    architecture = forms.ModelChoiceField(queryset=architecture_queryset())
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
    strategy = strategy_field()
    regen = forms.ChoiceField(choices=REGEN_OR_SPEC, required=False, label="Regen")
    max_nfev = forms.IntegerField(
        initial=60, min_value=1, max_value=MAX_NFEV_LIMIT, label="Most residual evaluations"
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
        choices=[("", "Choose a test")] + [c for c in TEST_CHOICES if c[0] != "all"],
        required=False,
    )
    metric = forms.ChoiceField(
        choices=[("", "Choose a figure")] + [(k, figure_heading("", k)) for k in metric_keys()],
        required=False,
        help_text="a figure the test reports",
    )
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

"""The form of a new sweep: up to three swept parameters, the tests, the objectives."""

from __future__ import annotations

import math

from django import forms
from django.core.exceptions import ValidationError

import simcore
from simcore.parameters import SWEEP_PARAMETERS, resolve
from simcore.sweep import SENSES
from tradestudy.choices import TEST_CHOICES
from tradestudy.forms import (
    REGEN_OR_SPEC,
    ArchitectureJobForm,
    architecture_queryset,
    parameter_choices,
    regen_value,
    strategy_field,
)
from tradestudy.models import Sweep
from tradestudy.sweeps.services import objective_problem, strategy_problem

SENSE_WORDS = {"min": "lowest is best", "max": "highest is best"}
SENSE_CHOICES = [(s, SENSE_WORDS.get(s, s)) for s in SENSES]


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
    architecture = forms.ModelChoiceField(queryset=architecture_queryset())
    parameter_1, start_1, stop_1, num_1, values_1 = _axis_fields(1, True).values()
    parameter_2, start_2, stop_2, num_2, values_2 = _axis_fields(2, False).values()
    tests = forms.MultipleChoiceField(choices=TEST_CHOICES, widget=forms.CheckboxSelectMultiple)
    strategy = strategy_field()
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
                # the API's check: an objective the tests report
                problem = objective_problem(figure, cleaned.get("tests") or [])
                if problem and cleaned.get("tests"):
                    self.add_error(f"objective_{n}", problem)
        if len(objectives) == 1:
            missing = "objective_2" if cleaned.get("objective_1") else "objective_1"
            self.add_error(missing, "give two objectives for a Pareto front, or none")
        cleaned["objectives"] = objectives or None
        cleaned["regen"] = regen_value(cleaned.get("regen"))
        problem = strategy_problem(
            architecture, cleaned.get("strategy") or "", cleaned.get("tests") or []
        )
        if problem:
            self.add_error("strategy", problem)
        return cleaned

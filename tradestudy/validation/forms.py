"""The forms of a new validation and of attaching one to a test case."""

from __future__ import annotations

import math

from django import forms
from django.core.exceptions import ValidationError

from tradestudy.forms import (
    REGEN_OR_SPEC,
    STRATEGY_OR_SPEC,
    ArchitectureJobForm,
    architecture_queryset,
    parse_log_upload,
)


class ValidationForm(ArchitectureJobForm):
    action = "validating it"

    architecture = forms.ModelChoiceField(queryset=architecture_queryset())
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

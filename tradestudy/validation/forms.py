"""The forms of a new validation and of attaching one to a test case."""

from __future__ import annotations

from django import forms
from django.core.exceptions import ValidationError

from tradestudy.forms import (
    REGEN_OR_SPEC,
    ArchitectureJobForm,
    architecture_queryset,
    parse_log_upload,
    strategy_field,
)
from tradestudy.validation.services import resample_problem


class ValidationForm(ArchitectureJobForm):
    action = "validating it"

    architecture = forms.ModelChoiceField(queryset=architecture_queryset())
    file = forms.FileField(
        label="Logged drive (CSV)",
        help_text="time_s, speed_mps or speed_mph, optional grade, and any of motor_torque_nm, "
        "motor_torque_front_nm, motor_torque_rear_nm, battery_current_a, battery_voltage_v, soc",
    )
    name = forms.CharField(required=False, max_length=200, help_text="blank: the file's name")
    strategy = strategy_field()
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
        problem = resample_problem(value)  # the API's bound
        if problem:
            raise ValidationError(problem)
        return value

"""The pages of model validation, parameter sweeps, calibration and the FASTSim import: a form
that submits the job, and a page that follows its progress (polling the job's API resource)
and then shows its results and charts. Function views; every page needs a login, shows only the
jobs of the user's projects (another project's job is a 404) and submits a job only for an
editor of the architecture's project (a 403 otherwise)."""

from __future__ import annotations

import math

from django.core.exceptions import ValidationError

MAX_CHART_POINTS = 4000


def apply_errors(form, exc: ValidationError, fields: dict[str, str], fallback: str) -> None:
    """Report a service's ValidationError on the form fields it names."""
    for key, errors in exc.message_dict.items():
        target = fields.get(key, key if key in form.fields else fallback)
        form.add_error(target, errors)


def thin_out(values, step: int) -> list:
    return [None if not math.isfinite(v) else round(float(v), 6) for v in values[::step]]


# ---------------------------------------------------------------------------------------------
# Validation


# ---------------------------------------------------------------------------------------------
# Sweeps


# ---------------------------------------------------------------------------------------------
# Calibration


# ---------------------------------------------------------------------------------------------
# FASTSim import

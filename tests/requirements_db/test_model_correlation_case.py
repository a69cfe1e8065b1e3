"""The shipped model-correlation test case (TC-CAL-001) judges a validation's NCCP, so a
validation of the project's vehicle can be attached to it as evidence."""

from pathlib import Path

import pytest
from django.conf import settings

from requirements_db.forms import AttachValidationForm
from requirements_db.models import TestCase
from requirements_db.reference_data import load_reference_data

pytestmark = pytest.mark.django_db


def test_the_model_correlation_case_is_offered_for_a_validation():
    load_reference_data(Path(settings.BASE_DIR) / "fixtures")
    case = TestCase.objects.get(identifier="TC-CAL-001")
    assert (case.metric, case.comparator, case.threshold) == ("nccp_min", ">=", 0.9)
    form = AttachValidationForm(project_id=case.leg.project_id)
    assert case in form.fields["test_case"].queryset

"""Requirements and test cases refuse incomplete criteria, unknown metrics and parent loops."""

import pytest
from django.core.exceptions import ValidationError

from requirements_db.models import Requirement, TestCase

pytestmark = pytest.mark.django_db


def errors_of(instance):
    with pytest.raises(ValidationError) as caught:
        instance.full_clean()
    return caught.value.message_dict


def new_requirement(**values):
    base = {"identifier": "R-1", "title": "t", "text": "x", "category": "performance"}
    return Requirement(**{**base, **values})


def test_it_refuses_a_threshold_without_metric_and_comparator():
    errors = errors_of(new_requirement(threshold=6.5))
    assert errors == {
        "metric": ["is required when metric, comparator or threshold is given"],
        "comparator": ["is required when metric, comparator or threshold is given"],
    }


def test_it_refuses_a_metric_simcore_does_not_report():
    errors = errors_of(new_requirement(metric="top_speed_mph", comparator=">=", threshold=100))
    assert list(errors) == ["metric"]


def test_it_refuses_an_unknown_category_and_level():
    errors = errors_of(new_requirement(category="marketing", vmodel_level="XIL"))
    assert sorted(errors) == ["category", "vmodel_level"]


def test_it_refuses_a_requirement_as_its_own_ancestor(requirement):
    child = Requirement.objects.create(
        identifier="R-2", title="child", text="x", category="performance", parent=requirement
    )
    requirement.parent = child
    assert errors_of(requirement) == {"parent": ["a requirement cannot be its own ancestor"]}


def test_it_describes_a_measurable_criterion(requirement):
    assert requirement.is_measurable
    assert requirement.criterion_text == "ivm60_s <= 6.5 s"
    assert new_requirement().criterion_text == ""


def test_it_refuses_required_signals_that_are_not_a_list_of_names(test_case):
    test_case.required_signals = "vehicle_speed_mps"
    assert errors_of(test_case) == {"required_signals": ["must be a list of signal names"]}


def test_it_refuses_a_test_case_comparator_without_threshold(leg):
    case = TestCase(identifier="TC-1", title="t", leg=leg, metric="mpge", comparator=">=")
    assert errors_of(case) == {
        "threshold": ["is required when metric, comparator or threshold is given"]
    }

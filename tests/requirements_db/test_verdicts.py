"""Verdicts from a measurable criterion and a result dict."""

import math

import pytest

from requirements_db.models import TestCase
from requirements_db.verification import meets, verdict


@pytest.mark.parametrize(
    ("value", "comparator", "threshold", "expected"),
    [
        (6.1, "<=", 6.5, True),
        (6.5, "<=", 6.5, True),
        (6.6, "<=", 6.5, False),
        (6.5, "<", 6.5, False),
        (292.0, ">=", 250.0, True),
        (249.9, ">=", 250.0, False),
        (250.0, ">", 250.0, False),
        (0.1 + 0.2, "==", 0.3, True),
        (math.nan, "<=", 6.5, False),
    ],
)
def test_it_compares_a_value_with_the_threshold(value, comparator, threshold, expected):
    assert meets(value, comparator, threshold) is expected


def test_it_refuses_an_unknown_comparator():
    with pytest.raises(ValueError) as caught:
        meets(1.0, "=<", 2.0)
    assert str(caught.value) == "comparator must be one of <=, <, >=, >, =="


def test_it_judges_a_test_case_on_its_metric():
    case = TestCase(metric="ivm60_s", comparator="<=", threshold=6.5)
    assert verdict(case, {"test": "ivm60", "ivm60_s": 5.88}) is True
    assert verdict(case, {"test": "ivm60", "ivm60_s": 7.0}) is False
    assert verdict(case, {"test": "udds", "mpge": 131.0}) is None
    assert verdict(TestCase(), {"ivm60_s": 5.0}) is None

"""The shipped PSC requirement set: consistent, measurable where it should be, loaded once."""

import json
from pathlib import Path

import pytest

from requirements_db.choices import METRICS
from requirements_db.models import ChangeRecord, Requirement, TestCase
from requirements_db.requirement_sets import load_requirement_set

PATH = Path(__file__).resolve().parents[2] / "fixtures" / "requirements" / "psc_requirements.json"
DATA = json.loads(PATH.read_text(encoding="utf-8"))


def test_it_names_only_known_requirements_legs_and_metrics():
    identifiers = {r["identifier"] for r in DATA["requirements"]}
    legs = {leg["identifier"] for leg in DATA["test_legs"]}
    for r in DATA["requirements"]:
        assert r.get("parent") in identifiers | {None}
        assert r.get("metric", "ivm60_s") in METRICS
    for case in DATA["test_cases"]:
        assert case["leg"] in legs
        assert set(case["requirements"]) <= identifiers
        assert case.get("metric", "ivm60_s") in METRICS


def test_it_has_the_performance_targets():
    targets = {
        r["metric"]: (r["comparator"], r["threshold"], r["unit"])
        for r in DATA["requirements"]
        if "metric" in r
    }
    assert targets["ivm60_s"] == ("<=", 6.5, "s")
    assert targets["t50_70_s"] == ("<=", 4.0, "s")
    assert targets["braking_distance_m"] == ("<=", 45.0, "m")
    assert targets["range_adjusted_mi"] == (">=", 250.0, "mi")


def test_it_has_a_test_leg_of_each_kind():
    assert sorted(leg["kind"] for leg in DATA["test_legs"]) == [
        "calibration",
        "cavs",
        "energy_consumption",
        "functionality",
        "performance",
        "systems_safety",
    ]


@pytest.mark.django_db
def test_it_loads_once_and_then_changes_nothing():
    first = load_requirement_set(PATH)
    assert first["created"] == len(DATA["requirements"]) + len(DATA["test_legs"]) + len(
        DATA["test_cases"]
    )
    records = ChangeRecord.objects.count()
    assert load_requirement_set(PATH) == {"created": 0, "changed": 0}
    assert ChangeRecord.objects.count() == records
    assert Requirement.objects.filter(parent__isnull=True).count() == 9
    braking = TestCase.objects.get(identifier="TC-PERF-003")
    assert (braking.test, braking.metric, braking.threshold) == (
        "braking",
        "braking_distance_m",
        45,
    )
    assert [r.identifier for r in braking.requirements.all()] == ["PSC-PERF-003"]

"""load_reference_data fills the library, requirements and risk matrix; a second run changes
nothing."""

import json
from io import StringIO
from pathlib import Path

import pytest
from django.apps import apps
from django.core.management import call_command

from requirements_db.models import ChangeRecord, Requirement, TestCase, TestLeg
from tradestudy.models import (
    Architecture,
    DriveCycle,
    DriveUnit,
    RiskCase,
    RiskMatrix,
    RiskRating,
    Study,
    TradeOffMatrix,
)
from tradestudy.risk.services import risk_summary

pytestmark = pytest.mark.django_db

FIXTURES = Path(__file__).resolve().parents[2] / "fixtures"


def snapshot():
    """Every row of both apps (including many-to-many link tables), as plain values."""
    rows = {}
    for label in ("tradestudy", "requirements_db"):
        for model in apps.get_app_config(label).get_models(include_auto_created=True):
            rows[model._meta.label] = list(model.objects.order_by("pk").values())
    return rows


def load():
    out = StringIO()
    call_command("load_reference_data", stdout=out)
    return out.getvalue()


def test_it_changes_nothing_the_second_time():
    load()
    first = snapshot()
    output = load()
    assert output == "Reference data already loaded; nothing changed.\n"
    assert snapshot() == first


def test_it_loads_the_cycles_and_the_reference_architectures():
    load()
    assert sorted(DriveCycle.objects.values_list("name", flat=True)) == [
        "hwfet",
        "udds",
        "us06",
        "wltc3b",
    ]
    udds = DriveCycle.objects.get(name="udds")
    assert len(udds.time_s) == len(udds.speed_mps) == 1370
    assert udds.source == "builtin"

    for path in sorted((FIXTURES / "vehicles").glob("*.json")):
        document = json.loads(path.read_text(encoding="utf-8"))
        assert Architecture.objects.get(name=document["name"]).to_spec() == document
    assert Architecture.objects.count() == 5
    assert DriveUnit.objects.filter(name="generic").exists()


def test_it_loads_the_requirement_set_and_test_plan():
    load()
    data = json.loads((FIXTURES / "requirements" / "psc_requirements.json").read_text())
    assert Requirement.objects.count() == len(data["requirements"])
    assert TestLeg.objects.count() == len(data["test_legs"])
    assert TestCase.objects.count() == len(data["test_cases"])
    ivm = Requirement.objects.get(metric="ivm60_s")
    assert (ivm.comparator, ivm.threshold, ivm.unit) == ("<=", 6.5, "s")
    assert ivm.parent.identifier == "PSC-PERF-000"
    assert list(TestCase.objects.get(metric="ivm60_s").requirements.all()) == [ivm]
    assert ChangeRecord.objects.filter(changed_by_name="load_reference_data").exists()


def test_it_loads_the_risk_matrix_with_arch1_preferred():
    load()
    matrix = RiskMatrix.objects.get()
    assert matrix.architectures.count() == 3
    assert RiskCase.objects.filter(matrix=matrix).count() == 12
    assert RiskRating.objects.count() == 36
    summary = risk_summary(matrix)
    assert summary.missing == []
    assert {a.name: total for a, total in summary.totals.items()} == {
        "Architecture 1 - eFAD + iDM-190 AWD": 903,
        "Architecture 2 - AAM single motor RWD": 1049,
        "Architecture 3 - dual iDM-190 AWD": 1106,
    }
    assert summary.preferred.name == "Architecture 1 - eFAD + iDM-190 AWD"
    assert TradeOffMatrix.objects.get().risk_matrix == matrix
    assert Study.objects.count() == 2


def test_it_puts_back_a_row_that_was_edited():
    load()
    RiskRating.objects.filter(pk=RiskRating.objects.first().pk).update(severity=1)
    assert "risk matrix rows: 1 written" in load()
    assert load() == "Reference data already loaded; nothing changed.\n"

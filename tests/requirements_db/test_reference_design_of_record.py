"""``run_reference_study`` makes the architecture the risk matrix prefers the default project's
design of record, and keeps one an owner chose."""

from io import StringIO
from pathlib import Path

import pytest
from django.conf import settings
from django.core.management import call_command

from evstudy.projects.models import default_project
from evstudy.projects.services import choose_design_of_record
from requirements_db.reference_data import load_reference_data
from tradestudy.models import Architecture, RiskMatrix
from tradestudy.risk.services import risk_summary

pytestmark = pytest.mark.django_db


@pytest.fixture
def reference(monkeypatch):
    load_reference_data(Path(settings.BASE_DIR) / "fixtures")
    # the studies' runs are not what this is about: nothing is simulated
    monkeypatch.setattr(
        "requirements_db.management.commands.run_reference_study.run_study_inline",
        lambda study, force=False: (0, 0, 0),
    )
    return risk_summary(RiskMatrix.objects.get(project=default_project())).preferred


def test_it_makes_the_preferred_architecture_the_design_of_record(reference):
    out = StringIO()
    call_command("run_reference_study", stdout=out, stderr=StringIO())
    assert default_project().design_of_record == reference
    assert f"Design of record: {reference.name}" in out.getvalue()


def test_it_keeps_the_design_of_record_an_owner_chose(reference):
    other = Architecture.objects.filter(project=default_project()).exclude(pk=reference.pk)[0]
    choose_design_of_record(default_project(), other)
    call_command("run_reference_study", stdout=StringIO(), stderr=StringIO())
    assert default_project().design_of_record == other

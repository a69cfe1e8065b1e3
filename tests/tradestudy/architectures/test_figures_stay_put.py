"""A sweep and a calibration on an architecture leave its own figures, its compare column and
its trade-off total where they were; the API gives what the command line gives for its spec."""

from io import StringIO
from pathlib import Path

import pytest
from django.conf import settings
from django.core.management import call_command
from rest_framework.test import APIClient

from simcore import procedures
from simcore.spec import parse_spec
from tradestudy.calibration import services as calibration_services
from tradestudy.comparison import comparison
from tradestudy.jobs import claims
from tradestudy.jobs.runs import execute_run, queue_run
from tradestudy.models import (
    Architecture,
    CalibrationJob,
    Sweep,
    TradeOffCriterion,
    TradeOffMatrix,
    TradeOffScore,
)
from tradestudy.risk.services import trade_off_summary

pytestmark = pytest.mark.django_db

LYRIQ = "2023 Cadillac LYRIQ RWD (stock)"
ARCH2 = "Architecture 2 - AAM single motor RWD"


@pytest.fixture
def reference(no_dispatch):
    from requirements_db.reference_data import load_reference_data

    load_reference_data(Path(settings.BASE_DIR) / "fixtures")
    return {a.name: a for a in Architecture.objects.all()}


@pytest.fixture
def no_dispatch(monkeypatch):
    monkeypatch.setattr("tradestudy.jobs.transport.dispatch", lambda *a, **k: None)


def api_figures(architecture, superuser) -> dict:
    client = APIClient()
    client.force_authenticate(superuser)
    response = client.get(f"/api/v1/architectures/{architecture.pk}/figures/?headline=true")
    assert response.status_code == 200, response.content
    return {(f["test"], f["key"]): f for f in response.json()["figures"]}


@pytest.fixture
def superuser(django_user_model):
    return django_user_model.objects.create_superuser("root", "root@example.com", "pw-12345678")


def test_a_sweep_and_a_calibration_move_no_figure(reference, superuser):
    lyriq, arch2 = reference[LYRIQ], reference[ARCH2]
    for architecture in (lyriq, arch2):
        execute_run(queue_run(architecture, "ivm60").id)
    cli = procedures.run_test(parse_spec(lyriq.to_spec()), "ivm60")["ivm60_s"]
    matrix = TradeOffMatrix.objects.create(name="pick", project=lyriq.project)
    matrix.architectures.set([lyriq, arch2])
    cost = TradeOffCriterion.objects.create(
        matrix=matrix, name="Cost", direction="lower", weight=1, order=1
    )
    TradeOffScore.objects.create(criterion=cost, architecture=lyriq, value=20000)
    TradeOffScore.objects.create(criterion=cost, architecture=arch2, value=18000)
    TradeOffCriterion.objects.create(
        matrix=matrix,
        name="IVM-60",
        kind="simulated",
        test="ivm60",
        metric="ivm60_s",
        direction="lower",
        weight=1,
        order=2,
    )

    def snapshot():
        figures = api_figures(lyriq, superuser)[("ivm60", "ivm60_s")]
        page = comparison([lyriq, arch2])
        column = [row["values"] for row in page["figure_rows"]]
        return figures["value"], figures["current"], column, trade_off_summary(matrix).result

    before = snapshot()
    assert before[0] == pytest.approx(cli, abs=1e-9) and before[1] is True
    assert before[0] == pytest.approx(5.80, abs=0.05)  # PHYSICS.md: the stock LYRIQ
    assert before[3] is not None

    out = StringIO()
    call_command("run_sweep", stdout=out)  # the shipped mass sweep of the stock LYRIQ
    assert "11 points, 11 runs (0 failed)" in out.getvalue()
    assert Sweep.objects.get(architecture=lyriq).runs.count() == 11

    job = calibration_services.submit_calibration(
        lyriq,
        ["body.drag_coefficient"],
        [{"test": "hwfet", "metric": "energy_kwh_per_100mi", "value": 25.0}],
        max_nfev=3,
    )
    assert calibration_services.execute_calibration(claims.claim_run(job.pk, CalibrationJob).claim)
    job.refresh_from_db()
    assert job.status == "succeeded" and job.calibrated_architecture is not None

    after = snapshot()
    assert after[:3] == before[:3]
    assert after[3].totals == before[3].totals

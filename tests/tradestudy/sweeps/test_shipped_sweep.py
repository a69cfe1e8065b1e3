"""The shipped sweep (stock LYRIQ, mass sensitivity of IVM-60) is loaded by
load_reference_data, idempotently, and ``manage.py run_sweep`` runs it in-process."""

from io import StringIO

import numpy as np
import pytest
from django.core.management import call_command

from simcore.sweep import linear_sensitivity
from tradestudy.models import Sweep
from tradestudy.sweeps.services import sweep_points

pytestmark = pytest.mark.django_db

NAME = "Stock LYRIQ RWD: mass sensitivity of IVM-60"


def load() -> str:
    out = StringIO()
    call_command("load_reference_data", stdout=out)
    return out.getvalue()


def test_it_loads_the_shipped_sweep_once_and_runs_it():
    load()
    sweep = Sweep.objects.get(name=NAME)
    assert (
        sweep.architecture.name.startswith("Cadillac LYRIQ") or "LYRIQ" in sweep.architecture.name
    )
    assert sweep.parameters[0]["path"] == "body.mass_kg" and sweep.points == 11
    assert (sweep.tests, sweep.submitted_at) == (["ivm60"], None)
    assert "nothing changed" in load()

    out = StringIO()
    call_command("run_sweep", stdout=out)
    assert "11 points, 11 runs (0 failed)" in out.getvalue()
    sweep.refresh_from_db()
    assert (sweep.status, sweep.progress) == ("succeeded", 100)
    points = sweep_points(sweep)
    mass = [p["values"]["body.mass_kg"] for p in points]
    ivm60 = [p["results"]["ivm60"]["ivm60_s"] for p in points]
    assert mass == pytest.approx(np.linspace(2300, 3300, 11).tolist())
    assert all(np.diff(ivm60) > 0)
    # README: the stock LYRIQ's IVM-60 rises about 0.22 s per 100 kg
    assert 100 * linear_sensitivity(mass, ivm60)["slope"] == pytest.approx(0.22, abs=0.03)

    again = StringIO()
    call_command("run_sweep", stdout=again)
    assert again.getvalue() == ""  # nothing left unsubmitted
    assert "nothing changed" in load()

"""A run stores the command line's figures and every sample of every series, compactly."""

import json

import numpy as np
import pytest

import simcore
from simcore import procedures
from simcore.cycles import builtin_cycle
from simcore.result import SERIES, STEP_SERIES
from tradestudy.jobs import runs as run_jobs
from tradestudy.jobs.api import flatten
from tradestudy.models import RunSeries

pytestmark = pytest.mark.django_db


def test_it_keeps_every_sample_of_a_cycle(architecture):
    run = run_jobs.execute_run(run_jobs.queue_run(architecture, "udds", strategy="TA").id)
    assert run.status == "succeeded", run.error
    (stored,) = run.series.all()
    arrays = stored.arrays()
    samples = len(builtin_cycle("udds").time_s)
    assert samples == 1370
    assert stored.part == "udds" and stored.samples == samples
    assert set(SERIES) | set(STEP_SERIES) | {"time_s", "reference_mps"} <= set(arrays)
    assert len(arrays["speed_mps"]) == samples
    assert len(arrays["battery_current_a"]) == samples - 1
    assert arrays["time_s"].dtype == np.float64 and arrays["soc"].dtype == np.float32


def test_it_stores_the_series_in_a_fraction_of_their_json_size(architecture):
    run = run_jobs.execute_run(run_jobs.queue_run(architecture, "udds").id)
    stored = run.series.get()
    arrays = stored.arrays()
    as_json = json.dumps({name: values.tolist() for name, values in arrays.items()})
    assert len(bytes(stored.data)) < len(as_json) / 5
    # float32 compressed: under 3 bytes a value
    assert len(bytes(stored.data)) < 3 * sum(len(values) for values in arrays.values())


def test_it_stores_the_same_figures_as_simcore(architecture):
    run = run_jobs.execute_run(
        run_jobs.queue_run(architecture, "hwfet", strategy="TA", regen=False).id
    )
    expected = simcore.run_test(simcore.parse_spec(run.spec), "hwfet", strategy="TA", regen=False)
    assert set(run.results) == set(expected)
    for key, value in flatten(expected).items():
        if key != "wall_time_s":
            assert flatten(run.results)[key] == pytest.approx(value), key


def test_it_assembles_range_from_its_parts_as_simcore_does(architecture):
    run = run_jobs.execute_run(run_jobs.queue_run(architecture, "range").id)
    expected = simcore.run_test(simcore.parse_spec(run.spec), "range")
    assert set(run.results) == set(expected)
    assert run.results["range_combined_mi"] == pytest.approx(expected["range_combined_mi"])
    assert run.results["udds"]["energy_kwh_per_100mi"] == pytest.approx(
        expected["udds"]["energy_kwh_per_100mi"]
    )
    assert sorted(RunSeries.objects.filter(run=run).values_list("part", flat=True)) == [
        "hwfet",
        "udds",
    ]


def test_it_reports_progress_between_the_parts_of_all(architecture, monkeypatch):
    seen = []
    original = run_jobs.report_progress
    monkeypatch.setattr(
        run_jobs, "report_progress", lambda claim, p: (seen.append(p), original(claim, p))
    )
    run = run_jobs.execute_run(run_jobs.queue_run(architecture, "all").id)
    assert run.status == "succeeded", run.error
    assert seen == sorted(seen) and len(seen) == len(procedures.parts_of("all")) - 1
    assert seen[0] > 0 and seen[-1] < 100 and run.progress == 100
    assert set(run.results) == {*procedures.parts_of("all"), "range"}
    assert run.series.count() == len(procedures.parts_of("all"))


def test_it_marks_a_run_failed_with_simcores_message(architecture):
    run = run_jobs.queue_run(architecture, "udds")
    run.spec["body"]["mass_kg"] = -5
    run.save(update_fields=["spec"])
    run = run_jobs.execute_run(run.id)
    assert (run.status, run.progress) == ("failed", 100)
    assert run.error == "body.mass_kg: must be > 0 (got -5)"
    assert not run.series.exists() and run.results is None

"""An architecture's figures are its own: the newest succeeded run of its current spec, never a
sweep point, and a run of an older spec only as stale (tradestudy.figures)."""

import itertools
from datetime import timedelta

import pytest
from django.utils import timezone

import simcore
from tradestudy.architectures.services import architecture_from_spec
from tradestudy.comparison import figure_rows, missing_combinations
from tradestudy.figures import figures_for, figures_of, physics_of, spec_changes
from tradestudy.models import Run, Sweep

pytestmark = pytest.mark.django_db

_seconds = itertools.count()


def a_run(architecture, test, results, **fields):
    """A succeeded run of the architecture as it is now, finished after the previous one."""
    values = {
        "architecture": architecture,
        "test": test,
        "status": "succeeded",
        "results": results,
        "spec": architecture.to_spec(),
        "simcore_version": simcore.__version__,
        "finished_at": timezone.now() + timedelta(seconds=next(_seconds)),
    }
    values.update(fields)
    return Run.objects.create(**values)


@pytest.fixture
def architecture(spec_document):
    return architecture_from_spec(spec_document)


def ivm60(architecture):
    return figures_for(architecture).figure("ivm60", "ivm60_s")


def test_it_takes_the_newest_run_of_the_current_spec(architecture):
    a_run(architecture, "ivm60", {"ivm60_s": 6.0})
    newest = a_run(architecture, "ivm60", {"ivm60_s": 5.9})
    figure = ivm60(architecture)
    assert (figure.value, figure.current, figure.standing.run) == (5.9, True, newest)
    assert figure.text == "5.90 s"


def test_it_never_takes_a_sweep_point(architecture):
    own = a_run(architecture, "ivm60", {"ivm60_s": 5.9})
    sweep = Sweep.objects.create(
        name="mass", architecture=architecture, parameters=[], tests=["ivm60"]
    )
    # a newer point of the very same spec still belongs to the sweep, not to the architecture
    a_run(architecture, "ivm60", {"ivm60_s": 7.2}, sweep=sweep, point_index=0)
    assert ivm60(architecture).standing.run == own
    assert figure_rows(figures_of([architecture]))[0]["values"] == [5.9]


def test_it_ignores_failed_runs_and_other_settings(architecture):
    a_run(architecture, "ivm60", {"ivm60_s": 5.9})
    a_run(architecture, "ivm60", {"ivm60_s": 1.0}, status="failed")
    a_run(architecture, "ivm60", {"ivm60_s": 2.0}, strategy="TA")
    a_run(architecture, "ivm60", {"ivm60_s": 3.0}, regen=False)
    assert ivm60(architecture).value == 5.9
    # asked for, the other settings stand for their own figures
    entry = figures_for(architecture)
    assert entry.figure("ivm60", "ivm60_s", "TA", True).value == 2.0
    assert entry.figure("ivm60", "ivm60_s", architecture.strategy, False).value == 3.0


def test_a_run_naming_the_specs_own_settings_counts_as_its_own(architecture):
    a_run(architecture, "ivm60", {"ivm60_s": 5.9}, strategy=architecture.strategy, regen=True)
    assert ivm60(architecture).current


def test_a_figure_of_an_older_spec_is_stale_and_says_what_changed(architecture):
    old = a_run(architecture, "ivm60", {"ivm60_s": 5.9})
    body = architecture.body
    body.mass_kg = 3300.0
    body.save()
    architecture.refresh_from_db()
    figure = ivm60(architecture)
    assert (figure.value, figure.current, figure.standing.run) == (5.9, False, old)
    (reason,) = figure.standing.stale_reasons
    assert "body.mass_kg 2750 -> 3300" in reason
    cell = figure.cell()
    assert cell["stale"] and not cell["current"]
    # stale means missing to the comparison: "run the missing runs" re-runs it
    assert (architecture, "ivm60", "", None) in missing_combinations(figures_of([architecture]))
    # a run of the new spec replaces it
    fresh = a_run(architecture, "ivm60", {"ivm60_s": 6.6})
    assert ivm60(architecture).standing.run == fresh and ivm60(architecture).current


def test_a_stale_value_never_wins_a_row(architecture, spec_document):
    spec_document["name"] = "other"
    other = architecture_from_spec(spec_document)
    a_run(architecture, "ivm60", {"ivm60_s": 5.0})
    a_run(other, "ivm60", {"ivm60_s": 6.0})
    other.controller = {**other.controller, "pedal_exponent": 1.5}
    other.save()
    architecture.controller = {**architecture.controller, "pedal_exponent": 1.5}
    architecture.save()  # both stale now: no best
    row = figure_rows(figures_of([architecture, other]))[0]
    assert [c.get("best") for c in row["cells"]] == [None, None]
    a_run(other, "ivm60", {"ivm60_s": 6.0})
    row = figure_rows(figures_of([architecture, other]))[0]
    assert [c.get("best", False) for c in row["cells"]] == [False, False]  # one current value
    a_run(architecture, "ivm60", {"ivm60_s": 5.0})
    row = figure_rows(figures_of([architecture, other]))[0]
    assert [c["best"] for c in row["cells"]] == [True, False]
    assert [c.get("delta") for c in row["cells"]] == [None, "+1.00"]


def test_a_new_name_or_notes_leave_the_figures_current(architecture):
    a_run(architecture, "ivm60", {"ivm60_s": 5.9})
    architecture.name = "renamed"
    architecture.notes = "a note"
    architecture.save()
    assert ivm60(architecture).current


def test_a_run_of_another_simcore_version_is_stale(architecture):
    a_run(architecture, "ivm60", {"ivm60_s": 5.9}, simcore_version="0.0.1")
    figure = ivm60(architecture)
    assert figure.value == 5.9 and not figure.current
    assert "simcore changed after the run (0.0.1 ->" in figure.standing.stale_reasons[0]


def test_it_reads_a_part_of_an_all_or_range_run(architecture):
    a_run(architecture, "all", {"ivm60": {"ivm60_s": 5.8}, "range": {"range_adjusted_mi": 290}})
    a_run(architecture, "range", {"udds": {"range_mi": 400.0}, "range_adjusted_mi": 280.0})
    entry = figures_for(architecture)
    assert entry.figure("ivm60", "ivm60_s").value == 5.8
    assert entry.figure("udds", "range_mi").value == 400.0
    assert entry.figure("range", "range_adjusted_mi").value == 280.0  # the newer run
    assert entry.figure("hwfet", "range_mi").value is None


def test_spec_changes_name_each_leaf():
    old = {"name": "a", "body": {"mass_kg": 2000.0, "notes": "x"}, "controller": {}}
    new = {"name": "b", "body": {"mass_kg": 2100.0}, "controller": {"regen": False}}
    assert spec_changes(old, new) == [
        "body.mass_kg 2000 -> 2100",
        "controller.regen unset -> False",
    ]
    assert physics_of(old)["body"] == {"mass_kg": 2000.0}


def test_a_current_run_without_the_figure_stands_over_an_older_value(architecture):
    a_run(architecture, "0-100", {"t0_100_kmh_s": 5.1})
    architecture.body.mass_kg = 9000.0
    architecture.body.save()
    architecture.refresh_from_db()
    newest = a_run(architecture, "0-100", {"t0_100_kmh_s": None})  # never reached 100 km/h
    figure = figures_for(architecture).figure("0-100", "t0_100_kmh_s")
    assert (figure.value, figure.standing.run, figure.standing.current) == (None, newest, True)
    assert not missing_of(architecture, "0-100")


def missing_of(architecture, test):
    return [m for m in missing_combinations(figures_of([architecture])) if m[1] == test]


def test_a_cycle_run_goes_stale_when_its_cycle_changes(architecture):
    from tradestudy.jobs.runs import cycle_trace
    from tradestudy.models import DriveCycle

    cycle = DriveCycle.objects.create(name="ramp", time_s=[0, 1, 2], speed_mps=[0, 1, 2])
    a_run(architecture, "cycle", {"energy_kwh_per_100mi": 20.0}, cycle=cycle,
          cycle_trace=cycle_trace(cycle))  # fmt: skip
    entry = figures_for(architecture)
    assert entry.figure("cycle", "energy_kwh_per_100mi", cycle=cycle.pk).current
    cycle.speed_mps = [0, 2, 4]
    cycle.save()
    figure = figures_for(architecture).figure("cycle", "energy_kwh_per_100mi", cycle=cycle.pk)
    assert figure.value == 20.0 and not figure.current
    assert figure.standing.stale_reasons == ("the cycle ramp changed after the run",)


def test_no_delta_is_taken_from_or_against_a_stale_value(architecture, spec_document):
    spec_document["name"] = "other"
    other = architecture_from_spec(spec_document)
    a_run(architecture, "ivm60", {"ivm60_s": 5.0})
    a_run(other, "ivm60", {"ivm60_s": 6.0})
    architecture.controller = {**architecture.controller, "pedal_exponent": 1.5}
    architecture.save()  # the baseline's value is stale now
    row = figure_rows(figures_of([architecture, other]))[0]
    assert [c.get("delta") for c in row["cells"]] == [None, None]

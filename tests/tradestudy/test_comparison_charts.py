"""The chart specs of the run and comparison pages (tradestudy.comparison): a performance test
plotted from its pedal or brake step, the reference drawn over the vehicles, the speed error
beneath a cycle, and one panel per architecture where traces would pile up on one axis."""

from importlib import import_module

import numpy as np
import pytest

from simcore import procedures
from simcore.procedures import PROCEDURES
from simcore.spec import parse_spec
from simcore.vehicle import Vehicle
from tests.requirements_factories import architecture_named, succeeded_run
from tests.tradestudy.jobs.conftest import vehicle_document
from tradestudy.comparison import (
    LEAD_IN_S,
    PEDAL_SPEEDS_MPH,
    PERFORMANCE_STEPS,
    envelope_chart,
    pedal_charts,
    run_chart,
    trace_charts,
)
from tradestudy.figures import figures_of

pytestmark = pytest.mark.django_db


def traces_of(chart: dict) -> list[dict]:
    """The chart's traces in drawing order (the fetched ones after the given ones)."""
    return [*chart.get("traces", []), *(t for source in chart["fetch"] for t in source["traces"])]


def test_it_plots_a_performance_test_from_its_step():
    run = succeeded_run(architecture_named("Launcher"), {}, test="ivm60")
    for part, (step_s, _) in PERFORMANCE_STEPS.items():
        chart = run_chart(run, part)
        (source,) = chart["fetch"]
        assert source["shift_s"] == step_s and source["start_s"] == -LEAD_IN_S
        assert chart["layout"]["xaxis"]["title"]["text"].startswith("time from")
        assert "panels" not in chart  # a step the vehicle cannot follow has no error to show
    assert run_chart(run, "ivm60")["layout"]["xaxis"]["title"]["text"] == "time from launch (s)"


class ReferenceBuiltError(Exception):
    """Stops a procedure at its simulate() call, carrying the cycle it built."""


def test_it_shifts_each_performance_test_by_where_its_procedure_steps(monkeypatch):
    """The steps of PERFORMANCE_STEPS are where the procedures' references jump."""

    def capture(vehicle, cycle, *args, **kwargs):
        raise ReferenceBuiltError(cycle)

    for module in ("base", "braking", "fifty_seventy"):  # where the procedures simulate
        monkeypatch.setattr(import_module(f"simcore.procedures.{module}"), "simulate", capture)
    vehicle = Vehicle(parse_spec(vehicle_document()))
    assert set(PERFORMANCE_STEPS) == set(procedures.names(procedures.PERFORMANCE))
    for name, (step_s, _) in PERFORMANCE_STEPS.items():
        with pytest.raises(ReferenceBuiltError) as stepped:
            PROCEDURES[name].run(vehicle, "FR", True)
        cycle = stepped.value.args[0]
        jump = int(np.argmax(np.abs(np.diff(cycle.speed_mps))))
        assert cycle.time_s[jump] == pytest.approx(step_s), name


def test_it_draws_the_reference_over_the_speed_and_the_speed_error_beneath():
    run = succeeded_run(architecture_named("Cycler"), {}, test="udds")
    traces = traces_of(run_chart(run, "udds"))
    assert traces[-1]["y"] == "reference_mps"
    (error,) = [t for t in traces if t.get("minus")]
    assert error["y"] == "speed_mps" and error["minus"] == "reference_mps" and error["panel"] == 1


def test_it_compares_cycles_in_panels_with_the_reference_on_top():
    first, second = architecture_named("First AWD"), architecture_named("Second AWD")
    for arch in (first, second):
        succeeded_run(arch, {"energy_kwh_per_100mi": 20.0}, test="udds")
    speed, torque, soc = trace_charts(figures_of([first, second]), "udds")

    traces = traces_of(speed)
    assert traces[-1]["y"] == "reference_mps" and traces[-1]["name"] == "UDDS reference"
    errors = [t for t in traces if t.get("minus") == "reference_mps"]
    assert [t["name"] for t in errors] == ["First AWD error", "Second AWD error"]
    assert {t["panel"] for t in errors} == {1}

    # one panel per architecture, front and rear in each, one legend entry per axle
    assert [p["title"] for p in torque["panels"]] == ["First AWD", "Second AWD"]
    traces = traces_of(torque)
    assert [(t["panel"], t["name"]) for t in traces] == [
        (0, "front"),
        (0, "rear"),
        (1, "front"),
        (1, "rear"),
    ]
    assert [t["showlegend"] for t in traces] == [True, True, False, False]
    assert "panels" not in soc


def test_it_names_each_architecture_once_however_many_curves_it_has():
    archs = [architecture_named("First AWD"), architecture_named("Second AWD")]
    vehicles = [(arch, Vehicle(parse_spec(arch.to_spec()))) for arch in archs]
    _, torque = pedal_charts(vehicles)
    assert [p["title"] for p in torque["panels"]] == [f"at {v} mph" for v in PEDAL_SPEEDS_MPH]
    assert [t["name"] for t in torque["traces"] if t["showlegend"]] == ["First AWD", "Second AWD"]
    # one curve per drive unit, its motoring and regen limits in it
    envelopes = envelope_chart(vehicles)["traces"]
    assert len(envelopes) == 4 and all(None in t["y"] for t in envelopes)

"""Sweeps: expansion into points, a run per point, the Pareto front, the shipped LYRIQ example."""

import copy
import json
import math
from pathlib import Path

import numpy as np
import pytest

from simcore import SimcoreInputError
from simcore.sweep import (
    SweepDefinition,
    expand,
    load_sweep,
    pareto_front,
    parse_sweep,
    run_point,
    run_sweep,
    sweep_axis,
)

from .conftest import VEHICLES_DIR

SWEEPS_DIR = Path(__file__).resolve().parents[2] / "fixtures" / "sweeps"


@pytest.fixture(scope="module")
def stock():
    return json.loads((VEHICLES_DIR / "lyriq_stock_rwd.json").read_text())


def test_the_shipped_example_ivm60_rises_with_mass():
    sweep = load_sweep(SWEEPS_DIR / "lyriq_mass_ivm60.json")
    seen = []
    result = run_sweep(sweep, progress=lambda done, total: seen.append((done, total)))
    assert seen[-1] == (11, 11)
    mass = [p.values["body.mass_kg"] for p in result.points]
    assert mass[0] == 2300 and mass[-1] == 3300
    ivm60 = result.values("ivm60_s")
    assert np.all(np.isfinite(ivm60))
    assert np.all(np.diff(ivm60) > 0)  # monotonic in mass
    sens = result.sensitivity("ivm60_s", "mass")
    per_100kg = 100.0 * sens["slope"]
    # a power-limited launch: t ~ m, about 5.8 s x 100 / 2681 kg = 0.22 s per 100 kg
    assert 0.18 < per_100kg < 0.26
    assert sens["r_squared"] > 0.999
    out = json.loads(json.dumps(result.to_dict()))
    assert out["points"][0]["results"]["ivm60"]["ivm60_s"] == pytest.approx(ivm60[0])


def test_two_parameters_expand_into_the_grid(stock):
    before = copy.deepcopy(stock)
    axes = [
        sweep_axis("mass", values=[2500, 2700, 2900]),
        sweep_axis("drive_units[rear].gear_ratio", start=10.0, stop=12.0, num=2),
    ]
    points = expand(stock, axes)
    assert stock == before
    assert len(points) == 6
    assert [p.values["body.mass_kg"] for p in points] == [2500, 2500, 2700, 2700, 2900, 2900]
    assert [p.values["drive_units[rear].gear_ratio"] for p in points[:2]] == [10.0, 12.0]
    assert points[3].document["body"]["mass_kg"] == 2700
    assert points[3].document["drive_units"][0]["gear_ratio"] == 12.0


def test_run_point_gives_the_command_line_figures(stock):
    out = run_point(stock, ["udds", "range"], strategy="FR")
    assert out["udds"]["energy_kwh_per_100mi"] > 0
    assert out["range"]["range_adjusted_mi"] > 0
    assert out["udds"]["strategy"] == "FR"


def test_a_failing_point_is_recorded_and_the_sweep_goes_on(stock):
    sweep = SweepDefinition(
        "bad", stock, [sweep_axis("battery.auxiliary_load_w", values=[-1.0, 300.0])], ["udds"]
    )
    result = run_sweep(sweep)
    assert "battery.auxiliary_load_w" in result.results[0]["error"]
    assert result.results[1]["udds"]["energy_kwh_per_100mi"] > 0
    assert math.isnan(result.values("energy_kwh_per_100mi")[0])


def test_a_two_axis_sweep_has_a_pareto_front(stock):
    sweep = SweepDefinition(
        "mass x power",
        stock,
        [
            sweep_axis("mass", values=[2500, 2900]),
            sweep_axis("drive_units[rear].peak_power_kw", values=[200, 300]),
        ],
        ["ivm60", "range"],
        objectives=[("range_adjusted_mi", "max"), ("ivm60_s", "min")],
    )
    result = run_sweep(sweep)
    front = result.pareto
    assert front
    rng, ivm = result.values("range_adjusted_mi"), result.values("ivm60_s")
    for i in range(len(result.points)):
        dominated = any(
            rng[j] >= rng[i] and ivm[j] <= ivm[i] and (rng[j] > rng[i] or ivm[j] < ivm[i])
            for j in range(len(result.points))
        )
        assert (i in front) == (not dominated)


def test_pareto_front_handles_ties_and_nans():
    points = [
        {"a": 1.0, "b": 5.0},
        {"a": 2.0, "b": 4.0},  # dominated by the next
        {"a": 3.0, "b": 4.0},
        {"a": 3.0, "b": 4.0},  # a tie: both stay
        {"a": float("nan"), "b": 1.0},  # not comparable: never on the front
        {"b": 0.0},  # missing objective
        {"a": 0.5, "b": 4.5},  # dominated by the first
    ]
    objectives = [("a", "max"), ("b", "max")]
    assert pareto_front(points, objectives) == [0, 2, 3]
    assert pareto_front(points, [("a", "min"), ("b", "min")]) == [1, 6]
    nested = [{"range": {"range_adjusted_mi": 300.0}, "ivm60": {"ivm60_s": 6.0}}]
    assert pareto_front(nested) == [0]
    with pytest.raises(SimcoreInputError, match="objectives"):
        pareto_front(points, [("a", "up")])


@pytest.mark.parametrize(
    ("change", "words"),
    [
        ({"parameters": [{"path": "body.colour", "values": [1]}]}, "'body.colour'"),
        ({"parameters": [{"path": "mass", "start": 1, "stop": 2}]}, "start, stop and num"),
        ({"parameters": [{"path": "mass", "values": [1], "num": 3}]}, "not both"),
        ({"tests": ["drag-race"]}, "unknown test"),
        ({"vehicle": "nowhere.json"}, "no such file"),
        ({"speed": 1}, "speed: unknown key"),
        ({"objectives": [["ivm60_s", "lowest"]]}, "objectives"),
    ],
)
def test_a_bad_sweep_definition_is_named(change, words):
    definition = json.loads((SWEEPS_DIR / "lyriq_mass_ivm60.json").read_text())
    definition.update(change)
    with pytest.raises(SimcoreInputError, match=words.replace("(", r"\(")):
        parse_sweep(definition, SWEEPS_DIR)

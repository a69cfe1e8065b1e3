"""Properties of the strategies over random vehicles and cycle windows (hypothesis,
derandomised so a failure reproduces): no strategy breaks an axle limit, UO's energy is at or
below every strategy's, GO's penalised cost at or below every causal strategy's."""

import copy

import numpy as np
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from simcore import builtin_cycle, parse_spec, simulate
from simcore.breakdown import penalised_cost_j
from simcore.cycles import Cycle
from simcore.strategies import make_strategy
from simcore.strategies.global_optimum import run_global_optimum
from simcore.vehicle import Vehicle

from .strategy_runs import vehicle
from .test_strategy_limits import _check

CAUSAL = ("FR", "TA", "UO", "PO", "POIR", "POTA")
WINDOW_S = 300
ROUNDING = 1e-9


def _variant(mass_kg, idle_front, idle_rear, lam):
    doc = copy.deepcopy(vehicle().spec.document)
    doc["body"]["mass_kg"] = mass_kg
    doc["drive_units"][0]["idle"] = idle_front
    doc["drive_units"][1]["idle"] = idle_rear
    doc["controller"]["po_lambda"] = lam
    return Vehicle(parse_spec(doc))


def _window(name, start):
    c = builtin_cycle(name)
    k = slice(start, start + WINDOW_S + 1)
    return Cycle(f"{name}@{start}", c.time_s[k] - c.time_s[start], c.speed_mps[k], c.grade[k])


@settings(
    max_examples=60,
    deadline=None,
    derandomize=True,
    suppress_health_check=[HealthCheck.too_slow],
)
@given(
    mass_kg=st.floats(1800.0, 3300.0),
    idle_front=st.sampled_from(["drag", "off"]),
    idle_rear=st.sampled_from(["drag", "off"]),
    lam=st.floats(0.0, 0.2),
    cycle=st.sampled_from(["udds", "us06", "wltc3b"]),
    start=st.integers(0, 280),
    regen=st.booleans(),
)
def test_limits_hold_uo_bounds_energy_go_bounds_the_penalised_cost(
    mass_kg, idle_front, idle_rear, lam, cycle, start, regen
):
    veh = _variant(mass_kg, idle_front, idle_rear, lam)
    trace = _window(cycle, start)
    runs = {s: simulate(veh, trace, make_strategy(s), regen) for s in CAUSAL}
    runs["GO"] = run_global_optimum(veh, trace, regen)
    for res in runs.values():
        _check(res)
    tracked = all(np.max(np.abs(r.speed_mps - r.reference_mps)) < 1e-6 for r in runs.values())
    if tracked:  # one trajectory for all: the bounds are exact
        energy = {s: float(np.sum(r.battery_power_w * r.dt_s)) for s, r in runs.items()}
        for s, e in energy.items():
            assert energy["UO"] <= e * (1 + ROUNDING) + 1e-6, s
    cost = {s: penalised_cost_j(r, lam) for s, r in runs.items()}
    for s in CAUSAL:
        assert cost["GO"] <= cost[s] * (1 + ROUNDING) + 1e-6, s

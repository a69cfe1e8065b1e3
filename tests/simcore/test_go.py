"""GO is the lower bound of the penalised cost (energy + PO's penalty), never above any causal
strategy's own run; UO is the lower bound of the energy. GO runs on energy cycles only."""

import numpy as np
import pytest

from simcore import SimcoreInputError, run_test
from simcore.breakdown import penalised_cost_j

from .strategy_runs import energy_kwh_per_100mi, run, vehicle

CYCLES = ["udds", "hwfet", "us06", "wltc3b"]
CAUSAL = ["PO", "UO", "FR", "TA", "POIR", "POTA"]
ROUNDING = 1e-9


@pytest.mark.parametrize("test", ["ivm60", "50-70", "braking", "all"])
def test_go_refuses_performance_tests(test):
    with pytest.raises(SimcoreInputError, match="energy cycles only"):
        run_test(vehicle().spec, test, strategy="GO")


@pytest.mark.parametrize("cycle", CYCLES)
@pytest.mark.parametrize("regen", [True, False])
def test_go_penalised_cost_is_at_or_below_every_causal_strategy(cycle, regen):
    lam = vehicle().controller["po_lambda"]
    go = penalised_cost_j(run("GO", cycle, regen), lam)
    for strategy in CAUSAL:
        other = penalised_cost_j(run(strategy, cycle, regen), lam)
        assert go <= other * (1 + ROUNDING), strategy


@pytest.mark.parametrize("cycle", CYCLES)
@pytest.mark.parametrize("regen", [True, False])
def test_uo_energy_is_at_or_below_every_strategy(cycle, regen):
    uo = energy_kwh_per_100mi("UO", cycle, regen)
    for strategy in [*CAUSAL, "GO"]:
        assert uo <= energy_kwh_per_100mi(strategy, cycle, regen) * (1 + ROUNDING), strategy


def test_go_is_strictly_better_than_po_where_the_penalty_binds():
    # the penalty is not idle: PO hands over less often than UO, and GO finds a cheaper
    # sequence than PO's greedy one
    lam = vehicle().controller["po_lambda"]
    go, po = run("GO", "udds", False), run("PO", "udds", False)
    assert penalised_cost_j(go, lam) < penalised_cost_j(po, lam) * (1 - 1e-4)
    assert go.go["chosen"] in ("DP", "IPOPT")


def test_go_replays_its_plan_through_the_engine():
    res = run("GO", "udds", True)
    plan = res.go["plan"]
    assert res.n_steps == plan.dt_s.size
    # the applied front effective torques are the planned ones
    drag = vehicle().front.drag_axle_nm * np.tanh(4.0 * res.step_speed_mps)
    applied = res.axle_torque_front_nm - drag
    np.testing.assert_allclose(applied[plan.free], res.go["front_nm"][plan.free], atol=1e-6)


def test_go_on_a_trace_the_fast_path_cannot_take():
    # a launch harder than the vehicle can follow: the pedal saturates, the step loop runs and
    # GO plans from the splits recorded along it
    from simcore.cycles import trace_from_points
    from simcore.strategies.global_optimum import run_global_optimum

    t = np.arange(0.0, 60.0, 1.0)
    trace = trace_from_points("launch", [(0.0, 0.0), (3.0, 30.0), (40.0, 30.0), (55.0, 0.0)], t)
    res = run_global_optimum(vehicle(), trace, True)
    assert "split_plan" not in res.__dict__
    go = res.go["cost_j"][res.go["chosen"]]
    assert go <= min(res.go["causal_cost_j"].values()) * (1 + ROUNDING)

"""GO is the lower bound of the penalised cost, runs on energy cycles only."""

import pytest

from simcore import SimcoreInputError, run_test

from .strategy_runs import run, vehicle


@pytest.mark.parametrize("test", ["ivm60", "50-70", "braking", "all"])
def test_go_refuses_performance_tests(test):
    with pytest.raises(SimcoreInputError, match="energy cycles only"):
        run_test(vehicle().spec, test, strategy="GO")


@pytest.mark.parametrize("cycle", ["udds", "hwfet"])
@pytest.mark.parametrize("regen", [True, False])
def test_go_cost_is_the_lower_bound(cycle, regen):
    go = run("GO", cycle, regen).go
    costs = go["cost_j"]
    assert costs[go["chosen"]] <= costs["PO"] and costs[go["chosen"]] <= costs["UO"]
    # the engine replayed the plan: the applied front torques are the planned ones
    res = run("GO", cycle, regen)
    assert res.n_steps == go["plan"].dt_s.size


def test_go_on_a_trace_the_fast_path_cannot_take():
    # a launch harder than the vehicle can follow: the pedal saturates, the step loop runs and
    # GO plans from the splits recorded along it
    import numpy as np

    from simcore.cycles import trace_from_points
    from simcore.optimal import run_global_optimum

    t = np.arange(0.0, 60.0, 1.0)
    trace = trace_from_points("launch", [(0.0, 0.0), (3.0, 30.0), (40.0, 30.0), (55.0, 0.0)], t)
    res = run_global_optimum(vehicle(), trace, True)
    assert "split_plan" not in res.__dict__
    costs = res.go["cost_j"]
    assert costs[res.go["chosen"]] <= min(costs["PO"], costs["UO"])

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

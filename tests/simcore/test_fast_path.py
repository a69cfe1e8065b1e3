"""The vectorised fast path and the step loop agree on UDDS and HWFET for the reference vehicles
and every causal strategy; the fast path gives way to the loop where a limit binds."""

import numpy as np
import pytest

from simcore import builtin_cycle
from simcore.result import SERIES, STEP_SERIES
from simcore.simulate import simulate
from simcore.strategies import make_strategy

from .strategy_runs import VEHICLES_DIR, vehicle

REFERENCE = sorted(p.stem for p in VEHICLES_DIR.glob("*.json"))
CAUSAL = ("FR", "TA", "UO", "PO", "POIR", "POTA")


@pytest.mark.parametrize("name", REFERENCE)
@pytest.mark.parametrize("cycle", ["udds", "hwfet"])
def test_fast_path_matches_the_loop(name, cycle):
    veh = vehicle(name)
    trace = builtin_cycle(cycle)
    for strategy in CAUSAL:
        for regen in (True, False):
            fast = simulate(veh, trace, make_strategy(strategy), regen)
            assert "split_plan" in fast.__dict__, f"{strategy}: fast path not taken"
            loop = simulate(veh, trace, make_strategy(strategy), regen, fast_path=False)
            e_fast, e_loop = fast.energies_j()["battery"], loop.energies_j()["battery"]
            assert e_fast == pytest.approx(e_loop, rel=1e-6), strategy
            for axle in ("front", "rear"):
                key = f"motor_torque_{axle}_nm"
                np.testing.assert_allclose(getattr(fast, key), getattr(loop, key), atol=1e-6)
            for key in (*SERIES, *STEP_SERIES):
                np.testing.assert_allclose(
                    getattr(fast, key), getattr(loop, key), rtol=1e-6, atol=1e-6, err_msg=key
                )


def test_infeasible_cycle_falls_back_to_the_loop():
    # a step from 60 mph to 0: full brake, the brake ramp and ABS bind, the trace is not followed
    from simcore.cycles import trace_from_points
    from simcore.units import MPH_TO_MPS

    t = np.arange(0.0, 20.0, 0.1)
    trace = trace_from_points("stop", [(5.0, 60 * MPH_TO_MPS), (5.000001, 0.0)], t)
    res = simulate(vehicle(), trace, make_strategy("FR"), True)
    assert "split_plan" not in res.__dict__
    assert res.speed_mps[-1] == 0.0

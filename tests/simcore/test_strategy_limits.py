"""No strategy breaks a per-axle limit: motor torque within its envelope, axle force within
adhesion, battery power within the BMS limits; on cycles and on the performance procedures."""

import numpy as np
import pytest

from simcore.procedures import braking, fifty_seventy, ivm60

from .strategy_runs import ALL_STRATEGIES, run, vehicle

REL = 1e-6


def _check(res):
    veh = res.vehicle
    r = veh.radius_m
    for axle, unit in veh.units.items():
        t = getattr(res, f"motor_torque_{axle}_nm")
        w = getattr(res, f"motor_speed_{axle}_radps")
        assert np.all(t <= unit.max_torque_nm(w) * (1 + REL) + 1e-9)
        assert np.all(-t <= unit.max_regen_torque_nm(w) * (1 + REL) + 1e-9)
        force = getattr(res, f"axle_torque_{axle}_nm") / r - getattr(
            res, f"friction_force_{axle}_n"
        )
        fz = getattr(res, f"normal_load_{axle}_n")
        assert np.all(np.abs(force) <= veh.mu * np.maximum(fz, 0) * (1 + REL) + 1e-6)
    p = res.battery_power_w
    assert np.all(p <= res.battery_discharge_limit_w * (1 + REL) + 1e-6)
    assert np.all(-p <= res.battery_charge_limit_w * (1 + REL) + 1e-6)


@pytest.mark.parametrize("strategy", ALL_STRATEGIES)
@pytest.mark.parametrize("regen", [True, False])
def test_cycle_within_limits(strategy, regen):
    _check(run(strategy, "udds", regen))


@pytest.mark.parametrize("strategy", [s for s in ALL_STRATEGIES if s != "GO"])
@pytest.mark.parametrize("procedure", [ivm60, fifty_seventy, braking])
def test_performance_within_limits(strategy, procedure):
    _check(procedure(vehicle(), strategy, True)["result"])

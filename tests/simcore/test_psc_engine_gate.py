"""The time-step engine's torque commands pass the PSC torque gate: outside propulsion active in D
the drive units give no torque and only the friction brakes act."""

import numpy as np
import pytest

from simcore import SimcoreInputError, builtin_cycle, simulate
from simcore.strategies import make_strategy
from simcore.vehicle import Vehicle

from .conftest import cycle_run, reference_spec


def _run(power_mode, range_):
    veh = Vehicle(reference_spec("arch1_efad_idm190_awd"))
    return simulate(
        veh, builtin_cycle("udds"), make_strategy("FR"), True, power_mode=power_mode, range_=range_
    )


@pytest.mark.parametrize(
    ("power_mode", "range_"),
    [("PROPULSION_ACTIVE", "N"), ("PROPULSION_ACTIVE", "P"), ("OFF", "D"), ("FAULT", "D")],
)
def test_it_commands_no_torque_unless_propulsion_is_active_in_d(power_mode, range_):
    res = _run(power_mode, range_)
    assert np.all(res.motor_torque_front_nm == 0.0)
    assert np.all(res.motor_torque_rear_nm == 0.0)
    assert np.max(res.speed_mps) == 0.0  # the vehicle cannot leave standstill
    assert res.energies_j()["wheel_traction"] == 0.0


def test_it_is_the_identity_in_d_with_propulsion_active():
    gated = simulate(
        Vehicle(reference_spec("arch1_efad_idm190_awd")),
        builtin_cycle("udds"),
        make_strategy("FR"),
        True,
        fast_path=False,
    )
    default = cycle_run("arch1_efad_idm190_awd", "udds", "FR", True)
    assert np.allclose(gated.motor_torque_rear_nm, default.motor_torque_rear_nm, atol=1e-9)


def test_it_refuses_to_simulate_reverse():
    with pytest.raises(SimcoreInputError, match="range R"):
        _run("PROPULSION_ACTIVE", "R")

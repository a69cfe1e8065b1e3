"""POIR brakes on the ideal braking-force distribution: the front unit limits the regen, the rear
regenerates on the curve, and the rear braking force is never above the ideal curve for the
front force in use."""

import numpy as np
import pytest

from simcore.procedures import braking
from simcore.strategies.ideal_regen import ideal_front_braking_force_n, ideal_rear_braking_force_n
from simcore.units import GRAVITY_MPS2

from .strategy_runs import run, vehicle


def _braking_forces(res):
    r = res.vehicle.radius_m
    drag = np.tanh(4.0 * res.step_speed_mps)
    u_f = res.axle_torque_front_nm - res.vehicle.front.drag_axle_nm * drag
    u_r = res.axle_torque_rear_nm - res.vehicle.rear.drag_axle_nm * drag
    front = -u_f / r + res.friction_force_front_n
    rear = -u_r / r + res.friction_force_rear_n
    return front, rear, u_r


def test_ideal_curve_matches_physics_formula():
    veh = vehicle()
    mg = veh.mass_kg * GRAVITY_MPS2
    a, h, L = veh.cg_to_front_m, veh.cg_height_m, veh.wheelbase_m
    for total in (500.0, 5e3, 15e3, 25e3):
        f = ideal_front_braking_force_n(veh, total)
        f_br = total - f
        c = 2 * h / mg
        expected = (a - c * f_br - np.sqrt(a * a - 4 * L * h / mg * f_br)) / c
        assert f == pytest.approx(expected, rel=1e-9)
        assert ideal_rear_braking_force_n(veh, f) == pytest.approx(f_br, rel=1e-9)


@pytest.mark.parametrize("case", ["udds", "braking"])
def test_rear_never_above_the_ideal_curve(case):
    res = (
        run("POIR", "udds", True) if case == "udds" else braking(vehicle(), "POIR", True)["result"]
    )
    front, rear, u_r = _braking_forces(res)
    braking_steps = res.brake > 0
    assert np.any(braking_steps)
    allowed = np.array([ideal_rear_braking_force_n(res.vehicle, f) for f in front])
    assert np.all(rear[braking_steps] <= allowed[braking_steps] + 1e-6)
    # the rear unit regenerates too, on the curve (within the total rear force checked above)
    assert np.any(u_r[braking_steps] < -1.0)


def test_poir_regen_recovers_energy():
    assert (
        run("POIR", "udds", True).energies_j()["battery"]
        < run("POIR", "udds", False).energies_j()["battery"]
    )

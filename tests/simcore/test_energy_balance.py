"""The energy balance closes on every cycle run, for every reference vehicle and strategy.

Electrical side: battery terminal energy = wheel traction work - regenerated wheel work
+ drive-unit loss + gearbox loss + auxiliary. Mechanical side: wheel traction - regenerated =
kinetic energy change + road-load work + grade work + friction-brake energy. Each side is built
from different arrays (battery current and voltage vs axle torques vs the speed trajectory).
"""

import numpy as np
import pytest

from .conftest import REFERENCE_VEHICLES, cycle_run

TOLERANCE = 0.005  # 0.5 % of the battery energy throughput
CASES = [
    (name, cycle, strategy, regen)
    for name in REFERENCE_VEHICLES
    for cycle in ("udds", "hwfet", "us06", "wltc3b")
    for strategy in ("FR", "TA")
    for regen in (True, False)
    if regen or cycle in ("udds", "hwfet")
]


@pytest.mark.parametrize(("name", "cycle", "strategy", "regen"), CASES)
def test_it_closes_the_energy_balance(name, cycle, strategy, regen):
    res = cycle_run(name, cycle, strategy, regen)
    e = res.energies_j()
    dt = res.dt_s
    # battery terminal energy from the battery's own state: (OCV - I R) I
    battery = float(
        np.sum(
            (res.battery_ocv_v - res.battery_current_a * res.vehicle.battery.resistance_ohm)
            * res.battery_current_a
            * dt
        )
    )
    scale = e["wheel_traction"] + e["motor_loss"] + e["gearbox_loss"] + e["auxiliary"]
    electrical = (
        e["wheel_traction"]
        - e["wheel_regen"]
        + e["motor_loss"]
        + e["gearbox_loss"]
        + e["auxiliary"]
    )
    assert abs(battery - electrical) <= TOLERANCE * scale
    mechanical = e["kinetic_change"] + e["road_load"] + e["grade"] + e["friction_brake"]
    assert abs((e["wheel_traction"] - e["wheel_regen"]) - mechanical) <= TOLERANCE * scale
    # the kinetic energy change comes from the trajectory, not from the forces
    v = res.speed_mps
    assert e["kinetic_change"] == pytest.approx(
        0.5 * res.vehicle.effective_mass_kg * (v[-1] ** 2 - v[0] ** 2), abs=1.0
    )


@pytest.mark.parametrize("name", REFERENCE_VEHICLES)
def test_it_integrates_soc_from_the_battery_current(name):
    res = cycle_run(name, "udds", "FR", True)
    bat = res.vehicle.battery
    charge_as = float(np.sum(res.battery_current_a * res.dt_s))
    assert res.soc[0] - res.soc[-1] == pytest.approx(charge_as / bat.capacity_as, rel=1e-9)


def test_it_recovers_braking_energy_only_with_regen():
    with_regen = cycle_run("arch1_efad_idm190_awd", "udds", "FR", True).energies_j()
    without = cycle_run("arch1_efad_idm190_awd", "udds", "FR", False).energies_j()
    # without regen the motors never generate: the only negative axle work is spin drag
    assert without["friction_brake"] > 0.8 * with_regen["wheel_regen"]
    assert with_regen["friction_brake"] < 0.05 * without["friction_brake"]
    assert without["battery"] > 1.4 * with_regen["battery"]

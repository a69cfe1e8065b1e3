"""No run ever exceeds a limit: motor torque and power envelopes, battery power and current,
tyre adhesion. Checked on cycles and on the performance procedures, where the limits bind."""

import numpy as np
import pytest

from simcore import run_test
from simcore.vehicle import Vehicle

from .conftest import REFERENCE_VEHICLES, cycle_run, reference_spec

REL = 1e-6


def _check_limits(res):
    veh = res.vehicle
    for axle, unit in veh.units.items():
        t = getattr(res, f"motor_torque_{axle}_nm")
        w = getattr(res, f"motor_speed_{axle}_radps")
        t_max = unit.max_torque_nm(w)
        t_regen = unit.max_regen_torque_nm(w)
        assert np.all(t <= t_max * (1 + REL) + 1e-9), f"{axle} motor torque above its envelope"
        assert np.all(-t <= t_regen * (1 + REL) + 1e-9), f"{axle} regen torque above its envelope"
        assert np.all(t * w <= unit.peak_power_w * (1 + REL)), f"{axle} motor power above peak"
        assert np.all(w <= unit.max_speed_radps * (1 + REL)), f"{axle} motor over speed"
    bat = veh.battery
    p = res.battery_power_w
    assert np.all(p <= res.battery_discharge_limit_w * (1 + REL) + 1e-6)
    assert np.all(-p <= res.battery_charge_limit_w * (1 + REL) + 1e-6)
    assert np.all(res.battery_current_a <= bat.max_discharge_current_a * (1 + REL))
    assert np.all(-res.battery_current_a <= bat.max_charge_current_a * (1 + REL))
    assert np.all(res.battery_voltage_v >= bat.min_voltage_v * (1 - REL))
    # adhesion: each axle's longitudinal force within mu F_z
    r = veh.radius_m
    for axle in ("front", "rear"):
        fx = getattr(res, f"axle_torque_{axle}_nm") / r - getattr(res, f"friction_force_{axle}_n")
        fz = getattr(res, f"normal_load_{axle}_n")
        assert np.all(np.abs(fx) <= veh.mu * fz * (1 + REL) + 1e-6), f"{axle} axle slips"


@pytest.mark.parametrize("name", REFERENCE_VEHICLES)
@pytest.mark.parametrize("strategy", ["FR", "TA"])
@pytest.mark.parametrize("cycle", ["udds", "hwfet", "us06"])
def test_it_keeps_every_limit_on_cycles(name, strategy, cycle):
    _check_limits(cycle_run(name, cycle, strategy, True))


@pytest.mark.parametrize("name", REFERENCE_VEHICLES)
@pytest.mark.parametrize("strategy", ["FR", "TA"])
@pytest.mark.parametrize("test", ["ivm60", "50-70", "braking"])
def test_it_keeps_every_limit_in_the_performance_tests(name, strategy, test):
    out = run_test(reference_spec(name), test, strategy, True, keep_result=True)
    _check_limits(out["result"])


def test_it_holds_the_battery_at_its_power_limit_when_the_motors_want_more():
    # Architecture 3's two 210 kW units ask for more than the 360 kW pack gives.
    out = run_test(reference_spec("arch3_dual_idm190_awd"), "ivm60", "FR", True, keep_result=True)
    res = out["result"]
    assert np.max(res.battery_power_w / res.battery_discharge_limit_w) == pytest.approx(
        1.0, abs=1e-3
    )
    _check_limits(res)


def test_it_makes_a_weaker_battery_slower():
    doc = dict(reference_spec("arch1_efad_idm190_awd").document)
    doc["battery"] = dict(doc["battery"], max_discharge_power_kw=120)
    from simcore import parse_spec

    weak = run_test(parse_spec(doc), "ivm60", "FR", True, keep_result=True)
    base = run_test(reference_spec("arch1_efad_idm190_awd"), "ivm60", "FR", True)
    assert weak["ivm60_s"] > base["ivm60_s"] + 1.0
    assert np.max(weak["result"].battery_power_w) <= 120e3 * (1 + REL)
    _check_limits(weak["result"])


def test_it_is_traction_limited_on_a_slippery_road():
    doc = dict(reference_spec("lyriq_stock_rwd").document)
    doc["body"] = dict(doc["body"], tyre_friction_coefficient=0.3)
    from simcore import parse_spec

    out = run_test(parse_spec(doc), "ivm60", "FR", True, keep_result=True)
    res = out["result"]
    _check_limits(res)
    veh = Vehicle(parse_spec(doc))
    # the rear axle sits on its adhesion limit during the launch
    fx = res.axle_torque_rear_nm / veh.radius_m
    assert np.max(fx / (veh.mu * res.normal_load_rear_n)) == pytest.approx(1.0, abs=1e-6)
    assert out["ivm60_s"] > 2 * run_test(reference_spec("lyriq_stock_rwd"), "ivm60")["ivm60_s"]

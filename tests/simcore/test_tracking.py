"""The driver follows the trace: within 2 mph at every instant on UDDS and HWFET for all five
reference vehicles; and the tracking figures report a miss when a vehicle cannot follow."""

import numpy as np
import pytest

from simcore import builtin_cycle, parse_spec, run_test, simulate
from simcore.strategies import make_strategy
from simcore.units import MPS_TO_MPH
from simcore.vehicle import Vehicle

from .conftest import REFERENCE_VEHICLES, cycle_run, reference_spec


@pytest.mark.parametrize("name", REFERENCE_VEHICLES)
@pytest.mark.parametrize("cycle", ["udds", "hwfet"])
@pytest.mark.parametrize("strategy", ["FR", "TA"])
def test_it_follows_the_trace_within_2_mph(name, cycle, strategy):
    res = cycle_run(name, cycle, strategy, True)
    err = np.abs(res.speed_mps - res.reference_mps) * MPS_TO_MPH
    assert err.max() <= 2.0


def test_it_reports_a_trace_miss_for_an_underpowered_vehicle():
    doc = dict(reference_spec("lyriq_stock_rwd").document)
    doc["drive_units"] = [dict(doc["drive_units"][0], peak_power_kw=40)]
    out = run_test(parse_spec(doc), "us06")
    assert out["max_speed_error_mph"] > 2.0
    assert 0 < out["rms_speed_error_mph"] < out["max_speed_error_mph"]


def test_it_catches_up_after_a_miss():
    # after the limited acceleration the PI + feed-forward driver returns to the trace
    doc = dict(reference_spec("lyriq_stock_rwd").document)
    doc["drive_units"] = [dict(doc["drive_units"][0], peak_power_kw=60)]
    res = simulate(Vehicle(parse_spec(doc)), builtin_cycle("us06"), make_strategy("FR"))
    err = np.abs(res.speed_mps - res.reference_mps) * MPS_TO_MPH
    assert err.max() > 2.0
    assert err[-12:].max() < 0.01  # the last stop of the cycle


def test_it_catches_up_without_overshoot_with_a_softer_driver():
    # a driver with lag (proportional gain well below m_eff / dt) plus a small integral term
    # closes a trace miss without overshooting the reference by more than 0.5 mph
    doc = dict(reference_spec("lyriq_stock_rwd").document)
    doc["drive_units"] = [dict(doc["drive_units"][0], peak_power_kw=60)]
    doc["controller"] = dict(doc["controller"], driver={"kp_n_per_mps": 1500, "ki_n_per_m": 20})
    res = simulate(Vehicle(parse_spec(doc)), builtin_cycle("us06"), make_strategy("FR"))
    err = (res.speed_mps - res.reference_mps) * MPS_TO_MPH
    assert err.min() < -2.0  # it misses the trace...
    assert err.max() < 0.5  # ...and does not overshoot it catching up
    assert np.abs(err[-12:]).max() < 0.2

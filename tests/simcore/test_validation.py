"""Model validation on a logged drive: NCCP and r per signal, overlays, JSON."""

import json

import numpy as np
import pytest

from simcore import SimcoreInputError, builtin_cycle
from simcore.logdata import LoggedDrive
from simcore.validation import synthesise_log, validate

from .conftest import reference_spec

SIGNALS = ("motor_torque_rear_nm", "battery_current_a", "battery_voltage_v", "soc")


@pytest.fixture(scope="module")
def lyriq():
    return reference_spec("lyriq_stock_rwd")


@pytest.fixture(scope="module")
def udds_log(lyriq):
    return synthesise_log(lyriq, builtin_cycle("udds"), SIGNALS)


def test_the_model_reproduces_its_own_log(lyriq, udds_log):
    result = validate(lyriq, udds_log)
    assert set(result.signals) == set(SIGNALS)
    for comparison in result.signals.values():
        assert comparison.nccp == pytest.approx(1.0, abs=1e-9)
        assert comparison.correlation_coefficient == pytest.approx(1.0, abs=1e-9)
        assert comparison.rms_error == pytest.approx(0.0, abs=1e-9)
    assert result.nccp_min == pytest.approx(1.0, abs=1e-9)
    assert result.tracking["max_speed_error_mph"] < 1e-9


def test_a_wrong_amplitude_lowers_nccp_but_not_r(lyriq, udds_log):
    signals = dict(udds_log.signals)
    signals["battery_current_a"] = 1.25 * signals["battery_current_a"]
    log = LoggedDrive("scaled", udds_log.time_s, udds_log.speed_mps, udds_log.grade, signals)
    result = validate(lyriq, log)
    current = result.signals["battery_current_a"]
    assert current.nccp == pytest.approx(0.8, abs=1e-6)  # NCCP = 1 / 1.25
    assert current.correlation_coefficient == pytest.approx(1.0, abs=1e-9)
    assert result.nccp_min == pytest.approx(0.8, abs=1e-6)
    assert result.figures()["signals"]["battery_voltage_v"]["nccp"] == pytest.approx(1.0)


def test_the_run_starts_at_the_logged_soc(lyriq):
    log = synthesise_log(lyriq, builtin_cycle("hwfet"), ("soc",))
    shifted = {"soc": log.signals["soc"] + 0.3}  # logged at 80 %, the spec says 50 %
    log = LoggedDrive("high", log.time_s, log.speed_mps, log.grade, shifted)
    soc = validate(lyriq, log).signals["soc"]
    assert soc.simulated[0] == pytest.approx(soc.logged[0])
    # only the drop differs (the current is lower at the higher pack voltage), not the 0.3 offset
    assert soc.max_abs_error < 0.005


def test_a_single_unit_torque_maps_to_that_units_axle(lyriq, udds_log):
    torque = {"motor_torque_nm": udds_log.signals["motor_torque_rear_nm"]}
    log = LoggedDrive("one", udds_log.time_s, udds_log.speed_mps, udds_log.grade, torque)
    assert validate(lyriq, log).signals["motor_torque_nm"].nccp == pytest.approx(1.0)


def test_it_resamples_a_fine_log(lyriq, udds_log):
    t = np.arange(0.0, udds_log.time_s[-1] + 1e-9, 0.1)
    fine = LoggedDrive(
        "10 Hz",
        t,
        np.interp(t, udds_log.time_s, udds_log.speed_mps),
        np.zeros(t.size),
        {"battery_current_a": np.interp(t, udds_log.time_s, udds_log.signals["battery_current_a"])},
    )
    result = validate(lyriq, fine, resample_s=1.0)
    assert result.signals["battery_current_a"].nccp > 0.95
    assert result.signals["battery_current_a"].correlation_coefficient > 0.99
    assert result.time_s.size == t.size


def test_it_serialises_to_json_with_the_overlays(lyriq, udds_log):
    out = json.loads(json.dumps(validate(lyriq, udds_log).to_dict()))
    assert out["figures"]["nccp_min"] == pytest.approx(1.0)
    overlay = out["overlays"]["signals"]["battery_current_a"]
    assert len(overlay["logged"]) == len(overlay["simulated"]) == len(out["overlays"]["time_s"])
    assert "overlays" not in validate(lyriq, udds_log).to_dict(overlays=False)


def test_it_refuses_what_it_cannot_compare(lyriq, udds_log):
    empty = LoggedDrive("empty", udds_log.time_s, udds_log.speed_mps, udds_log.grade, {})
    with pytest.raises(SimcoreInputError, match="no signal"):
        validate(lyriq, empty)
    front = {"motor_torque_front_nm": udds_log.signals["motor_torque_rear_nm"]}
    log = LoggedDrive("front", udds_log.time_s, udds_log.speed_mps, udds_log.grade, front)
    with pytest.raises(SimcoreInputError, match="no front drive unit"):
        validate(lyriq, log)


def test_the_command_line_validates_a_log_file(lyriq, udds_log, tmp_path, capsys):
    from simcore.cli import main
    from simcore.logdata import log_to_csv

    log = tmp_path / "drive.csv"
    log.write_text(log_to_csv(udds_log))
    spec = tmp_path / "spec.json"
    spec.write_text(json.dumps(lyriq.document))
    assert main(["validate", str(spec), str(log), "--json"]) == 0
    out = json.loads(capsys.readouterr().out)
    assert out["figures"]["nccp_min"] == pytest.approx(1.0)
    assert "overlays" not in out
    log.write_text("time_s,speed_mps,colour\n0,0,1\n")
    assert main(["validate", str(spec), str(log), "--json"]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and "line 1: unknown column 'colour'" in err

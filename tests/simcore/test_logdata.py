"""Logged-drive CSV: the signals it carries and the validation that names the bad line."""

import numpy as np
import pytest

from simcore import CycleError
from simcore.logdata import LogDataError, load_log_csv, log_to_csv, parse_log_csv

GOOD = (
    "time_s,speed_kph,motor_torque_rear_nm,battery_current_a,battery_voltage_v,soc,grade\n"
    "0,0,0,1.5,352.0,0.80,0\n"
    "0.5,3.6,120,40.2,350.1,0.80,0.01\n"
    "1.0,7.2,-30,-8.0,352.9,0.7999,-0.02\n"
)


def test_it_reads_the_speed_trace_and_the_signals():
    log = parse_log_csv(GOOD, name="drive")
    assert log.name == "drive"
    np.testing.assert_allclose(log.time_s, [0.0, 0.5, 1.0])
    np.testing.assert_allclose(log.speed_mps, [0.0, 1.0, 2.0])
    np.testing.assert_allclose(log.grade, [0.0, 0.01, -0.02])
    assert list(log.signals) == [
        "motor_torque_rear_nm",
        "battery_current_a",
        "battery_voltage_v",
        "soc",
    ]
    assert log.signals["battery_current_a"][2] == -8.0
    assert log.cycle().speed_mps[1] == pytest.approx(1.0)


def test_it_round_trips_through_csv():
    log = parse_log_csv(GOOD)
    again = parse_log_csv(log_to_csv(log))
    np.testing.assert_array_equal(again.speed_mps, log.speed_mps)
    for name, values in log.signals.items():
        np.testing.assert_array_equal(again.signals[name], values)


def test_a_signal_column_is_optional():
    log = parse_log_csv("time_s,speed_mph\n0,0\n1,10\n")
    assert log.signals == {}
    assert log.speed_mps[1] == pytest.approx(4.4704)


@pytest.mark.parametrize(
    ("text", "line", "words"),
    [
        ("time_s,speed_mps,soc\n0,0,0.5\n1,5,0.5\n1,6,0.5\n", 4, "increase strictly"),
        ("time_s,speed_mps,battery_current_a\n0,0,1\n1,2,inf\n", 3, "not finite"),
        ("time_s,speed_mps,battery_current_a\n0,0,1\n1,2,lots\n", 3, "not a number"),
        ("time_s,speed_mps,soc\n0,0,0.5\n1,2,55\n", 3, "soc must lie within [0, 1]"),
        ("time_s,speed_mps,battery_voltage_v\n0,0,350\n1,2,0\n", 3, "battery_voltage_v must be"),
        ("time_s,speed_mps\n0,0\n1,-5\n", 3, ">= 0"),
        ("time_s,speed_mps,soc\n0,0,0.5\n\n", 3, "empty line"),
        ("time_s,speed_mps,soc\n0,0\n", 2, "expected 3 values"),
        ("time_s,speed_mps,motor_temp_k\n0,0,300\n", 1, "unknown column 'motor_temp_k'"),
        ("time_s,soc\n0,0.5\n", 1, "exactly one of speed_mps"),
        ("speed_mps,soc\n0,0.5\n", 1, "time_s"),
        ("time_s,speed_mps,soc,soc\n0,0,0.5,0.5\n", 1, "appears twice"),
        (
            "time_s,speed_mps,motor_torque_nm,motor_torque_front_nm\n0,0,0,0\n",
            1,
            "cannot be given with per-axle",
        ),
    ],
)
def test_it_names_the_bad_line(text, line, words):
    with pytest.raises(LogDataError) as info:
        parse_log_csv(text, source="drive.csv")
    assert info.value.line == line
    assert words in str(info.value)
    assert str(info.value).startswith(f"drive.csv: line {line}:")


def test_its_errors_are_the_cycle_reader_errors():
    # one CSV reader for cycles and logs: a caller catching CycleError catches both
    with pytest.raises(CycleError, match="at least two"):
        parse_log_csv("time_s,speed_mps\n0,0\n")


def test_it_names_a_missing_file(tmp_path):
    with pytest.raises(LogDataError, match="no such file"):
        load_log_csv(tmp_path / "absent.csv")
    path = tmp_path / "drive.csv"
    path.write_text(GOOD)
    assert load_log_csv(path).name == "drive"

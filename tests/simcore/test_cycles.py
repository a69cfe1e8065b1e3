"""Drive cycles: the shipped traces and the CSV validation that names the bad line."""

import pytest

from simcore import CycleError, builtin_cycle, parse_cycle_csv
from simcore.units import MILE_M


@pytest.mark.parametrize(
    ("name", "miles", "seconds"),
    [("udds", 7.45, 1369), ("hwfet", 10.26, 765), ("us06", 8.01, 600), ("wltc3b", 14.46, 1800)],
)
def test_it_ships_the_regulatory_cycles(name, miles, seconds):
    cycle = builtin_cycle(name)
    assert cycle.distance_m / MILE_M == pytest.approx(miles, abs=0.02)
    assert cycle.duration_s == pytest.approx(seconds, abs=1)


def test_it_converts_speed_units():
    kph = parse_cycle_csv("time_s,speed_kph\n0,0\n1,36\n")
    mph = parse_cycle_csv("time_s,speed_mph,grade\n0,0,0\n1,10,0.02\n")
    assert kph.speed_mps[1] == pytest.approx(10.0)
    assert mph.speed_mps[1] == pytest.approx(4.4704)
    assert mph.grade[1] == 0.02


@pytest.mark.parametrize(
    ("text", "line", "words"),
    [
        ("time_s,speed_mps\n0,0\n1,5\n1,6\n", 4, "increase strictly"),
        ("time_s,speed_mps\n0,0\n1,-5\n", 3, ">= 0"),
        ("time_s,speed_mps\n0,0\n1,nan\n", 3, "not finite"),
        ("time_s,speed_mps\n0,0\n1,fast\n", 3, "not a number"),
        ("time_s,speed_mps\n0,0\n\n2,1\n", 3, "empty line"),
        ("time_s,speed_mps\n0,0\n1\n", 3, "expected 2 values"),
        ("time,speed_mps\n0,0\n", 1, "time_s"),
        ("time_s,speed_mps,speed_kph\n0,0,0\n", 1, "exactly one"),
        ("time_s,speed_mps,colour\n0,0,red\n", 1, "unknown column"),
    ],
)
def test_it_names_the_bad_line(text, line, words):
    with pytest.raises(CycleError) as info:
        parse_cycle_csv(text, source="trace.csv")
    assert info.value.line == line
    assert words in str(info.value)
    assert str(info.value).startswith(f"trace.csv: line {line}:")


def test_it_needs_two_samples():
    with pytest.raises(CycleError, match="at least two"):
        parse_cycle_csv("time_s,speed_mps\n0,0\n")

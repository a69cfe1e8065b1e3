"""The range select on its own: each rule, each refusal reason, the fallback."""

import pytest

from simcore.etrs import ETRS_TRANSITIONS, EtrsConfig, EtrsInputs, EtrsMachine, Range

KPH = 1 / 3.6


def machine_in(range_: Range) -> EtrsMachine:
    m = EtrsMachine()
    if range_ is not Range.P:
        out = m.step(EtrsInputs(range_, True, True, 0.0))
        assert out.range is range_
    return m


@pytest.mark.parametrize("start", list(Range))
@pytest.mark.parametrize("target", list(Range))
def test_every_shift_is_granted_when_active_braked_and_stopped(start, target):
    m = machine_in(start)
    out = m.step(EtrsInputs(target, True, True, 0.0))
    assert out.range is target and out.refusal is None
    assert out.direction_cmd == {Range.D: 1, Range.R: -1}.get(target, 0)


@pytest.mark.parametrize(
    ("start", "target", "active", "brake", "speed_kph", "reason"),
    [
        (Range.P, Range.D, False, True, 0, "propulsion_not_active"),
        (Range.P, Range.N, True, False, 0, "brake_not_pressed"),
        (Range.P, Range.R, True, True, 6, "speed_above_threshold"),
        (Range.N, Range.D, True, False, 0, "brake_not_pressed"),
        (Range.N, Range.D, True, True, 50, "speed_above_threshold"),
        (Range.D, Range.R, True, True, 5.0, "speed_above_threshold"),  # the bound is strict
        (Range.D, Range.P, True, True, 20, "speed_above_threshold"),
    ],
)
def test_a_refused_shift_holds_the_range_and_says_why(
    start, target, active, brake, speed_kph, reason
):
    m = machine_in(start)
    out = m.step(EtrsInputs(target, active, brake, speed_kph * KPH))
    if active:
        assert out.range is start
    assert out.refusal == reason
    assert out.refusal_text == EtrsConfig().refusal_text(reason)


def test_the_refusal_texts():
    cfg = EtrsConfig()
    assert cfg.refusal_text("brake_not_pressed") == "brake not pressed"
    assert cfg.refusal_text("speed_above_threshold") == "speed above 5 km/h"
    assert cfg.refusal_text("propulsion_not_active") == "propulsion not active"
    assert EtrsConfig(3.0).refusal_text("speed_above_threshold") == "speed above 3 km/h"


@pytest.mark.parametrize("start", [Range.D, Range.R])
def test_neutral_is_granted_at_any_speed_without_the_brake(start):
    m = machine_in(start)
    out = m.step(EtrsInputs(Range.N, True, False, 130 * KPH))
    assert out.range is Range.N and out.direction_cmd == 0


def test_a_request_is_an_event_not_a_level():
    m = EtrsMachine()
    assert m.step(EtrsInputs(Range.D, True, False, 0.0)).refusal == "brake_not_pressed"
    # The brake pressed later does not grant the earlier request.
    assert m.step(EtrsInputs(None, True, True, 0.0)).range is Range.P


@pytest.mark.parametrize("start", [Range.D, Range.R, Range.N])
def test_without_propulsion_the_range_parks_when_slow(start):
    m = machine_in(start)
    out = m.step(EtrsInputs(None, False, False, 1 * KPH))
    assert out.range is Range.P and out.direction_cmd == 0


@pytest.mark.parametrize("start", [Range.D, Range.R])
def test_without_propulsion_at_speed_the_range_goes_neutral_then_parks(start):
    m = machine_in(start)
    assert m.step(EtrsInputs(None, False, False, 40 * KPH)).range is Range.N
    assert m.step(EtrsInputs(Range.P, False, False, 40 * KPH)).refusal == "speed_above_threshold"
    assert m.step(EtrsInputs(None, False, False, 40 * KPH)).range is Range.N
    assert m.step(EtrsInputs(None, False, False, 2 * KPH)).range is Range.P


def test_the_transition_list():
    assert len(ETRS_TRANSITIONS) == len(set(ETRS_TRANSITIONS)) == 12 + 3 + 2
    with pytest.raises(ValueError):
        EtrsConfig(0.0)

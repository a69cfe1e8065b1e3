"""The torque gate: the only path from the torque architecture to the drive units."""

import math

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from simcore.etrs import Range
from simcore.powermode import PowerMode
from simcore.psc import gate_torque


def test_d_passes_the_request_and_r_reverses_it():
    active = PowerMode.PROPULSION_ACTIVE
    assert gate_torque((100.0, 300.0), active, Range.D) == (100.0, 300.0)
    assert gate_torque((100.0, 300.0), active, Range.R) == (-100.0, -300.0)
    assert gate_torque((-50.0, -20.0), active, "D") == (-50.0, -20.0)  # regen in D
    assert gate_torque((-50.0, -20.0), "PROPULSION_ACTIVE", "R") == (50.0, 20.0)


@pytest.mark.parametrize("range_", [Range.P, Range.N])
def test_p_and_n_command_nothing(range_):
    assert gate_torque((100.0, 300.0), PowerMode.PROPULSION_ACTIVE, range_) == (0.0, 0.0)


@pytest.mark.parametrize("state", [s for s in PowerMode if s is not PowerMode.PROPULSION_ACTIVE])
def test_no_torque_without_propulsion_active(state):
    assert gate_torque((100.0, 300.0), state, Range.D) == (0.0, 0.0)


def test_a_non_finite_request_commands_zero_on_that_axle():
    assert gate_torque((math.nan, 300.0), PowerMode.PROPULSION_ACTIVE, Range.D) == (0.0, 300.0)
    assert gate_torque((100.0, -math.inf), PowerMode.PROPULSION_ACTIVE, Range.R) == (-100.0, 0.0)


def test_unknown_states_are_an_error_not_a_torque():
    with pytest.raises(ValueError):
        gate_torque((1.0, 1.0), "ACTIVE", Range.D)
    with pytest.raises(ValueError):
        gate_torque((1.0, 1.0), PowerMode.PROPULSION_ACTIVE, "L")


@settings(max_examples=300, deadline=None)
@given(
    st.tuples(st.floats(allow_nan=True), st.floats(allow_nan=True)),
    st.sampled_from(list(PowerMode)),
    st.sampled_from(list(Range)),
)
def test_the_gate_never_commands_torque_in_p_or_n_or_without_propulsion(request, state, range_):
    command = gate_torque(request, state, range_)
    assert all(math.isfinite(c) for c in command)
    if state is not PowerMode.PROPULSION_ACTIVE or range_ in (Range.P, Range.N):
        assert command == (0.0, 0.0)
    else:
        sign = 1.0 if range_ is Range.D else -1.0
        for c, r in zip(command, request):
            assert c == (sign * r if math.isfinite(r) else 0.0)

"""The power-moding machine on its own: sequence, timing, fault reaction, latch, calibration."""

import pytest

from simcore.hvplant import HvPlant
from simcore.powermode import (
    POWER_MODE_TRANSITIONS,
    PowerMode,
    PowerModeConfig,
    PowerModeInputs,
    PowerModeMachine,
    StageTiming,
    with_timing,
)

S = PowerMode
TICK_S = 0.01


def run(machine, plant, ticks, **driver):
    """Step machine and plant together; return the list of (state, outputs) per tick."""
    out = []
    for _ in range(ticks):
        o = machine.step(plant.feedback(**driver), TICK_S)
        plant.step(o, TICK_S)
        out.append(o)
    return out


def first(outs, predicate):
    return next(k for k, o in enumerate(outs) if predicate(o))


def test_it_powers_up_in_order_with_each_step_inside_its_window():
    machine, plant = PowerModeMachine(), HvPlant()
    outs = run(machine, plant, 100, key_on=True)
    k_bat = first(outs, lambda o: o.battery_contactors)
    k_pre = first(outs, lambda o: o.precharge_contactor)
    k_hv = first(outs, lambda o: o.hv_bus_contactors)
    k_inv = first(outs, lambda o: o.inverters_enabled)
    k_act = first(outs, lambda o: o.propulsion_active)
    assert 2 <= k_bat < k_pre < k_hv < k_inv <= k_act
    assert all((b - a) * TICK_S <= 0.5 for a, b in [(0, k_bat), (k_bat, k_pre), (k_pre, k_hv)])
    assert not outs[k_inv].precharge_contactor
    assert outs[-1].state is S.PROPULSION_ACTIVE and outs[-1].fault is None


def test_it_waits_the_minimum_dwell_even_when_confirmed_at_once():
    machine = PowerModeMachine()
    healthy = PowerModeInputs(key_on=True)
    states = [machine.step(healthy, TICK_S).state for _ in range(4)]
    # The checks pass on the second tick in CHECKS (20 ms), not the first.
    assert states == [
        S.CHECKS,
        S.CHECKS,
        S.BATTERY_CONTACTORS_CLOSING,
        S.BATTERY_CONTACTORS_CLOSING,
    ]


def test_a_fault_disables_the_inverters_at_once_and_opens_in_reverse_order():
    machine, plant = PowerModeMachine(), HvPlant()
    run(machine, plant, 60, key_on=True)
    outs = run(machine, plant, 5, key_on=True, isolation_ok=False)
    assert [o.state for o in outs] == [S.FAULT] * 5
    assert [(o.inverters_enabled, o.hv_bus_contactors, o.battery_contactors) for o in outs[:3]] == [
        (False, True, True),
        (False, False, True),
        (False, False, False),
    ]
    assert outs[0].fault == "isolation_fault"


def test_the_fault_latches_until_a_key_cycle_and_keeps_its_first_reason():
    machine, plant = PowerModeMachine(), HvPlant()
    run(machine, plant, 60, key_on=True)
    run(machine, plant, 3, key_on=True, eds_closed=False)
    outs = run(machine, plant, 50, key_on=True, isolation_ok=False)
    assert {o.state for o in outs} == {S.FAULT} and outs[-1].fault == "eds_open"
    assert run(machine, plant, 1, key_on=True)[0].state is S.FAULT  # healthy again: still latched
    assert run(machine, plant, 1, key_on=False)[0].state is S.OFF
    assert machine.fault is None
    assert run(machine, plant, 60, key_on=True)[-1].state is S.PROPULSION_ACTIVE


def test_the_reset_does_not_cut_the_fault_reaction_short():
    machine, plant = PowerModeMachine(), HvPlant()
    run(machine, plant, 60, key_on=True)
    outs = run(machine, plant, 4, key_on=False, isolation_ok=False)
    # Key already off: the machine leaves FAULT only once everything is commanded open.
    assert [o.state for o in outs] == [S.FAULT, S.FAULT, S.FAULT, S.OFF]


def test_a_timeout_names_the_stage():
    machine, plant = PowerModeMachine(), HvPlant()
    plant.faults["precharge"] = "open_circuit"
    outs = run(machine, plant, 100, key_on=True)
    k_pre = first(outs, lambda o: o.state is S.PRECHARGE)
    k_fault = first(outs, lambda o: o.state is S.FAULT)
    assert (k_fault - k_pre) * TICK_S == pytest.approx(0.5)
    assert outs[-1].fault == "precharge_timeout"
    assert not any(o.hv_bus_contactors for o in outs)


def test_an_aborted_power_up_closes_nothing_new():
    machine, plant = PowerModeMachine(), HvPlant()
    outs = run(machine, plant, 20, key_on=True)  # in PRECHARGE
    assert outs[-1].state is S.PRECHARGE
    outs = run(machine, plant, 60, key_on=False)
    assert not any(o.hv_bus_contactors or o.precharge_contactor for o in outs)
    assert outs[-1].state is S.OFF and outs[-1].fault is None


def test_the_transition_list_has_no_duplicates_and_every_state():
    assert len(set(POWER_MODE_TRANSITIONS)) == len(POWER_MODE_TRANSITIONS)
    states = {t.source for t in POWER_MODE_TRANSITIONS} | {t.target for t in POWER_MODE_TRANSITIONS}
    assert states == {s.value for s in PowerMode}


def test_the_calibration_is_checked():
    with pytest.raises(ValueError, match="precharge"):
        with_timing(PowerModeConfig(), precharge=(0.5, 0.1))
    with pytest.raises(ValueError, match="fault_open_step_s"):
        PowerModeConfig(fault_open_step_s=0.06)
    with pytest.raises(ValueError, match="precharge_ratio"):
        PowerModeConfig(precharge_ratio=1.2)
    assert with_timing(PowerModeConfig(), checks=(0.0, 0.3)).checks == StageTiming(0.0, 0.3)


def test_every_power_up_step_fits_the_500_ms_requirement():
    config = PowerModeConfig()
    for state in (S.CHECKS, S.BATTERY_CONTACTORS_CLOSING, S.PRECHARGE, S.HV_BUS_CLOSING):
        assert config.timing(state).max_s <= 0.5
    assert 2 * config.fault_open_step_s <= config.fault_reaction_max_s <= 0.1

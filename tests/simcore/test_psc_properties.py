"""Property tests of the PSC logic: safety invariants that hold for any input sequence.

Two kinds of random sequences, each a list of segments of constant inputs:

- adversarial: every power-moding input (contactor and inverter feedback included) is random, so
  the machine sees feedback no real plant would give;
- plant-driven: the driver's inputs and injected hardware faults are random, the feedback comes
  from the HV plant model, so the sequences reach propulsion active and the range select often.

On every tick: the HV bus contactors are never commanded closed unless the battery contactors are
and have confirmed closed; the inverters are never enabled with a contactor commanded or reading
open or with an isolation fault or an open EDS; no torque is commanded unless propulsion is active
and the range is D or R, and then it is the request (D) or the request reversed (R).
"""

import math

from hypothesis import event, given, settings
from hypothesis import strategies as st

from simcore.etrs import Range
from simcore.hvplant import FAULT_CHOICES, HvPlant
from simcore.powermode import DEFAULT_TICK_S, PowerMode, PowerModeInputs
from simcore.psc import PscInputs, PscLogic

TICK_S = DEFAULT_TICK_S
SETTINGS = settings(max_examples=300, deadline=None)

speeds_mps = st.sampled_from([0.0, 0.5, 1.3, 1.4, 3.0, 10.0, 30.0])
torques_nm = st.one_of(
    st.floats(-2000, 2000, allow_nan=False),
    st.sampled_from([0.0, math.nan, math.inf, -math.inf]),
)
range_requests = st.one_of(st.none(), st.sampled_from(list(Range)))
mostly_true = st.sampled_from([True, True, True, True, False])

# Each feedback signal either follows the last command (None) or is forced to a value, so the
# sequences get deep into the power-up and still see feedback no real plant would give.
feedback = st.sampled_from([None, None, None, True, False])
adversarial_segment = st.fixed_dictionaries(
    {
        "key_on": st.sampled_from([True, True, True, False]),
        "eds_closed": st.sampled_from([True] * 9 + [False]),
        "isolation_ok": st.sampled_from([True] * 9 + [False]),
        "fault_reset": st.sampled_from([False] * 5 + [True]),
        "battery_fb": feedback,
        "hv_bus_fb": feedback,
        "front_fb": feedback,
        "rear_fb": feedback,
        "dc_link_v": st.sampled_from([None, None, 0.0, 340.0, 350.0]),
        "battery_voltage_v": st.sampled_from([350.0, 350.0, 0.0]),
        "request_tick": st.integers(0, 59),
        "range_request": range_requests,
        "brake_pressed": st.sampled_from([True, True, False]),
        "vehicle_speed_mps": speeds_mps,
        "front_nm": torques_nm,
        "rear_nm": torques_nm,
    }
)
adversarial_segments = st.lists(
    st.tuples(st.integers(1, 60), adversarial_segment), min_size=1, max_size=20
)

plant_faults = st.fixed_dictionaries(
    {
        name: st.sampled_from(["none"] * 20 + list(choices))
        for name, choices in FAULT_CHOICES.items()
    }
)
driver_segment = st.fixed_dictionaries(
    {
        "key_on": st.sampled_from([True, True, True, False]),
        "eds_closed": st.sampled_from([True] * 9 + [False]),
        "isolation_ok": st.sampled_from([True] * 9 + [False]),
        "fault_reset": st.sampled_from([False] * 5 + [True]),
        "request_tick": st.integers(0, 59),
        "range_request": range_requests,
        "brake_pressed": st.sampled_from([True, True, False]),
        "vehicle_speed_mps": speeds_mps,
        "front_nm": torques_nm,
        "rear_nm": torques_nm,
        "faults": plant_faults,
    }
)
plant_segments = st.lists(st.tuples(st.integers(1, 60), driver_segment), min_size=1, max_size=20)


class Invariants:
    """Checks one tick's inputs and outputs against the safety properties."""

    def __init__(self):
        self.last = None  # outputs of the previous tick
        self.fault_entry_tick = None
        self.tick = 0
        self.states = set()
        self.ranges_with_torque = set()

    def check(self, x: PscInputs, out) -> None:
        p, e = out.power, out.etrs
        pin = x.power
        self.states.add(p.state)
        # Never the HV bus before the battery contactors (commanded and confirmed).
        assert not p.hv_bus_contactors or p.battery_contactors
        assert not p.precharge_contactor or p.battery_contactors
        if p.hv_bus_contactors and not (self.last and self.last.power.hv_bus_contactors):
            assert self.last is not None and self.last.power.battery_contactors
            assert pin.battery_contactors_closed
        # Never the inverters with an open contactor, an isolation fault or an open EDS.
        if p.inverters_enabled:
            assert p.battery_contactors and p.hv_bus_contactors and not p.precharge_contactor
            assert pin.battery_contactors_closed and pin.hv_bus_contactors_closed
            assert pin.isolation_ok and pin.eds_closed
        # The fault reaction: everything open within the stated bound.
        if p.state is PowerMode.FAULT:
            if self.fault_entry_tick is None:
                self.fault_entry_tick = self.tick
            elapsed_s = (self.tick - self.fault_entry_tick) * TICK_S
            assert not p.inverters_enabled
            if elapsed_s >= 0.1 - 1e-9:
                assert not (p.battery_contactors or p.hv_bus_contactors or p.precharge_contactor)
        else:
            self.fault_entry_tick = None
        # Never torque in P or N, never without propulsion; R reverses the request.
        commands = (out.axle_torque_cmd_front_nm, out.axle_torque_cmd_rear_nm)
        requests = (x.axle_torque_request_front_nm, x.axle_torque_request_rear_nm)
        if any(c != 0.0 for c in commands):
            assert p.state is PowerMode.PROPULSION_ACTIVE
            assert e.range in (Range.D, Range.R)
            self.ranges_with_torque.add(e.range)
        sign = {Range.D: 1.0, Range.R: -1.0}.get(e.range, 0.0) * p.propulsion_active
        for c, r in zip(commands, requests):
            assert math.isfinite(c)
            assert c == (sign * r if math.isfinite(r) and sign else 0.0)
        # The direction command follows the range, the same for both drive units.
        assert e.direction_cmd == {Range.D: 1, Range.R: -1}.get(e.range, 0)
        self.last = out
        self.tick += 1


def _pick(forced, followed):
    return followed if forced is None else forced


@SETTINGS
@given(adversarial_segments)
def test_adversarial_inputs_never_break_the_safety_invariants(segments):
    psc, inv = PscLogic(), Invariants()
    cmd = psc.power.outputs
    for n_ticks, seg in segments:
        for k in range(n_ticks):
            charged = cmd.battery_contactors and (cmd.precharge_contactor or cmd.hv_bus_contactors)
            power = PowerModeInputs(
                key_on=seg["key_on"],
                eds_closed=seg["eds_closed"],
                isolation_ok=seg["isolation_ok"],
                battery_contactors_closed=_pick(seg["battery_fb"], cmd.battery_contactors),
                hv_bus_contactors_closed=_pick(seg["hv_bus_fb"], cmd.hv_bus_contactors),
                battery_voltage_v=seg["battery_voltage_v"],
                dc_link_voltage_v=_pick(seg["dc_link_v"], 350.0 if charged else 0.0),
                inverter_front_ready=_pick(seg["front_fb"], cmd.inverters_enabled),
                inverter_rear_ready=_pick(seg["rear_fb"], cmd.inverters_enabled),
                fault_reset=seg["fault_reset"],
            )
            x = PscInputs(
                power,
                seg["range_request"] if k == seg["request_tick"] % n_ticks else None,
                seg["brake_pressed"],
                seg["vehicle_speed_mps"],
                seg["front_nm"],
                seg["rear_nm"],
            )
            out = psc.step(x, TICK_S)
            inv.check(x, out)
            cmd = out.power
    for state in inv.states:
        event(f"adversarial reached {state}")
    for r in inv.ranges_with_torque:
        event(f"adversarial commanded torque in {r}")


# Half the plant-driven sequences start powered up in D (brake pressed, stopped), so that the
# random part exercises the range select and the torque gate with propulsion active.
POWERED_START = (
    60,
    {
        "key_on": True,
        "eds_closed": True,
        "isolation_ok": True,
        "fault_reset": False,
        "request_tick": 59,
        "range_request": Range.D,
        "brake_pressed": True,
        "vehicle_speed_mps": 0.0,
        "front_nm": 100.0,
        "rear_nm": 300.0,
        "faults": dict.fromkeys(FAULT_CHOICES, "none"),
    },
)


@SETTINGS
@given(st.booleans(), plant_segments)
def test_plant_driven_sequences_never_break_the_safety_invariants(powered_start, segments):
    psc, plant, inv = PscLogic(), HvPlant(), Invariants()
    last = psc.power.outputs
    for n_ticks, seg in [POWERED_START, *segments] if powered_start else segments:
        if seg["faults"] != plant.faults:
            plant.faults = dict(seg["faults"])
            plant.step(last, 0.0)
        for k in range(n_ticks):
            x = PscInputs(
                plant.feedback(
                    key_on=seg["key_on"],
                    eds_closed=seg["eds_closed"],
                    isolation_ok=seg["isolation_ok"],
                    fault_reset=seg["fault_reset"],
                ),
                seg["range_request"] if k == seg["request_tick"] % n_ticks else None,
                seg["brake_pressed"],
                seg["vehicle_speed_mps"],
                seg["front_nm"],
                seg["rear_nm"],
            )
            out = psc.step(x, TICK_S)
            inv.check(x, out)
            plant.step(out.power, TICK_S)
            last = out.power
    for state in inv.states:
        event(f"plant-driven reached {state}")
    for r in inv.ranges_with_torque:
        event(f"plant-driven commanded torque in {r}")

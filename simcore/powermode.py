"""Power moding of the PSC: the high-voltage power-up and power-down state machine.

A discrete-time machine: :meth:`PowerModeMachine.step` takes the inputs sampled at one tick
(:class:`PowerModeInputs`) and the tick length, fires at most one transition, and returns the
commands for that tick (:class:`PowerModeOutputs`). The default tick is 10 ms. Every number below
is a field of :class:`PowerModeConfig`; docs/psc-logic.md has the same tables with the reasons
behind them.

HV topology assumed: battery contactors (main + and -) connect the pack to the HV bus junction;
the HV bus contactors connect the junction to the inverters' DC links; the precharge contactor,
with its resistor, is in parallel with the HV bus contactors and charges the DC links before those
close.

States and the commands they hold (``closed`` = commanded closed, ``on`` = inverters enabled):

============================  =======  =========  ======  =========
state                         battery  precharge  HV bus  inverters
============================  =======  =========  ======  =========
OFF                           open     open       open    off
CHECKS                        open     open       open    off
BATTERY_CONTACTORS_CLOSING    closed   open       open    off
PRECHARGE                     closed   closed     open    off
HV_BUS_CLOSING                closed   closed     closed  off
INVERTERS_ENABLING            closed   open       closed  on
PROPULSION_ACTIVE             closed   open       closed  on
INVERTERS_DISABLING           held     open       held    off
HV_BUS_OPENING                held     open       open    off
BATTERY_CONTACTORS_OPENING    open     open       open    off
FAULT                         open at  open at    open at off
                              +2 step  +1 step    +1 step
============================  =======  =========  ======  =========

``held`` means "as on the tick before": the power-down states and FAULT only ever open things,
so aborting a power-up half-way never closes a contactor that was still open.

Transitions, in the priority order they are checked on each tick (first that holds fires):

1. ``eds_open`` / ``isolation_fault``: from every state except OFF and FAULT, an open EDS or an
   isolation monitor not reporting "no fault" goes to FAULT on the tick it is seen.
2. ``feedback_lost``: a contactor that is commanded closed and has confirmed closed since it was
   commanded reads open (battery contactors from PRECHARGE to HV_BUS_OPENING, HV bus contactors
   from INVERTERS_ENABLING to INVERTERS_DISABLING), or an inverter drops its ready status in
   PROPULSION_ACTIVE: FAULT on that tick. No debounce here: the feedback is taken as already
   filtered by the I/O layer, and an inverter must never stay enabled on an open contactor. A
   contactor held closed by an aborted power-up that never confirmed is not monitored.
3. ``key_off``: the key (propulsion request) is off. CHECKS goes back to OFF; every later
   power-up state and PROPULSION_ACTIVE go to INVERTERS_DISABLING (the power-down sequence; from
   a state that had not closed everything yet it only opens what was closed). A key turned back on
   during a power-down lets the power-down finish first.
4. ``confirmed``: the state's confirmation input holds and the state has lasted at least its
   minimum time; the machine moves to the next state of the sequence.
5. ``timeout``: the state has lasted its maximum time without confirmation: FAULT.

=========================== ============================================== ===== =====
state                       confirmation (-> next state)                   min   max
=========================== ============================================== ===== =====
OFF                         key on (``key_on`` -> CHECKS)                  --    --
CHECKS                      EDS closed, isolation ok, all contactors read  20 ms 500 ms
                            open, both inverters not ready
BATTERY_CONTACTORS_CLOSING  battery contactors read closed                 20 ms 200 ms
PRECHARGE                   DC-link voltage >= 95 % of battery voltage     50 ms 500 ms
HV_BUS_CLOSING              HV bus contactors read closed                  20 ms 200 ms
INVERTERS_ENABLING          both inverters report ready                    20 ms 300 ms
PROPULSION_ACTIVE           (none: left by key off or a fault)             --    --
INVERTERS_DISABLING         both inverters report not ready                20 ms 200 ms
HV_BUS_OPENING              HV bus contactors read open                    20 ms 200 ms
BATTERY_CONTACTORS_OPENING  battery contactors read open (-> OFF)          20 ms 200 ms
FAULT                       key off or fault reset, all commands open      --    --
                            (``reset`` -> OFF)
=========================== ============================================== ===== =====

The minimum time is a dwell: the confirmation must still hold when it has elapsed (contactor
auxiliary contacts bounce; the isolation reading settles). Every maximum is at most 500 ms, the
step time of requirement PSC-PM-003.

FAULT reaction: on entry the inverters are disabled at once; the HV bus and precharge contactors
are opened one ``fault_open_step_s`` (10 ms) later and the battery contactors one step after that,
so the order of PSC-PM-004 is kept and the whole reaction ends within ``2 x fault_open_step_s``,
below ``fault_reaction_max_s`` (100 ms, PSC-PM-005). The reaction never waits for feedback: a
welded contactor must not stop the others from opening (the weld is then caught by the next
CHECKS). FAULT latches the first reason until the key is off or ``fault_reset`` is set, and never
before the fault reaction has opened everything; the machine then goes to OFF and a key on
restarts the power-up from CHECKS. A fault during a power-down (key already off) therefore ends
in OFF as soon as the reaction is complete.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field, fields, replace
from enum import StrEnum

DEFAULT_TICK_S = 0.01
_EPS_S = 1e-9  # timers add up floating-point ticks: 2 x 0.01 must count as 0.02


class PowerMode(StrEnum):
    """The power-moding states, in the order of the power-up and power-down sequences."""

    OFF = "OFF"
    CHECKS = "CHECKS"
    BATTERY_CONTACTORS_CLOSING = "BATTERY_CONTACTORS_CLOSING"
    PRECHARGE = "PRECHARGE"
    HV_BUS_CLOSING = "HV_BUS_CLOSING"
    INVERTERS_ENABLING = "INVERTERS_ENABLING"
    PROPULSION_ACTIVE = "PROPULSION_ACTIVE"
    INVERTERS_DISABLING = "INVERTERS_DISABLING"
    HV_BUS_OPENING = "HV_BUS_OPENING"
    BATTERY_CONTACTORS_OPENING = "BATTERY_CONTACTORS_OPENING"
    FAULT = "FAULT"


S = PowerMode
POWER_UP = (
    S.CHECKS,
    S.BATTERY_CONTACTORS_CLOSING,
    S.PRECHARGE,
    S.HV_BUS_CLOSING,
    S.INVERTERS_ENABLING,
)
POWER_DOWN = (S.INVERTERS_DISABLING, S.HV_BUS_OPENING, S.BATTERY_CONTACTORS_OPENING)
_NEXT = {
    S.CHECKS: S.BATTERY_CONTACTORS_CLOSING,
    S.BATTERY_CONTACTORS_CLOSING: S.PRECHARGE,
    S.PRECHARGE: S.HV_BUS_CLOSING,
    S.HV_BUS_CLOSING: S.INVERTERS_ENABLING,
    S.INVERTERS_ENABLING: S.PROPULSION_ACTIVE,
    S.INVERTERS_DISABLING: S.HV_BUS_OPENING,
    S.HV_BUS_OPENING: S.BATTERY_CONTACTORS_OPENING,
    S.BATTERY_CONTACTORS_OPENING: S.OFF,
}
# Where a confirmed closed contactor is monitored (PSC-PM-008).
_BATTERY_MONITORED = (
    S.PRECHARGE,
    S.HV_BUS_CLOSING,
    S.INVERTERS_ENABLING,
    S.PROPULSION_ACTIVE,
    S.INVERTERS_DISABLING,
    S.HV_BUS_OPENING,
)
_HV_BUS_MONITORED = (S.INVERTERS_ENABLING, S.PROPULSION_ACTIVE, S.INVERTERS_DISABLING)

# (battery, precharge, HV bus, inverters) commanded in each state; None = held from the last tick.
_COMMANDS = {
    S.OFF: (False, False, False, False),
    S.CHECKS: (False, False, False, False),
    S.BATTERY_CONTACTORS_CLOSING: (True, False, False, False),
    S.PRECHARGE: (True, True, False, False),
    S.HV_BUS_CLOSING: (True, True, True, False),
    S.INVERTERS_ENABLING: (True, False, True, True),
    S.PROPULSION_ACTIVE: (True, False, True, True),
    S.INVERTERS_DISABLING: (None, False, None, False),
    S.HV_BUS_OPENING: (None, False, False, False),
    S.BATTERY_CONTACTORS_OPENING: (False, False, False, False),
}


@dataclass(frozen=True)
class Transition:
    """One edge of a state machine: ``source -> target`` when ``trigger`` holds."""

    source: str
    target: str
    trigger: str

    def __str__(self) -> str:
        return f"{self.source} -> {self.target} [{self.trigger}]"


def _power_mode_transitions() -> tuple[Transition, ...]:
    edges = [Transition(S.OFF.value, S.CHECKS.value, "key_on")]
    for state in (*POWER_UP, S.PROPULSION_ACTIVE, *POWER_DOWN):
        for trigger in ("eds_open", "isolation_fault"):
            edges.append(Transition(state.value, S.FAULT.value, trigger))
        if state in _BATTERY_MONITORED or state in _HV_BUS_MONITORED:
            edges.append(Transition(state.value, S.FAULT.value, "feedback_lost"))
        if state is S.CHECKS:
            edges.append(Transition(state.value, S.OFF.value, "key_off"))
        elif state in POWER_UP or state is S.PROPULSION_ACTIVE:
            edges.append(Transition(state.value, S.INVERTERS_DISABLING.value, "key_off"))
        if state in _NEXT:
            edges.append(Transition(state.value, _NEXT[state].value, "confirmed"))
            edges.append(Transition(state.value, S.FAULT.value, "timeout"))
    edges.append(Transition(S.FAULT.value, S.OFF.value, "reset"))
    return tuple(edges)


POWER_MODE_TRANSITIONS = _power_mode_transitions()
"""Every transition of the power-moding machine (the coverage test counts against this)."""


@dataclass(frozen=True)
class StageTiming:
    """Minimum dwell and maximum duration of one sequence state, in seconds."""

    min_s: float
    max_s: float


@dataclass(frozen=True)
class PowerModeConfig:
    """Calibration of the power-moding machine; see the module docstring for each value's use.

    Parameters
    ----------
    checks, battery_closing, precharge, hv_bus_closing, inverters_enabling,
    inverters_disabling, hv_bus_opening, battery_opening : StageTiming
        Minimum dwell and maximum time of each sequence state.
    precharge_ratio : float
        DC-link voltage over battery voltage that ends the precharge.
    fault_open_step_s : float
        Delay between the steps of the fault reaction (inverters off, HV bus open, battery open).
    fault_reaction_max_s : float
        The bound the whole fault reaction must meet (requirement PSC-PM-005).
    """

    checks: StageTiming = StageTiming(0.02, 0.5)
    battery_closing: StageTiming = StageTiming(0.02, 0.2)
    precharge: StageTiming = StageTiming(0.05, 0.5)
    hv_bus_closing: StageTiming = StageTiming(0.02, 0.2)
    inverters_enabling: StageTiming = StageTiming(0.02, 0.3)
    inverters_disabling: StageTiming = StageTiming(0.02, 0.2)
    hv_bus_opening: StageTiming = StageTiming(0.02, 0.2)
    battery_opening: StageTiming = StageTiming(0.02, 0.2)
    precharge_ratio: float = 0.95
    fault_open_step_s: float = 0.01
    fault_reaction_max_s: float = 0.1

    def __post_init__(self):
        for f in fields(self):
            value = getattr(self, f.name)
            if isinstance(value, StageTiming) and not (
                0 <= value.min_s < value.max_s and math.isfinite(value.max_s)
            ):
                raise ValueError(f"{f.name}: need 0 <= min_s < max_s, got {value}")
        if not 0 < self.precharge_ratio < 1:
            raise ValueError(f"precharge_ratio: must be in (0, 1), got {self.precharge_ratio}")
        if not 0 < 2 * self.fault_open_step_s <= self.fault_reaction_max_s:
            raise ValueError(
                "fault_open_step_s: two steps of the fault reaction must fit in "
                f"fault_reaction_max_s ({self.fault_reaction_max_s} s)"
            )

    def timing(self, state: PowerMode) -> StageTiming | None:
        """The timing of a sequence state, None for OFF, PROPULSION_ACTIVE and FAULT."""
        return {
            S.CHECKS: self.checks,
            S.BATTERY_CONTACTORS_CLOSING: self.battery_closing,
            S.PRECHARGE: self.precharge,
            S.HV_BUS_CLOSING: self.hv_bus_closing,
            S.INVERTERS_ENABLING: self.inverters_enabling,
            S.INVERTERS_DISABLING: self.inverters_disabling,
            S.HV_BUS_OPENING: self.hv_bus_opening,
            S.BATTERY_CONTACTORS_OPENING: self.battery_opening,
        }.get(state)


@dataclass(frozen=True)
class PowerModeInputs:
    """What the PSC reads on one tick.

    ``isolation_ok`` is True only while the isolation monitor reports a valid "no fault"
    status; a fault and an unknown status are both False (PSC-PM-002). ``eds_closed`` is the
    electronic disconnect switch closed and reporting no fault. Contactor and inverter values are
    feedback (auxiliary contacts, inverter status frames), not commands.
    """

    key_on: bool = False
    eds_closed: bool = True
    isolation_ok: bool = True
    battery_contactors_closed: bool = False
    hv_bus_contactors_closed: bool = False
    battery_voltage_v: float = 350.0
    dc_link_voltage_v: float = 0.0
    inverter_front_ready: bool = False
    inverter_rear_ready: bool = False
    fault_reset: bool = False


@dataclass(frozen=True)
class PowerModeOutputs:
    """The commands of one tick and the state they come from."""

    state: PowerMode
    battery_contactors: bool
    precharge_contactor: bool
    hv_bus_contactors: bool
    inverters_enabled: bool
    fault: str | None = None

    @property
    def propulsion_active(self) -> bool:
        return self.state is S.PROPULSION_ACTIVE


_ALL_OPEN = (False, False, False, False)


@dataclass
class PowerModeMachine:
    """The power-moding state machine; one instance per vehicle, stepped once per tick.

    ``visited`` and ``fired`` record the states entered and the transitions taken since
    construction, for coverage measurement.
    """

    config: PowerModeConfig = field(default_factory=PowerModeConfig)
    state: PowerMode = S.OFF
    time_in_state_s: float = 0.0
    fault: str | None = None
    visited: set = field(default_factory=set)
    fired: set = field(default_factory=set)
    last_transition: Transition | None = None
    _commands: tuple = _ALL_OPEN
    # Whether the battery / HV bus contactors have confirmed closed since last commanded closed.
    _battery_confirmed: bool = False
    _hv_bus_confirmed: bool = False

    def __post_init__(self):
        self.visited.add(self.state.value)

    @property
    def outputs(self) -> PowerModeOutputs:
        battery, precharge, hv_bus, inverters = self._commands
        return PowerModeOutputs(self.state, battery, precharge, hv_bus, inverters, self.fault)

    def step(self, inputs: PowerModeInputs, dt_s: float = DEFAULT_TICK_S) -> PowerModeOutputs:
        """Advance one tick of ``dt_s`` seconds with ``inputs``; return this tick's commands.

        The commands already reflect a transition taken on this tick, so a fault seen on a tick
        disables the inverters on that same tick.
        """
        self.time_in_state_s += dt_s
        self.last_transition = None
        decision = self._decide(inputs)
        if decision is not None:
            target, trigger, reason = decision
            self.last_transition = Transition(self.state.value, target.value, trigger)
            self.fired.add(self.last_transition)
            if trigger == "confirmed" and self.state is S.BATTERY_CONTACTORS_CLOSING:
                self._battery_confirmed = True
            if trigger == "confirmed" and self.state is S.HV_BUS_CLOSING:
                self._hv_bus_confirmed = True
            if target is S.FAULT and self.fault is None:
                self.fault = reason
            elif target is S.OFF and self.state is S.FAULT:
                self.fault = None
            self.state = target
            self.time_in_state_s = 0.0
            self.visited.add(target.value)
        self._commands = self._command(self.state)
        self._battery_confirmed &= self._commands[0]
        self._hv_bus_confirmed &= self._commands[2]
        return self.outputs

    def _decide(self, x: PowerModeInputs) -> tuple[PowerMode, str, str | None] | None:
        state = self.state
        if state is S.OFF:
            return (S.CHECKS, "key_on", None) if x.key_on else None
        if state is S.FAULT:
            # Only once the fault reaction has opened everything, so the reset cannot skip it.
            done = not any(self._commands)
            return (S.OFF, "reset", None) if done and (not x.key_on or x.fault_reset) else None
        if not x.eds_closed:
            return S.FAULT, "eds_open", "eds_open"
        if not x.isolation_ok:
            return S.FAULT, "isolation_fault", "isolation_fault"
        lost = self._feedback_lost(x)
        if lost:
            return S.FAULT, "feedback_lost", lost
        if not x.key_on and state is S.CHECKS:
            return S.OFF, "key_off", None
        if not x.key_on and (state in POWER_UP or state is S.PROPULSION_ACTIVE):
            return S.INVERTERS_DISABLING, "key_off", None
        timing = self.config.timing(state)
        if timing is None:
            return None
        if self.time_in_state_s + _EPS_S >= timing.min_s and self._confirmed(x):
            return _NEXT[state], "confirmed", None
        if self.time_in_state_s + _EPS_S >= timing.max_s:
            return S.FAULT, "timeout", self._timeout_reason(x)
        return None

    def _timeout_reason(self, x: PowerModeInputs) -> str:
        if self.state is not S.CHECKS:
            return f"{self.state.value.lower()}_timeout"
        if x.battery_contactors_closed or x.hv_bus_contactors_closed:
            return "checks_timeout_contactor_reads_closed"
        return "checks_timeout_inverter_ready"

    def _feedback_lost(self, x: PowerModeInputs) -> str | None:
        # Only a confirmed contactor is monitored: after an aborted power-up a contactor may be
        # held commanded closed without ever having confirmed, and that is no loss.
        if (
            self.state in _BATTERY_MONITORED
            and self._battery_confirmed
            and not x.battery_contactors_closed
        ):
            return "battery_contactors_feedback_lost"
        if (
            self.state in _HV_BUS_MONITORED
            and self._hv_bus_confirmed
            and not x.hv_bus_contactors_closed
        ):
            return "hv_bus_contactors_feedback_lost"
        if self.state is S.PROPULSION_ACTIVE and not (
            x.inverter_front_ready and x.inverter_rear_ready
        ):
            return "inverter_ready_lost"
        return None

    def _confirmed(self, x: PowerModeInputs) -> bool:
        state = self.state
        if state is S.CHECKS:
            return not (
                x.battery_contactors_closed
                or x.hv_bus_contactors_closed
                or x.inverter_front_ready
                or x.inverter_rear_ready
            )
        if state is S.BATTERY_CONTACTORS_CLOSING:
            return x.battery_contactors_closed
        if state is S.PRECHARGE:
            return (
                x.battery_voltage_v > 0
                and x.dc_link_voltage_v >= self.config.precharge_ratio * x.battery_voltage_v
            )
        if state is S.HV_BUS_CLOSING:
            return x.hv_bus_contactors_closed
        if state is S.INVERTERS_ENABLING:
            return x.inverter_front_ready and x.inverter_rear_ready
        if state is S.INVERTERS_DISABLING:
            return not (x.inverter_front_ready or x.inverter_rear_ready)
        if state is S.HV_BUS_OPENING:
            return not x.hv_bus_contactors_closed
        return not x.battery_contactors_closed  # BATTERY_CONTACTORS_OPENING

    def _command(self, state: PowerMode) -> tuple:
        last = self._commands
        if state is S.FAULT:
            # Reverse order, one step apart, never waiting for feedback.
            step = self.config.fault_open_step_s
            hv_open = self.time_in_state_s + _EPS_S >= step
            battery_open = self.time_in_state_s + _EPS_S >= 2 * step
            return (
                last[0] and not battery_open,
                last[1] and not hv_open,
                last[2] and not hv_open,
                False,
            )
        wanted = _COMMANDS[state]
        # None = hold; and a power-down state may open but never close.
        return tuple(
            prev if want is None else (want and prev if state in POWER_DOWN else want)
            for prev, want in zip(last, wanted)
        )


def with_timing(config: PowerModeConfig, **stages: tuple[float, float]) -> PowerModeConfig:
    """A copy of ``config`` with some stage timings replaced, e.g. ``precharge=(0.05, 0.4)``."""
    return replace(config, **{name: StageTiming(*v) for name, v in stages.items()})

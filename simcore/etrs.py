"""ETRS, electronic transmission range select: which of P, R, N, D the PSC grants.

A discrete-time machine like :mod:`simcore.powermode`: :meth:`EtrsMachine.step` takes one tick's
inputs (:class:`EtrsInputs`) and returns the range, the direction command sent to both drive
units and, when a request was refused, why (:class:`EtrsOutputs`).

A range request is an event, evaluated once on the tick it arrives: a refused request is not
remembered, so a driver who asks for D without the brake and presses the brake later does not get
D without asking again (PSC-ETRS-004: the range and the direction command stay as they were).

Rules for a request (threshold ``shift_speed_max_kph``, default 5 km/h):

=====================  ==============================================================
request                granted when
=====================  ==============================================================
N from D or R          always: any speed, brake not needed (removes propulsion torque,
                       the safe direction) (PSC-ETRS-006)
P                      speed below the threshold (the park pawl must not engage at
                       speed); brake not needed (PSC-ETRS-008)
R, N or D out of P     propulsion active, brake pressed, speed below the threshold
                       (PSC-ETRS-002)
D or R from N, D <-> R propulsion active, brake pressed, speed below the threshold
                       (PSC-ETRS-003, PSC-ETRS-007)
the current range      nothing to do; neither a transition nor a refusal
=====================  ==============================================================

Engaging D or R from N at speed is refused on purpose: the PSC model knows the speed magnitude,
not the direction of travel, so it cannot confirm that the engaged direction matches the motion.

A refused request reports the first condition that failed, checked in this order:
``propulsion_not_active`` ("propulsion not active"), ``speed_above_threshold`` ("speed above
5 km/h"), ``brake_not_pressed`` ("brake not pressed").

Fallback (PSC-ETRS-005): whenever propulsion is not active and the range is not P, the range goes
to P if the speed is below the threshold, otherwise from D or R to N (and from N to P once the
speed has fallen below the threshold). This runs before requests on each tick, so losing
propulsion removes the direction command on that same tick.

Direction command (PSC-ETRS-001): +1 in D, -1 in R, 0 in P and N, the same to both drive units.

Transitions: the twelve granted shifts between distinct ranges (trigger ``shift``), D/R/N -> P
(``fallback_park``) and D/R -> N (``fallback_neutral``).
"""

from __future__ import annotations

from dataclasses import dataclass, field
from enum import StrEnum

from .powermode import Transition
from .units import MPS_TO_KPH


class Range(StrEnum):
    """Transmission range."""

    P = "P"
    R = "R"
    N = "N"
    D = "D"


DIRECTION = {Range.P: 0, Range.R: -1, Range.N: 0, Range.D: 1}

REFUSAL_REASONS = ("propulsion_not_active", "speed_above_threshold", "brake_not_pressed")


def _etrs_transitions() -> tuple[Transition, ...]:
    edges = [Transition(a.value, b.value, "shift") for a in Range for b in Range if a is not b]
    edges += [Transition(r, "P", "fallback_park") for r in ("R", "N", "D")]
    edges += [Transition(r, "N", "fallback_neutral") for r in ("R", "D")]
    return tuple(edges)


ETRS_TRANSITIONS = _etrs_transitions()
"""Every transition of the ETRS machine (the coverage test counts against this)."""


@dataclass(frozen=True)
class EtrsConfig:
    """Calibration of the range select.

    Parameters
    ----------
    shift_speed_max_kph : float
        Shifts into P, out of P and into D or R are granted only below this speed.
    """

    shift_speed_max_kph: float = 5.0

    def __post_init__(self):
        if not self.shift_speed_max_kph > 0:
            raise ValueError(f"shift_speed_max_kph: must be > 0, got {self.shift_speed_max_kph}")

    def refusal_text(self, reason: str) -> str:
        """The driver-facing text of a refusal reason code."""
        return {
            "propulsion_not_active": "propulsion not active",
            "speed_above_threshold": f"speed above {self.shift_speed_max_kph:g} km/h",
            "brake_not_pressed": "brake not pressed",
        }[reason]


@dataclass(frozen=True)
class EtrsInputs:
    """One tick's inputs: a range request (None when there is none on this tick) and the
    conditions it is judged on."""

    range_request: Range | str | None = None
    propulsion_active: bool = False
    brake_pressed: bool = False
    vehicle_speed_mps: float = 0.0


@dataclass(frozen=True)
class EtrsOutputs:
    """The granted range, the direction command and this tick's refusal (code, None if none)."""

    range: Range
    direction_cmd: int
    refusal: str | None = None
    refusal_text: str | None = None


@dataclass
class EtrsMachine:
    """The range-select state machine; ``visited``, ``fired`` and ``refusals`` record coverage."""

    config: EtrsConfig = field(default_factory=EtrsConfig)
    range: Range = Range.P
    visited: set = field(default_factory=set)
    fired: set = field(default_factory=set)
    refusals: set = field(default_factory=set)
    last_transitions: list = field(default_factory=list)

    def __post_init__(self):
        self.visited.add(self.range.value)

    @property
    def direction_cmd(self) -> int:
        return DIRECTION[self.range]

    def step(self, inputs: EtrsInputs) -> EtrsOutputs:
        """Apply the fallback, then this tick's request; return the range and the command."""
        self.last_transitions = []
        slow = abs(inputs.vehicle_speed_mps) * MPS_TO_KPH < self.config.shift_speed_max_kph
        if not inputs.propulsion_active and self.range is not Range.P:
            if slow:
                self._go(Range.P, "fallback_park")
            elif self.range is not Range.N:
                self._go(Range.N, "fallback_neutral")
        refusal = None
        if inputs.range_request is not None:
            wanted = Range(inputs.range_request)
            if wanted is not self.range:
                refusal = self.refusal(wanted, inputs, slow)
                if refusal is None:
                    self._go(wanted, "shift")
                else:
                    self.refusals.add(refusal)
        text = self.config.refusal_text(refusal) if refusal else None
        return EtrsOutputs(self.range, self.direction_cmd, refusal, text)

    def refusal(self, wanted: Range, x: EtrsInputs, slow: bool) -> str | None:
        """Why a shift from the current range to ``wanted`` is refused, None if it is granted."""
        if wanted is Range.N and self.range in (Range.D, Range.R):
            return None
        if wanted is Range.P:
            return None if slow else "speed_above_threshold"
        if not x.propulsion_active:
            return "propulsion_not_active"
        if not slow:
            return "speed_above_threshold"
        if not x.brake_pressed:
            return "brake_not_pressed"
        return None

    def _go(self, target: Range, trigger: str) -> None:
        edge = Transition(self.range.value, target.value, trigger)
        self.fired.add(edge)
        self.last_transitions.append(edge)
        self.range = target
        self.visited.add(target.value)

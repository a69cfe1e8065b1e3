"""Torque-distribution strategies: how the derated total axle torque is split front / rear.

Strategies work in *effective* axle torque u (axle torque beyond each unit's spin drag, see
:mod:`simcore.driveunit`): the request U = u_front + u_rear, with per-axle limits
``lo <= u <= hi`` (``lo <= 0`` generating, ``hi >= 0`` motoring) already holding the envelope,
thermal derate and adhesion. A strategy returns a split; :func:`reallocate` then re-requests what
one axle cannot deliver from the other (PHYSICS.md section 4 item 4), so a strategy may ask for
more than an axle's limit.

Every strategy has a motoring role (``split_drive``, U >= 0) and a regenerative role
(``split_regen``, U <= 0). A strategy with memory (PO) keeps it between ``start`` and the end of
the run, updated through ``commit`` after each step.
"""

from __future__ import annotations

from dataclasses import dataclass


@dataclass
class StepContext:
    """What a strategy may know about the current step besides the request and the limits."""

    k: int = 0  # step index
    dt_s: float = 1.0
    speed_mps: float = 0.0  # the step's mean speed
    motor_speed_front_radps: float = 0.0
    motor_speed_rear_radps: float = 0.0
    moving: float = 0.0  # tanh(4 v): scales the spin drag and spin loss


@dataclass
class AxleLimits:
    """Per-axle effective-torque limits for one step (N m at the axle)."""

    lo_front: float
    hi_front: float
    lo_rear: float
    hi_rear: float


class Strategy:
    """Base class: subclasses set ``name`` and implement the two split roles."""

    name = ""
    causal = True

    def start(self, vehicle, n_steps: int) -> None:
        self.vehicle = vehicle

    def split_drive(self, total: float, lim: AxleLimits, ctx: StepContext) -> tuple[float, float]:
        raise NotImplementedError

    def split_regen(self, total: float, lim: AxleLimits, ctx: StepContext) -> tuple[float, float]:
        raise NotImplementedError

    def commit(self, ctx: StepContext, power_front_w: float, power_rear_w: float) -> None:
        """Called once per step with the electrical powers that were applied."""


class FixedRatio(Strategy):
    """FR: rear takes a fixed share of the total (T_cap,r / (T_cap,f + T_cap,r) by default), in
    motoring and regen alike; a saturated axle stays at its limit and the other takes the rest."""

    name = "FR"

    def start(self, vehicle, n_steps):
        super().start(vehicle, n_steps)
        self.rear_share = vehicle.fr_rear_share

    def split_drive(self, total, lim, ctx):
        rear = self.rear_share * total
        return total - rear, rear

    split_regen = split_drive


class TorqueAssist(Strategy):
    """TA: rear alone up to its instantaneous maximum, then the front supplies the rest; in regen
    the roles swap (front first up to its limit, then rear), which keeps the rear from locking."""

    name = "TA"

    def split_drive(self, total, lim, ctx):
        rear = min(total, lim.hi_rear)
        return total - rear, rear

    def split_regen(self, total, lim, ctx):
        front = max(total, lim.lo_front)
        return front, total - front


def reallocate(front: float, rear: float, lim: AxleLimits, safety_factor: float):
    """Clip each axle to its limits and move what one cannot deliver to the other, which takes it
    up to ``safety_factor`` times its own limit."""
    excess_f = max(front - lim.hi_front, 0.0) + min(front - lim.lo_front, 0.0)
    excess_r = max(rear - lim.hi_rear, 0.0) + min(rear - lim.lo_rear, 0.0)
    front -= excess_f
    rear -= excess_r
    if excess_f > 0.0:
        rear = max(rear, min(rear + excess_f, safety_factor * lim.hi_rear))
    elif excess_f < 0.0:
        rear = min(rear, max(rear + excess_f, safety_factor * lim.lo_rear))
    if excess_r > 0.0:
        front = max(front, min(front + excess_r, safety_factor * lim.hi_front))
    elif excess_r < 0.0:
        front = min(front, max(front + excess_r, safety_factor * lim.lo_front))
    return front, rear


STRATEGIES: dict[str, type[Strategy]] = {"FR": FixedRatio, "TA": TorqueAssist}


def make_strategy(name: str) -> Strategy:
    """A fresh strategy object by its spec name (FR, TA, ...)."""
    try:
        return STRATEGIES[name.upper()]()
    except KeyError:
        known = ", ".join(STRATEGIES)
        raise ValueError(f"strategy {name!r} is not available (available: {known})") from None

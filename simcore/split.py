"""The split contract between the simulation and the torque-distribution strategies.

Strategies work in *effective* axle torque u (axle torque beyond each unit's spin drag, see
:mod:`simcore.driveunit`): the request U = u_front + u_rear, with per-axle limits
``lo <= u <= hi`` (``lo <= 0`` generating, ``hi >= 0`` motoring) already holding the envelope,
thermal derate and adhesion. A strategy returns a split; :func:`reallocate` then re-requests what
one axle cannot deliver from the other (docs/model.md section 4 item 4), so a strategy may ask for
more than an axle's limit.

Every strategy has a motoring role (``split_drive``, U >= 0) and a regenerative role
(``split_regen``, U <= 0). A strategy with memory (PO) keeps it between ``start`` and the end of
the run, updated through ``commit`` after each step. ``friction_split`` places the friction-brake
force on the axles; the default aims at the spec's fixed brake-force distribution. In regen every
strategy is handed the largest total the axles can take (regen maximised).

The strategies themselves are the modules of :mod:`simcore.strategies`, listed in
:data:`STRATEGIES`.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .registry import Registry

STRATEGIES = Registry("strategy")


@dataclass
class StepContext:
    """What a strategy may know about the current step besides the request and the limits."""

    k: int = 0  # step index
    dt_s: float = 1.0
    speed_mps: float = 0.0  # the step's mean speed
    motor_speed_front_radps: float = 0.0
    motor_speed_rear_radps: float = 0.0
    moving: float = 0.0  # tanh(4 v): scales the spin drag and spin loss
    brake_demand_n: float = 0.0  # braking force asked of regen + friction (braking steps)


@dataclass
class AxleLimits:
    """Per-axle effective-torque limits for one step (N m at the axle)."""

    lo_front: float
    hi_front: float
    lo_rear: float
    hi_rear: float


class Strategy:
    """Base class: subclasses set ``name``, ``label``, ``description`` and ``order``, implement
    the two split roles and register with ``@STRATEGIES.register``. ``causal`` is False for a
    strategy that plans over a whole energy cycle (it cannot run the performance tests)."""

    name = ""
    label = ""
    description = ""
    order = 100
    causal = True

    def start(self, vehicle, n_steps: int) -> None:
        self.vehicle = vehicle

    def split_drive(self, total: float, lim: AxleLimits, ctx: StepContext) -> tuple[float, float]:
        raise NotImplementedError

    def split_regen(self, total: float, lim: AxleLimits, ctx: StepContext) -> tuple[float, float]:
        raise NotImplementedError

    def commit(self, ctx: StepContext, power_front_w: float, power_rear_w: float) -> None:
        """Called once per step with the electrical powers that were applied."""

    def friction_split(
        self,
        friction_n: float,
        regen_front_n: float,
        regen_rear_n: float,
        room_front_n: float,
        room_rear_n: float,
        ctx: StepContext,
    ) -> tuple[float, float]:
        """Friction-brake force per axle (N) for a friction total ``friction_n``.

        Default: aim the total braking force (regen + friction) at the spec's front share, then
        ABS holds each axle within its room (adhesion less regen, disc capacity) and the other
        axle takes what it can.
        """
        total_brake = friction_n + regen_front_n + regen_rear_n
        fric_f = min(
            max(self.vehicle.brake_front_share * total_brake - regen_front_n, 0.0), friction_n
        )
        fric_r = friction_n - fric_f
        if fric_f > room_front_n:
            fric_r += fric_f - room_front_n
            fric_f = room_front_n
        if fric_r > room_rear_n:
            fric_f = min(fric_f + fric_r - room_rear_n, room_front_n)
            fric_r = room_rear_n
        return fric_f, fric_r

    # Whole-cycle forms for the fast path (simcore.fastpath): the same splits over arrays. A
    # strategy without ``split_cycle`` always runs in the step loop.
    split_cycle = None

    def friction_split_cycle(
        self, friction_n, regen_front_n, regen_rear_n, room_front_n, room_rear_n, vehicle
    ):
        """:meth:`friction_split` over arrays (the same operations, elementwise)."""
        total_brake = friction_n + regen_front_n + regen_rear_n
        fric_f = np.minimum(
            np.maximum(vehicle.brake_front_share * total_brake - regen_front_n, 0.0), friction_n
        )
        fric_r = friction_n - fric_f
        over = fric_f > room_front_n
        fric_r = np.where(over, fric_r + fric_f - room_front_n, fric_r)
        fric_f = np.where(over, room_front_n, fric_f)
        over = fric_r > room_rear_n
        fric_f = np.where(over, np.minimum(fric_f + fric_r - room_rear_n, room_front_n), fric_f)
        fric_r = np.where(over, room_rear_n, fric_r)
        return fric_f, fric_r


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

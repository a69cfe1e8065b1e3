"""POIR: PO when motoring; braking on the ideal braking-force distribution, regen by the front
unit only, friction the balance with the rear never above the ideal curve."""

from __future__ import annotations

import math

import numpy as np

from ..split import STRATEGIES
from ..units import GRAVITY_MPS2
from .penalised_optimal import PenalisedOptimal


def ideal_front_braking_force_n(vehicle, total_n: float) -> float:
    """Front force of the ideal braking-force distribution for a total braking force: both axles
    at the same adhesion use, F_bf = m g z (b + h z) / L with z = F / (m g)."""
    mg = vehicle.mass_kg * GRAVITY_MPS2
    z = total_n / mg
    return mg * z * (vehicle.cg_to_rear_m + vehicle.cg_height_m * z) / vehicle.wheelbase_m


def ideal_rear_braking_force_n(vehicle, front_n: float) -> float:
    """The rear force on the ideal curve for a front force (the inverse of docs/model.md's
    F_bf(F_br) = (a - (2h/(m g)) F_br - sqrt(a^2 - (4 L h/(m g)) F_br)) / (2h/(m g)))."""
    mg = vehicle.mass_kg * GRAVITY_MPS2
    b, h, L = vehicle.cg_to_rear_m, vehicle.cg_height_m, vehicle.wheelbase_m
    f = max(front_n, 0.0)
    # deceleration (in g) at which the ideal front force is f; no load transfer when h = 0
    z = (-b + math.sqrt(b * b + 4.0 * h * L * f / mg)) / (2.0 * h) if h > 0.0 else f * L / (mg * b)
    return max(mg * z - f, 0.0)


@STRATEGIES.register
class PenalisedOptimalIdealRegen(PenalisedOptimal):
    """POIR: PO when motoring; regen on the ideal braking-force distribution. The front unit
    regenerates up to the ideal front force for the demand (so the front unit limits the regen);
    the rear unit regenerates the force the ideal curve gives for the front force in use, within
    its own limit; friction adds the balance on each axle, the rear never above the curve."""

    name = "POIR"
    label = "PO, ideal-distribution regen"
    description = (
        "PO when motoring; in braking the ideal braking-force distribution, regen by the front "
        "unit only."
    )
    order = 50

    def _ideal_regen(self, total, lo_f, lo_r, demand_n):
        r = self.vehicle.radius_m
        front = min(max(-ideal_front_braking_force_n(self.vehicle, demand_n) * r, total, lo_f), 0.0)
        rear = -ideal_rear_braking_force_n(self.vehicle, -front / r) * r
        return front, min(max(rear, lo_r, total - front), 0.0)

    def split_regen(self, total, lim, ctx):
        return self._ideal_regen(total, lim.lo_front, lim.lo_rear, ctx.brake_demand_n)

    def _regen_step(self, total, lo_f, lo_r, lo, hi, demand_n):
        return self._ideal_regen(total, lo_f, lo_r, demand_n)

    def friction_split_cycle(
        self, friction_n, regen_front_n, regen_rear_n, room_front_n, room_rear_n, vehicle
    ):
        mg = vehicle.mass_kg * GRAVITY_MPS2
        b, h, L = vehicle.cg_to_rear_m, vehicle.cg_height_m, vehicle.wheelbase_m
        total = friction_n + regen_front_n + regen_rear_n
        z = total / mg
        front = mg * z * (b + h * z) / L
        fric_f = np.minimum(
            np.minimum(np.maximum(front - regen_front_n, 0.0), room_front_n), friction_n
        )
        f = np.maximum(regen_front_n + fric_f, 0.0)
        if h > 0.0:
            z_in_use = (-b + np.sqrt(b * b + 4.0 * h * L * f / mg)) / (2.0 * h)
        else:
            z_in_use = f * L / (mg * b)
        rear_allowed = np.maximum(mg * z_in_use - f, 0.0) - regen_rear_n
        fric_r = np.maximum(
            np.minimum(np.minimum(friction_n - fric_f, rear_allowed), room_rear_n), 0.0
        )
        return fric_f, fric_r

    def friction_split(
        self, friction_n, regen_front_n, regen_rear_n, room_front_n, room_rear_n, ctx
    ):
        v = self.vehicle
        total = friction_n + regen_front_n + regen_rear_n
        front = ideal_front_braking_force_n(v, total)
        fric_f = min(max(front - regen_front_n, 0.0), room_front_n, friction_n)
        rear_allowed = ideal_rear_braking_force_n(v, regen_front_n + fric_f) - regen_rear_n
        fric_r = max(min(friction_n - fric_f, rear_allowed, room_rear_n), 0.0)
        return fric_f, fric_r

"""UO, unpenalised optimal: the split of least drive-unit + gearbox loss at each step, from the
closed form or the UO table of :mod:`simcore.optimal`, including each unit working alone."""

from __future__ import annotations

import numpy as np

from ..optimal import (
    UnitModel,
    build_uo_table,
    solve_split,
    split_interval,
    two_unit_optimum,
    uo_front,
)
from ..split import STRATEGIES, Strategy


@STRATEGIES.register
class UnpenalisedOptimal(Strategy):
    """UO: the least-loss split. For the coefficient model, the two-unit optimum in closed form
    (what the UO table holds) clipped to the step's limits; for loss maps, interpolated from the
    UO table and re-solved exactly when the step's limits (derate, adhesion, bus voltage)
    exclude it. Where a unit loses nothing at zero torque, the least of that and each unit
    alone."""

    name = "UO"
    label = "Unpenalised optimal"
    description = (
        "The split of least drive-unit and gearbox loss at each step, one unit alone where that"
        " loses less."
    )
    order = 30

    def start(self, vehicle, n_steps):
        super().start(vehicle, n_steps)
        self.table = build_uo_table(vehicle)
        self.front_model = UnitModel(vehicle.front)
        self.rear_model = UnitModel(vehicle.rear)
        self.radius_m = vehicle.radius_m
        self.corners = self.front_model.idles_free or self.rear_model.idles_free

    def _split(self, total, lim, ctx):
        lo, hi = split_interval(total, lim.lo_front, lim.hi_front, lim.lo_rear, lim.hi_rear)
        if hi - lo <= 1e-12:
            return lo, total - lo
        wf, wr = ctx.motor_speed_front_radps, ctx.motor_speed_rear_radps
        fm, rm = self.front_model, self.rear_model
        if self.table.convex:  # the coefficient model: the table's closed form, at this step
            u = min(max(float(two_unit_optimum(total, fm, rm, wf, wr)), lo), hi)
        else:
            u = self.table.front(ctx.speed_mps / self.radius_m, total)
            if not lo <= u <= hi:
                u = solve_split(total, lo, hi, fm, rm, wf, wr)
        if self.corners:
            u = min((u, lo, hi), key=lambda x: fm.power_w(x, wf) + rm.power_w(total - x, wr))
        return u, total - u

    split_drive = split_regen = _split

    def split_cycle(self, total, lo_f, hi_f, lo_r, hi_r, w_f, w_r, speed, steps, demand, veh):
        self.start(veh, total.size)
        lo = np.maximum(np.maximum(lo_f, total - hi_r), np.minimum(total, 0.0))
        hi = np.minimum(np.minimum(hi_f, total - lo_r), np.maximum(total, 0.0))
        if self.table.convex:  # the coefficient model: the table's closed form, at each step
            u = two_unit_optimum(total, self.front_model, self.rear_model, w_f, w_r)
            u = np.minimum(np.maximum(u, lo), hi)
        else:
            u = self.table.front_cycle(speed / veh.radius_m, total)
        # the table's split outside this step's limits: re-solve the step exactly
        bad = np.nonzero(steps & (hi - lo > 1e-12) & ((u < lo) | (u > hi)))[0]
        for k in bad:
            lo_k, hi_k = split_interval(total[k], lo_f[k], hi_f[k], lo_r[k], hi_r[k])
            u[k] = solve_split(
                float(total[k]), lo_k, hi_k, self.front_model, self.rear_model, w_f[k], w_r[k]
            )
        u = np.where((hi - lo <= 1e-12) & (lo <= hi), lo, u)
        if self.corners:
            u = np.where(
                steps, uo_front(u, total, lo, hi, self.front_model, self.rear_model, w_f, w_r), u
            )
        return u, total - u

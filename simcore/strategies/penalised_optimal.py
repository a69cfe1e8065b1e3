"""PO, penalised optimal: least loss + lambda |P_i(t) - P_i(t-1)| summed over the units, solved
exactly each step; lambda is ``controller.po_lambda`` in W per W of power change."""

from __future__ import annotations

import numpy as np

from ..optimal import UnitModel, solve_split, split_interval
from ..split import STRATEGIES, AxleLimits, Strategy, reallocate


@STRATEGIES.register
class PenalisedOptimal(Strategy):
    """PO: least loss + lambda |P_i(t) - P_i(t-1)| over both units, solved exactly each step from
    the powers applied at the previous step (causal)."""

    name = "PO"
    label = "Penalised optimal"
    description = (
        "Least loss plus a penalty on each unit's power change from the previous step "
        "(controller.po_lambda): fewer hand-overs between units."
    )
    order = 40

    def start(self, vehicle, n_steps):
        super().start(vehicle, n_steps)
        self.front_model = UnitModel(vehicle.front)
        self.rear_model = UnitModel(vehicle.rear)
        self.lam = float(vehicle.controller["po_lambda"])
        self.prev_front_w = self.prev_rear_w = 0.0  # standing, inverters off

    def _split(self, total, lim, ctx):
        lo, hi = split_interval(total, lim.lo_front, lim.hi_front, lim.lo_rear, lim.hi_rear)
        u = solve_split(
            total, lo, hi, self.front_model, self.rear_model,
            ctx.motor_speed_front_radps, ctx.motor_speed_rear_radps,
            self.lam, self.prev_front_w, self.prev_rear_w,
        )  # fmt: skip
        return u, total - u

    split_drive = split_regen = _split

    def commit(self, ctx, power_front_w, power_rear_w):
        self.prev_front_w = power_front_w
        self.prev_rear_w = power_rear_w

    def _regen_step(self, total, lo_f, lo_r, lo, hi, demand_n):
        """The regen split of one step in the sequential loop (PO: the penalised solve)."""
        return solve_split(
            total, lo, hi, self.front_model, self.rear_model, self._wf, self._wr,
            self.lam, self.prev_front_w, self.prev_rear_w,
        )  # fmt: skip

    def split_cycle(self, total, lo_f, hi_f, lo_r, hi_r, w_f, w_r, speed, steps, demand, veh):
        """Sequential in the split only: a tight scalar loop over the precomputed arrays."""
        self.start(veh, total.size)
        sf = veh.controller["reallocation_safety_factor"]
        fm, rm = self.front_model, self.rear_model
        out_f = np.zeros(total.size)
        out_r = np.zeros(total.size)
        cols = (total.tolist(), lo_f.tolist(), hi_f.tolist(), lo_r.tolist(), hi_r.tolist())
        wfs, wrs, dem, use = w_f.tolist(), w_r.tolist(), demand.tolist(), steps.tolist()
        for k, (tot, a, b, c, d) in enumerate(zip(*cols)):
            wf, wr = wfs[k], wrs[k]
            if use[k]:
                lo, hi = split_interval(tot, a, b, c, d)
                if tot < 0.0:
                    self._wf, self._wr = wf, wr
                    f = self._regen_step(tot, a, c, lo, hi, dem[k])
                    f, rr = f if isinstance(f, tuple) else (f, tot - f)
                else:
                    f = solve_split(
                        tot, lo, hi, fm, rm, wf, wr, self.lam, self.prev_front_w, self.prev_rear_w
                    )
                    rr = tot - f
                f, rr = reallocate(f, rr, AxleLimits(a, b, c, d), sf)
                out_f[k], out_r[k] = f, rr
            else:
                f = rr = 0.0
            self.prev_front_w = fm.power_w(f, wf)
            self.prev_rear_w = rm.power_w(rr, wr)
        return out_f, out_r

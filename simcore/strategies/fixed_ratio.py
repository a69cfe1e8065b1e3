"""FR, fixed ratio: the rear takes T_cap,r / (T_cap,f + T_cap,r) of the total."""

from __future__ import annotations

from ..split import STRATEGIES, Strategy


@STRATEGIES.register
class FixedRatio(Strategy):
    """FR: rear takes a fixed share of the total (T_cap,r / (T_cap,f + T_cap,r) by default), in
    motoring and regen alike; a saturated axle stays at its limit and the other takes the rest."""

    name = "FR"
    label = "Fixed ratio"
    description = (
        "The rear takes a fixed share of the total, its share of the peak axle torques; the "
        "same in regen."
    )
    order = 10

    def start(self, vehicle, n_steps):
        super().start(vehicle, n_steps)
        self.rear_share = vehicle.fr_rear_share

    def split_drive(self, total, lim, ctx):
        rear = self.rear_share * total
        return total - rear, rear

    split_regen = split_drive

    def split_cycle(self, total, lo_f, hi_f, lo_r, hi_r, w_f, w_r, speed, steps, demand, veh):
        rear = veh.fr_rear_share * total
        return total - rear, rear

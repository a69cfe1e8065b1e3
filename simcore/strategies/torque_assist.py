"""TA, torque assist: rear first when motoring, front first in regen."""

from __future__ import annotations

import numpy as np

from ..split import STRATEGIES, Strategy


@STRATEGIES.register
class TorqueAssist(Strategy):
    """TA: rear alone up to its instantaneous maximum, then the front supplies the rest; in regen
    the roles swap (front first up to its limit, then rear), which keeps the rear from locking."""

    name = "TA"
    label = "Torque assist"
    description = (
        "The rear alone up to its limit, then the front adds the rest; in regen the front first."
    )
    order = 20

    def split_drive(self, total, lim, ctx):
        rear = min(total, lim.hi_rear)
        return total - rear, rear

    def split_regen(self, total, lim, ctx):
        front = max(total, lim.lo_front)
        return front, total - front

    def split_cycle(self, total, lo_f, hi_f, lo_r, hi_r, w_f, w_r, speed, steps, demand, veh):
        rear = np.minimum(total, hi_r)
        front_regen = np.maximum(total, lo_f)
        drive = total >= 0.0
        return np.where(drive, total - rear, front_regen), np.where(
            drive, rear, total - front_regen
        )

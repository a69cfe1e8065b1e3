"""POTA: PO when motoring, TA in regen."""

from __future__ import annotations

from ..split import STRATEGIES
from .penalised_optimal import PenalisedOptimal
from .torque_assist import TorqueAssist


@STRATEGIES.register
class PenalisedOptimalTorqueAssist(PenalisedOptimal):
    """POTA: PO when motoring, TA in regen (front first, then rear)."""

    name = "POTA"
    label = "PO, torque-assist regen"
    description = "PO when motoring; in regen the front first, then the rear (as TA)."
    order = 60

    split_regen = TorqueAssist.split_regen

    def _regen_step(self, total, lo_f, lo_r, lo, hi, demand_n):
        return max(total, lo_f)

"""PO's step solve is exact: no split in the interval has a lower penalised cost, and with
lambda = 0 it is UO's direct solve."""

import numpy as np
import pytest

from simcore.optimal import UnitModel, envelope_limits, solve_split, split_interval
from simcore.strategies import StepContext
from simcore.strategies.penalised_optimal import PenalisedOptimal

from .strategy_runs import run, vehicle


def _cost(front, rear, wf, wr, total, u, lam, pf0, pr0):
    pf, pr = front.power_w(u, wf), rear.power_w(total - u, wr)
    return pf + pr + lam * (abs(pf - pf0) + abs(pr - pr0))


@pytest.mark.parametrize("lam", [0.0, 0.05, 0.5, 2.0])
def test_step_solve_beats_a_dense_search(lam):
    veh = vehicle()
    front, rear = UnitModel(veh.front), UnitModel(veh.rear)
    rng = np.random.default_rng(11)
    for _ in range(150):
        w = rng.uniform(1.0, 150.0)
        wf, wr = veh.front.gear_ratio * w, veh.rear.gear_ratio * w
        lo_f, hi_f, lo_r, hi_r = (float(x) for x in envelope_limits(veh, np.array(w)))
        total = rng.uniform(lo_f + lo_r, hi_f + hi_r)
        lo, hi = split_interval(total, lo_f, hi_f, lo_r, hi_r)
        # previous powers near the present ones, so that the kinks fall inside the interval
        u0 = rng.uniform(lo, hi)
        pf0 = front.power_w(u0, wf) + rng.normal(0, 2e3)
        pr0 = rear.power_w(total - u0, wr) + rng.normal(0, 2e3)
        u = solve_split(total, lo, hi, front, rear, wf, wr, lam, pf0, pr0)
        assert lo <= u <= hi
        best = _cost(front, rear, wf, wr, total, u, lam, pf0, pr0)
        grid = np.linspace(lo, hi, 4001)
        dense = min(_cost(front, rear, wf, wr, total, x, lam, pf0, pr0) for x in grid)
        assert best <= dense + 1e-6 * abs(dense) + 1e-9


def test_commit_carries_the_applied_powers():
    veh = vehicle()
    po = PenalisedOptimal()
    po.start(veh, 10)
    assert po.lam == veh.controller["po_lambda"] == 0.02
    po.commit(StepContext(), 1234.0, -56.0)
    assert (po.prev_front_w, po.prev_rear_w) == (1234.0, -56.0)


def test_po_energy_within_half_a_percent_of_uo():
    for cycle in ("udds", "hwfet"):
        e_uo = run("UO", cycle, False).energies_j()["battery"]
        e_po = run("PO", cycle, False).energies_j()["battery"]
        assert e_uo <= e_po * (1 + 1e-9)
        assert e_po <= e_uo * 1.005

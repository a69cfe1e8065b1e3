"""The UO table agrees with a direct bounded minimisation of the loss, and is cached."""

import numpy as np
from scipy.optimize import minimize_scalar

from simcore.optimal import UnitModel, _envelope_limits, build_uo_table, split_interval

from .strategy_runs import vehicle

LOSS_RTOL = 1e-3  # docs/model.md section 5: the table within 0.1 % of the least loss


def _loss_w(front, rear, veh, w_wheel, total, u):
    wf, wr = veh.front.gear_ratio * w_wheel, veh.rear.gear_ratio * w_wheel
    # electrical power beyond the effective axle power: motor + proportional gearbox loss
    return front.power_w(u, wf) + rear.power_w(total - u, wr) - total * w_wheel


def test_table_matches_direct_solve_at_random_points():
    veh = vehicle()
    table = build_uo_table(veh)
    front, rear = UnitModel(veh.front), UnitModel(veh.rear)
    rng = np.random.default_rng(3)
    worst = 0.0
    for _ in range(1000):
        w = rng.uniform(0.5, table.wheel_speed_radps[-1])
        lo_f, hi_f, lo_r, hi_r = (float(x) for x in _envelope_limits(veh, np.array(w)))
        total = rng.uniform(lo_f + lo_r, hi_f + hi_r)
        lo, hi = split_interval(total, lo_f, hi_f, lo_r, hi_r)
        u_table = min(max(table.front(w, total), lo), hi)
        direct = minimize_scalar(
            lambda u, w=w, total=total: _loss_w(front, rear, veh, w, total, u),
            bounds=(lo, hi),
            method="bounded",
            options={"xatol": 1e-9},
        )
        best = min(
            direct.fun,
            _loss_w(front, rear, veh, w, total, lo),
            _loss_w(front, rear, veh, w, total, hi),
        )
        got = _loss_w(front, rear, veh, w, total, u_table)
        worst = max(worst, (got - best) / best)
    assert worst <= LOSS_RTOL, f"table loss {worst:.2e} above the direct solve"


def test_table_is_cached_and_quick():
    veh = vehicle()
    fresh = build_uo_table(veh, use_cache=False)
    assert fresh.build_time_s < 1.0
    assert build_uo_table(veh) is build_uo_table(veh)
    assert fresh.front_nm.shape == (fresh.wheel_speed_radps.size, fresh.total_nm.size)
    share = fresh.front_share
    assert np.all((share >= -1e-12) & (share <= 1 + 1e-12))

"""GO: the non-causal whole-cycle optimum of PO's cost, for energy cycles.

GO minimises the penalised cost summed over a whole energy cycle, each step weighted by its
duration, ``J = sum_k dt_k (P_f,k + P_r,k + lambda (|dP_f,k| + |dP_r,k|))`` plus the
synchronisation energy of a disconnect unit's clutch closing, for the trajectory the vehicle
follows along the trace (the total axle torque of each step is fixed by the trace). Dynamic
programming over a grid of splits (:func:`go_split`, mode switches included, with the causal
strategies' own sequences among the states) finds the global optimum on the grid; CasADi/IPOPT
refines it within its modes (:func:`refine_global_split`). Every candidate is run through the
engine and the cheapest is kept, so J(GO) never exceeds a causal strategy's J. Because UO is the
pointwise minimum of loss, GO's *energy* is at or above UO's whenever lambda > 0.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ..breakdown import penalised_cost_j
from ..optimal import UnitModel, split_interval
from ..simulate import simulate
from ..split import STRATEGIES, Strategy
from .unpenalised_optimal import UnpenalisedOptimal

GO_MAX_ITERATIONS = 300
GO_GRID_POINTS = 25  # splits per step in GO's dynamic programming, both ends included
_GO_SOLVERS: dict = {}


@STRATEGIES.register
class GlobalOptimal(Strategy):
    """GO: replays a split sequence planned over the whole cycle (non-causal); built and run by
    :func:`simcore.strategies.global_optimum.run_global_optimum`, energy cycles only."""

    name = "GO"
    label = "Global optimum"
    description = (
        "The split sequence of least penalised cost over a whole energy cycle, planned with the"
        " cycle known: a lower bound for the causal strategies (energy cycles only)."
    )
    order = 90
    causal = False

    def __init__(self, front_nm=None):
        self.front_nm = front_nm  # planned front effective torque per step

    def _split(self, total, lim, ctx):
        if self.front_nm is None:
            raise RuntimeError("GO needs a planned split: run it through run_global_optimum")
        lo, hi = split_interval(total, lim.lo_front, lim.hi_front, lim.lo_rear, lim.hi_rear)
        u = min(max(float(self.front_nm[ctx.k]), lo), hi)
        return u, total - u

    def split_cycle(self, total, lo_f, hi_f, lo_r, hi_r, w_f, w_r, speed, steps, demand, veh):
        if self.front_nm is None:
            raise RuntimeError("GO needs a planned split: run it through run_global_optimum")
        lo = np.maximum(np.maximum(lo_f, total - hi_r), np.minimum(total, 0.0))
        hi = np.minimum(np.minimum(hi_f, total - lo_r), np.maximum(total, 0.0))
        u = np.minimum(np.maximum(np.asarray(self.front_nm, float), lo), hi)
        return u, total - u

    split_drive = split_regen = _split


@dataclass
class CyclePlan:
    """What the split optimisation of a cycle needs, one entry per step.

    ``free`` steps had a split to choose (``total``, interval ``lo``..``hi`` of the front
    effective torque, motor speeds); the others had fixed unit powers ``power_*_w``.
    """

    dt_s: np.ndarray
    free: np.ndarray
    total_nm: np.ndarray
    lo_nm: np.ndarray
    hi_nm: np.ndarray
    w_front_radps: np.ndarray
    w_rear_radps: np.ndarray
    power_front_w: np.ndarray
    power_rear_w: np.ndarray


def plan_powers(vehicle, plan: CyclePlan, front_nm: np.ndarray):
    """Unit electrical powers of a split sequence on a plan."""
    fm, rm = UnitModel(vehicle.front), UnitModel(vehicle.rear)
    free = plan.free
    u = np.asarray(front_nm, float)
    pf = np.where(free, fm.power_array_w(u, plan.w_front_radps), plan.power_front_w)
    pr = np.where(free, rm.power_array_w(plan.total_nm - u, plan.w_rear_radps), plan.power_rear_w)
    return pf, pr


def _synchronisation(unit, powers_w, speeds_radps):
    """(closed, energy J) per state of a disconnect unit: closed where it draws power."""
    if unit is None or not unit.disconnects:
        return None, None
    return powers_w != 0.0, unit.synchronisation_j(speeds_radps)


def go_split(vehicle, plan: CyclePlan, lam: float, sequences=()) -> tuple[np.ndarray, float]:
    """The split sequence of least penalised cost over the plan, by dynamic programming.

    The states of a free step are ``GO_GRID_POINTS`` splits spread over its interval (both ends,
    where one unit works alone, included) and the splits of ``sequences`` at that step (the
    causal strategies' own, so the optimum is never above theirs); a fixed step has one state.
    The stage cost is ``dt (P_f + P_r)``, the transition cost ``lam dt (|dP_f| + |dP_r|)`` plus
    the synchronisation energy of a disconnect unit's clutch closing. Returns the front
    effective torques and the cost (J, without the auxiliary load).
    """
    n = plan.dt_s.size
    fm, rm = UnitModel(vehicle.front), UnitModel(vehicle.rear)
    free = np.nonzero(plan.free)[0]
    frac = np.linspace(0.0, 1.0, GO_GRID_POINTS)
    lo, hi = plan.lo_nm[free, None], plan.hi_nm[free, None]
    cols = [lo + (hi - lo) * frac[None, :]]
    for seq in sequences:
        cols.append(np.clip(np.asarray(seq, float)[free], lo[:, 0], hi[:, 0])[:, None])
    cand = np.concatenate(cols, axis=1)
    pf_free = fm.power_array_w(cand, plan.w_front_radps[free, None])
    pr_free = rm.power_array_w(plan.total_nm[free, None] - cand, plan.w_rear_radps[free, None])
    row = np.full(n, -1)
    row[free] = np.arange(free.size)
    units = (vehicle.front, vehicle.rear)
    clutched = any(u is not None and u.disconnects for u in units)

    prev_pf = prev_pr = np.zeros(1)
    prev_on = (np.zeros(1, bool), np.zeros(1, bool))
    cost = np.zeros(1)
    back: list = [None] * n
    for k in range(n):
        dt = float(plan.dt_s[k])
        if row[k] >= 0:
            pf, pr = pf_free[row[k]], pr_free[row[k]]
        else:
            pf, pr = plan.power_front_w[k : k + 1], plan.power_rear_w[k : k + 1]
        move = cost[:, None] + lam * dt * (
            np.abs(pf[None, :] - prev_pf[:, None]) + np.abs(pr[None, :] - prev_pr[:, None])
        )
        on = prev_on
        if clutched:
            on = []
            for i, (unit, p, w) in enumerate(
                ((units[0], pf, plan.w_front_radps[k]), (units[1], pr, plan.w_rear_radps[k]))
            ):
                closed, energy = _synchronisation(unit, p, w)
                if closed is None:
                    on.append(np.zeros(p.size, bool))
                    continue
                move = move + energy * (closed[None, :] & ~prev_on[i][:, None])
                on.append(closed)
        best = np.argmin(move, axis=0)
        cost = move[best, np.arange(pf.size)] + dt * (pf + pr)
        back[k] = best
        prev_pf, prev_pr, prev_on = pf, pr, tuple(on)
    j = int(np.argmin(cost))
    total_cost = float(cost[j])
    front = np.zeros(n)
    for k in range(n - 1, -1, -1):
        if row[k] >= 0:
            front[k] = cand[row[k], j]
        j = int(back[k][j])
    return front, total_cost


def _go_solver(n: int):
    """The IPOPT solver of the whole-cycle problem for n steps, built once per cycle length: the
    per-step power coefficients are parameters, fixed steps have a zero-width bound."""
    if n in _GO_SOLVERS:
        return _GO_SOLVERS[n]
    import casadi as ca

    x = ca.SX.sym("x", n)
    sf = ca.SX.sym("sf", n)
    sr = ca.SX.sym("sr", n)
    p = ca.SX.sym("p", 7 * n)
    af, bf, cf, ar, br, cr, dt = (p[i * n : (i + 1) * n] for i in range(7))
    # powers in kW keep IPOPT's scaling near 1
    pf = (af * x**2 + bf * x + cf) / 1e3
    pr = (ar * x**2 + br * x + cr) / 1e3
    dpf = pf - ca.vertcat(0.0, pf[:-1])
    dpr = pr - ca.vertcat(0.0, pr[:-1])
    lam = ca.SX.sym("lam")
    obj = ca.dot(dt, pf + pr + lam * (sf + sr))
    g = ca.vertcat(sf - dpf, sf + dpf, sr - dpr, sr + dpr)
    nlp = {"x": ca.vertcat(x, sf, sr), "p": ca.vertcat(p, lam), "f": obj, "g": g}
    opts = {
        "ipopt.print_level": 0,
        "print_time": 0,
        "ipopt.sb": "yes",
        "ipopt.tol": 1e-8,
        "ipopt.max_iter": GO_MAX_ITERATIONS,
    }
    _GO_SOLVERS[n] = ca.nlpsol("go", "ipopt", nlp, opts)
    return _GO_SOLVERS[n]


def refine_global_split(vehicle, plan: CyclePlan, lam: float, start_nm: np.ndarray):
    """Refine a split sequence with CasADi/IPOPT, each step's mode (which units make torque)
    held as in ``start_nm``: within fixed modes the powers are smooth quadratics, the |dP| terms
    are written with slacks (s >= dP, s >= -dP). A local solve; returns None for tabulated loss
    maps (no quadratic form)."""
    fm, rm = UnitModel(vehicle.front), UnitModel(vehicle.rear)
    if not ((fm.quadratic or not fm.present) and (rm.quadratic or not rm.present)):
        return None
    n = plan.dt_s.size
    idx = np.nonzero(plan.free)[0]
    if idx.size == 0:
        return start_nm.copy()
    coef = np.zeros((7, n))  # af, bf, cf, ar, br, cr (P_r in terms of u_f), dt
    coef[2] = np.where(plan.free, 0.0, plan.power_front_w)
    coef[5] = np.where(plan.free, 0.0, plan.power_rear_w)
    coef[6] = plan.dt_s
    lo = np.where(plan.free, plan.lo_nm, 0.0)
    hi = np.where(plan.free, plan.hi_nm, 0.0)
    for k in idx:
        U = plan.total_nm[k]
        u0 = float(start_nm[k])
        gen = U < 0.0
        front_idle = fm.idles_free and u0 == 0.0
        rear_idle = rm.idles_free and u0 == U
        if front_idle or rear_idle:
            lo[k] = hi[k] = u0
        if not front_idle:
            coef[:3, k] = fm.coefficients(plan.w_front_radps[k], gen)
        if not rear_idle:
            ar, br, cr = rm.coefficients(plan.w_rear_radps[k], gen)
            # P_r(U - u) = ar u^2 - (2 ar U + br) u + ar U^2 + br U + cr
            coef[3:6, k] = (ar, -(2.0 * ar * U + br), ar * U * U + br * U + cr)
    solver = _go_solver(n)
    p0f, p0r = plan_powers(vehicle, plan, start_nm)
    s0f = np.abs(np.diff(p0f, prepend=0.0)) / 1e3
    s0r = np.abs(np.diff(p0r, prepend=0.0)) / 1e3
    x0 = np.concatenate([np.clip(start_nm, lo, hi), s0f, s0r])
    lbx = np.concatenate([lo, np.zeros(2 * n)])
    ubx = np.concatenate([hi, np.full(2 * n, np.inf)])
    sol = solver(
        x0=x0, p=np.concatenate([coef.ravel(), [lam]]), lbx=lbx, ubx=ubx, lbg=0.0, ubg=np.inf
    )
    out = start_nm.copy()
    x = np.asarray(sol["x"]).ravel()[:n]
    out[idx] = np.clip(x[idx], plan.lo_nm[idx], plan.hi_nm[idx])
    return out


class _Recorder:
    """Wraps a strategy and records, at each commit, the widest-limit split it was asked for at
    the step's final total (the engine may ask again within a clutch's reduced limits)."""

    def __init__(self, inner):
        self.inner = inner
        self.name = inner.name
        self.causal = True
        self.rows = []

    def start(self, vehicle, n_steps):
        self.inner.start(vehicle, n_steps)
        self.vehicle = vehicle
        self._last = None

    def _wrap(self, role):
        def split(total, lim, ctx):
            last = self._last
            width = lim.hi_front - lim.lo_front + lim.hi_rear - lim.lo_rear
            if last is None or total != last[0] or width >= last[4]:
                self._last = (
                    total,
                    lim,
                    ctx.motor_speed_front_radps,
                    ctx.motor_speed_rear_radps,
                    width,
                )
            return getattr(self.inner, role)(total, lim, ctx)

        return split

    def __getattr__(self, name):
        if name in ("split_drive", "split_regen"):
            return self._wrap(name)
        return getattr(self.inner, name)

    def commit(self, ctx, power_front_w, power_rear_w):
        self.rows.append((ctx.dt_s, self._last, power_front_w, power_rear_w))
        self._last = None
        self.inner.commit(ctx, power_front_w, power_rear_w)


def _plan_from_rows(rows) -> CyclePlan:
    n = len(rows)
    arr = {k: np.zeros(n) for k in ("dt", "tot", "lo", "hi", "wf", "wr", "pf", "pr")}
    free = np.zeros(n, bool)
    for k, (dt, last, pf, pr) in enumerate(rows):
        arr["dt"][k], arr["pf"][k], arr["pr"][k] = dt, pf, pr
        if last is not None:
            total, lim, wf, wr, _ = last
            lo, hi = split_interval(total, lim.lo_front, lim.hi_front, lim.lo_rear, lim.hi_rear)
            if hi - lo > 1e-9:
                free[k] = True
                arr["tot"][k], arr["lo"][k], arr["hi"][k] = total, lo, hi
                arr["wf"][k], arr["wr"][k] = wf, wr
    return CyclePlan(
        arr["dt"], free, arr["tot"], arr["lo"], arr["hi"], arr["wf"], arr["wr"], arr["pf"],
        arr["pr"],
    )  # fmt: skip


# The causal strategies whose own split sequences join GO's search (GO is never above them).
GO_CAUSAL = ("UO", "PO", "FR", "TA")


def run_global_optimum(vehicle, cycle, regen: bool):
    """GO on an energy cycle: the split sequence of least penalised cost (energy + PO's penalty)
    over the whole cycle, run through the engine so its figures come from the same accounting.

    The trajectory is the one the vehicle follows under UO (on the trace, every strategy's);
    dynamic programming over the split (:func:`go_split`) searches it, with the causal
    strategies' own sequences among the states, and CasADi/IPOPT refines the result within its
    modes. Every candidate is run; the run of least penalised cost is GO. Its ``go`` attribute
    holds the plan, the cost (J) of every candidate and of each causal strategy's own run, and
    which was chosen.
    """
    lam = float(vehicle.controller["po_lambda"])
    causal = {name: simulate(vehicle, cycle, STRATEGIES[name](), regen) for name in GO_CAUSAL}
    first = causal["UO"]
    sp = first.__dict__.get("split_plan")
    if sp is not None:  # the fast path ran: its arrays are the plan
        plan = CyclePlan(
            first.dt_s, sp["free"], np.where(sp["free"], sp["total_nm"], 0.0),
            np.where(sp["free"], sp["lo_nm"], 0.0), np.where(sp["free"], sp["hi_nm"], 0.0),
            first.motor_speed_front_radps, first.motor_speed_rear_radps,
            sp["power_front_w"], sp["power_rear_w"],
        )  # fmt: skip
    else:
        rec = _Recorder(UnpenalisedOptimal())
        simulate(vehicle, cycle, rec, regen, fast_path=False)
        plan = _plan_from_rows(rec.rows)
    sequences = {
        name: np.where(plan.free, res.axle_torque_front_nm - _drag_front(vehicle, res), 0.0)
        for name, res in causal.items()
        if res.n_steps == plan.dt_s.size
    }
    candidates = {"DP": go_split(vehicle, plan, lam, list(sequences.values()))[0]}
    refined = refine_global_split(vehicle, plan, lam, candidates["DP"])
    if refined is not None:
        candidates["IPOPT"] = refined
    runs = {
        name: simulate(vehicle, cycle, GlobalOptimal(front), regen)
        for name, front in candidates.items()
    }
    costs = {name: penalised_cost_j(res, lam) for name, res in runs.items()}
    causal_costs = {name: penalised_cost_j(res, lam) for name, res in causal.items()}
    best = min(costs, key=costs.get)
    cheaper = min(causal_costs, key=causal_costs.get)
    if causal_costs[cheaper] < costs[best] and cheaper in sequences:
        # the trajectory differs from the plan's (a limit bound): replay that strategy's split
        best = f"replay of {cheaper}"
        runs[best] = simulate(vehicle, cycle, GlobalOptimal(sequences[cheaper]), regen)
        costs[best] = penalised_cost_j(runs[best], lam)
    res = runs[best]
    res.__dict__["go"] = {
        "plan": plan,
        "cost_j": costs,
        "causal_cost_j": causal_costs,
        "chosen": best,
        "front_nm": candidates.get(best),
    }
    return res


def _drag_front(vehicle, res):
    if vehicle.front is None:
        return 0.0
    return vehicle.front.drag_axle_nm * np.tanh(4.0 * res.step_speed_mps)

"""Loss-optimal torque splits: the exact one-step solvers behind UO and PO, the UO lookup table,
and the non-causal whole-cycle optimum (GO).

The split is one-dimensional: with the total effective axle torque U fixed, the front takes u and
the rear U - u, with u in an interval set by the per-axle limits. The axle power is then fixed, so
minimising the total electrical power P_f(u) + P_r(U - u) minimises the drive-unit + gearbox
loss. For the coefficient loss model each unit's electrical power is a quadratic in its effective
torque within one mode (motoring or generating)::

    P(u) = (kc / k^2) u^2 + (w / k) u + ki w + kw w^3 + C,     T = u / k

so UO has a closed form (a convex quadratic clipped to the interval), and PO's penalised cost
``P_f + P_r + lambda (|P_f - P_f,prev| + |P_r - P_r,prev|)`` is piecewise quadratic with kinks
where a unit's power equals its previous value: its minimum is among the interval ends, the kink
points and each smooth piece's stationary point, all found in closed form. Tabulated loss maps
fall back to bounded scalar minimisation on each smooth piece.

lambda (``controller.po_lambda``) is in W of penalty per W of change of one unit's electrical
power between consecutive steps: at the default 0.05 a 1 kW step in one unit's power costs as
much as 50 W of extra loss in that step. The default is small against the loss scale on purpose:
where both units' powers move in the same direction, |dP_f| + |dP_r| = |dP_f + dP_r| is fixed by
the trace whatever the split, so the penalty only acts where the least-loss split would move the
units' powers in opposite directions (a hand-over from one unit to the other), and damps that
without a measurable energy cost. With the coefficient model UO's split moves both units together
almost everywhere, so on architecture 1 PO's UDDS and HWFET energy equals UO's to about 1e-9.

GO minimises the same penalised cost summed over a whole energy cycle, each step weighted by its
duration, ``J = sum_k dt_k (P_f,k + P_r,k + lambda (|dP_f,k| + |dP_r,k|))``, for the trajectory
the vehicle follows along the trace (the total axle torque of each step is fixed by the trace).
It is solved with CasADi/IPOPT, the absolute values written with slack variables, warm-started
from the PO sequence; the best of the IPOPT result, PO and UO (by J) is kept, so J(GO) never
exceeds J(PO) or J(UO). Because UO is the pointwise minimum of loss, GO's *energy* is at or above
UO's whenever lambda > 0; GO is the lower bound of the penalised cost, and equals the minimum
energy at lambda = 0.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from .driveunit import CoefficientLoss

UO_TABLE_SPEED_POINTS = 64
UO_TABLE_TORQUE_POINTS = 129  # per sign of the total (motoring, generating), zero shared
GO_MAX_ITERATIONS = 300
_CACHE: dict = {}


class UnitModel:
    """Electrical power of one axle's unit as a function of its effective axle torque.

    ``unit`` may be None (an axle without a drive unit): its power is 0 and its torque must be 0.
    """

    def __init__(self, unit):
        self.unit = unit
        self.present = unit is not None
        self.quadratic = (
            self.present and isinstance(unit.loss, CoefficientLoss) and unit.regen_loss is None
        )
        if self.present:
            self.k_m, self.k_g = unit.k_motoring, unit.k_generating
        if self.quadratic:
            loss = unit.loss
            self.kc, self.ki, self.kw, self.c_w = loss.kc, loss.ki, loss.kw, loss.c_w

    def power_w(self, u: float, w: float) -> float:
        """Electrical power (W, negative generating) at effective axle torque u, motor speed w."""
        if not self.present:
            return 0.0
        t = u / self.k_m if u >= 0.0 else u / self.k_g
        if self.quadratic:
            aw = abs(w)
            loss = self.kc * t * t + self.ki * aw + self.kw * aw**3
            if aw > 0.0 or t != 0.0:
                loss += self.c_w
            return t * w + loss
        p, _ = self.unit.electrical_power_w(t, w)
        return float(p)

    def coefficients(self, w: float, generating: bool) -> tuple[float, float, float]:
        """(a, b, c) with P(u) = a u^2 + b u + c in one mode (quadratic model, w > 0)."""
        if not self.present:
            return 0.0, 0.0, 0.0
        k = self.k_g if generating else self.k_m
        aw = abs(w)
        return self.kc / (k * k), w / k, self.ki * aw + self.kw * aw**3 + self.c_w


def split_interval(total: float, lo_f: float, hi_f: float, lo_r: float, hi_r: float):
    """The front effective torques u with both u and total - u within their limits and of the
    sign of the total (no unit motors while the other generates)."""
    lo = max(lo_f, total - hi_r, min(total, 0.0))
    hi = min(hi_f, total - lo_r, max(total, 0.0))
    if lo > hi:  # infeasible total: the reallocation downstream clips it
        lo = hi = min(max(total, lo_f), hi_f)
    return lo, hi


def _roots(a: float, b: float, c: float) -> list[float]:
    """Real roots of a x^2 + b x + c = 0."""
    if a == 0.0:
        return [-c / b] if b != 0.0 else []
    disc = b * b - 4.0 * a * c
    if disc < 0.0:
        return []
    sq = math.sqrt(disc)
    # the numerically stable pair
    q = -0.5 * (b + math.copysign(sq, b))
    return [q / a, c / q] if q != 0.0 else [0.0]


def solve_split(
    total: float,
    lo: float,
    hi: float,
    front: UnitModel,
    rear: UnitModel,
    w_f: float,
    w_r: float,
    lam: float = 0.0,
    prev_f_w: float = 0.0,
    prev_r_w: float = 0.0,
) -> float:
    """The front effective torque u in [lo, hi] minimising the (penalised) electrical power.

    Cost: ``P_f(u) + P_r(total - u) + lam (|P_f(u) - prev_f_w| + |P_r(total - u) - prev_r_w|)``;
    ``lam = 0`` is UO. Exact: the candidates are the interval ends, the kinks and the stationary
    point of each smooth piece (closed form for the coefficient model, bounded scalar
    minimisation otherwise).
    """
    if hi - lo <= 1e-12:
        return lo

    def cost(u):
        pf = front.power_w(u, w_f)
        pr = rear.power_w(total - u, w_r)
        c = pf + pr
        if lam:
            c += lam * (abs(pf - prev_f_w) + abs(pr - prev_r_w))
        return c

    quad = (front.quadratic or not front.present) and (rear.quadratic or not rear.present)
    if quad:
        gen = total < 0.0
        af, bf, cf = front.coefficients(w_f, gen)
        ar, br, cr = rear.coefficients(w_r, gen)
        points = [lo, hi]
        if lam:
            if front.present:
                points += [x for x in _roots(af, bf, cf - prev_f_w) if lo < x < hi]
            if rear.present:
                # P_r(v) = prev with v = total - u
                points += [total - v for v in _roots(ar, br, cr - prev_r_w) if lo < total - v < hi]
            points.sort()
        cands = list(points)
        for x0, x1 in zip(points[:-1], points[1:]):
            if x1 - x0 <= 0.0:
                continue
            m = 0.5 * (x0 + x1)
            sf = 1.0 + (lam * math.copysign(1.0, af * m * m + bf * m + cf - prev_f_w) if lam else 0)
            v = total - m
            sr = 1.0 + (lam * math.copysign(1.0, ar * v * v + br * v + cr - prev_r_w) if lam else 0)
            den = 2.0 * (sf * af + sr * ar)
            if den > 0.0:
                x = (sr * (2.0 * ar * total + br) - sf * bf) / den
                if x0 < x < x1:
                    cands.append(x)
        return min(cands, key=cost)
    return _solve_numeric(cost, total, lo, hi, front, rear, w_f, w_r, lam, prev_f_w, prev_r_w)


def _solve_numeric(cost, total, lo, hi, front, rear, w_f, w_r, lam, prev_f_w, prev_r_w):
    """Tabulated-map units: bounded scalar minimisation on each smooth piece."""
    from scipy.optimize import brentq, minimize_scalar

    points = [lo, hi]
    if lam:
        xs = np.linspace(lo, hi, 65)
        for g in (
            lambda u: front.power_w(u, w_f) - prev_f_w,
            lambda u: rear.power_w(total - u, w_r) - prev_r_w,
        ):
            gs = [g(x) for x in xs]
            for i in range(len(xs) - 1):
                if gs[i] * gs[i + 1] < 0.0:
                    points.append(brentq(g, xs[i], xs[i + 1], xtol=1e-10))
        points.sort()
    cands = list(points)
    for x0, x1 in zip(points[:-1], points[1:]):
        if x1 - x0 > 1e-9:
            r = minimize_scalar(cost, bounds=(x0, x1), method="bounded", options={"xatol": 1e-8})
            cands.append(float(r.x))
    return min(cands, key=cost)


# -- the UO table ------------------------------------------------------------------------------


@dataclass
class UOTable:
    """Loss-optimal front effective torque over (wheel speed, total effective axle torque).

    For the coefficient loss model (``convex``) the table holds the stationary point of the loss
    in each mode, before any limit: it is exactly bilinear in (speed, total), so interpolation
    adds no error, and because the cost is a convex function of the split, clipping it to the
    step's own limits (envelope, derate, adhesion, bus voltage) gives the exact constrained
    optimum. For tabulated loss maps the table holds the optimum on the ideal envelopes and a step
    whose limits exclude it is re-solved directly. ``front_share`` is the share of the split on
    the ideal envelopes (``envelope_lo_nm`` .. ``envelope_hi_nm``).
    """

    wheel_speed_radps: np.ndarray  # uniform, from 0
    total_nm: np.ndarray  # uniform on each side of 0: [-regen max .. 0 .. drive max]
    front_nm: np.ndarray  # shape (speeds, totals)
    n_neg: int
    envelope_lo_nm: np.ndarray
    envelope_hi_nm: np.ndarray
    convex: bool
    build_time_s: float = 0.0

    def __post_init__(self):
        self._dw = float(self.wheel_speed_radps[1] - self.wheel_speed_radps[0])
        self._neg = -float(self.total_nm[0])
        self._pos = float(self.total_nm[-1])
        self._du_neg = self._neg / (self.n_neg - 1)
        self._du_pos = self._pos / (self.total_nm.size - self.n_neg)
        self._rows = self.front_nm.tolist()

    @property
    def front_share(self) -> np.ndarray:
        with np.errstate(divide="ignore", invalid="ignore"):
            front = np.clip(self.front_nm, self.envelope_lo_nm, self.envelope_hi_nm)
            return np.where(self.total_nm != 0.0, front / self.total_nm, 0.0)

    def front(self, wheel_speed_radps: float, total: float) -> float:
        """Bilinear interpolation (clamped at the table's edges)."""
        nw = self.wheel_speed_radps.size
        fi = min(max(wheel_speed_radps / self._dw, 0.0), nw - 1.000001)
        i = int(fi)
        fw = fi - i
        n0 = self.n_neg - 1
        if total < 0.0:
            fj = n0 + max(total / self._du_neg, -n0)
        else:
            fj = n0 + min(total / self._du_pos, self.total_nm.size - 1 - n0)
        fj = min(fj, self.total_nm.size - 1.000001)
        j = int(fj)
        ft = fj - j
        r0, r1 = self._rows[i], self._rows[i + 1]
        return (r0[j] * (1.0 - ft) + r0[j + 1] * ft) * (1.0 - fw) + (
            r1[j] * (1.0 - ft) + r1[j + 1] * ft
        ) * fw

    def front_cycle(self, wheel_speed_radps: np.ndarray, total: np.ndarray) -> np.ndarray:
        """:meth:`front` over arrays."""
        nw, nt = self.wheel_speed_radps.size, self.total_nm.size
        fi = np.clip(wheel_speed_radps / self._dw, 0.0, nw - 1.000001)
        i = fi.astype(int)
        fw = fi - i
        n0 = self.n_neg - 1
        with np.errstate(divide="ignore", invalid="ignore"):
            fj = np.where(
                total < 0.0,
                n0 + np.maximum(total / self._du_neg, -n0),
                n0 + np.minimum(total / self._du_pos, nt - 1 - n0),
            )
        fj = np.minimum(fj, nt - 1.000001)
        j = fj.astype(int)
        ft = fj - j
        m = self.front_nm
        return (m[i, j] * (1.0 - ft) + m[i, j + 1] * ft) * (1.0 - fw) + (
            m[i + 1, j] * (1.0 - ft) + m[i + 1, j + 1] * ft
        ) * fw


def _envelope_limits(vehicle, wheel_speed_radps):
    """(lo_f, hi_f, lo_r, hi_r) of the ideal envelopes at a wheel speed (arrays)."""
    out = []
    for unit in (vehicle.front, vehicle.rear):
        if unit is None:
            z = np.zeros_like(wheel_speed_radps)
            out += [z, z]
            continue
        w = unit.gear_ratio * wheel_speed_radps
        out += [
            -unit.k_generating * unit.max_regen_torque_nm(w),
            unit.k_motoring * unit.max_torque_nm(w),
        ]
    return out


def _table_key(vehicle) -> str:
    import json

    return json.dumps(vehicle.spec.drive_units, sort_keys=True, default=str)


def build_uo_table(vehicle, use_cache: bool = True) -> UOTable:
    """The UO table of a vehicle's drive units, cached in memory by their parameters."""
    import time

    key = _table_key(vehicle)
    if use_cache and key in _CACHE:
        return _CACHE[key]
    started = time.perf_counter()
    units = [u for u in (vehicle.front, vehicle.rear) if u is not None]
    w_max = max(u.max_speed_radps / u.gear_ratio for u in units)
    ws = np.linspace(0.0, w_max, UO_TABLE_SPEED_POINTS)
    lo_f, hi_f, lo_r, hi_r = _envelope_limits(vehicle, ws)
    drive_max = float(np.max(hi_f + hi_r))
    regen_max = float(np.max(-(lo_f + lo_r)))
    n = UO_TABLE_TORQUE_POINTS
    totals = np.concatenate([np.linspace(-regen_max, 0.0, n), np.linspace(0.0, drive_max, n)[1:]])
    front, rear = UnitModel(vehicle.front), UnitModel(vehicle.rear)
    W = ws[:, None]
    U = totals[None, :]
    lo = np.maximum(np.maximum(lo_f[:, None], U - hi_r[:, None]), np.minimum(U, 0.0))
    hi = np.minimum(np.minimum(hi_f[:, None], U - lo_r[:, None]), np.maximum(U, 0.0))
    hi = np.maximum(hi, lo)
    quad = (front.quadratic or not front.present) and (rear.quadratic or not rear.present)
    if quad:
        gen = U < 0.0

        def a_b(model, g_ratio):
            if not model.present:
                return np.zeros_like(U * W), np.zeros_like(U * W)
            k = np.where(gen, model.k_g, model.k_m)
            return model.kc / k**2 + 0 * W, g_ratio * W / k

        af, bf = a_b(front, vehicle.front.gear_ratio if front.present else 0.0)
        ar, br = a_b(rear, vehicle.rear.gear_ratio if rear.present else 0.0)
        den = 2.0 * (af + ar)
        with np.errstate(divide="ignore", invalid="ignore"):
            x = np.where(den > 0, (2.0 * ar * U + br - bf) / den, lo)
        table = x
    else:
        table = np.empty_like(lo)
        for i, w in enumerate(ws):
            wf = vehicle.front.gear_ratio * w if front.present else 0.0
            wr = vehicle.rear.gear_ratio * w if rear.present else 0.0
            for j, u in enumerate(totals):
                table[i, j] = solve_split(u, lo[i, j], hi[i, j], front, rear, wf, wr)
    out = UOTable(ws, totals, table, n, lo, hi, quad, time.perf_counter() - started)
    if use_cache:
        _CACHE[key] = out
    return out


# -- GO: the whole-cycle optimum ----------------------------------------------------------------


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


def penalised_cost_j(vehicle, plan: CyclePlan, front_nm: np.ndarray, lam: float) -> float:
    """J = sum_k dt_k (P_f + P_r + lam (|dP_f| + |dP_r|)) of a split sequence on a plan."""
    pf, pr = plan_powers(vehicle, plan, front_nm)
    dpf = np.abs(np.diff(pf, prepend=0.0))
    dpr = np.abs(np.diff(pr, prepend=0.0))
    return float(np.sum(plan.dt_s * (pf + pr + lam * (dpf + dpr))))


def plan_powers(vehicle, plan: CyclePlan, front_nm: np.ndarray):
    """Unit electrical powers of a split sequence on a plan."""
    fm, rm = UnitModel(vehicle.front), UnitModel(vehicle.rear)
    pf = plan.power_front_w.copy()
    pr = plan.power_rear_w.copy()
    for k in np.nonzero(plan.free)[0]:
        u = float(front_nm[k])
        pf[k] = fm.power_w(u, float(plan.w_front_radps[k]))
        pr[k] = rm.power_w(float(plan.total_nm[k]) - u, float(plan.w_rear_radps[k]))
    return pf, pr


def po_sequence(vehicle, plan: CyclePlan, lam: float) -> np.ndarray:
    """The causal PO split sequence on a plan (the same exact step solve as the PO strategy)."""
    fm, rm = UnitModel(vehicle.front), UnitModel(vehicle.rear)
    out = np.zeros(plan.dt_s.size)
    pf_prev = pr_prev = 0.0
    for k in range(out.size):
        if plan.free[k]:
            total, wf, wr = float(plan.total_nm[k]), plan.w_front_radps[k], plan.w_rear_radps[k]
            u = solve_split(
                total, plan.lo_nm[k], plan.hi_nm[k], fm, rm, wf, wr, lam, pf_prev, pr_prev
            )
            out[k] = u
            pf_prev, pr_prev = fm.power_w(u, wf), rm.power_w(total - u, wr)
        else:
            pf_prev, pr_prev = plan.power_front_w[k], plan.power_rear_w[k]
    return out


class _Recorder:
    """Wraps a strategy and records, at each commit, the last split it was asked for."""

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
            self._last = (total, lim, ctx.motor_speed_front_radps, ctx.motor_speed_rear_radps)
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
            total, lim, wf, wr = last
            lo, hi = split_interval(total, lim.lo_front, lim.hi_front, lim.lo_rear, lim.hi_rear)
            if hi - lo > 1e-9:
                free[k] = True
                arr["tot"][k], arr["lo"][k], arr["hi"][k] = total, lo, hi
                arr["wf"][k], arr["wr"][k] = wf, wr
    return CyclePlan(
        arr["dt"], free, arr["tot"], arr["lo"], arr["hi"], arr["wf"], arr["wr"], arr["pf"],
        arr["pr"],
    )  # fmt: skip


_GO_SOLVERS: dict = {}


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


def solve_global_split(vehicle, plan: CyclePlan, lam: float, start_nm: np.ndarray):
    """Minimise J over the split sequence with CasADi/IPOPT from ``start_nm``: a local solve of
    the smooth reformulation with slacks (s >= dP, s >= -dP in place of |dP|). Returns None for
    tabulated loss maps (no quadratic form)."""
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
    for k in idx:
        gen = plan.total_nm[k] < 0.0
        af, bf, cf = fm.coefficients(plan.w_front_radps[k], gen)
        ar, br, cr = rm.coefficients(plan.w_rear_radps[k], gen)
        U = plan.total_nm[k]
        # P_r(U - u) = ar u^2 - (2 ar U + br) u + ar U^2 + br U + cr
        coef[:6, k] = (af, bf, cf, ar, -(2.0 * ar * U + br), ar * U * U + br * U + cr)
    solver = _go_solver(n)
    p0f, p0r = plan_powers(vehicle, plan, start_nm)
    s0f = np.abs(np.diff(p0f, prepend=0.0)) / 1e3
    s0r = np.abs(np.diff(p0r, prepend=0.0)) / 1e3
    lo = np.where(plan.free, plan.lo_nm, 0.0)
    hi = np.where(plan.free, plan.hi_nm, 0.0)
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


def run_global_optimum(vehicle, cycle, regen: bool):
    """GO on an energy cycle: record the trajectory with UO, optimise the split sequence of the
    penalised cost over the whole cycle, then run the engine with that sequence so the energy
    figures come from the same accounting. Returns the :class:`SimResult`; its ``go`` attribute
    holds the plan and J of GO, PO and UO on it."""
    from .simulate import simulate
    from .strategies import GlobalOptimal, UnpenalisedOptimal

    lam = float(vehicle.controller["po_lambda"])
    first = simulate(vehicle, cycle, UnpenalisedOptimal(), regen)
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
        first = simulate(vehicle, cycle, rec, regen, fast_path=False)
        plan = _plan_from_rows(rec.rows)
    uo = np.where(plan.free, first.axle_torque_front_nm - _drag_front(vehicle, first), 0.0)
    po = po_sequence(vehicle, plan, lam)
    candidates = {"UO": uo, "PO": po}
    go = solve_global_split(vehicle, plan, lam, po)
    if go is not None:
        candidates["IPOPT"] = go
    costs = {k: penalised_cost_j(vehicle, plan, v, lam) for k, v in candidates.items()}
    best = min(costs, key=costs.get)
    res = simulate(vehicle, cycle, GlobalOptimal(candidates[best]), regen)
    res.__dict__["go"] = {
        "plan": plan,
        "cost_j": costs,
        "chosen": best,
        "front_nm": candidates[best],
    }
    return res


def _drag_front(vehicle, res):
    if vehicle.front is None:
        return 0.0
    return vehicle.front.drag_axle_nm * np.tanh(4.0 * res.step_speed_mps)

"""Loss-optimal torque splits: the exact one-step solvers behind UO and PO, the UO lookup table,
the table of UO and the power model GO plans with
(:mod:`simcore.strategies.global_optimum`).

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
"""

from __future__ import annotations

import json
import math
import time
from dataclasses import dataclass

import numpy as np

from .driveunit import IDLE_TORQUE_NM, CoefficientLoss

UO_TABLE_SPEED_POINTS = 64
UO_TABLE_TORQUE_POINTS = 129  # per sign of the total (motoring, generating), zero shared
# a motor torque just above the idle threshold: the unit makes (almost) no torque but stays on
CONNECTED_EPS_NM = 10.0 * IDLE_TORQUE_NM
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
        # a unit that loses nothing at zero torque: its cost jumps at u = 0
        self.idles_free = self.present and unit.idles_free
        self.clutched_spin_nm = unit.clutched_spin_nm if self.present else 0.0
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
            if self.idles_free and abs(t) <= IDLE_TORQUE_NM:
                return 0.0
            aw = abs(w)
            loss = self.kc * t * t + self.ki * aw + self.kw * aw**3 + self.clutched_spin_nm * aw
            if aw > 0.0 or t != 0.0:
                loss += self.c_w
            return t * w + loss
        p, _ = self.unit.electrical_power_w(t, w)
        return float(p)

    def power_array_w(self, u, w):
        """:meth:`power_w` over arrays (the drive unit's own vectorised model)."""
        if not self.present:
            return np.zeros(np.broadcast(u, w).shape)
        p, _ = self.unit.electrical_power_w(self.unit.motor_torque(u), w)
        return p

    def coefficients(self, w: float, generating: bool) -> tuple[float, float, float]:
        """(a, b, c) with P(u) = a u^2 + b u + c in one mode while the unit makes torque
        (quadratic model, w > 0)."""
        if not self.present:
            return 0.0, 0.0, 0.0
        k = self.k_g if generating else self.k_m
        aw = abs(w)
        no_load = self.ki * aw + self.kw * aw**3 + self.c_w + self.clutched_spin_nm * aw
        return self.kc / (k * k), w / k, no_load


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
        if lam:
            cands += _connected_ends(total, lo, hi, front, rear)
        # the powers from the mode's coefficients (exact within it), zero where a unit idles
        # free; standing steps (w = 0) have no split to choose and returned above
        eps_f = IDLE_TORQUE_NM * (front.k_g if gen else front.k_m) if front.idles_free else -1.0
        eps_r = IDLE_TORQUE_NM * (rear.k_g if gen else rear.k_m) if rear.idles_free else -1.0
        best, best_cost = lo, math.inf
        for u in cands:
            v = total - u
            pf = 0.0 if -eps_f <= u <= eps_f else (af * u + bf) * u + cf
            pr = 0.0 if -eps_r <= v <= eps_r else (ar * v + br) * v + cr
            c = pf + pr
            if lam:
                c += lam * (abs(pf - prev_f_w) + abs(pr - prev_r_w))
            if c < best_cost:
                best, best_cost = u, c
        return best
    return min(
        [_solve_numeric(cost, total, lo, hi, front, rear, w_f, w_r, lam, prev_f_w, prev_r_w)]
        + _connected_ends(total, lo, hi, front, rear),
        key=cost,
    )


def _connected_ends(total, lo, hi, front: UnitModel, rear: UnitModel) -> list[float]:
    """Where a unit that loses nothing at zero torque idles at an end of the interval, the
    split just inside it, the unit still on: the cost there is the connected one, which with
    a penalty on the change of power can be below the idle cost at the end itself."""
    out = []
    into = 1.0 if total >= 0.0 else -1.0
    if front.idles_free and lo <= 0.0 <= hi:
        u = into * CONNECTED_EPS_NM * front.k_m
        if lo <= u <= hi:
            out.append(u)
    if rear.idles_free and lo <= total <= hi:
        u = total - into * CONNECTED_EPS_NM * rear.k_m
        if lo <= u <= hi:
            out.append(u)
    return out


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
    with both units making torque, before any limit: it is exactly bilinear in (speed, total), so
    interpolation adds no error, and because that cost is a convex function of the split,
    clipping it to the step's own limits (envelope, derate, adhesion, bus voltage) gives the
    exact constrained optimum of two-unit operation. For tabulated loss maps the table holds the
    optimum on the ideal envelopes and a step whose limits exclude it is re-solved directly.

    Where a unit loses nothing at zero torque (``idle`` off or disconnect) the cost jumps at the
    split's ends, and the set is not convex: every step then also compares the two ends (each
    unit alone, the other idle) and takes the least (:func:`uo_front`). ``front_best_nm`` is
    that choice on the ideal envelopes (``envelope_lo_nm`` .. ``envelope_hi_nm``), the map the
    compare page draws, and ``front_share`` its front share.
    """

    wheel_speed_radps: np.ndarray  # uniform, from 0
    total_nm: np.ndarray  # uniform on each side of 0: [-regen max .. 0 .. drive max]
    front_nm: np.ndarray  # shape (speeds, totals)
    n_neg: int
    envelope_lo_nm: np.ndarray
    envelope_hi_nm: np.ndarray
    convex: bool
    front_best_nm: np.ndarray | None = None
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
            front = self.front_best_nm
            if front is None:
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


def two_unit_optimum(total, front: UnitModel, rear: UnitModel, w_f, w_r):
    """The stationary point of P_f(u) + P_r(total - u) with both units making torque, for the
    coefficient model (arrays or floats): u = (2 a_r U + b_r - b_f) / (2 (a_f + a_r))."""
    total = np.asarray(total, float)
    gen = total < 0.0

    def a_b(model, w):
        if not model.present:
            return 0.0, 0.0
        k = np.where(gen, model.k_g, model.k_m)
        return model.kc / (k * k), w / k

    af, bf = a_b(front, w_f)
    ar, br = a_b(rear, w_r)
    den = 2.0 * (af + ar)
    with np.errstate(divide="ignore", invalid="ignore"):
        return np.where(den > 0.0, (2.0 * ar * total + br - bf) / den, 0.0)


def uo_front(interior, total, lo, hi, front: UnitModel, rear: UnitModel, w_f, w_r):
    """The least-loss front effective torque of each step among the two-unit optimum
    ``interior`` (already within [lo, hi]) and the ends of the split (arrays, broadcast)."""
    best = np.asarray(interior, float)
    cost = front.power_array_w(best, w_f) + rear.power_array_w(total - best, w_r)
    for end in (lo, hi):
        c = front.power_array_w(end, w_f) + rear.power_array_w(total - end, w_r)
        better = c < cost
        best = np.where(better, end, best)
        cost = np.where(better, c, cost)
    return best


def envelope_limits(vehicle, wheel_speed_radps):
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
    return json.dumps(vehicle.spec.drive_units, sort_keys=True, default=str)


def build_uo_table(vehicle, use_cache: bool = True) -> UOTable:
    """The UO table of a vehicle's drive units, cached in memory by their parameters."""
    key = _table_key(vehicle)
    if use_cache and key in _CACHE:
        return _CACHE[key]
    started = time.perf_counter()
    units = [u for u in (vehicle.front, vehicle.rear) if u is not None]
    w_max = max(u.max_speed_radps / u.gear_ratio for u in units)
    ws = np.linspace(0.0, w_max, UO_TABLE_SPEED_POINTS)
    lo_f, hi_f, lo_r, hi_r = envelope_limits(vehicle, ws)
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
    best = np.clip(table, lo, hi)
    if front.idles_free or rear.idles_free:
        wf = (vehicle.front.gear_ratio if front.present else 0.0) * W
        wr = (vehicle.rear.gear_ratio if rear.present else 0.0) * W
        best = uo_front(best, U, lo, hi, front, rear, wf, wr)
    out = UOTable(ws, totals, table, n, lo, hi, quad, best, time.perf_counter() - started)
    if use_cache:
        _CACHE[key] = out
    return out

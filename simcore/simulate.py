"""The forward-facing time-step simulation: driver -> PSC torque architecture -> drive units,
friction brakes, tyres -> glider, with the battery and the units' thermal state.

Each step holds torques and forces constant and evaluates every power at the step's mean speed
``v_step = (v_k + v_k+1) / 2``, so that the work of the forces equals the change in kinetic
energy exactly and the energy balance closes. When the driver's demand is feasible the step is
explicit; when a limit binds, the step is solved by fixed-point iteration on its acceleration
(the limits depend on it through load transfer and speed). A run that follows its trace exactly
with no limit binding is computed over whole arrays instead (:mod:`simcore.fastpath`).

The controller chain (docs/model.md section 4):

1. pedal map: request = pedal^n x ideal total envelope (sum of the axle envelopes);
2. limits on the total: thermal derate K_th per unit, chassis (adhesion per axle), BMS power;
3. distribution by the strategy; 4. per-axle limits with re-allocation to the other axle;
5. regen: available regen = K_SoC K_v x regen envelope; friction brakes take the balance, placed
   on the axles by the strategy's ``friction_split`` (by default the spec's brake distribution);
6. the driver: feed-forward of the reference acceleration (preview of the next sample) plus PI on
   the speed error.
"""

from __future__ import annotations

import math

import numpy as np

from .clutch import Clutches, snap_below_threshold
from .cycles import Cycle
from .errors import SimcoreInputError
from .fastpath import simulate_fast
from .psc import gate_torque
from .result import ACTIVE_LIMITS, SERIES, STEP_SERIES, SimResult
from .split import AxleLimits, StepContext, Strategy, reallocate
from .vehicle import Vehicle

ACCEL_GUESS_LIMIT_MPS2 = 12.0  # bound on the first guess of an infeasible step's acceleration
MAX_ITERATIONS = 12
ACCEL_TOLERANCE_MPS2 = 1e-9
STANDSTILL_MPS = 1e-9

_CODE = {name: i + 1 for i, name in enumerate(ACTIVE_LIMITS)}


def _soc_derate(soc: float, d: dict) -> float:
    lo, hi = d["full_below_soc"], d["zero_at_soc"]
    return min(1.0, max(0.0, (hi - soc) / (hi - lo)))


def _speed_derate(v: float, d: dict) -> float:
    lo, hi = d["zero_below_mps"], d["full_above_mps"]
    return min(1.0, max(0.0, (v - lo) / (hi - lo)))


def _solve_increasing(f, lo: float, hi: float, target: float, tol: float = 0.5) -> float:
    """x in [lo, hi] with f(x) = target for increasing f, f(lo) <= target < f(hi) (Illinois)."""
    f_lo, f_hi = f(lo) - target, f(hi) - target
    side = 0
    x = lo
    for _ in range(60):
        x = (lo * f_hi - hi * f_lo) / (f_hi - f_lo) if f_hi != f_lo else 0.5 * (lo + hi)
        fx = f(x) - target
        if -tol < fx <= 0.0 or hi - lo < 1e-9:
            break
        if fx > 0:
            hi, f_hi = x, fx
            if side == -1:
                f_lo *= 0.5
            side = -1
        else:
            lo, f_lo = x, fx
            if side == 1:
                f_hi *= 0.5
            side = 1
    # stay on the feasible side: lo always is
    return x if fx <= 0.0 else lo


def _envelope_code(uf, ur, w_f, w_r, bus_v, default):
    """Which limit sets the motoring envelope: the motor's own, the bus voltage (field
    weakening) or the inverter's current."""
    for unit, w in ((ur, w_r), (uf, w_f)):
        if unit is not None:
            kind = unit.envelope_limit(w, bus_v)
            if kind != "motor_envelope":
                return _CODE[kind]
    return default


class _Unit:
    """Per-step view of one axle's unit, or a null unit where the axle has none."""

    def __init__(self, unit):
        self.unit = unit

    def electrical(self, u: float, w: float, moving: float):
        """Motor torque, electrical power, motor loss and gearbox loss for effective torque u."""
        unit = self.unit
        if unit is None:
            return 0.0, 0.0, 0.0, 0.0
        t = float(unit.motor_torque(u))
        p, loss = unit.electrical_power_w(t, w)
        return t, float(p), float(loss), float(unit.gearbox_loss_w(t, w, moving))


def simulate(
    vehicle: Vehicle,
    cycle: Cycle,
    strategy: Strategy,
    regen: bool = True,
    stop=None,
    fast_path: bool = True,
    power_mode: str = "PROPULSION_ACTIVE",
    range_: str = "D",
) -> SimResult:
    """Run ``vehicle`` over ``cycle`` with ``strategy``.

    ``stop(k, speed_mps, distance_m)`` may end the run early: it is called after each step with
    the sample index reached, and the run ends when it returns True.

    ``power_mode`` and ``range_`` are the PSC states the run is held in: every axle torque the
    distribution commands passes :func:`simcore.psc.gate_torque`, so outside propulsion active
    in D the drive units give no torque and only the friction brakes act. R is refused: the
    longitudinal model drives forwards only.

    With ``fast_path`` (and no ``stop``) the run is first tried over whole arrays
    (:mod:`simcore.fastpath`), which applies when the trace is followed exactly with no limit
    binding; otherwise, or when that fails, the step loop below runs from the start.
    """
    if range_ == "R":
        raise SimcoreInputError("range R is not simulated: the longitudinal model drives forwards")
    gated = not (power_mode == "PROPULSION_ACTIVE" and range_ == "D")
    if fast_path and stop is None and not gated:
        strategy.start(vehicle, cycle.time_s.size - 1)
        res = simulate_fast(vehicle, cycle, strategy, regen)
        if res is not None:
            return res
    t = cycle.time_s
    vref = cycle.speed_mps
    grade_arr = cycle.grade if np.any(cycle.grade) else np.full(t.size, vehicle.default_grade)
    n = t.size
    s = {name: np.zeros(n) for name in SERIES}
    s.update({name: np.zeros(n - 1) for name in STEP_SERIES})
    ctl = vehicle.controller
    bat = vehicle.battery
    r = vehicle.radius_m
    m_eff = vehicle.effective_mass_kg
    mu = vehicle.mu
    mu_brake = vehicle.mu * vehicle.abs_utilisation
    uf, ur = vehicle.front, vehicle.rear
    units = (_Unit(uf), _Unit(ur))
    g_f = uf.gear_ratio if uf else 0.0
    g_r = ur.gear_ratio if ur else 0.0
    drag_f = uf.drag_axle_nm if uf else 0.0
    drag_r = ur.drag_axle_nm if ur else 0.0
    kp = ctl["driver"]["kp_n_per_mps"]
    ki = ctl["driver"]["ki_n_per_m"]
    pedal_n = ctl["pedal_exponent"]
    sf = ctl["reallocation_safety_factor"]
    soc_derate, speed_derate = ctl["regen_soc_derate"], ctl["regen_speed_derate"]
    brake_cap_f = vehicle.brake_axle_max_force_n["front"]
    brake_cap_r = vehicle.brake_axle_max_force_n["rear"]
    brake_max_torque = vehicle.brake_max_force_n * r
    aux = bat.auxiliary_load_w
    strategy.start(vehicle, n - 1)

    v = float(vref[0])
    x = 0.0
    soc = bat.initial_soc
    temp_f = uf.thermal.initial_temperature_k if uf else vehicle.ambient_k
    temp_r = ur.thermal.initial_temperature_k if ur else vehicle.ambient_k
    integral = 0.0
    brake_prev = 0.0
    bus_v = bat.ocv_v_at(soc)
    s["speed_mps"][0], s["soc"][0] = v, soc
    s["temperature_front_k"][0], s["temperature_rear_k"][0] = temp_f, temp_r
    steps_run = n - 1

    clutches = Clutches(vehicle)
    unit_pair = (uf, ur)
    limit_code = np.zeros(n - 1)
    envelope_code = _CODE["motor_envelope"]

    for k in range(n - 1):
        t_k = float(t[k])
        dt = float(t[k + 1] - t[k])
        grade = float(grade_arr[k])
        v_target = float(vref[k + 1])
        # 6. driver: feed-forward of the reference's own acceleration (the preview of the next
        # sample) plus PI on the speed error. On the trace the error is zero and the vehicle
        # follows the reference exactly; off it, the default proportional gain m_eff / dt closes
        # the error within one step (a dynamometer driver aiming at the next trace point).
        err = float(vref[k]) - v
        gain = kp if kp is not None else m_eff / dt
        a_ff = (v_target - float(vref[k])) / dt + (gain * err + ki * integral) / m_eff
        v_ff = max(v + 0.5 * a_ff * dt, 0.0)
        fzf, fzr = vehicle.normal_loads_n(a_ff, v_ff, grade)
        f_grade = float(vehicle.grade_force_n(grade))
        f_req = m_eff * a_ff + float(vehicle.road_load_n(v_ff, fzf, fzr)) + f_grade
        tau_req = f_req * r

        ocv = float(bat.ocv_v_at(soc))
        p_dis_lim, p_chg_lim = (float(p) for p in bat.power_limits_w(soc, ocv))
        k_th_f = float(uf.thermal.derate(temp_f)) if uf else 0.0
        k_th_r = float(ur.thermal.derate(temp_r)) if ur else 0.0
        k_soc = _soc_derate(soc, soc_derate)
        request = [0.0, 0.0]  # the split asked for with the full limits (clutches)

        def settle(split_fn, u_total, lim, ctx, t_k=t_k, dt=dt, request=request):
            """The strategy's split, re-allocated; within what the clutches allow; gated."""
            split = reallocate(*split_fn(u_total, lim, ctx), lim, sf)
            if clutches.any:
                split = snap_below_threshold(*split, lim, unit_pair)
                request[0], request[1] = split
                share_f, share_r = clutches.shares(t_k, dt, split)
                if share_f < 1.0 or share_r < 1.0:
                    lim = AxleLimits(
                        lim.lo_front * share_f,
                        lim.hi_front * share_f,
                        lim.lo_rear * share_r,
                        lim.hi_rear * share_r,
                    )
                    split = reallocate(*split_fn(u_total, lim, ctx), lim, sf)
                    split = snap_below_threshold(*split, lim, unit_pair)
            return gate_torque(split, power_mode, range_) if gated else split

        a_est = min(max(a_ff, -ACCEL_GUESS_LIMIT_MPS2), ACCEL_GUESS_LIMIT_MPS2)
        for _ in range(MAX_ITERATIONS):
            v_step = max(v + 0.5 * a_est * dt, 0.0)
            w_wheel = v_step / r
            w_f, w_r = g_f * w_wheel, g_r * w_wheel
            moving = math.tanh(4.0 * v_step)
            ctx = StepContext(k, dt, v_step, w_f, w_r, moving)
            d_f, d_r = drag_f * moving, drag_r * moving
            env_f = float(uf.max_torque_nm(w_f, bus_v)) if uf else 0.0
            env_r = float(ur.max_torque_nm(w_r, bus_v)) if ur else 0.0
            reg_f = float(uf.max_regen_torque_nm(w_f)) if uf else 0.0
            reg_r = float(ur.max_regen_torque_nm(w_r)) if ur else 0.0
            hi_f_ideal = uf.k_motoring * env_f if uf else 0.0
            hi_r_ideal = ur.k_motoring * env_r if ur else 0.0
            fzf, fzr = (float(z) for z in vehicle.normal_loads_n(a_est, v_step, grade))
            adh_f = mu * max(fzf, 0.0) * r if uf else 0.0
            adh_r = mu * max(fzr, 0.0) * r if ur else 0.0
            sum_d = d_f + d_r
            fric_f = fric_r = 0.0
            pedal = brake = 0.0
            code = 0

            def apply(u_front, u_rear, w_f=w_f, w_r=w_r, moving=moving):
                return (
                    units[0].electrical(u_front, w_f, moving),
                    units[1].electrical(u_rear, w_r, moving),
                )

            if tau_req >= sum_d:
                # 1. pedal map on the ideal envelope
                ideal = hi_f_ideal + hi_r_ideal
                pedal = min(1.0, (tau_req - sum_d) / ideal) if ideal > 0 else 0.0
                pedal = pedal ** (1.0 / pedal_n) if pedal_n != 1.0 else pedal
                request_total = pedal**pedal_n * ideal
                # 2. limits on the total: thermal, chassis; 4. per-axle limits
                lim = AxleLimits(
                    0.0,
                    max(min(k_th_f * hi_f_ideal, adh_f - d_f), 0.0),
                    0.0,
                    max(min(k_th_r * hi_r_ideal, adh_r - d_r), 0.0),
                )
                total = min(request_total, lim.hi_front + lim.hi_rear)
                if pedal >= 1.0:
                    code = _envelope_code(uf, ur, w_f, w_r, bus_v, envelope_code)
                    short_f, short_r = hi_f_ideal - lim.hi_front, hi_r_ideal - lim.hi_rear
                    if max(short_f, short_r) > 1e-9 * max(ideal, 1.0):
                        if short_f >= short_r:
                            thermal = k_th_f * hi_f_ideal <= adh_f - d_f
                        else:
                            thermal = k_th_r * hi_r_ideal <= adh_r - d_r
                        code = _CODE["thermal_derate" if thermal else "adhesion"]

                def distribute(u_total, lim=lim, ctx=ctx):
                    return settle(strategy.split_drive, u_total, lim, ctx)

                u_f, u_r = distribute(total)
                ef, er = apply(u_f, u_r)
                budget = p_dis_lim - aux
                if ef[1] + er[1] > budget:
                    # 2. BMS: the largest total the battery can supply under this strategy

                    def power(u_total):
                        a, b = apply(*distribute(u_total))
                        return a[1] + b[1]

                    if power(0.0) >= budget:
                        total = 0.0
                    else:
                        total = _solve_increasing(power, 0.0, total, budget)
                    u_f, u_r = distribute(total)
                    ef, er = apply(u_f, u_r)
                    code = _CODE[bat.discharge_limit(soc, ocv)]
            else:
                demand = sum_d - tau_req  # braking torque beyond the spin drag (> 0)
                brake = min(1.0, demand / brake_max_torque)
                if brake >= 1.0:
                    code = _CODE["brake_capacity"]
                if vehicle.brake_build_up_s > 0:
                    ramp = brake_prev + dt / vehicle.brake_build_up_s
                    if brake > ramp:
                        brake = ramp
                        code = _CODE["brake_build_up"]
                demand = brake * brake_max_torque
                ctx.brake_demand_n = demand / r
                u_f = u_r = 0.0
                # axle braking capacity under ABS, less the drag already braking that axle
                cap_f = mu_brake * max(fzf, 0.0) * r + d_f
                cap_r = mu_brake * max(fzr, 0.0) * r + d_r
                if regen:
                    k_v = _speed_derate(v_step, speed_derate)
                    lim = AxleLimits(
                        -max(min(k_th_f * k_soc * k_v * uf.k_generating * reg_f, cap_f), 0.0)
                        if uf
                        else 0.0,
                        0.0,
                        -max(min(k_th_r * k_soc * k_v * ur.k_generating * reg_r, cap_r), 0.0)
                        if ur
                        else 0.0,
                        0.0,
                    )
                    total = -min(demand, -(lim.lo_front + lim.lo_rear))

                    def distribute(u_total, lim=lim, ctx=ctx):
                        return settle(strategy.split_regen, u_total, lim, ctx)

                    u_f, u_r = distribute(total)
                    ef, er = apply(u_f, u_r)
                    floor = -(p_chg_lim + aux)
                    if ef[1] + er[1] < floor:

                        def charge(u_total):
                            a, b = apply(*distribute(-u_total))
                            return -(a[1] + b[1])

                        total = -_solve_increasing(charge, 0.0, -total, -floor)
                        u_f, u_r = distribute(total)
                        ef, er = apply(u_f, u_r)
                else:
                    ef, er = apply(0.0, 0.0)
                # 5. friction brakes take the balance, placed by the strategy (by default aiming
                # at the brake-force distribution, ABS holding each axle at its adhesion limit)
                friction = max(demand + u_f + u_r, 0.0) / r
                regen_f, regen_r = -u_f / r, -u_r / r
                room_f = max(min(cap_f / r - regen_f, brake_cap_f), 0.0)
                room_r = max(min(cap_r / r - regen_r, brake_cap_r), 0.0)
                fric_f, fric_r = strategy.friction_split(
                    friction, regen_f, regen_r, room_f, room_r, ctx
                )
                if friction - fric_f - fric_r > 1e-9 * max(friction, 1.0):
                    code = _CODE["adhesion"]  # ABS holds the axles below what the pedal asks

            tau_f = u_f + d_f
            tau_r = u_r + d_r
            f_road = float(vehicle.road_load_n(v_step, fzf, fzr))
            f_wheels = (tau_f + tau_r) / r - fric_f - fric_r
            a = (f_wheels - f_road - f_grade) / m_eff
            if v + a * dt < 0.0 and fric_f + fric_r > 0.0:
                # the brakes stop the vehicle within the step: only the force that stops it
                excess = min(-(v + a * dt) / dt * m_eff, fric_f + fric_r)
                scale = 1.0 - excess / (fric_f + fric_r)
                fric_f *= scale
                fric_r *= scale
                a = ((tau_f + tau_r) / r - fric_f - fric_r - f_road - f_grade) / m_eff
            if abs(a - a_est) < ACCEL_TOLERANCE_MPS2:
                break
            a_est = a

        (tq_f, p_f, ml_f, gl_f), (tq_r, p_r, ml_r, gl_r) = ef, er
        sync_f = sync_r = 0.0
        if clutches.any:
            e_f, e_r = clutches.commit(t_k, request, (tq_f, tq_r), (w_f, w_r))
            sync_f, sync_r = e_f / dt, e_r / dt
        p_batt = p_f + p_r + sync_f + sync_r + aux
        current = float(bat.current_a(p_batt, ocv))
        v_next = v + a * dt
        if v_next < STANDSTILL_MPS:
            # at rest: rounding must not leave a speed of 1e-16 m/s that keeps the inverters
            # switching (their constant loss) while the vehicle stands
            v_next = 0.0
        x += v_step * dt
        soc -= current * dt / bat.capacity_as
        bus_v = ocv - current * bat.resistance_ohm
        if uf:
            temp_f = float(uf.thermal.step(temp_f, ml_f, vehicle.ambient_k, dt))
        if ur:
            temp_r = float(ur.thermal.step(temp_r, ml_r, vehicle.ambient_k, dt))
        saturated = pedal >= 1.0 or brake >= 1.0 or abs(a - a_ff) > 1e-6
        if not saturated:
            integral += err * dt
        brake_prev = brake
        strategy.commit(ctx, p_f, p_r)
        limit_code[k] = code

        row = (
            v_step, a, pedal, brake, tq_f, tq_r, w_f, w_r, tau_f, tau_r, fric_f, fric_r,
            fzf, fzr, f_road, f_grade, p_f, p_r, ml_f, ml_r, gl_f, gl_r, p_batt, current,
            bus_v, ocv, p_dis_lim, p_chg_lim, env_f, env_r, reg_f, reg_r, k_th_f, k_th_r,
            sync_f, sync_r,
        )  # fmt: skip
        for name, value in zip(STEP_SERIES, row):
            s[name][k] = value
        v = v_next
        s["speed_mps"][k + 1] = v
        s["distance_m"][k + 1] = x
        s["soc"][k + 1] = soc
        s["temperature_front_k"][k + 1] = temp_f
        s["temperature_rear_k"][k + 1] = temp_r
        if stop is not None and stop(k + 1, v, x):
            steps_run = k + 1
            break

    time_s = t[: steps_run + 1]
    for name in SERIES:
        s[name] = s[name][: steps_run + 1]
    for name in STEP_SERIES:
        s[name] = s[name][:steps_run]
    return SimResult(
        vehicle=vehicle,
        cycle=cycle,
        strategy=strategy.name,
        regen=regen,
        time_s=time_s,
        reference_mps=vref[: steps_run + 1],
        series=s,
        n_steps=steps_run,
        limit_code=limit_code[:steps_run],
    )

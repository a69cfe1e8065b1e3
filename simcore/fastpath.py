"""The vectorised fast path of :func:`simcore.simulate.simulate` for energy cycles.

When the driver's feed-forward is feasible at every step (no pedal or brake saturation, no brake
ramp, no thermal derate, no BMS limit, no adhesion limit: the usual case on UDDS and HWFET), the
step loop follows the trace exactly and every step is explicit. Then every quantity is a
function of the trace alone and is computed with numpy over the whole cycle: speeds, load
transfer, road load, the total torque, envelopes and limits, the split (vectorised for FR, TA,
UO; a tight scalar loop for the penalised strategies, which are sequential in the split only),
losses, the battery by a fixed-point iteration on the cumulative charge (SoC -> OCV -> current),
and the units' temperatures by their exact per-step recurrence (a short float loop).

Feasibility of every limit is then checked over the whole cycle; if any step is infeasible the
caller runs the step loop from the start, so the fast path never changes a result, only its
cost (the two agree to rounding, see tests/simcore/test_fast_path.py).
"""

from __future__ import annotations

import numpy as np

from .result import SERIES, STEP_SERIES, SimResult

BATTERY_ITERATIONS = 8
BATTERY_TOLERANCE = 1e-14  # SoC change between fixed-point iterations
ACCEL_TOLERANCE_MPS2 = 1e-9  # the step loop's own convergence tolerance
ACCEL_GUESS_LIMIT_MPS2 = 12.0


def _reallocate_vec(front, rear, lo_f, hi_f, lo_r, hi_r, sf):
    """:func:`simcore.strategies.reallocate` over arrays (the same operations, elementwise)."""
    excess_f = np.maximum(front - hi_f, 0.0) + np.minimum(front - lo_f, 0.0)
    excess_r = np.maximum(rear - hi_r, 0.0) + np.minimum(rear - lo_r, 0.0)
    front = front - excess_f
    rear = rear - excess_r
    rear = np.where(
        excess_f > 0.0,
        np.maximum(rear, np.minimum(rear + excess_f, sf * hi_r)),
        np.where(excess_f < 0.0, np.minimum(rear, np.maximum(rear + excess_f, sf * lo_r)), rear),
    )
    front = np.where(
        excess_r > 0.0,
        np.maximum(front, np.minimum(front + excess_r, sf * hi_f)),
        np.where(excess_r < 0.0, np.minimum(front, np.maximum(front + excess_r, sf * lo_f)), front),
    )
    return front, rear


def _unit_arrays(unit, u, w, moving):
    """Motor torque, electrical power, motor loss, gearbox loss over arrays (zeros if no unit)."""
    if unit is None:
        z = np.zeros_like(u)
        return z, z, z, z
    t = unit.motor_torque(u)
    p, loss = unit.electrical_power_w(t, w)
    return t, p, loss, unit.gearbox_loss_w(t, w, moving)


def _temperatures(unit, loss_w, dt, ambient_k, t0):
    """Temperature at the start of every step and at the end: the exact per-step update
    T+ = T_inf + (T - T_inf) e^(-dt/tau), a first-order linear recurrence."""
    n = loss_w.size
    if unit is None:
        return np.full(n + 1, ambient_k)
    th = unit.thermal
    tau = th.capacity_j_per_k * th.resistance_k_per_w
    decay = np.exp(-dt / tau)
    t_inf = ambient_k + loss_w * th.resistance_k_per_w
    out = [t0] * (n + 1)
    x = t0
    # a plain float loop: the recurrence is sequential and cheap (no filter import at start-up)
    for k, (ti, dk) in enumerate(zip(t_inf.tolist(), decay.tolist())):
        x = ti + (x - ti) * dk
        out[k + 1] = x
    return np.asarray(out)


def _same_split_inputs(previous, total, hi_f, hi_r, steps) -> bool:
    """Whether a pass of the bus-voltage iteration would split as the last one did: the same
    totals, and unchanged motoring limits wherever a limit is an end of the split interval
    (elsewhere the split does not see it)."""
    old_total, old_f, old_r = previous[:3]
    if not np.allclose(total, old_total, rtol=1e-13, atol=1e-9):
        return False
    for new, old in ((hi_f, old_f), (hi_r, old_r)):
        end = steps & ((new < total) | (old < total))
        if np.any(end & (np.abs(new - old) > 1e-12 * np.maximum(np.abs(new), 1.0))):
            return False
    return True


def simulate_fast(vehicle, cycle, strategy, regen: bool):
    """The step loop's result computed over whole arrays, or None when a step is infeasible
    (or the strategy has no vectorised split) and the loop must run."""
    split = getattr(strategy, "split_cycle", None)
    if split is None:
        return None
    if any(u is not None and u.disconnects for u in (vehicle.front, vehicle.rear)):
        return None  # a clutch's state runs step by step: the loop takes it
    t = cycle.time_s
    vref = cycle.speed_mps
    n = t.size
    if n < 2:
        return None
    grade = cycle.grade if np.any(cycle.grade) else np.full(n, vehicle.default_grade)
    grade = np.asarray(grade, float)[:-1]
    ctl = vehicle.controller
    bat = vehicle.battery
    r = vehicle.radius_m
    m_eff = vehicle.effective_mass_kg
    uf, ur = vehicle.front, vehicle.rear
    sf = ctl["reallocation_safety_factor"]
    pedal_n = ctl["pedal_exponent"]
    aux = bat.auxiliary_load_w

    dt = np.diff(t)
    v = vref[:-1].astype(float)
    a_ff = np.diff(vref) / dt
    if np.any(np.abs(a_ff) > ACCEL_GUESS_LIMIT_MPS2):
        return None
    v_step = v + 0.5 * a_ff * dt
    if np.any(v_step < 0.0):
        return None
    w_wheel = v_step / r
    w_f = (uf.gear_ratio if uf else 0.0) * w_wheel
    w_r = (ur.gear_ratio if ur else 0.0) * w_wheel
    moving = np.tanh(4.0 * v_step)
    d_f = (uf.drag_axle_nm if uf else 0.0) * moving
    d_r = (ur.drag_axle_nm if ur else 0.0) * moving
    sum_d = d_f + d_r
    fzf, fzr = vehicle.normal_loads_n(a_ff, v_step, grade)
    f_grade = vehicle.grade_force_n(grade) * np.ones(n - 1)
    f_road = vehicle.road_load_n(v_step, fzf, fzr)
    tau_req = (m_eff * a_ff + f_road + f_grade) * r
    drive = tau_req >= sum_d
    brake_steps = ~drive

    reg_f = uf.max_regen_torque_nm(w_f) if uf else np.zeros(n - 1)
    reg_r = ur.max_regen_torque_nm(w_r) if ur else np.zeros(n - 1)
    mu = vehicle.mu
    adh_f = mu * np.maximum(fzf, 0.0) * r if uf else np.zeros(n - 1)
    adh_r = mu * np.maximum(fzr, 0.0) * r if ur else np.zeros(n - 1)
    mu_brake = vehicle.mu * vehicle.abs_utilisation
    cap_f = mu_brake * np.maximum(fzf, 0.0) * r + d_f
    cap_r = mu_brake * np.maximum(fzr, 0.0) * r + d_r

    # braking demand, and the brake ramp that must not bind
    brake_max_torque = vehicle.brake_max_force_n * r
    demand0 = np.where(brake_steps, sum_d - tau_req, 0.0)
    brake = np.minimum(1.0, demand0 / brake_max_torque)
    if np.any(brake >= 1.0):
        return None
    if vehicle.brake_build_up_s > 0:
        prev = np.concatenate([[0.0], brake[:-1]])
        if np.any(brake > prev + dt / vehicle.brake_build_up_s):
            return None
    demand = brake * brake_max_torque

    soc0 = bat.initial_soc
    soc = np.full(n, soc0)
    bus_v = np.full(n - 1, float(bat.ocv_v_at(soc0)))
    voltage_dependent = any(
        u is not None and (u.rated_voltage_v is not None or u.inverter_max_current_a is not None)
        for u in (uf, ur)
    )
    soc_derate, speed_derate = ctl["regen_soc_derate"], ctl["regen_speed_derate"]
    k_v = np.clip(
        (v_step - speed_derate["zero_below_mps"])
        / (speed_derate["full_above_mps"] - speed_derate["zero_below_mps"]),
        0.0,
        1.0,
    )

    previous = None  # the last pass's split inputs and split
    for _outer in range(4 if voltage_dependent else 1):
        env_f = uf.max_torque_nm(w_f, bus_v) if uf else np.zeros(n - 1)
        env_r = ur.max_torque_nm(w_r, bus_v) if ur else np.zeros(n - 1)
        hi_f_ideal = uf.k_motoring * env_f if uf else np.zeros(n - 1)
        hi_r_ideal = ur.k_motoring * env_r if ur else np.zeros(n - 1)
        ideal = hi_f_ideal + hi_r_ideal
        with np.errstate(divide="ignore", invalid="ignore"):
            pedal = np.where(drive & (ideal > 0), np.minimum(1.0, (tau_req - sum_d) / ideal), 0.0)
        if np.any(pedal >= 1.0):
            return None
        if pedal_n != 1.0:
            pedal = pedal ** (1.0 / pedal_n)
            request = pedal**pedal_n * ideal
        else:
            request = pedal * ideal
        # thermal derate is checked to be 1 below, so the limits hold envelope and adhesion
        hi_f = np.where(drive, np.maximum(np.minimum(hi_f_ideal, adh_f - d_f), 0.0), 0.0)
        hi_r = np.where(drive, np.maximum(np.minimum(hi_r_ideal, adh_r - d_r), 0.0), 0.0)
        if regen:
            lo_f = -np.maximum(np.minimum(k_v * uf.k_generating * reg_f, cap_f), 0.0) if uf else 0.0
            lo_r = -np.maximum(np.minimum(k_v * ur.k_generating * reg_r, cap_r), 0.0) if ur else 0.0
            lo_f = np.where(brake_steps, lo_f, 0.0)
            lo_r = np.where(brake_steps, lo_r, 0.0)
            regen_total = -np.minimum(demand, -(lo_f + lo_r))
        else:
            lo_f = lo_r = np.zeros(n - 1)
            regen_total = np.zeros(n - 1)
        drive_total = np.minimum(request, hi_f + hi_r)
        if np.any(drive & (drive_total < request)):
            return None
        total = np.where(drive, drive_total, regen_total)
        split_steps = drive | (brake_steps & regen)
        if previous is not None and _same_split_inputs(previous, total, hi_f, hi_r, split_steps):
            u_f, u_r = previous[3], previous[4]  # the bus voltage moved no limit that matters
        else:
            u_f, u_r = split(
                total, lo_f, hi_f, lo_r, hi_r, w_f, w_r, v_step, split_steps, demand / r, vehicle
            )
        previous = (total, hi_f, hi_r, u_f, u_r)
        u_f, u_r = _reallocate_vec(u_f, u_r, lo_f, hi_f, lo_r, hi_r, sf)
        u_f = np.where(split_steps, u_f, 0.0)
        u_r = np.where(split_steps, u_r, 0.0)
        tq_f, p_f, ml_f, gl_f = _unit_arrays(uf, u_f, w_f, moving)
        tq_r, p_r, ml_r, gl_r = _unit_arrays(ur, u_r, w_r, moving)
        p_batt = p_f + p_r + aux

        # battery: SoC -> OCV -> current -> SoC, a fixed point on the cumulative charge
        for _ in range(BATTERY_ITERATIONS):
            ocv = bat.ocv_v_at(soc[:-1])
            current = bat.current_a(p_batt, ocv)
            new = np.empty(n)
            new[0] = soc0
            new[1:] = soc0 - np.cumsum(current * dt / bat.capacity_as)
            change = float(np.max(np.abs(new - soc)))
            soc = new
            if change < BATTERY_TOLERANCE:
                break
        ocv = bat.ocv_v_at(soc[:-1])
        current = bat.current_a(p_batt, ocv)
        new_bus = np.concatenate(
            [[float(bat.ocv_v_at(soc0))], (ocv - current * bat.resistance_ohm)[:-1]]
        )
        if not voltage_dependent or np.max(np.abs(new_bus - bus_v)) < 1e-9:
            bus_v = new_bus
            break
        bus_v = new_bus
    else:
        return None

    # the SoC derate of regen must be 1 (it was assumed above)
    if regen and np.any(brake_steps & (soc[:-1] > soc_derate["full_below_soc"])):
        return None
    p_dis_lim, p_chg_lim = bat.power_limits_w(soc[:-1], ocv)
    if np.any(drive & (p_f + p_r > p_dis_lim - aux)):
        return None
    if regen and np.any(brake_steps & (p_f + p_r < -(p_chg_lim + aux))):
        return None

    temp_f = _temperatures(
        uf, ml_f, dt, vehicle.ambient_k, uf.thermal.initial_temperature_k if uf else 0
    )
    temp_r = _temperatures(
        ur, ml_r, dt, vehicle.ambient_k, ur.thermal.initial_temperature_k if ur else 0
    )
    k_th_f = uf.thermal.derate(temp_f[:-1]) if uf else np.zeros(n - 1)
    k_th_r = ur.thermal.derate(temp_r[:-1]) if ur else np.zeros(n - 1)
    if (uf and np.any(k_th_f < 1.0)) or (ur and np.any(k_th_r < 1.0)):
        return None

    # friction brakes take the balance
    friction = np.where(brake_steps, np.maximum(demand + u_f + u_r, 0.0) / r, 0.0)
    regen_f, regen_r = -u_f / r, -u_r / r
    room_f = np.maximum(
        np.minimum(cap_f / r - regen_f, vehicle.brake_axle_max_force_n["front"]), 0.0
    )
    room_r = np.maximum(
        np.minimum(cap_r / r - regen_r, vehicle.brake_axle_max_force_n["rear"]), 0.0
    )
    fric_f, fric_r = strategy.friction_split_cycle(
        friction, regen_f, regen_r, room_f, room_r, vehicle
    )
    fric_f = np.where(brake_steps, fric_f, 0.0)
    fric_r = np.where(brake_steps, fric_r, 0.0)

    tau_f = u_f + d_f
    tau_r = u_r + d_r
    f_wheels = (tau_f + tau_r) / r - fric_f - fric_r
    a = (f_wheels - f_road - f_grade) / m_eff
    stops = (v + a * dt < 0.0) & (fric_f + fric_r > 0.0)
    if np.any(stops):
        excess = np.minimum(-(v + a * dt) / dt * m_eff, fric_f + fric_r)
        with np.errstate(divide="ignore", invalid="ignore"):
            scale = np.where(stops, 1.0 - excess / (fric_f + fric_r), 1.0)
        fric_f = fric_f * scale
        fric_r = fric_r * scale
        a = np.where(stops, ((tau_f + tau_r) / r - fric_f - fric_r - f_road - f_grade) / m_eff, a)
    if np.any(np.abs(a - a_ff) >= ACCEL_TOLERANCE_MPS2):
        return None

    speed = np.empty(n)
    speed[0] = vref[0]
    v_next = v + a * dt
    speed[1:] = np.where(v_next < 1e-9, 0.0, v_next)  # simulate.STANDSTILL_MPS
    s = {
        "speed_mps": speed,
        "distance_m": np.concatenate([[0.0], np.cumsum(v_step * dt)]),
        "soc": soc,
        "temperature_front_k": temp_f if uf else np.full(n, vehicle.ambient_k),
        "temperature_rear_k": temp_r if ur else np.full(n, vehicle.ambient_k),
    }
    reg_lim_f = uf.max_regen_torque_nm(w_f) if uf else np.zeros(n - 1)
    reg_lim_r = ur.max_regen_torque_nm(w_r) if ur else np.zeros(n - 1)
    rows = {
        "step_speed_mps": v_step,
        "accel_mps2": a,
        "pedal": pedal,
        "brake": brake,
        "motor_torque_front_nm": tq_f,
        "motor_torque_rear_nm": tq_r,
        "motor_speed_front_radps": w_f,
        "motor_speed_rear_radps": w_r,
        "axle_torque_front_nm": tau_f,
        "axle_torque_rear_nm": tau_r,
        "friction_force_front_n": fric_f,
        "friction_force_rear_n": fric_r,
        "normal_load_front_n": fzf,
        "normal_load_rear_n": fzr,
        "road_load_n": f_road,
        "grade_force_n": f_grade,
        "electrical_power_front_w": p_f,
        "electrical_power_rear_w": p_r,
        "motor_loss_front_w": ml_f,
        "motor_loss_rear_w": ml_r,
        "gearbox_loss_front_w": gl_f,
        "gearbox_loss_rear_w": gl_r,
        "battery_power_w": p_batt,
        "battery_current_a": current,
        "battery_voltage_v": ocv - current * bat.resistance_ohm,
        "battery_ocv_v": ocv,
        "battery_discharge_limit_w": p_dis_lim,
        "battery_charge_limit_w": p_chg_lim,
        "drive_envelope_front_nm": env_f,
        "drive_envelope_rear_nm": env_r,
        "regen_envelope_front_nm": reg_lim_f,
        "regen_envelope_rear_nm": reg_lim_r,
        "derate_front": k_th_f,
        "derate_rear": k_th_r,
        "synchronisation_front_w": 0.0,
        "synchronisation_rear_w": 0.0,
    }
    for name in STEP_SERIES:
        s[name] = np.asarray(rows[name], float) * np.ones(n - 1)
    assert set(s) == set(SERIES) | set(STEP_SERIES)
    res = SimResult(
        vehicle=vehicle,
        cycle=cycle,
        strategy=strategy.name,
        regen=regen,
        time_s=t,
        reference_mps=vref,
        series=s,
        n_steps=n - 1,
        limit_code=np.zeros(n - 1),  # no limit binds on the fast path
    )
    lo = np.maximum(np.maximum(lo_f, total - hi_r), np.minimum(total, 0.0))
    hi = np.minimum(np.minimum(hi_f, total - lo_r), np.maximum(total, 0.0))
    res.__dict__["split_plan"] = {
        "free": split_steps & (hi - lo > 1e-9),
        "total_nm": total,
        "lo_nm": lo,
        "hi_nm": hi,
        "power_front_w": p_f,
        "power_rear_w": p_r,
    }
    return res

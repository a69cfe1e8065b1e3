"""Why a run used the energy it did: its energy by loss term, the penalised cost of its split,
how often its units switched on and off, how long each stood idle, and which limits bound the
torque of a performance test.

The loss breakdown closes two balances over the run (docs/model.md section 5.1):

- at the battery terminals: traction at the wheels - regen recovered at the wheels + each unit's
  motor-inverter loss (copper, iron, windage, constant; or its map) + gearbox loss +
  synchronisation of its clutch + auxiliary load = net DC energy (``energy_kwh_per_100mi``);
  with the battery's own resistance loss that is the chemical energy drawn;
- at the wheels: traction - regen recovered - friction braking = road load + grade + the change
  of kinetic energy.

Every term is in kWh/100 mi, over the distance of the run.
"""

from __future__ import annotations

import numpy as np

from .driveunit import IDLE_TORQUE_NM
from .result import ACTIVE_LIMITS, SimResult
from .units import J_PER_KWH, MILE_M

MOVING_MPS = 0.1  # a unit "stands idle" only while the vehicle moves


def unit_powers_w(res: SimResult) -> tuple[np.ndarray, np.ndarray]:
    """The electrical power of each unit per step, without clutch synchronisation: the powers
    PO's penalty acts on."""
    return res.electrical_power_front_w, res.electrical_power_rear_w


def penalty_j(res: SimResult, lam: float) -> float:
    """lambda sum_k dt_k (|dP_front,k| + |dP_rear,k|), from standing with the inverters off."""
    dt = res.dt_s
    total = 0.0
    for p in unit_powers_w(res):
        total += float(np.sum(dt * np.abs(np.diff(p, prepend=0.0))))
    return lam * total


def penalised_cost_j(res: SimResult, lam: float | None = None) -> float:
    """The net DC energy of the run plus PO's penalty on its split (J): the cost GO minimises."""
    if lam is None:
        lam = float(res.vehicle.controller["po_lambda"])
    return float(np.sum(res.battery_power_w * res.dt_s)) + penalty_j(res, lam)


def unit_switches(res: SimResult) -> int:
    """How many times a unit went between zero and non-zero motor torque, both units."""
    count = 0
    for unit, torque in (
        (res.vehicle.front, res.motor_torque_front_nm),
        (res.vehicle.rear, res.motor_torque_rear_nm),
    ):
        if unit is None or torque.size < 2:
            continue
        on = np.abs(torque) > IDLE_TORQUE_NM
        count += int(np.count_nonzero(on[1:] != on[:-1]))
    return count


def unit_idle_s(res: SimResult) -> dict:
    """Seconds each unit made no torque while the vehicle moved (a disconnect unit: its clutch
    was open)."""
    dt = res.dt_s
    moving = res.step_speed_mps > MOVING_MPS
    out = {}
    for axle, unit, torque in (
        ("front", res.vehicle.front, res.motor_torque_front_nm),
        ("rear", res.vehicle.rear, res.motor_torque_rear_nm),
    ):
        if unit is not None:
            idle = moving & (np.abs(torque) <= IDLE_TORQUE_NM)
            out[axle] = float(np.sum(dt[idle]))
    return out


def loss_breakdown(res: SimResult) -> dict:
    """The run's energy by term in kWh/100 mi (see the module docstring), with the relative
    residual of each balance (``closure_battery``, ``closure_wheel``).

    An axle whose unit makes no torque only spins its gearbox: that spin loss is taken from the
    wheels (``spin_while_idle``, a wheel-side term), not from the battery.
    """
    dt = res.dt_s
    distance_mi = float(res.distance_m[-1]) / MILE_M
    scale = 100.0 / (J_PER_KWH * distance_mi) if distance_mi > 0 else float("nan")
    e = res.energies_j()
    v = res.vehicle
    w_wheel = res.step_speed_mps / v.radius_m
    traction = regen = idle_spin = unit_total = 0.0
    units = {}
    for axle, unit in (("front", v.front), ("rear", v.rear)):
        if unit is None:
            continue
        torque = res.series[f"motor_torque_{axle}_nm"]
        speed = res.series[f"motor_speed_{axle}_radps"]
        working = np.abs(torque) > IDLE_TORQUE_NM
        axle_w = res.series[f"axle_torque_{axle}_nm"] * w_wheel
        gearbox_w = res.series[f"gearbox_loss_{axle}_w"]
        traction += float(np.sum(np.maximum(axle_w, 0.0) * dt * working))
        regen += float(np.sum(np.maximum(-axle_w, 0.0) * dt * working))
        terms = {
            name: float(np.sum(value * dt))
            for name, value in unit.loss_terms_w(torque, speed).items()
        }
        terms["gearbox"] = float(np.sum(gearbox_w * dt * working))
        terms["synchronisation"] = float(np.sum(res.series[f"synchronisation_{axle}_w"] * dt))
        unit_total += sum(terms.values())
        spin = float(np.sum(gearbox_w * dt * ~working))
        idle_spin += spin
        units[axle] = {name: value * scale for name, value in terms.items()}
        units[axle]["spin_while_idle"] = spin * scale
    out: dict = {"wheel_traction": traction * scale, "regen_recovered": regen * scale}
    out.update(units)
    out["auxiliary"] = e["auxiliary"] * scale
    out["battery_terminal"] = e["battery"] * scale
    out["battery_resistance"] = e["battery_internal_loss"] * scale
    out["battery_chemical"] = (e["battery"] + e["battery_internal_loss"]) * scale
    out["friction_brake"] = e["friction_brake"] * scale
    out["road_load"] = e["road_load"] * scale
    out["grade"] = e["grade"] * scale
    out["kinetic_change"] = e["kinetic_change"] * scale
    battery_sum = traction - regen + unit_total + e["auxiliary"]
    wheel_sum = e["road_load"] + e["grade"] + e["kinetic_change"] + e["friction_brake"]
    out["closure_battery"] = _residual(battery_sum, e["battery"])
    out["closure_wheel"] = _residual(wheel_sum, traction - regen - idle_spin)
    return out


def _residual(terms: float, total: float) -> float:
    scale = max(abs(total), 1.0)
    return (terms - total) / scale


def active_limits(res: SimResult, start_s: float) -> dict:
    """Share of the test from ``start_s`` (time-weighted) in which each limit bounded the
    torque; ``none`` is the share in which none did (the driver asked for less)."""
    codes = res.limit_code
    dt = res.dt_s
    window = res.time_s[:-1] >= start_s
    span = float(np.sum(dt[window]))
    out = dict.fromkeys(("none", *ACTIVE_LIMITS), 0.0)
    if codes is None or span <= 0.0:
        return out
    for i, name in enumerate(("none", *ACTIVE_LIMITS)):
        out[name] = float(np.sum(dt[window & (codes == i)])) / span
    return out

"""What one run returns: the arrays of :func:`simcore.simulate.simulate` and its fast path, with
the names of its series and of the limits that can bound a step."""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from .cycles import Cycle
from .vehicle import Vehicle

SERIES = (
    "speed_mps",  # n samples
    "distance_m",
    "soc",
    "temperature_front_k",
    "temperature_rear_k",
)
STEP_SERIES = (
    "step_speed_mps",
    "accel_mps2",
    "pedal",
    "brake",
    "motor_torque_front_nm",
    "motor_torque_rear_nm",
    "motor_speed_front_radps",
    "motor_speed_rear_radps",
    "axle_torque_front_nm",
    "axle_torque_rear_nm",
    "friction_force_front_n",
    "friction_force_rear_n",
    "normal_load_front_n",
    "normal_load_rear_n",
    "road_load_n",
    "grade_force_n",
    "electrical_power_front_w",
    "electrical_power_rear_w",
    "motor_loss_front_w",
    "motor_loss_rear_w",
    "gearbox_loss_front_w",
    "gearbox_loss_rear_w",
    "battery_power_w",
    "battery_current_a",
    "battery_voltage_v",
    "battery_ocv_v",
    "battery_discharge_limit_w",
    "battery_charge_limit_w",
    "drive_envelope_front_nm",
    "drive_envelope_rear_nm",
    "regen_envelope_front_nm",
    "regen_envelope_rear_nm",
    "derate_front",
    "derate_rear",
    "synchronisation_front_w",  # a disconnect unit's clutch closing: 1/2 J w^2 over the step
    "synchronisation_rear_w",
)
# What bounded the torque of a step (SimResult.limit_code: 0 none, i + 1 for ACTIVE_LIMITS[i]).
ACTIVE_LIMITS = (
    "motor_envelope",
    "bus_voltage",
    "inverter_current",
    "battery_power",
    "battery_current",
    "battery_voltage",
    "adhesion",
    "thermal_derate",
    "brake_capacity",
    "brake_build_up",
)


@dataclass
class SimResult:
    """Raw arrays of one run. Samples (length n) and per-step values (length n - 1)."""

    vehicle: Vehicle
    cycle: Cycle
    strategy: str
    regen: bool
    time_s: np.ndarray
    reference_mps: np.ndarray
    series: dict = field(repr=False)
    n_steps: int = 0  # steps actually run (a procedure may stop early)
    limit_code: np.ndarray | None = field(default=None, repr=False)  # per step, see ACTIVE_LIMITS

    def __getattr__(self, name):
        try:
            return self.__dict__["series"][name]
        except KeyError:
            raise AttributeError(name) from None

    @property
    def dt_s(self) -> np.ndarray:
        return np.diff(self.time_s)

    def energies_j(self) -> dict:
        """The terms of the energy balance over the run, in joules (all >= 0 but ``battery``)."""
        dt = self.dt_s
        w_wheel = self.step_speed_mps / self.vehicle.radius_m
        axle_power = (self.axle_torque_front_nm + self.axle_torque_rear_nm) * w_wheel
        # per-axle split into traction and regenerated work (an axle's spin drag counts as regen
        # on that axle only if the axle as a whole absorbs power)
        pf = self.axle_torque_front_nm * w_wheel
        pr = self.axle_torque_rear_nm * w_wheel
        traction = np.sum((np.maximum(pf, 0) + np.maximum(pr, 0)) * dt)
        regen = -np.sum((np.minimum(pf, 0) + np.minimum(pr, 0)) * dt)
        friction = np.sum(
            (self.friction_force_front_n + self.friction_force_rear_n) * self.step_speed_mps * dt
        )
        v = self.speed_mps
        m_eff = self.vehicle.effective_mass_kg
        return {
            "battery": float(np.sum(self.battery_power_w * dt)),
            "battery_internal_loss": float(
                np.sum(self.battery_current_a**2 * self.vehicle.battery.resistance_ohm * dt)
            ),
            "wheel_traction": float(traction),
            "wheel_regen": float(regen),
            "wheel_net": float(np.sum(axle_power * dt)),
            "motor_loss": float(np.sum((self.motor_loss_front_w + self.motor_loss_rear_w) * dt)),
            "gearbox_loss": float(
                np.sum((self.gearbox_loss_front_w + self.gearbox_loss_rear_w) * dt)
            ),
            "synchronisation": float(
                np.sum((self.synchronisation_front_w + self.synchronisation_rear_w) * dt)
            ),
            "friction_brake": float(friction),
            "auxiliary": float(self.vehicle.battery.auxiliary_load_w * np.sum(dt)),
            "kinetic_change": float(0.5 * m_eff * (v[-1] ** 2 - v[0] ** 2)),
            "road_load": float(np.sum(self.road_load_n * self.step_speed_mps * dt)),
            "grade": float(np.sum(self.grade_force_n * self.step_speed_mps * dt)),
        }

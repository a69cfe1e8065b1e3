"""The vehicle: a 1-DOF longitudinal glider with load transfer, its drive units and battery.

Road load is either drag + rolling resistance or the EPA coast-down polynomial; axle normal loads
follow docs/model.md section 1::

    F_z,front = (b m g cos(theta) - h (m a_x + F_drag + m g sin(theta)) - M_pitch) / L
    F_z,rear  = m g cos(theta) - F_z,front
"""

from __future__ import annotations

import math

import numpy as np

from .battery import Battery
from .driveunit import DriveUnit
from .spec import VehicleSpec
from .units import (
    EPA_B_TO_N_PER_MPS,
    EPA_C_TO_N_PER_MPS2,
    GAS_CONSTANT_AIR_J_PER_KG_K,
    GRAVITY_MPS2,
    LBF_TO_N,
)


class Vehicle:
    """Everything the simulation needs about one architecture, built from a :class:`VehicleSpec`."""

    def __init__(self, spec: VehicleSpec):
        self.spec = spec
        body, env = spec.body, spec.environment
        self.name = spec.name
        self.mass_kg = body["mass_kg"]
        self.wheelbase_m = body["wheelbase_m"]
        self.cg_to_front_m = body["cg_to_front_axle_m"] or 0.5 * self.wheelbase_m
        self.cg_to_rear_m = self.wheelbase_m - self.cg_to_front_m
        self.cg_height_m = body["cg_height_m"]
        self.radius_m = body["tyre_rolling_radius_m"]
        self.mu = body["tyre_friction_coefficient"]
        self.air_density_kg_m3 = env["air_pressure_pa"] / (
            GAS_CONSTANT_AIR_J_PER_KG_K * env["ambient_temperature_k"]
        )
        self.ambient_k = env["ambient_temperature_k"]
        self.wind_mps = env["wind_speed_mps"]
        self.default_grade = env["grade"]

        rl = body["road_load"]
        self.epa = rl is not None
        if self.epa:
            self.epa_a_n = rl["epa_A_lbf"] * LBF_TO_N
            self.epa_b_n_per_mps = rl["epa_B_lbf_per_mph"] * EPA_B_TO_N_PER_MPS
            self.epa_c_n_per_mps2 = rl["epa_C_lbf_per_mph2"] * EPA_C_TO_N_PER_MPS2
            # The C term is aerodynamic: use it as the drag that loads the rear axle.
            self.drag_area_term = self.epa_c_n_per_mps2
        else:
            self.drag_area_term = (
                0.5 * self.air_density_kg_m3 * body["drag_coefficient"] * body["frontal_area_m2"]
            )
            rr = body["rolling_resistance"]
            if rr is None:
                rr = {
                    "a": body["rolling_resistance_coefficient"],
                    "b_s_per_m": 0.0,
                    "c_s2_per_m2": 0.0,
                    "load_exponent": 1.0,
                    "pressure_exponent": 0.0,
                    "tyre_pressure_kpa": 250.0,
                }
            self.rr = rr
            self.rr_pressure_factor = (rr["tyre_pressure_kpa"] * 1e3) ** rr["pressure_exponent"]
        area = body["frontal_area_m2"] or 0.0
        self.pitch_term = (
            0.5
            * self.air_density_kg_m3
            * body["pitch_moment_coefficient"]
            * area
            * self.wheelbase_m
        )

        self.battery = Battery(spec.battery)
        self.units = {du["axle"]: DriveUnit(du, self.ambient_k) for du in spec.drive_units}
        self.front = self.units.get("front")
        self.rear = self.units.get("rear")

        wheel_j = 4.0 * body["wheel_inertia_kg_m2"]
        rotor_j = sum(u.rotor_inertia_kg_m2 * u.gear_ratio**2 for u in self.units.values())
        self.effective_mass_kg = self.mass_kg + (wheel_j + rotor_j) / self.radius_m**2

        br = body["brakes"]
        self.brake_front_share = br["front_share"]
        self.brake_max_force_n = br["max_deceleration_g"] * self.mass_kg * GRAVITY_MPS2
        self.brake_build_up_s = br["build_up_time_s"]
        self.abs_utilisation = br["abs_slip_utilisation"]
        # Disc brakes, where given, cap each axle: T_b = mu P pi B_a^2 R_m N_pads / 4.
        self.brake_axle_max_force_n = {}
        for axle in ("front", "rear"):
            disc = br[f"{axle}_disc"]
            if disc is not None:
                torque = (
                    disc["pad_friction_coefficient"]
                    * disc["max_pressure_pa"]
                    * math.pi
                    * disc["piston_diameter_m"] ** 2
                    * disc["effective_radius_m"]
                    * disc["pads_per_axle"]
                    / 4.0
                )
                self.brake_axle_max_force_n[axle] = torque / self.radius_m
            else:
                self.brake_axle_max_force_n[axle] = math.inf

        ctl = spec.controller
        self.controller = ctl
        t_cap_f = self.front.peak_torque_nm if self.front else 0.0
        t_cap_r = self.rear.peak_torque_nm if self.rear else 0.0
        self.fr_rear_share = (
            ctl["fr_rear_share"]
            if ctl["fr_rear_share"] is not None
            else t_cap_r / (t_cap_f + t_cap_r)
        )

    # -- road load ---------------------------------------------------------------------------

    def drag_force_n(self, speed_mps):
        rel = speed_mps - (0.0 if self.epa else self.wind_mps)
        return self.drag_area_term * rel * np.abs(rel)

    def normal_loads_n(self, accel_mps2, speed_mps, grade):
        """(F_z,front, F_z,rear) with load transfer."""
        theta = np.arctan(grade)
        mg = self.mass_kg * GRAVITY_MPS2
        drag = self.drag_force_n(speed_mps)
        pitch = self.pitch_term * speed_mps * speed_mps
        fz_front = (
            self.cg_to_rear_m * mg * np.cos(theta)
            - self.cg_height_m * (self.mass_kg * accel_mps2 + drag + mg * np.sin(theta))
            - pitch
        ) / self.wheelbase_m
        return fz_front, mg * np.cos(theta) - fz_front

    def road_load_n(self, speed_mps, fz_front, fz_rear):
        """Drag + rolling resistance (or the EPA polynomial), signed with the speed."""
        v = speed_mps
        if self.epa:
            return self.epa_a_n * np.tanh(4.0 * v) + self.epa_b_n_per_mps * v + self.drag_force_n(v)
        rr = self.rr
        coeff = (rr["a"] + rr["b_s_per_m"] * np.abs(v) + rr["c_s2_per_m2"] * v * v) * np.tanh(
            4.0 * v
        )
        beta = rr["load_exponent"]
        if beta == 1.0:
            load = fz_front + fz_rear
        else:
            load = np.maximum(fz_front, 0.0) ** beta + np.maximum(fz_rear, 0.0) ** beta
        return coeff * load * self.rr_pressure_factor + self.drag_force_n(v)

    def grade_force_n(self, grade):
        return self.mass_kg * GRAVITY_MPS2 * np.sin(np.arctan(grade))

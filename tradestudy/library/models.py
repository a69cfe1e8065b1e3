"""The component library: drive units, vehicle bodies, batteries and drive cycles.

Body, battery and drive unit columns mirror the vehicle-spec/1 keys one to one (same names, same
units, bounds from simcore.spec.SCHEMA); see tradestudy.spec_fields.
"""

from __future__ import annotations

from django.core.exceptions import ValidationError
from django.db import models

from evstudy.projects.models import project_field
from tradestudy.choices import CycleSource
from tradestudy.spec_fields import (
    SpecFragmentModel,
    extra_field,
    notes_field,
    spec_number,
    spec_object,
)
from tradestudy.validators import CycleSeriesError, check_cycle_series


class DriveUnit(SpecFragmentModel):
    """Motor + inverter + single-speed gearbox, as a ``drive_units`` item without its axle."""

    spec_section = "drive_unit"

    # NULL, not "", marks a name the document did not give (simcore then calls it "generic").
    name = models.CharField(max_length=100, null=True, blank=True)
    maker = models.CharField(max_length=100, null=True, blank=True)
    peak_power_kw = spec_number("drive_unit", "peak_power_kw")
    rated_voltage_v = spec_number("drive_unit", "rated_voltage_v")
    peak_torque_nm = spec_number("drive_unit", "peak_torque_nm")
    max_speed_rpm = spec_number("drive_unit", "max_speed_rpm")
    gear_ratio = spec_number("drive_unit", "gear_ratio")
    gearbox_efficiency = spec_number("drive_unit", "gearbox_efficiency")
    gearbox_loss_coefficient = spec_number("drive_unit", "gearbox_loss_coefficient")
    rotor_inertia_kg_m2 = spec_number("drive_unit", "rotor_inertia_kg_m2")
    regen_peak_torque_nm = spec_number("drive_unit", "regen_peak_torque_nm")
    regen_peak_power_kw = spec_number("drive_unit", "regen_peak_power_kw")
    torque_speed_envelope = spec_object("drive_unit", "torque_speed_envelope")
    loss_model = spec_object("drive_unit", "loss_model")
    thermal = spec_object("drive_unit", "thermal")
    notes = notes_field()
    extra = extra_field()
    created_at = models.DateTimeField(auto_now_add=True)

    project = project_field(shared=True)

    project_path = "project"
    project_shared = True

    class Meta:
        ordering = ["name", "peak_power_kw", "id"]

    def __str__(self) -> str:
        return f"{self.name or 'generic'} ({self.peak_power_kw:g} kW)"


class VehicleBody(SpecFragmentModel):
    """Glider: mass, geometry, aerodynamics, tyres, brakes (the spec's ``body``)."""

    spec_section = "body"
    non_spec_fields = ("name",)

    name = models.CharField(max_length=200, help_text="library label; not part of the spec")
    mass_kg = spec_number("body", "mass_kg")
    wheelbase_m = spec_number("body", "wheelbase_m")
    cg_to_front_axle_m = spec_number("body", "cg_to_front_axle_m")
    cg_height_m = spec_number("body", "cg_height_m")
    tyre_rolling_radius_m = spec_number("body", "tyre_rolling_radius_m")
    drag_coefficient = spec_number("body", "drag_coefficient")
    frontal_area_m2 = spec_number("body", "frontal_area_m2")
    pitch_moment_coefficient = spec_number("body", "pitch_moment_coefficient")
    rolling_resistance_coefficient = spec_number("body", "rolling_resistance_coefficient")
    rolling_resistance = spec_object("body", "rolling_resistance")
    road_load = spec_object("body", "road_load")
    tyre_friction_coefficient = spec_number("body", "tyre_friction_coefficient")
    wheel_inertia_kg_m2 = spec_number("body", "wheel_inertia_kg_m2")
    brakes = spec_object("body", "brakes")
    notes = notes_field()
    extra = extra_field()
    created_at = models.DateTimeField(auto_now_add=True)

    project = project_field(shared=True)

    project_path = "project"
    project_shared = True

    class Meta:
        ordering = ["name", "id"]
        verbose_name_plural = "vehicle bodies"

    def __str__(self) -> str:
        return f"{self.name} ({self.mass_kg:g} kg)"


class Battery(SpecFragmentModel):
    """Traction battery and its BMS limits (the spec's ``battery``)."""

    spec_section = "battery"
    non_spec_fields = ("name",)

    name = models.CharField(max_length=200, help_text="library label; not part of the spec")
    capacity_kwh = spec_number("battery", "capacity_kwh")
    nominal_voltage_v = spec_number("battery", "nominal_voltage_v")
    initial_soc = spec_number("battery", "initial_soc")
    soc_min = spec_number("battery", "soc_min")
    soc_max = spec_number("battery", "soc_max")
    internal_resistance_ohm = spec_number("battery", "internal_resistance_ohm")
    ocv_table = spec_object("battery", "ocv_table")
    max_discharge_power_kw = spec_number("battery", "max_discharge_power_kw")
    max_charge_power_kw = spec_number("battery", "max_charge_power_kw")
    max_discharge_current_a = spec_number("battery", "max_discharge_current_a")
    max_charge_current_a = spec_number("battery", "max_charge_current_a")
    min_voltage_v = spec_number("battery", "min_voltage_v")
    max_voltage_v = spec_number("battery", "max_voltage_v")
    auxiliary_load_w = spec_number("battery", "auxiliary_load_w")
    charger_efficiency = spec_number("battery", "charger_efficiency")
    notes = notes_field()
    extra = extra_field()
    created_at = models.DateTimeField(auto_now_add=True)

    project = project_field(shared=True)

    project_path = "project"
    project_shared = True

    class Meta:
        ordering = ["name", "id"]
        verbose_name_plural = "batteries"

    def __str__(self) -> str:
        capacity = f"{self.capacity_kwh:g} kWh" if self.capacity_kwh is not None else "default"
        return f"{self.name} ({capacity})"


class DriveCycle(models.Model):
    """A speed trace: time (s) and speed (m/s) samples, optionally grade (rise/run)."""

    name = models.CharField(max_length=100, unique=True)
    description = models.TextField(blank=True)
    source = models.CharField(max_length=20, choices=CycleSource, default=CycleSource.UPLOAD)
    # Plain JSON arrays: a few thousand samples, read whole, never queried by value.
    time_s = models.JSONField(help_text="sample times, s, strictly increasing")
    speed_mps = models.JSONField(help_text="speeds, m/s, >= 0, one per time sample")
    grade = models.JSONField(null=True, blank=True, help_text="rise/run per sample, optional")
    created_at = models.DateTimeField(auto_now_add=True)

    project = project_field(shared=True)

    project_path = "project"
    project_shared = True

    class Meta:
        ordering = ["name"]

    def __str__(self) -> str:
        return self.name

    def clean(self) -> None:
        super().clean()
        try:
            check_cycle_series(self.time_s, self.speed_mps, self.grade)
        except CycleSeriesError as exc:
            raise ValidationError({exc.field: exc.message}) from None

    @property
    def duration_s(self) -> float:
        return float(self.time_s[-1] - self.time_s[0]) if self.time_s else 0.0

    @property
    def distance_m(self) -> float:
        """Trapezoidal distance of the trace."""
        t, v = self.time_s, self.speed_mps
        return float(sum((t[i] - t[i - 1]) * (v[i] + v[i - 1]) / 2 for i in range(1, len(t))))

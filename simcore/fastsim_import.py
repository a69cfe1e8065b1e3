"""Import a FASTSim 3 vehicle file (YAML) as a vehicle-spec/1 document.

Battery-electric vehicles only (``pt_type: BEV``). The mapping, field by field, and what it
approximates, is documented in ``docs/fastsim-import.md``; in short:

- chassis drag coefficient, frontal area, rolling-resistance coefficient, wheel radius, wheel
  inertia, CG height, wheelbase, tyre friction -> the same ``body`` terms; the vehicle mass ->
  ``body.mass_kg``; ``drive_type`` FWD/RWD -> one drive unit on that axle, AWD -> one unit per
  axle with half the power each and a 50/50 fixed ratio (the same operating point per unit, so
  the same losses as FASTSim's single machine); ``drive_axle_weight_frac`` -> the CG position;
- the electric machine's efficiency vs output-power fraction -> a loss map over motor speed x
  torque, loss = P (1/eta(P / P_max) - 1) at P = T w (FASTSim's curve, evaluated as FASTSim
  does for motoring), and a ``regen_loss_model`` of constant efficiency eta(0) for generating
  (FASTSim 3.1 clamps the negative power fraction to the curve's first point);
- the transmission efficiency -> ``gearbox_efficiency``, no spin loss;
- the battery's energy capacity, power limit, SoC window and initial SoC -> ``battery``; its
  efficiency at 1 C -> an internal resistance at the default nominal voltage (FASTSim gives no
  voltage); ``pwr_aux_base_watts`` -> ``battery.auxiliary_load_w``;
- FASTSim regenerates to standstill with no friction brake below a speed: the regen speed
  derate is made a 0.1 m/s ramp; FASTSim's standard air (22 C at 180 m, 99.35 kPa) ->
  ``environment``.

FASTSim gives neither gear ratio, peak torque nor maximum speed: the drive unit takes simcore's
generic values for them (:mod:`simcore.driveunit`); they shape the performance envelope only,
not the efficiency (FASTSim's depends on power alone). HVAC and the thermal models are not
imported. The document's ``notes`` record the source file and every approximation.
"""

from __future__ import annotations

from pathlib import Path
from typing import Any

import numpy as np

from .driveunit import GENERIC_BASE_SPEED_RPM, GENERIC_GEAR_RATIO, GENERIC_MAX_SPEED_RPM
from .errors import SimcoreInputError
from .spec import SCHEMA_ID, parse_spec
from .units import GAS_CONSTANT_AIR_J_PER_KG_K, J_PER_KWH, RPM_TO_RADPS

# FASTSim 3's drag uses its standard air: 22 C at 180 m above sea level, the pressure from its
# standard atmosphere p = 101.29 kPa ((15.04 - 0.00649 h + 273.15) / 288.08)^5.256 (h in m),
# which gives rho = 1.1728 kg/m^3 (the drag of FASTSim's own Bolt run on UDDS matches it).
FASTSIM_AIR_TEMPERATURE_K = 295.15
FASTSIM_ELEVATION_M = 180.0
FASTSIM_AIR_PRESSURE_PA = (
    101.29e3 * ((15.04 - 0.00649 * FASTSIM_ELEVATION_M + 273.15) / 288.08) ** 5.256
)
# The loss map's grid: fine enough that the bilinear interpolation of P (1/eta - 1) over
# (speed, torque) follows FASTSim's piecewise-linear curve in power (P = T w itself is exact):
# within 0.15 % of the power at 99 % of operating points, 0.25 % at the worst.
MAP_SPEED_POINTS = 33
MAP_TORQUE_POINTS = 33
REGEN_FULL_ABOVE_MPS = 0.1
# the battery's efficiency is read at this C-rate and, if it depends on temperature, at this one
RESISTANCE_C_RATE = 1.0
DEFAULT_CELL_TEMPERATURE_C = 23.0
DEFAULT_NOMINAL_VOLTAGE_V = 350.0  # simcore's default; FASTSim gives no pack voltage
DRIVE_TYPES = {"FWD": ("front",), "RWD": ("rear",), "AWD": ("front", "rear")}


def _get(obj: Any, path: str, kind=(int, float), required: bool = True):
    """The value at a dotted path of the YAML tree; a missing or mistyped one is named."""
    node = obj
    for key in path.split("."):
        if not isinstance(node, dict) or key not in node:
            if required:
                raise SimcoreInputError(f"FASTSim file: {path} is missing")
            return None
        node = node[key]
    if node is None:
        if required:
            raise SimcoreInputError(f"FASTSim file: {path} is null")
        return None
    if kind is not None and (isinstance(node, bool) or not isinstance(node, kind)):
        raise SimcoreInputError(f"FASTSim file: {path} has the wrong type ({type(node).__name__})")
    return node


def _curve_1d(interp: Any, path: str) -> tuple[np.ndarray, np.ndarray]:
    """(x, y) of a FASTSim 1-D interpolator: ``{data: {grid: [[x...]], values: [y...]}}`` (3.1)
    or ``{x: [...], f_x: [...]}`` (3.0)."""
    if isinstance(interp, dict) and "data" in interp:
        grid, values = interp["data"].get("grid"), interp["data"].get("values")
        x = grid[0] if isinstance(grid, list) and len(grid) == 1 else None
    elif isinstance(interp, dict) and "x" in interp:
        x, values = interp.get("x"), interp.get("f_x")
    else:
        x = values = None
    try:
        x, y = np.asarray(x, float), np.asarray(values, float)
    except (TypeError, ValueError):
        x = y = None
    if x is None or x.ndim != 1 or x.shape != y.shape or x.size < 2 or np.any(np.diff(x) <= 0):
        raise SimcoreInputError(f"FASTSim file: {path} is not a 1-D efficiency curve")
    if np.any(y <= 0) or np.any(y > 1):
        raise SimcoreInputError(f"FASTSim file: {path} has an efficiency outside (0, 1]")
    return x, y


def _battery_efficiency(res: dict, temperature_c: float) -> tuple[float, str]:
    """FASTSim's battery efficiency at 1 C discharge (and the cell temperature), with a note."""
    interp = res.get("eff_interp")
    if isinstance(interp, (int, float)) and not isinstance(interp, bool):
        return float(interp), "constant eff_interp"
    if isinstance(interp, dict) and "Constant" in interp:
        return float(interp["Constant"]), "constant eff_interp"
    if isinstance(interp, dict) and "CRateTemperature" in interp:
        data = interp["CRateTemperature"]["data"]
        c_rates, temps = (np.asarray(g, float) for g in data["grid"])
        values = np.asarray(data["values"], float)
        by_c = np.array([np.interp(temperature_c, temps, row) for row in values])
        eta = float(np.interp(RESISTANCE_C_RATE, c_rates, by_c))
        return eta, f"eff_interp CRateTemperature at {RESISTANCE_C_RATE:g} C, {temperature_c:g} C"
    if isinstance(interp, dict) and "CRate" in interp:
        c_rates, values = _curve_1d(interp["CRate"], "pt_type.BEV.res.eff_interp.CRate")
        return float(np.interp(RESISTANCE_C_RATE, c_rates, values)), "eff_interp CRate at 1 C"
    raise SimcoreInputError("FASTSim file: pt_type.BEV.res.eff_interp is not a known form")


def _loss_map(frac: np.ndarray, eta: np.ndarray, peak_power_w: float, peak_torque_nm: float):
    """Loss map (rpm x N m -> W) of FASTSim's efficiency-vs-output-power-fraction curve."""
    # quadratic spacing: fine near zero, where the efficiency (and so loss / power) changes
    # fastest with power, coarse near the envelope where it hardly does
    speed_rpm = GENERIC_MAX_SPEED_RPM * np.linspace(0.0, 1.0, MAP_SPEED_POINTS) ** 2
    torque_nm = peak_torque_nm * np.linspace(0.0, 1.0, MAP_TORQUE_POINTS) ** 2
    power_w = (speed_rpm * RPM_TO_RADPS)[:, None] * torque_nm[None, :]
    # above the envelope (P > P_max) FASTSim has no efficiency; the map holds its last value
    eff = np.interp(np.minimum(power_w / peak_power_w, frac[-1]), frac, eta)
    loss = power_w * (1.0 / eff - 1.0)
    return {
        "kind": "loss_map",
        "speed_rpm": [round(float(v), 6) for v in speed_rpm],
        "torque_nm": [round(float(v), 6) for v in torque_nm],
        "loss_w": [[round(float(v), 4) for v in row] for row in loss],
    }


def import_fastsim_vehicle(data: dict, source: str = "") -> dict:
    """The vehicle-spec/1 document of a parsed FASTSim 3 vehicle (a BEV).

    Parameters
    ----------
    data : dict
        The FASTSim vehicle as loaded from its YAML.
    source : str
        Where it came from (a file name), recorded in the notes.

    Returns
    -------
    dict
        A valid vehicle-spec/1 document (checked with :func:`simcore.parse_spec`).

    Raises
    ------
    SimcoreInputError
        Naming the FASTSim field that is missing or cannot be mapped.
    """
    if not isinstance(data, dict):
        raise SimcoreInputError("FASTSim file: not a FASTSim vehicle (a YAML mapping)")
    pt = _get(data, "pt_type", dict)
    if "BEV" not in pt:
        kinds = ", ".join(pt) or "none"
        raise SimcoreInputError(f"FASTSim file: pt_type: only BEV can be imported (got {kinds})")
    em = _get(data, "pt_type.BEV.em", dict)
    res = _get(data, "pt_type.BEV.res", dict)
    _get(data, "chassis", dict)
    name = _get(data, "name", str)
    mass_kg = _get(data, "mass_kilograms")
    drive_type = _get(data, "chassis.drive_type", str)
    if drive_type not in DRIVE_TYPES:
        raise SimcoreInputError(
            f"FASTSim file: chassis.drive_type must be FWD, RWD or AWD (got {drive_type!r})"
        )
    axles = DRIVE_TYPES[drive_type]
    wheelbase_m = float(_get(data, "chassis.wheel_base_meters"))
    drive_frac = _get(data, "chassis.drive_axle_weight_frac", required=False)
    if drive_type == "AWD" or drive_frac is None:
        cg_to_front_m, cg_note = 0.5 * wheelbase_m, "half the wheelbase (no axle load split)"
    else:
        # static front load share = b / L; drive_axle_weight_frac is the driven axle's share
        front_share = drive_frac if drive_type == "FWD" else 1.0 - drive_frac
        cg_to_front_m = (1.0 - front_share) * wheelbase_m
        cg_note = f"from drive_axle_weight_frac {drive_frac:g} on the {axles[0]} axle"
    num_wheels = _get(data, "chassis.num_wheels", int, required=False) or 4
    wheel_j = float(_get(data, "chassis.wheel_inertia_kilogram_square_meters"))

    peak_power_w = float(_get(data, "pt_type.BEV.em.pwr_out_max_watts"))
    frac, eta = _curve_1d(
        _get(em, "eff_interp_achieved", dict), "pt_type.BEV.em.eff_interp_achieved"
    )
    if frac[0] != 0.0:
        raise SimcoreInputError(
            "FASTSim file: pt_type.BEV.em.eff_interp_achieved must start at zero power"
        )
    trans_eff = _get(data, "pt_type.BEV.transmission.eff_interp", required=False)
    if trans_eff is None:
        trans_eff = 1.0
    if isinstance(trans_eff, dict) and "Constant" in trans_eff:
        trans_eff = trans_eff["Constant"]
    if isinstance(trans_eff, bool) or not isinstance(trans_eff, (int, float)):
        raise SimcoreInputError(
            "FASTSim file: pt_type.BEV.transmission.eff_interp must be a constant efficiency"
        )

    capacity_kwh = float(_get(data, "pt_type.BEV.res.energy_capacity_joules")) / J_PER_KWH
    res_power_kw = float(_get(data, "pt_type.BEV.res.pwr_out_max_watts")) / 1e3
    soc_min = float(_get(data, "pt_type.BEV.res.min_soc", required=False) or 0.0)
    soc_max = float(_get(data, "pt_type.BEV.res.max_soc", required=False) or 1.0)
    soc0 = _get(data, "pt_type.BEV.res.state.soc", required=False)
    soc0 = 0.5 if soc0 is None else float(soc0)
    cell_temp_k = _get(
        data, "pt_type.BEV.res.thrml.RESLumpedThermal.state.temperature_kelvin", required=False
    )
    cell_temp_c = DEFAULT_CELL_TEMPERATURE_C if cell_temp_k is None else cell_temp_k - 273.15
    res_eta, res_eta_note = _battery_efficiency(res, cell_temp_c)
    # loss at 1 C = P (1/eta - 1) = I^2 R with I = P / V: R = (1/eta - 1) V^2 / P
    p_1c_w = RESISTANCE_C_RATE * capacity_kwh * 1e3
    resistance_ohm = (1.0 / res_eta - 1.0) * DEFAULT_NOMINAL_VOLTAGE_V**2 / p_1c_w

    unit_power_w = peak_power_w / len(axles)
    unit_torque_nm = unit_power_w / (GENERIC_BASE_SPEED_RPM * RPM_TO_RADPS)
    loss_map = _loss_map(frac, eta, unit_power_w, unit_torque_nm)
    # FASTSim 3.1 reads the machine's curve at the signed output-power fraction, and the curve
    # starts at zero: every generated watt gets the curve's first efficiency. Carried over as a
    # constant generating efficiency (electrical out / mechanical in), written as the loss
    # (1 - eta0) |T w|, which bilinear interpolation over the corners of the map holds exactly.
    s_max, t_max = loss_map["speed_rpm"][-1], loss_map["torque_nm"][-1]
    corner_loss_w = (1.0 - float(eta[0])) * s_max * RPM_TO_RADPS * t_max
    regen_map = {
        "kind": "loss_map",
        "speed_rpm": [0.0, s_max],
        "torque_nm": [0.0, t_max],
        "loss_w": [[0.0, 0.0], [0.0, round(corner_loss_w, 6)]],
    }
    units = [
        {
            "axle": axle,
            "name": f"FASTSim electric machine{' (half)' if len(axles) > 1 else ''}",
            "peak_power_kw": unit_power_w / 1e3,
            "peak_torque_nm": round(unit_torque_nm, 6),
            "max_speed_rpm": GENERIC_MAX_SPEED_RPM,
            "gear_ratio": GENERIC_GEAR_RATIO,
            "gearbox_efficiency": float(trans_eff),
            "gearbox_loss_coefficient": 0.0,
            "rotor_inertia_kg_m2": 0.0,
            "loss_model": loss_map,
            "regen_loss_model": regen_map,
            "notes": {
                "peak_power_kw": "em.pwr_out_max_watts"
                + (", split evenly between the axles (AWD)" if len(axles) > 1 else ""),
                "loss_model": "em.eff_interp_achieved (efficiency vs output-power fraction) as "
                "a loss map P (1/eta - 1) over speed x torque, motoring",
                "regen_loss_model": "em.eff_interp_achieved at zero power fraction, constant: "
                "FASTSim 3.1 reads its curve at the signed power fraction and clamps regen to "
                "the first point",
                "gearbox_efficiency": "transmission.eff_interp; FASTSim has no spin loss",
                "peak_torque_nm": "not in FASTSim: simcore generic, P_peak / 4500 rpm",
                "gear_ratio": "not in FASTSim: simcore generic 9.0",
                "max_speed_rpm": "not in FASTSim: simcore generic 16000 rpm",
                "rotor_inertia_kg_m2": "FASTSim models no rotor inertia",
            },
        }
        for axle in axles
    ]
    document = {
        "schema": SCHEMA_ID,
        "name": name,
        "notes": {
            "source": f"FASTSim 3 vehicle file{f' {source}' if source else ''}: {name!r}",
            "fastsim_version": str(data.get("min_fastsim_version") or "3"),
            "mapping": "simcore.fastsim_import; docs/fastsim-import.md",
            "not_imported": "HVAC, cabin and battery thermal models; FASTSim's component "
            "masses (the vehicle mass is used as given)",
        },
        "body": {
            "mass_kg": float(mass_kg),
            "wheelbase_m": wheelbase_m,
            "cg_to_front_axle_m": round(cg_to_front_m, 6),
            "cg_height_m": float(_get(data, "chassis.cg_height_meters")),
            "tyre_rolling_radius_m": float(_get(data, "chassis.wheel_radius_meters")),
            "drag_coefficient": float(_get(data, "chassis.drag_coef")),
            "frontal_area_m2": float(_get(data, "chassis.frontal_area_square_meters")),
            "rolling_resistance_coefficient": float(_get(data, "chassis.wheel_rr_coef")),
            "tyre_friction_coefficient": float(_get(data, "chassis.wheel_fric_coef")),
            "wheel_inertia_kg_m2": wheel_j * num_wheels / 4.0,
            "notes": {
                "mass_kg": "mass_kilograms",
                "cg_to_front_axle_m": cg_note,
                "wheel_inertia_kg_m2": f"{num_wheels} wheels x "
                "chassis.wheel_inertia_kilogram_square_meters, as the 4 wheels simcore models",
                "rolling_resistance_coefficient": "chassis.wheel_rr_coef (constant)",
            },
        },
        "battery": {
            "capacity_kwh": capacity_kwh,
            "nominal_voltage_v": DEFAULT_NOMINAL_VOLTAGE_V,
            "initial_soc": soc0,
            "soc_min": soc_min,
            "soc_max": soc_max,
            "internal_resistance_ohm": round(resistance_ohm, 6),
            "max_discharge_power_kw": res_power_kw,
            "max_charge_power_kw": res_power_kw,
            "auxiliary_load_w": float(_get(data, "pwr_aux_base_watts")),
            "notes": {
                "capacity_kwh": "res.energy_capacity_joules",
                "max_discharge_power_kw": "res.pwr_out_max_watts",
                "max_charge_power_kw": "res.pwr_out_max_watts (FASTSim's charge limit too)",
                "nominal_voltage_v": "not in FASTSim: simcore default 350 V",
                "internal_resistance_ohm": f"from the battery efficiency {res_eta:.5f} "
                f"({res_eta_note}) at 350 V; it changes the current and voltage, not the "
                "terminal energy",
                "auxiliary_load_w": "pwr_aux_base_watts (HVAC not imported)",
                "charger_efficiency": "not in the FASTSim vehicle: simcore default 0.90",
            },
        },
        "drive_units": units,
        "controller": {
            "strategy": "FR",
            "regen": True,
            "regen_speed_derate": {"zero_below_mps": 0.0, "full_above_mps": REGEN_FULL_ABOVE_MPS},
            "notes": "FASTSim regenerates down to standstill: the regen speed derate is a "
            "0.1 m/s ramp"
            + (
                "; AWD: a 50/50 fixed ratio keeps both halves at FASTSim's operating point"
                if len(axles) > 1
                else ""
            ),
        },
        "environment": {
            "ambient_temperature_k": FASTSIM_AIR_TEMPERATURE_K,
            "air_pressure_pa": round(FASTSIM_AIR_PRESSURE_PA, 1),
            "wind_speed_mps": 0.0,
            "grade": 0.0,
            "notes": "FASTSim's standard air (22 C, 180 m: its standard-atmosphere pressure), "
            f"rho {FASTSIM_AIR_PRESSURE_PA / (GAS_CONSTANT_AIR_J_PER_KG_K * 295.15):.4f} kg/m^3",
        },
    }
    if len(axles) > 1:
        document["controller"]["fr_rear_share"] = 0.5
    parse_spec(document)  # the mapping must give a valid document
    return document


def parse_fastsim_yaml(text: str, source: str = "") -> dict:
    """The vehicle-spec/1 document of FASTSim 3 vehicle YAML text (see
    :func:`import_fastsim_vehicle`)."""
    import yaml  # PyYAML (installed with drf-spectacular); imported here, only importers need it

    try:
        data = yaml.safe_load(text)
    except yaml.YAMLError as exc:
        mark = getattr(exc, "problem_mark", None)
        where = f" at line {mark.line + 1}" if mark is not None else ""
        raise SimcoreInputError(f"FASTSim file: bad YAML{where}") from None
    return import_fastsim_vehicle(data, source)


def load_fastsim_yaml(path: str | Path) -> dict:
    """Read a FASTSim 3 vehicle YAML file and import it as a vehicle-spec/1 document."""
    path = Path(path)
    try:
        text = path.read_text(encoding="utf-8")
    except FileNotFoundError:
        raise SimcoreInputError(f"{path}: no such file") from None
    except (OSError, UnicodeDecodeError) as exc:
        raise SimcoreInputError(f"{path}: cannot read ({exc.__class__.__name__})") from None
    return parse_fastsim_yaml(text, path.name)

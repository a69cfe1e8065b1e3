"""The vehicle spec file (``"schema": "vehicle-spec/1"``): its fields, defaults and validation.

One document describes one architecture: body, battery, drive units, controller calibration and
the test environment. :func:`parse_spec` checks a document against :data:`SCHEMA` and returns a
:class:`VehicleSpec` with every default filled in; any problem raises :class:`SpecError` naming
the dotted path of the field. The document itself is never changed, so it round-trips unchanged.

Every number carries its unit in its key. A ``notes`` key (string or object) is allowed in every
object and is kept, never interpreted.
"""

from __future__ import annotations

import json
import math
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from .errors import SpecError
from .split import STRATEGIES

SCHEMA_ID = "vehicle-spec/1"
AXLES = ("front", "rear")


@dataclass(frozen=True)
class Field:
    """One key of the schema: its kind, whether it is required, its default and its bounds."""

    kind: str  # number | integer | string | bool | object | list | numbers | matrix | strategy
    default: Any = None
    required: bool = False
    minimum: float | None = None
    maximum: float | None = None
    exclusive_minimum: bool = False
    exclusive_maximum: bool = False
    choices: tuple = ()
    children: dict | None = None  # for object, and for list items
    doc: str = ""


def num(default=None, *, required=False, gt=None, ge=None, lt=None, le=None, doc=""):
    """A number field: ``gt``/``ge``/``lt``/``le`` are its bounds."""
    lo, lo_ex = (gt, True) if gt is not None else (ge, False)
    hi, hi_ex = (lt, True) if lt is not None else (le, False)
    return Field("number", default, required, lo, hi, lo_ex, hi_ex, doc=doc)


def obj(children: dict, *, required=False, doc=""):
    return Field("object", None, required, children=children, doc=doc)


# Thermal model of one drive unit (lumped): C dT/dt = P_loss - (T - T_amb) / R.
THERMAL = {
    "thermal_capacity_j_per_k": num(12000.0, gt=0, doc="lumped heat capacity of motor + inverter"),
    "thermal_resistance_k_per_w": num(0.02, gt=0, doc="to coolant/ambient"),
    "initial_temperature_k": num(None, gt=0, doc="defaults to the ambient temperature"),
    "derate_start_k": num(403.15, gt=0, doc="K_th = 1 below this temperature"),
    "derate_end_k": num(433.15, gt=0, doc="K_th falls linearly to 0 at this temperature"),
}

LOSS_MODEL_KINDS = ("coefficients", "efficiency_map", "loss_map")
# What a unit loses while it makes no torque (docs/model.md section 2.1).
IDLE_MODES = ("drag", "off", "disconnect")
DISCONNECT = {
    "torque_threshold_nm": num(
        2.0, ge=0, doc="motor torque below which the clutch opens and the other axle takes it"
    ),
    "engage_delay_s": num(
        0.3, ge=0, le=2, doc="from a torque request to torque at the wheels: synchronise, close"
    ),
    "open_spin_loss_share": num(
        0.3,
        ge=0,
        le=1,
        doc="share of the gearbox spin loss still turning with the wheels while the clutch is "
        "open (output gears, differential, bearings and seals)",
    ),
}
LOSS_MODEL = {
    "kind": Field("string", required=True, choices=LOSS_MODEL_KINDS),
    # Larminie & Lowry: P_loss = kc T^2 + ki w + kw w^3 + c_w  (T in N m, w in rad/s)
    "kc": num(None, ge=0, doc="copper-loss coefficient, W/(N m)^2"),
    "ki": num(None, ge=0, doc="iron-loss coefficient, W/(rad/s)"),
    "kw": num(None, ge=0, doc="windage coefficient, W/(rad/s)^3"),
    "c_w": num(None, ge=0, doc="constant (inverter) loss, W"),
    # maps: grid over motor speed x |motor torque|, same map motoring and generating
    "speed_rpm": Field("numbers", doc="map speed breakpoints, rpm, strictly increasing, >= 0"),
    "torque_nm": Field("numbers", doc="map torque breakpoints, N m, strictly increasing, >= 0"),
    "efficiency": Field("matrix", doc="rows per speed, columns per torque, each in (0, 1]"),
    "loss_w": Field("matrix", doc="rows per speed, columns per torque, each >= 0"),
}

DRIVE_UNIT = {
    "axle": Field("string", required=True, choices=AXLES),
    "name": Field("string", "generic"),
    "maker": Field("string", ""),
    "peak_power_kw": num(required=True, gt=0),
    "rated_voltage_v": num(
        None,
        gt=0,
        doc="bus voltage of the peak-power rating: above base speed, power scales with the bus "
        "voltage below this (field weakening)",
    ),
    "inverter_max_current_a": num(
        None, gt=0, doc="inverter DC current limit: electrical power <= bus voltage x this"
    ),
    "peak_torque_nm": num(None, gt=0, doc="T_cap; generic unit: P_peak / generic base speed"),
    "max_speed_rpm": num(None, gt=0, doc="motor speed limit; generic: 16000 rpm"),
    "gear_ratio": num(None, gt=0, doc="single-speed reduction G; generic: 9.0"),
    "gearbox_efficiency": num(0.97, gt=0, le=1, doc="gamma"),
    "gearbox_loss_coefficient": num(
        0.001, ge=0, lt=1, doc="phi: spin loss torque as a share of T_cap (oil churning, bearings)"
    ),
    "rotor_inertia_kg_m2": num(None, ge=0, doc="generic: scaled with peak torque"),
    "regen_peak_torque_nm": num(None, gt=0, doc="generating envelope; symmetric if absent"),
    "regen_peak_power_kw": num(None, gt=0, doc="generating envelope; symmetric if absent"),
    "torque_speed_envelope": obj(
        {
            "speed_rpm": Field("numbers", required=True),
            "torque_nm": Field("numbers", required=True),
        },
        doc="tabulated max motor torque vs speed, replacing min(T_cap, P/w)",
    ),
    "loss_model": obj(LOSS_MODEL, doc="generic: coefficients scaled from the reference unit"),
    "regen_loss_model": obj(
        LOSS_MODEL,
        doc="loss when generating, where it differs (an efficiency map here is electrical out "
        "/ mechanical in); absent: loss_model serves both directions",
    ),
    "thermal": obj(THERMAL),
    "idle": Field(
        "string",
        "drag",
        choices=IDLE_MODES,
        doc="loss at zero torque: drag pays the no-load loss (PM, no disconnect); off pays no "
        "motor-inverter loss (induction or wound rotor, inverter off; efficiency-map "
        "semantics); disconnect opens a clutch",
    ),
    "disconnect": obj(DISCONNECT, doc="the clutch of an idle 'disconnect' unit"),
}

DISC_BRAKE = {
    "pad_friction_coefficient": num(0.4, gt=0, le=1.5),
    "max_pressure_pa": num(required=True, gt=0),
    "piston_diameter_m": num(required=True, gt=0, doc="B_a"),
    "effective_radius_m": num(required=True, gt=0, doc="R_m"),
    "pads_per_axle": Field("integer", 4, minimum=1),
}

BODY = {
    "mass_kg": num(required=True, gt=0, doc="test mass (with EPA road load: the test weight)"),
    "wheelbase_m": num(3.094, gt=0),
    "cg_to_front_axle_m": num(None, gt=0, doc="a; default half the wheelbase"),
    "cg_height_m": num(0.6, ge=0),
    "tyre_rolling_radius_m": num(0.376, gt=0),
    "drag_coefficient": num(None, gt=0, lt=3),
    "frontal_area_m2": num(None, gt=0, lt=20),
    "pitch_moment_coefficient": num(0.0, doc="C_m; M_pitch = 1/2 rho C_m A L v^2"),
    "rolling_resistance_coefficient": num(None, ge=0, lt=1),
    "rolling_resistance": obj(
        {
            "a": num(required=True, ge=0, lt=1, doc="A_r"),
            "b_s_per_m": num(0.0, ge=0, doc="B_r"),
            "c_s2_per_m2": num(0.0, ge=0, doc="C_r"),
            "load_exponent": num(1.0, gt=0, doc="beta"),
            "pressure_exponent": num(0.0, doc="alpha"),
            "tyre_pressure_kpa": num(250.0, gt=0, doc="p"),
        },
        doc="R_e (A_r + B_r|v| + C_r v^2) F_z^beta p^alpha tanh(4v), per axle",
    ),
    "road_load": obj(
        {
            "epa_A_lbf": num(required=True, ge=0),
            "epa_B_lbf_per_mph": num(required=True),
            "epa_C_lbf_per_mph2": num(required=True, ge=0),
        },
        doc="EPA coast-down targets, replacing drag and rolling resistance",
    ),
    "tyre_friction_coefficient": num(1.0, gt=0, le=2, doc="peak mu, dry asphalt"),
    "wheel_inertia_kg_m2": num(1.2, ge=0, doc="per wheel, tyre + wheel + hub + disc"),
    "brakes": obj(
        {
            "front_share": num(0.65, ge=0, le=1, doc="friction brake-force distribution"),
            "max_deceleration_g": num(1.1, gt=0, le=2, doc="capacity of the friction brakes"),
            "build_up_time_s": num(0.2, ge=0, lt=5, doc="pedal-to-full-pressure ramp"),
            "abs_slip_utilisation": num(0.9, gt=0, le=1, doc="share of peak mu held by ABS"),
            "front_disc": obj(DISC_BRAKE),
            "rear_disc": obj(DISC_BRAKE),
        }
    ),
}

BATTERY = {
    "capacity_kwh": num(102.0, gt=0),
    "nominal_voltage_v": num(350.0, gt=0),
    "initial_soc": num(0.5, ge=0, le=1),
    "soc_min": num(0.02, ge=0, le=1),
    "soc_max": num(1.0, ge=0, le=1),
    "internal_resistance_ohm": num(0.05, ge=0),
    "ocv_table": obj(
        {"soc": Field("numbers", required=True), "voltage_v": Field("numbers", required=True)},
        doc="open-circuit voltage vs SoC; default: an NMC curve scaled to the nominal voltage",
    ),
    "max_discharge_power_kw": num(360.0, gt=0),
    "max_charge_power_kw": num(190.0, gt=0),
    "max_discharge_current_a": num(1100.0, gt=0),
    "max_charge_current_a": num(550.0, gt=0),
    "min_voltage_v": num(None, gt=0, doc="default 0.8 x nominal"),
    "max_voltage_v": num(None, gt=0, doc="default 1.2 x nominal"),
    "auxiliary_load_w": num(300.0, ge=0, doc="12 V and accessory load, HVAC off"),
    "charger_efficiency": num(0.90, gt=0, le=1, doc="AC wall to DC battery, for MPGe"),
}

CURVE = {"x": Field("numbers", required=True), "y": Field("numbers", required=True)}

CONTROLLER = {
    "strategy": Field("strategy", "FR", choices=STRATEGIES),
    "regen": Field("bool", True),
    "fr_rear_share": num(None, ge=0, le=1, doc="FR: rear share; default T_cap,r/(T_cap,f+T_cap,r)"),
    "po_lambda": num(
        0.02,
        ge=0,
        doc="PO penalty: W of penalty per W of change of a unit's electrical power between steps",
    ),
    "pedal_exponent": num(1.0, gt=0, doc="request = pedal^n x available total axle torque"),
    "regen_soc_derate": obj(
        {"full_below_soc": num(0.90, ge=0, le=1), "zero_at_soc": num(0.98, ge=0, le=1)}
    ),
    "regen_speed_derate": obj({"zero_below_mps": num(0.5, ge=0), "full_above_mps": num(2.5, ge=0)}),
    "reallocation_safety_factor": num(1.0, gt=0, le=1),
    "driver": obj(
        {
            "kp_n_per_mps": num(
                None, ge=0, doc="proportional gain; default m_eff / dt: the error closes in a step"
            ),
            "ki_n_per_m": num(0.0, ge=0, doc="integral gain on the speed error"),
        },
    ),
}

ENVIRONMENT = {
    "ambient_temperature_k": num(298.0, gt=0),
    "air_pressure_pa": num(101325.0, gt=0),
    "wind_speed_mps": num(0.0, doc="head wind positive"),
    "grade": num(0.0, gt=-1, lt=1, doc="rise/run, used where the cycle has none"),
}

SCHEMA = {
    "schema": Field("string", required=True, choices=(SCHEMA_ID,)),
    "name": Field("string", required=True),
    "body": obj(BODY, required=True),
    "battery": obj(BATTERY),
    "drive_units": Field("list", required=True, children=DRIVE_UNIT),
    "controller": obj(CONTROLLER),
    "environment": obj(ENVIRONMENT),
}


# ---------------------------------------------------------------------------------------------
# Validation


def _check_number(path: str, value: Any, f: Field) -> float:
    if isinstance(value, bool) or not isinstance(value, (int, float)):
        raise SpecError(path, f"must be a number (got {json.dumps(value)})")
    value = float(value)
    if not math.isfinite(value):
        raise SpecError(path, "must be finite")
    if f.minimum is not None:
        if f.exclusive_minimum and value <= f.minimum:
            raise SpecError(path, f"must be > {f.minimum:g} (got {value:g})")
        if not f.exclusive_minimum and value < f.minimum:
            raise SpecError(path, f"must be >= {f.minimum:g} (got {value:g})")
    if f.maximum is not None:
        if f.exclusive_maximum and value >= f.maximum:
            raise SpecError(path, f"must be < {f.maximum:g} (got {value:g})")
        if not f.exclusive_maximum and value > f.maximum:
            raise SpecError(path, f"must be <= {f.maximum:g} (got {value:g})")
    return value


def _check_numbers(path: str, value: Any) -> list[float]:
    if not isinstance(value, list) or not value:
        raise SpecError(path, "must be a non-empty list of numbers")
    return [_check_number(f"{path}[{i}]", v, num()) for i, v in enumerate(value)]


def _check_value(path: str, value: Any, f: Field) -> Any:
    if f.kind == "number":
        return _check_number(path, value, f)
    if f.kind == "integer":
        if isinstance(value, bool) or not isinstance(value, int):
            raise SpecError(path, f"must be an integer (got {json.dumps(value)})")
        if f.minimum is not None and value < f.minimum:
            raise SpecError(path, f"must be >= {f.minimum:g} (got {value})")
        return value
    if f.kind in ("string", "strategy"):
        if not isinstance(value, str):
            raise SpecError(path, f"must be a string (got {json.dumps(value)})")
        if f.kind == "strategy":
            value = value.upper()
        if f.choices and value not in f.choices:
            raise SpecError(path, f"must be one of {', '.join(f.choices)} (got {value!r})")
        return value
    if f.kind == "bool":
        if not isinstance(value, bool):
            raise SpecError(path, f"must be true or false (got {json.dumps(value)})")
        return value
    if f.kind == "numbers":
        return _check_numbers(path, value)
    if f.kind == "matrix":
        if not isinstance(value, list) or not value:
            raise SpecError(path, "must be a non-empty list of rows")
        return [_check_numbers(f"{path}[{i}]", row) for i, row in enumerate(value)]
    if f.kind == "object":
        return _check_object(path, value, f.children)
    if f.kind == "list":
        if not isinstance(value, list) or not value:
            raise SpecError(path, "must be a non-empty list")
        return [_check_object(f"{path}[{i}]", item, f.children) for i, item in enumerate(value)]
    raise AssertionError(f.kind)


def _check_object(path: str, value: Any, children: dict) -> dict:
    """Check one object; return it with defaults filled in (``None`` for absent optional keys)."""
    if not isinstance(value, dict):
        raise SpecError(path, "must be an object")
    for key in value:
        if key != "notes" and key not in children:
            raise SpecError(_join(path, key), "unknown key")
    if "notes" in value and not isinstance(value["notes"], (str, dict)):
        raise SpecError(_join(path, "notes"), "must be a string or an object")
    out: dict[str, Any] = {}
    for key, f in children.items():
        sub = _join(path, key)
        if key in value and value[key] is not None:
            out[key] = _check_value(sub, value[key], f)
        elif f.required:
            raise SpecError(sub, "is required")
        elif f.kind == "object" and not any(c.required for c in f.children.values()):
            out[key] = None if key in _OPTIONAL_BLOCKS else _check_object(sub, {}, f.children)
        else:
            out[key] = f.default
    return out


# Objects that are absent unless given (their presence changes the model).
_OPTIONAL_BLOCKS = {
    "front_disc",
    "rear_disc",
    "torque_speed_envelope",
    "loss_model",
    "regen_loss_model",
    "ocv_table",
}


def _join(path: str, key: str) -> str:
    return f"{path}.{key}" if path else key


# ---------------------------------------------------------------------------------------------
# Parsed spec


@dataclass(frozen=True)
class VehicleSpec:
    """A validated vehicle spec: ``document`` as given, ``values`` with every default filled."""

    document: dict
    values: dict = field(repr=False)

    @property
    def name(self) -> str:
        return self.values["name"]

    @property
    def body(self) -> dict:
        return self.values["body"]

    @property
    def battery(self) -> dict:
        return self.values["battery"]

    @property
    def drive_units(self) -> list[dict]:
        return self.values["drive_units"]

    @property
    def controller(self) -> dict:
        return self.values["controller"]

    @property
    def environment(self) -> dict:
        return self.values["environment"]


def parse_spec(document: Any) -> VehicleSpec:
    """Validate a vehicle-spec/1 document; raise :class:`SpecError` naming the field at fault."""
    if not isinstance(document, dict):
        raise SpecError("", "a vehicle spec must be a JSON object")
    if "schema" in document and document["schema"] != SCHEMA_ID:
        raise SpecError("schema", f"must be {SCHEMA_ID!r} (got {json.dumps(document['schema'])})")
    _check_text("", document)
    values = _check_object("", document, SCHEMA)
    _check_consistency(values)
    return VehicleSpec(document=document, values=values)


def _check_text(path: str, value: Any) -> None:
    """Refuse a NUL character (U+0000) in any key or string of the document: it carries nothing
    a spec needs, and a document holding one cannot be stored (PostgreSQL's jsonb refuses it)."""
    if isinstance(value, str):
        if "\x00" in value:
            raise SpecError(path, "must not contain a NUL character (U+0000)")
    elif isinstance(value, dict):
        for key, item in value.items():
            if isinstance(key, str) and "\x00" in key:
                raise SpecError(path, "a key must not contain a NUL character (U+0000)")
            _check_text(_join(path, str(key)), item)
    elif isinstance(value, list):
        for index, item in enumerate(value):
            _check_text(f"{path}[{index}]", item)


def load_spec(path: str | Path) -> VehicleSpec:
    """Read and validate a spec file; a missing file or bad JSON raises :class:`SpecError`."""
    path = Path(path)
    try:
        text = path.read_text(encoding="utf-8")
    except FileNotFoundError:
        raise SpecError("", f"{path}: no such file") from None
    except (OSError, UnicodeDecodeError) as exc:
        raise SpecError("", f"{path}: cannot read ({exc.__class__.__name__})") from None
    try:
        document = json.loads(text)
    except json.JSONDecodeError as exc:
        where = f"line {exc.lineno} column {exc.colno}"
        raise SpecError("", f"{path}: bad JSON at {where}: {exc.msg}") from None
    return parse_spec(document)


def _check_consistency(v: dict) -> None:
    body = v["body"]
    if body["road_load"] is None:
        for key in ("drag_coefficient", "frontal_area_m2"):
            if body[key] is None:
                raise SpecError(f"body.{key}", "is required unless body.road_load is given")
        if body["rolling_resistance_coefficient"] is None and body["rolling_resistance"] is None:
            raise SpecError(
                "body.rolling_resistance_coefficient",
                "is required unless body.road_load or body.rolling_resistance is given",
            )
    a = body["cg_to_front_axle_m"]
    if a is not None and a >= body["wheelbase_m"]:
        raise SpecError("body.cg_to_front_axle_m", "must be less than body.wheelbase_m")

    bat = v["battery"]
    if bat["soc_min"] >= bat["soc_max"]:
        raise SpecError("battery.soc_min", "must be less than battery.soc_max")
    if not bat["soc_min"] <= bat["initial_soc"] <= bat["soc_max"]:
        raise SpecError("battery.initial_soc", "must lie within [soc_min, soc_max]")
    if bat["ocv_table"] is not None:
        t = bat["ocv_table"]
        _check_curve(
            "battery.ocv_table", t["soc"], t["voltage_v"], x_name="soc", y_name="voltage_v"
        )

    seen = set()
    for i, du in enumerate(v["drive_units"]):
        path = f"drive_units[{i}]"
        if du["axle"] in seen:
            raise SpecError(f"{path}.axle", f"a second drive unit on the {du['axle']} axle")
        seen.add(du["axle"])
        th = du["thermal"]
        if th["derate_end_k"] <= th["derate_start_k"]:
            raise SpecError(f"{path}.thermal.derate_end_k", "must exceed derate_start_k")
        env = du["torque_speed_envelope"]
        if env is not None:
            _check_curve(
                f"{path}.torque_speed_envelope",
                env["speed_rpm"],
                env["torque_nm"],
                x_name="speed_rpm",
                y_name="torque_nm",
            )
        for key in ("loss_model", "regen_loss_model"):
            if du[key] is not None:
                _check_loss_model(f"{path}.{key}", du[key])

    ctl = v["controller"]
    d = ctl["regen_soc_derate"]
    if d["zero_at_soc"] <= d["full_below_soc"]:
        raise SpecError("controller.regen_soc_derate.zero_at_soc", "must exceed full_below_soc")
    d = ctl["regen_speed_derate"]
    if d["full_above_mps"] <= d["zero_below_mps"]:
        raise SpecError(
            "controller.regen_speed_derate.full_above_mps", "must exceed zero_below_mps"
        )


def _check_curve(path: str, x: list, y: list, *, x_name: str, y_name: str) -> None:
    if len(x) != len(y):
        raise SpecError(f"{path}.{y_name}", f"must have as many values as {x_name}")
    if any(b <= a for a, b in zip(x, x[1:])):
        raise SpecError(f"{path}.{x_name}", "must be strictly increasing")
    if any(val < 0 for val in y):
        raise SpecError(f"{path}.{y_name}", "must be >= 0")


def _check_loss_model(path: str, lm: dict) -> None:
    if lm["kind"] == "coefficients":
        for key in ("kc", "ki", "kw", "c_w"):
            if lm[key] is None:
                raise SpecError(f"{path}.{key}", "is required for kind 'coefficients'")
        return
    table = "efficiency" if lm["kind"] == "efficiency_map" else "loss_w"
    for key in ("speed_rpm", "torque_nm", table):
        if lm[key] is None:
            raise SpecError(f"{path}.{key}", f"is required for kind {lm['kind']!r}")
    for key in ("speed_rpm", "torque_nm"):
        axis = lm[key]
        if len(axis) < 2 or any(b <= a for a, b in zip(axis, axis[1:])) or axis[0] < 0:
            raise SpecError(f"{path}.{key}", "must be >= 0, strictly increasing, 2 or more values")
    grid = lm[table]
    if len(grid) != len(lm["speed_rpm"]):
        raise SpecError(f"{path}.{table}", "must have one row per speed_rpm value")
    for i, row in enumerate(grid):
        if len(row) != len(lm["torque_nm"]):
            raise SpecError(f"{path}.{table}[{i}]", "must have one value per torque_nm value")
        for j, val in enumerate(row):
            bad = not 0 < val <= 1 if table == "efficiency" else val < 0
            if bad:
                rule = "in (0, 1]" if table == "efficiency" else ">= 0"
                raise SpecError(f"{path}.{table}[{i}][{j}]", f"must be {rule} (got {val:g})")

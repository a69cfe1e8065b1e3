"""Dotted paths to the numbers of a vehicle-spec/1 document, for calibration and sweeps.

A path names one number: ``body.drag_coefficient``, ``battery.auxiliary_load_w``,
``drive_units[rear].loss_model.kc``. A drive unit is addressed by its axle (``[front]``,
``[rear]``) or by its index in the list (``[0]``); paths are reported with the axle.

Only the paths of a whitelist may be fitted or swept (a typo must not silently fit nothing):

- :data:`CALIBRATION_PARAMETERS`: road load (``body.drag_coefficient``, ``body.frontal_area_m2``,
  ``body.rolling_resistance_coefficient``, ``body.road_load.epa_A_lbf``,
  ``body.road_load.epa_B_lbf_per_mph``, ``body.road_load.epa_C_lbf_per_mph2``), ``body.mass_kg``,
  ``battery.auxiliary_load_w``, ``battery.internal_resistance_ohm``, and per drive unit the loss
  coefficients ``loss_model.kc``, ``.ki``, ``.kw``, ``.c_w``, ``gearbox_efficiency`` and
  ``gearbox_loss_coefficient``;
- :data:`SWEEP_PARAMETERS`: those, and per drive unit ``gear_ratio``, ``peak_power_kw``,
  ``peak_torque_nm``, and ``controller.fr_rear_share``, ``controller.po_lambda``,
  ``battery.capacity_kwh``.

Short names (:data:`ALIASES`): ``mass`` -> ``body.mass_kg``, ``fr_ratio`` ->
``controller.fr_rear_share``, ``po_lambda`` -> ``controller.po_lambda``.

Reading a path gives the value the simulation uses: the document's, else the schema default,
else the derived one (a generic unit's scaled loss coefficients, FR's default share). Setting a
loss coefficient of a unit without an explicit loss model writes the whole coefficient model
(the scaled values, with the one changed), so the other three stay what they were. A document is
never modified: :func:`with_values` returns a deep copy.
"""

from __future__ import annotations

import copy
import re
from dataclasses import dataclass

from .errors import SimcoreInputError, SpecError
from .spec import AXLES, parse_spec
from .vehicle import Vehicle

LOSS_COEFFICIENTS = ("kc", "ki", "kw", "c_w")
_UNIT_CALIBRATION = (
    *(f"loss_model.{k}" for k in LOSS_COEFFICIENTS),
    "gearbox_efficiency",
    "gearbox_loss_coefficient",
)
CALIBRATION_PARAMETERS = (
    "body.mass_kg",
    "body.drag_coefficient",
    "body.frontal_area_m2",
    "body.rolling_resistance_coefficient",
    "body.road_load.epa_A_lbf",
    "body.road_load.epa_B_lbf_per_mph",
    "body.road_load.epa_C_lbf_per_mph2",
    "battery.auxiliary_load_w",
    "battery.internal_resistance_ohm",
    *(f"drive_units[*].{p}" for p in _UNIT_CALIBRATION),
)
SWEEP_PARAMETERS = (
    *CALIBRATION_PARAMETERS,
    "drive_units[*].gear_ratio",
    "drive_units[*].peak_power_kw",
    "drive_units[*].peak_torque_nm",
    "controller.fr_rear_share",
    "controller.po_lambda",
    "battery.capacity_kwh",
)
ALIASES = {
    "mass": "body.mass_kg",
    "fr_ratio": "controller.fr_rear_share",
    "po_lambda": "controller.po_lambda",
}

_UNIT_PATH = re.compile(r"^drive_units\[(\w+)\]\.(.+)$")


@dataclass(frozen=True)
class ParameterPath:
    """A resolved path: ``path`` as reported (with the axle), the unit's list index if any."""

    path: str
    keys: tuple[str, ...]  # below the drive unit when ``unit_index`` is set, else from the top
    unit_index: int | None = None
    axle: str | None = None


def resolve(path: str, document: dict, allowed: tuple[str, ...] = SWEEP_PARAMETERS):
    """Check ``path`` against the whitelist and this document; raise naming it if it is bad.

    Parameters
    ----------
    path : str
        A dotted path or an alias.
    document : dict
        The vehicle-spec/1 document the path is to address.
    allowed : tuple of str
        The whitelist (:data:`CALIBRATION_PARAMETERS` or :data:`SWEEP_PARAMETERS`).

    Returns
    -------
    ParameterPath
    """
    if not isinstance(path, str):
        raise SimcoreInputError(f"parameter {path!r}: must be a dotted path string")
    full = ALIASES.get(path, path)
    m = _UNIT_PATH.match(full)
    if m is None:
        if full not in allowed:
            raise SimcoreInputError(
                f"parameter {path!r}: not a parameter that can be set here "
                f"(one of {', '.join(allowed)})"
            )
        return ParameterPath(full, tuple(full.split(".")))
    selector, rest = m.groups()
    if f"drive_units[*].{rest}" not in allowed:
        raise SimcoreInputError(
            f"parameter {path!r}: not a parameter that can be set here "
            f"(one of {', '.join(allowed)})"
        )
    units = document.get("drive_units") if isinstance(document, dict) else None
    if not isinstance(units, list):
        raise SimcoreInputError(f"parameter {path!r}: the document has no drive_units list")
    if selector.isdigit():
        index = int(selector)
        if index >= len(units):
            raise SimcoreInputError(
                f"parameter {path!r}: no drive unit {index} (the document has {len(units)})"
            )
    elif selector in AXLES:
        found = [
            i for i, u in enumerate(units) if isinstance(u, dict) and u.get("axle") == selector
        ]
        if not found:
            raise SimcoreInputError(f"parameter {path!r}: the vehicle has no {selector} drive unit")
        index = found[0]
    else:
        raise SimcoreInputError(
            f"parameter {path!r}: address a drive unit by axle (front, rear) or index"
        )
    axle = units[index].get("axle")
    return ParameterPath(f"drive_units[{axle}].{rest}", tuple(rest.split(".")), index, axle)


def _effective(document: dict, p: ParameterPath) -> float | None:
    """The value the simulation uses at ``p`` (None when the document does not use that term)."""
    try:
        spec = parse_spec(document)
    except SpecError as exc:
        raise SimcoreInputError(f"parameter {p.path!r}: the document is invalid ({exc})") from None
    if p.unit_index is None:
        node = spec.values
        for key in p.keys:
            node = node.get(key) if isinstance(node, dict) else None
        if node is None and p.path == "controller.fr_rear_share":
            return Vehicle(spec).fr_rear_share
        return node
    entry = spec.values["drive_units"][p.unit_index]
    unit = Vehicle(spec).units[entry["axle"]]
    if p.keys[0] == "loss_model":
        if not hasattr(unit.loss, p.keys[1]):
            raise SimcoreInputError(
                f"parameter {p.path!r}: this drive unit has a map loss model, not coefficients"
            )
        return float(getattr(unit.loss, p.keys[1]))
    attr = {"peak_torque_nm": "peak_torque_nm", "gear_ratio": "gear_ratio"}.get(p.keys[0])
    value = entry.get(p.keys[0])
    if value is None and attr is not None:
        return float(getattr(unit, attr))
    return value


def _loss_coefficients(document: dict, p: ParameterPath) -> dict[str, float]:
    """The loss coefficients a drive unit is simulated with (scaled ones for a generic unit)."""
    return {
        k: _effective(document, ParameterPath(p.path, ("loss_model", k), p.unit_index, p.axle))
        for k in LOSS_COEFFICIENTS
    }


def get_value(document: dict, path: str, allowed: tuple[str, ...] = SWEEP_PARAMETERS) -> float:
    """The value the simulation uses for ``path`` in ``document``.

    Raises :class:`SimcoreInputError` naming the path when it is not whitelisted, addresses a
    unit the vehicle does not have, or a term the document does not use (for example
    ``body.drag_coefficient`` when the road load is given by EPA coefficients).
    """
    p = resolve(path, document, allowed)
    value = _effective(document, p)
    if value is None:
        raise SimcoreInputError(f"parameter {p.path!r}: not used by this document")
    return float(value)


def with_values(
    document: dict, values: dict[str, float], allowed: tuple[str, ...] = SWEEP_PARAMETERS
) -> dict:
    """A deep copy of ``document`` with each path set to its value (the input is untouched).

    Parameters
    ----------
    document : dict
        A vehicle-spec/1 document.
    values : dict
        Path (or alias) -> new value.
    allowed : tuple of str
        The whitelist the paths are checked against.

    Returns
    -------
    dict
        The new document; it is not validated here (:func:`simcore.spec.parse_spec` does that,
        naming a value out of bounds).
    """
    out = copy.deepcopy(document)
    for path, value in values.items():
        p = resolve(path, out, allowed)
        if _effective(out, p) is None and not p.path.startswith("controller."):
            raise SimcoreInputError(f"parameter {p.path!r}: not used by this document")
        if p.unit_index is None:
            node = out
            for key in p.keys[:-1]:
                node = node.setdefault(key, {})
        else:
            node = out["drive_units"][p.unit_index]
            if p.keys[0] == "loss_model":
                lm = node.get("loss_model")
                if lm is None:
                    # make the generic unit's scaled coefficients explicit, so only one changes
                    node["loss_model"] = {"kind": "coefficients", **_loss_coefficients(out, p)}
                node = node["loss_model"]
        node[p.keys[-1]] = float(value)
    return out

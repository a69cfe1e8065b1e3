"""A library drive unit as simcore models it: its torque-speed envelope and its motor + inverter
efficiency map (motoring and regenerating quadrants, masked outside the envelope), and the chart
specs of its page (drawn by evstudy/web/static/web/charts.js).

Efficiency at motor speed w and motor torque T, with P_mech = |T w| and P_loss the unit's own
motor-inverter loss there (simcore.driveunit: its loss model, its regen loss model when
generating, its idle setting)::

    motoring      eta = P_mech / (P_mech + P_loss)
    regenerating  eta = (P_mech - P_loss) / P_mech     (electrical out / mechanical in)

A regenerating point whose loss exceeds the mechanical power taken in returns nothing to the
battery: its efficiency shows as 0.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from simcore.driveunit import DriveUnit as UnitModel
from simcore.spec import parse_spec
from simcore.units import RADPS_TO_RPM, RPM_TO_RADPS
from tradestudy.library.models import DriveUnit
from tradestudy.pages import MAX_CHART_POINTS, thin_out
from tradestudy.spec_fields import document_for_fragment

MAP_SPEED_POINTS = 81
MAP_TORQUE_POINTS = 61  # per sign of the torque; zero torque is shared (and has no efficiency)
ENVELOPE_POINTS = 160
EFFICIENCY_CONTOURS = {"start": 60.0, "end": 98.0, "size": 2.0}  # %
LABELLED_CONTOURS = {"start": 80.0, "end": 95.0, "size": 5.0}


def unit_model(part: DriveUnit) -> UnitModel:
    """simcore's model of a library drive unit on its own (a minimal document around it)."""
    document, _ = document_for_fragment("drive_unit", part.to_spec_fragment())
    spec = parse_spec(document)
    return UnitModel(spec.drive_units[0], spec.environment["ambient_temperature_k"])


@dataclass
class EfficiencyMap:
    """The efficiency of a unit over a grid of motor speed (columns) x motor torque (rows).

    ``efficiency`` and ``loss_w`` are NaN outside the envelope (and at zero torque, zero speed,
    where no power flows); negative torque is the regenerating quadrant.
    """

    speed_rpm: np.ndarray
    torque_nm: np.ndarray
    efficiency: np.ndarray
    loss_w: np.ndarray

    @property
    def speed_radps(self) -> np.ndarray:
        return self.speed_rpm * RPM_TO_RADPS


def envelope(unit: UnitModel, points: int = ENVELOPE_POINTS) -> tuple[np.ndarray, ...]:
    """(speed_rpm, motoring limit, regenerating limit as a magnitude) in N m, over the speed
    range, without a bus voltage (the unit's own envelope)."""
    speed = np.linspace(0.0, unit.max_speed_radps * 0.999, points)
    return speed * RADPS_TO_RPM, unit.max_torque_nm(speed), unit.max_regen_torque_nm(speed)


def efficiency(unit: UnitModel, torque_nm, speed_radps) -> tuple[np.ndarray, np.ndarray]:
    """(efficiency, motor-inverter loss in W) at motor torques and speeds (arrays that
    broadcast); NaN where no mechanical power flows."""
    t = np.asarray(torque_nm, float)
    w = np.asarray(speed_radps, float)
    t, w = np.broadcast_arrays(t, w)
    _, loss = unit.electrical_power_w(t, w)
    loss = np.broadcast_to(np.asarray(loss, float), t.shape)
    mech = t * w
    power = np.abs(mech)
    with np.errstate(divide="ignore", invalid="ignore"):
        motoring = power / (power + loss)
        generating = np.maximum(power - loss, 0.0) / power
    eta = np.where(mech >= 0.0, motoring, generating)
    return np.where(power > 0.0, eta, np.nan), np.asarray(loss, float)


def efficiency_map(
    unit: UnitModel,
    speed_points: int = MAP_SPEED_POINTS,
    torque_points: int = MAP_TORQUE_POINTS,
) -> EfficiencyMap:
    """The unit's efficiency over its speed range and both torque signs, masked outside its
    envelope. The torque grid is symmetric about zero, so each regenerating point mirrors a
    motoring one."""
    speed = np.linspace(0.0, unit.max_speed_radps * 0.999, speed_points)
    speed[0] = speed[1] / 4.0  # at standstill no power flows: start just above it
    top = float(max(unit.peak_torque_nm, unit.regen_peak_torque_nm))
    torque = np.linspace(-top, top, 2 * torque_points - 1)
    t, w = torque[:, None], speed[None, :]
    eta, loss = efficiency(unit, t, w)
    # a hair of slack: the envelope's corner points are on the grid
    inside = np.where(
        t >= 0.0,
        t <= unit.max_torque_nm(w) * (1 + 1e-9),
        -t <= unit.max_regen_torque_nm(w) * (1 + 1e-9),
    )
    loss = np.where(inside & np.isfinite(eta), loss, np.nan)
    return EfficiencyMap(speed * RADPS_TO_RPM, torque, np.where(inside, eta, np.nan), loss)


# ---------------------------------------------------------------------------------------------
# Chart specs


def _rounded(values, decimals: int) -> list:
    return [None if not np.isfinite(v) else v for v in np.round(values, decimals).tolist()]


def _envelope_traces(unit: UnitModel, *, legend: bool = True) -> list[dict]:
    rpm, motoring, regen = envelope(unit)
    x = np.round(rpm, 0).tolist()
    line = {"color": "#1d232b", "width": 2}
    return [
        {
            "type": "scatter",
            "mode": "lines",
            "x": x,
            "y": np.round(motoring, 2).tolist(),
            "name": "motoring limit",
            "line": line,
            "showlegend": legend,
        },
        {
            "type": "scatter",
            "mode": "lines",
            "x": x,
            "y": np.round(-regen, 2).tolist(),
            "name": "regen limit",
            "line": {**line, "dash": "dash"},
            "showlegend": legend,
        },
    ]


AXES = {
    "xaxis": {"title": {"text": "motor speed (rpm)"}, "rangemode": "tozero"},
    "yaxis": {"title": {"text": "motor torque (N·m), negative: regen"}, "zeroline": True},
}


def envelope_chart(part: DriveUnit, unit: UnitModel) -> dict:
    """Motoring (positive) and regen (negative) motor torque limits over motor speed."""
    return {
        "id": "chart-envelope",
        "title": "Torque-speed envelope",
        "traces": _envelope_traces(unit),
        "layout": AXES,
    }


def efficiency_chart(part: DriveUnit, unit: UnitModel, points: dict | None = None) -> dict:
    """The efficiency map as a contour (in %), the envelope over it, and a run's operating
    points (``points``: x, y and name of a scatter) when given."""
    grid = efficiency_map(unit)
    x = np.round(grid.speed_rpm, 0).tolist()
    y = np.round(grid.torque_nm, 2).tolist()
    z = [_rounded(row, 2) for row in grid.efficiency * 100.0]
    traces: list[dict] = [
        {
            "type": "contour",
            "x": x,
            "y": y,
            "z": z,
            "contours": EFFICIENCY_CONTOURS,
            "line": {"width": 0.5, "color": "rgba(0, 0, 0, 0.3)"},
            "colorscale": "Viridis",
            "colorbar": {"title": {"text": "η (%)"}, "thickness": 14},
            "hovertemplate": "%{x:.0f} rpm, %{y:.0f} N·m: %{z:.1f} %<extra></extra>",
            "name": "efficiency",
            "showlegend": False,
        },
        {
            # a few labelled lines: labels on every filled level crowd the zero-torque band
            "type": "contour",
            "x": x,
            "y": y,
            "z": z,
            "contours": {**LABELLED_CONTOURS, "coloring": "none", "showlabels": True},
            "line": {"width": 1, "color": "rgba(0, 0, 0, 0.6)"},
            "showscale": False,
            "hoverinfo": "skip",
            "showlegend": False,
        },
        *_envelope_traces(unit),
    ]
    if points:
        traces.append(
            {
                "type": "scattergl" if len(points["x"]) > 2000 else "scatter",
                "mode": "markers",
                "marker": {"size": 4, "color": "#d6336c", "opacity": 0.55},
                "hovertemplate": "%{x:.0f} rpm, %{y:.0f} N·m<extra></extra>",
                **points,
            }
        )
    return {
        "id": "chart-efficiency",
        "title": "Motor + inverter efficiency",
        "traces": traces,
        "layout": AXES,
    }


def operating_points(
    speed_radps: np.ndarray, torque_nm: np.ndarray, limit: int = MAX_CHART_POINTS
) -> tuple[dict, int]:
    """A run's motor operating points as x (rpm) and y (N m) for a scatter, thinned to at most
    about ``limit`` points, leaving out the steps at standstill; and how many steps there were
    with the unit turning or making torque."""
    speed = np.asarray(speed_radps, float)
    torque = np.asarray(torque_nm, float)
    n = min(len(speed), len(torque))
    speed, torque = speed[:n], torque[:n]
    moving = (speed != 0.0) | (torque != 0.0)
    speed, torque = speed[moving], torque[moving]
    step = max(1, -(-len(speed) // limit))
    return {
        "x": thin_out(speed * RADPS_TO_RPM, step),
        "y": thin_out(torque, step),
    }, len(speed)

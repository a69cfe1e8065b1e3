"""A library drive unit's efficiency map: efficiency in (0, 1] inside the envelope and nothing
outside it, the loss at a point what the unit's own loss law gives, regenerating below
motoring where one loss law serves both directions, and a unit's own regen loss model used
when generating."""

from __future__ import annotations

import numpy as np
import pytest

from simcore.units import RPM_TO_RADPS
from tests.tradestudy.jobs.conftest import vehicle_document
from tradestudy.library.charts import (
    efficiency,
    efficiency_chart,
    efficiency_map,
    envelope_chart,
    operating_points,
    unit_model,
)
from tradestudy.models import DriveUnit


def library_unit(document: str = "arch2_aam_rwd", **changes) -> DriveUnit:
    """The first drive unit of a fixture vehicle as a (not saved) library row."""
    fragment = {k: v for k, v in vehicle_document(document)["drive_units"][0].items()}
    del fragment["axle"]
    fragment.update(changes)
    return DriveUnit(**DriveUnit.values_from_fragment(fragment))


def test_it_gives_an_efficiency_in_0_1_inside_the_envelope_and_none_outside():
    unit = unit_model(library_unit())
    grid = efficiency_map(unit)
    torque, speed = grid.torque_nm[:, None], grid.speed_radps[None, :]
    inside = np.where(
        torque >= 0, torque <= unit.max_torque_nm(speed), -torque <= unit.max_regen_torque_nm(speed)
    )
    flowing = inside & (torque != 0)
    assert flowing.sum() > 1000  # the map covers the envelope, not a corner of it
    eta = grid.efficiency
    assert np.all(np.isfinite(eta[flowing]))
    assert np.all(np.isnan(eta[~inside]))
    motoring = flowing & (torque > 0)
    assert np.all((eta[motoring] > 0) & (eta[motoring] <= 1))
    regenerating = flowing & (torque < 0)
    assert np.all((eta[regenerating] >= 0) & (eta[regenerating] <= 1))
    # a regenerating point that returns power has an efficiency above zero
    returns = regenerating & (grid.loss_w < np.abs(torque * speed))
    assert np.all(eta[returns] > 0)
    # the AAM unit's map peaks where published PM traction units do (about 96 %)
    assert 0.94 < np.nanmax(eta) < 0.98


def test_it_takes_the_loss_at_a_point_from_the_units_own_coefficients():
    part = library_unit()
    kc, ki, kw, c_w = (part.loss_model[k] for k in ("kc", "ki", "kw", "c_w"))
    unit = unit_model(part)
    torque, speed = 120.0, 6000 * RPM_TO_RADPS
    eta, loss = efficiency(unit, torque, speed)
    expected_loss = kc * torque**2 + ki * speed + kw * speed**3 + c_w
    assert float(loss) == pytest.approx(expected_loss, rel=1e-12)
    mech = torque * speed
    assert float(eta) == pytest.approx(mech / (mech + expected_loss), rel=1e-12)
    eta_regen, loss_regen = efficiency(unit, -torque, speed)
    assert float(loss_regen) == pytest.approx(expected_loss, rel=1e-12)
    assert float(eta_regen) == pytest.approx((mech - expected_loss) / mech, rel=1e-12)
    # the map's grid points carry the same law
    grid = efficiency_map(unit)
    i, j = 70, 40
    t, w = grid.torque_nm[i], grid.speed_radps[j]
    assert grid.loss_w[i, j] == pytest.approx(kc * t * t + ki * w + kw * w**3 + c_w, rel=1e-12)


def test_it_puts_regen_below_motoring_when_one_loss_law_serves_both():
    grid = efficiency_map(unit_model(library_unit()))
    middle = len(grid.torque_nm) // 2
    assert grid.torque_nm[middle] == 0.0
    motoring = grid.efficiency[middle + 1 :]
    regenerating = grid.efficiency[:middle][::-1]  # the same |torque|, row for row
    both = np.isfinite(motoring) & np.isfinite(regenerating)
    assert both.sum() > 1000
    assert np.all(regenerating[both] < motoring[both])


def test_it_uses_a_regen_loss_model_when_generating():
    # an efficiency map when generating: 0.99 everywhere, better than the motoring losses
    regen = {
        "kind": "efficiency_map",
        "speed_rpm": [0, 25000],
        "torque_nm": [0, 225],
        "efficiency": [[0.99, 0.99], [0.99, 0.99]],
    }
    part = library_unit(regen_loss_model=regen)
    assert part.extra == {"idle": "off", "regen_loss_model": regen}
    unit = unit_model(part)
    torque, speed = 150.0, 8000 * RPM_TO_RADPS
    eta_regen, loss_regen = efficiency(unit, -torque, speed)
    assert float(loss_regen) == pytest.approx(torque * speed * 0.01, rel=1e-9)
    assert float(eta_regen) == pytest.approx(0.99, rel=1e-9)
    eta_motoring, _ = efficiency(unit, torque, speed)
    assert float(eta_regen) > float(eta_motoring)


def test_it_draws_the_generic_units_envelope_from_its_peak_power():
    part = DriveUnit(name="generic", peak_power_kw=150)
    unit = unit_model(part)
    chart = envelope_chart(part, unit)
    motoring, regen = chart["traces"]
    # T_cap = P / generic base speed (4500 rpm), then constant power up to 16000 rpm
    t_cap = 150e3 / (4500 * RPM_TO_RADPS)
    assert max(motoring["y"]) == pytest.approx(t_cap, abs=0.01)
    assert min(regen["y"]) == pytest.approx(-t_cap, abs=0.01)
    at = motoring["x"].index(min(motoring["x"], key=lambda x: abs(x - 12000)))
    assert motoring["y"][at] == pytest.approx(150e3 / (motoring["x"][at] * RPM_TO_RADPS), rel=1e-3)
    assert motoring["x"][-1] < 16000


def test_it_overlays_operating_points_thinned_without_standstill():
    part = library_unit()
    unit = unit_model(part)
    speed = np.concatenate([np.zeros(100), np.linspace(10, 1500, 9900)])
    torque = np.concatenate([np.zeros(100), np.full(9900, 50.0)])
    points, count = operating_points(speed, torque, limit=1000)
    assert count == 9900
    assert 900 <= len(points["x"]) <= 1000
    assert points["x"][0] == pytest.approx(10 / RPM_TO_RADPS, rel=1e-6)
    chart = efficiency_chart(part, unit, {**points, "name": "udds"})
    assert chart["traces"][0]["type"] == "contour"
    assert chart["traces"][-1]["mode"] == "markers" and chart["traces"][-1]["name"] == "udds"

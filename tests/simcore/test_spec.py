"""The vehicle spec file: validation names the offending field; defaults fill the rest."""

import copy
import json

import pytest

from simcore import SpecError, load_spec, parse_spec

from .conftest import REFERENCE_VEHICLES, VEHICLES_DIR

MINIMAL = {
    "schema": "vehicle-spec/1",
    "name": "minimal",
    "body": {
        "mass_kg": 2000,
        "drag_coefficient": 0.3,
        "frontal_area_m2": 2.5,
        "rolling_resistance_coefficient": 0.009,
    },
    "drive_units": [{"axle": "rear", "peak_power_kw": 150}],
}


def _with(path: str, value):
    doc = copy.deepcopy(MINIMAL)
    *parents, last = path.split(".")
    node = doc
    for key in parents:
        node = node[int(key)] if key.isdigit() else node.setdefault(key, {})
    node[int(last) if last.isdigit() else last] = value
    return doc


def _error(doc) -> SpecError:
    with pytest.raises(SpecError) as info:
        parse_spec(doc)
    return info.value


@pytest.mark.parametrize("name", REFERENCE_VEHICLES)
def test_it_accepts_every_reference_vehicle(name):
    spec = load_spec(VEHICLES_DIR / f"{name}.json")
    assert spec.body["mass_kg"] > 0
    assert spec.document == json.loads((VEHICLES_DIR / f"{name}.json").read_text())


def test_it_fills_documented_defaults():
    spec = parse_spec(MINIMAL)
    assert spec.battery["capacity_kwh"] == 102.0
    assert spec.battery["initial_soc"] == 0.5
    assert spec.controller["strategy"] == "FR"
    assert spec.controller["regen"] is True
    assert spec.body["wheelbase_m"] == 3.094
    assert spec.drive_units[0]["gearbox_efficiency"] == 0.97
    assert spec.drive_units[0]["loss_model"] is None  # generic scaled unit


@pytest.mark.parametrize(
    ("path", "value", "field", "words"),
    [
        ("body.mass_kg", -5, "body.mass_kg", "> 0"),
        ("body.mass_kg", "heavy", "body.mass_kg", "number"),
        ("body.mas_kg", 5, "body.mas_kg", "unknown key"),
        ("colour", "red", "colour", "unknown key"),
        ("battery.initial_soc", 1.5, "battery.initial_soc", "<= 1"),
        ("drive_units.0.gear_ratio", 0, "drive_units[0].gear_ratio", "> 0"),
        ("drive_units.0.axle", "middle", "drive_units[0].axle", "front, rear"),
        (
            "drive_units.0.loss_model",
            {"kind": "coefficients", "kc": 0.1},
            "drive_units[0].loss_model.ki",
            "required",
        ),
        ("controller.strategy", "XX", "controller.strategy", "one of"),
        ("controller.regen", "yes", "controller.regen", "true or false"),
        ("schema", "vehicle-spec/2", "schema", "vehicle-spec/1"),
        ("body.cg_to_front_axle_m", 4.0, "body.cg_to_front_axle_m", "wheelbase"),
        ("body.brakes.front_share", 1.2, "body.brakes.front_share", "<= 1"),
    ],
)
def test_it_names_the_bad_field(path, value, field, words):
    err = _error(_with(path, value))
    assert err.field == field
    assert words in str(err)
    assert str(err).startswith(field)


def test_it_requires_a_road_load():
    doc = copy.deepcopy(MINIMAL)
    del doc["body"]["drag_coefficient"]
    assert _error(doc).field == "body.drag_coefficient"
    doc["body"] = {
        "mass_kg": 2268,
        "road_load": {
            "epa_A_lbf": 32.69,
            "epa_B_lbf_per_mph": 0.2393,
            "epa_C_lbf_per_mph2": 0.02023,
        },
    }
    assert parse_spec(doc).body["road_load"]["epa_A_lbf"] == 32.69


def test_it_requires_a_drive_unit_with_axle_and_power():
    assert _error(_with("drive_units", [])).field == "drive_units"
    assert _error(_with("drive_units", [{"axle": "rear"}])).field == "drive_units[0].peak_power_kw"
    two_rear = [{"axle": "rear", "peak_power_kw": 100}, {"axle": "rear", "peak_power_kw": 100}]
    assert _error(_with("drive_units", two_rear)).field == "drive_units[1].axle"


def test_it_keeps_notes_at_any_level():
    doc = _with("body.notes", {"mass_kg": "weighed"})
    doc["notes"] = "top"
    doc["drive_units"][0]["notes"] = "unit"
    spec = parse_spec(doc)
    assert spec.document["body"]["notes"] == {"mass_kg": "weighed"}
    assert _error(_with("body.notes", 5)).field == "body.notes"


def test_it_checks_efficiency_maps():
    lm = {
        "kind": "efficiency_map",
        "speed_rpm": [0, 5000],
        "torque_nm": [0, 100],
        "efficiency": [[0.9, 0.9], [0.9, 1.2]],
    }
    assert (
        _error(_with("drive_units.0.loss_model", lm)).field
        == "drive_units[0].loss_model.efficiency[1][1]"
    )
    lm["efficiency"] = [[0.9, 0.9]]
    assert (
        _error(_with("drive_units.0.loss_model", lm)).field
        == "drive_units[0].loss_model.efficiency"
    )


def test_it_reports_bad_json_and_missing_files(tmp_path):
    bad = tmp_path / "bad.json"
    bad.write_text('{"schema": "vehicle-spec/1",\n "name": }')
    assert "bad JSON at line 2" in str(pytest.raises(SpecError, load_spec, bad).value)
    assert "no such file" in str(pytest.raises(SpecError, load_spec, tmp_path / "none.json").value)

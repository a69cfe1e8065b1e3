"""The scenario format: validation names the bad field or line; the checks mean what they say."""

import copy
import json

import pytest

from simcore.errors import SimcoreInputError
from simcore.scenario import ScenarioError, load_scenario, parse_scenario
from simcore.scenario_run import run_scenario

BASE = {
    "schema": "psc-scenario/1",
    "name": "base",
    "requirements": ["PSC-PM-001"],
    "description": "key on",
    "duration_s": 1.0,
    "inputs": [{"time_s": 0.1, "label": "key_on", "set": {"key_on": True}}],
    "expect": [{"signal": "power_mode", "value": "PROPULSION_ACTIVE", "after": "key_on"}],
}


def doc(**changes):
    d = copy.deepcopy(BASE)
    d.update(changes)
    return d


def expect(*items, **changes):
    return run_scenario(doc(expect=list(items), **changes)).expectations


@pytest.mark.parametrize(
    ("document", "field"),
    [
        (doc(schema="psc-scenario/2"), "schema"),
        (doc(colour="red"), "colour"),
        ({k: v for k, v in BASE.items() if k != "requirements"}, "requirements"),
        (doc(requirements=[]), "requirements"),
        (doc(requirements=["PSC-PM-001", 7]), "requirements[1]"),
        (doc(duration_s=-1), "duration_s"),
        (doc(tick_s=0.05), "tick_s"),  # coarser than the fault reaction step
        (doc(inputs=[{"time_s": 2.0, "set": {}}]), "inputs[0].time_s"),
        (doc(inputs=[{"time_s": 0.5, "set": {}}, {"time_s": 0.2, "set": {}}]), "inputs[1].time_s"),
        (doc(inputs=[{"time_s": 0.1, "set": {"key": True}}]), "inputs[0].set.key"),
        (doc(inputs=[{"time_s": 0.1, "set": {"key_on": 1}}]), "inputs[0].set.key_on"),
        (
            doc(inputs=[{"time_s": 0.1, "set": {"range_request": "L"}}]),
            "inputs[0].set.range_request",
        ),
        (
            doc(inputs=[{"time_s": 0.1, "set": {"vehicle_speed_kph": -3}}]),
            "inputs[0].set.vehicle_speed_mps",
        ),
        (
            doc(inputs=[{"time_s": 0.1, "set": {"hv_bus_contactors_fault": "melted"}}]),
            "inputs[0].set.hv_bus_contactors_fault",
        ),
        (
            doc(
                inputs=[
                    {"time_s": 0.1, "label": "a", "set": {}},
                    {"time_s": 0.2, "label": "a", "set": {}},
                ]
            ),
            "inputs[1].label",
        ),
        (doc(initial={"range_request": "D"}), "initial.range_request"),
        (doc(expect=[]), "expect"),
        (doc(expect=[{"signal": "speed", "value": 1}]), "expect[0].signal"),
        (doc(expect=[{"signal": "power_mode", "value": "ON"}]), "expect[0].value"),
        (doc(expect=[{"signal": "battery_contactors", "value": True}]), "expect[0].value"),
        (doc(expect=[{"signal": "range", "value": "D", "check": "eventually"}]), "expect[0].check"),
        (doc(expect=[{"signal": "range", "value": "D", "within_s": [1, 0]}]), "expect[0].within_s"),
        (
            doc(expect=[{"signal": "range", "value": "D", "within_s": [-1, 0]}]),
            "expect[0].within_s",
        ),
        (doc(expect=[{"signal": "range", "value": "D", "after": "key_of"}]), "expect[0].after"),
        (
            doc(expect=[{"signal": "range", "value": "D", "after": {"signal": "range"}}]),
            "expect[0].after",
        ),
        (doc(expect=[{"signal": "range", "value": "D", "tolerance": -1}]), "expect[0].tolerance"),
        (doc(calibration={"precharge": [0.3, 0.1]}), "calibration.precharge"),
        (doc(calibration={"shift_speed_max_kmh": 3}), "calibration.shift_speed_max_kmh"),
        (doc(plant={"battery_voltage_v": "high"}), "plant.battery_voltage_v"),
    ],
)
def test_a_bad_document_names_the_field(document, field):
    with pytest.raises(ScenarioError) as info:
        parse_scenario(document)
    assert info.value.field == field
    assert "\n" not in str(info.value)
    assert isinstance(info.value, SimcoreInputError)


def test_broken_json_names_the_line(tmp_path):
    path = tmp_path / "broken.json"
    path.write_text('{\n  "schema": "psc-scenario/1",\n  "name": "x"\n  "duration_s": 1\n}\n')
    with pytest.raises(ScenarioError, match=r"broken.json: line 4 column 3"):
        load_scenario(path)
    with pytest.raises(ScenarioError, match="no such file"):
        load_scenario(tmp_path / "missing.json")


def test_a_file_error_names_the_file_and_the_field(tmp_path):
    path = tmp_path / "bad.json"
    path.write_text(json.dumps(doc(duration_s=0)))
    with pytest.raises(ScenarioError, match=r"bad.json: duration_s: must be a number > 0"):
        run_scenario(path)


def test_becomes_checks_the_first_time_the_value_is_taken():
    ok, early, late = expect(
        {
            "signal": "battery_contactors",
            "value": "closed",
            "within_s": [0.0, 0.1],
            "after": "key_on",
        },
        {
            "signal": "battery_contactors",
            "value": "closed",
            "within_s": [0.05, 0.1],
            "after": "key_on",
        },
        {
            "signal": "battery_contactors",
            "value": "closed",
            "within_s": [0.0, 0.01],
            "after": "key_on",
        },
    )
    assert ok["passed"] and ok["observed_s"] == pytest.approx(0.02)
    assert ok["observed_time_s"] == pytest.approx(0.12) and ok["window_s"] == [0.1, 0.2]
    assert not early["passed"] and not late["passed"]
    assert late["message"] == "took the value outside the window"


def test_holds_and_never():
    holds, broken, never, seen = expect(
        {"signal": "range", "value": "P", "check": "holds"},
        {"signal": "power_mode", "value": "OFF", "check": "holds", "within_s": [0.0, 0.5]},
        {"signal": "hv_bus_contactors", "value": "closed", "check": "never", "within_s": [0, 0.2]},
        {"signal": "hv_bus_contactors", "value": "closed", "check": "never"},
    )
    assert holds["passed"] and holds["observed_s"] is None
    assert not broken["passed"] and broken["observed_time_s"] == pytest.approx(0.1)
    assert never["passed"]
    assert not seen["passed"] and seen["observed_time_s"] > 0.2


def test_a_signal_anchor_is_the_first_change_into_the_value():
    (order,) = expect(
        {
            "signal": "hv_bus_contactors",
            "value": "closed",
            "within_s": [0.01, 0.5],
            "after": {"signal": "battery_contactors", "value": "closed"},
        }
    )
    assert order["passed"] and order["anchor_time_s"] == pytest.approx(0.12)
    (missing,) = expect(
        {"signal": "range", "value": "P", "after": {"signal": "range", "value": "D"}}
    )
    assert not missing["passed"] and missing["message"] == "the anchor never occurred"


def test_booleans_and_numbers_do_not_mix():
    (direction,) = expect({"signal": "direction_cmd_front", "value": 0, "check": "holds"})
    assert direction["passed"]
    with pytest.raises(ScenarioError, match="expect.0..value"):
        parse_scenario(doc(expect=[{"signal": "direction_cmd_front", "value": False}]))


def test_the_calibration_and_the_plant_are_parameters():
    slow_precharge = {"precharge_time_constant_s": 0.2}  # 95 % needs 0.6 s > 0.5 s
    result = run_scenario(
        doc(plant=slow_precharge, expect=[{"signal": "fault", "value": "precharge_timeout"}])
    )
    assert result.passed
    longer = doc(
        plant=slow_precharge,
        calibration={"precharge": [0.05, 0.9]},
        expect=[{"signal": "power_mode", "value": "PROPULSION_ACTIVE"}],
    )
    assert run_scenario(longer).passed
    speed = doc(
        calibration={"shift_speed_max_kph": 12},
        inputs=BASE["inputs"]
        + [
            {
                "time_s": 0.6,
                "set": {"vehicle_speed_kph": 10, "brake_pressed": True, "range_request": "D"},
            }
        ],
        expect=[{"signal": "range", "value": "D"}],
    )
    assert run_scenario(speed).passed


def test_the_result_dict_is_json():
    out = run_scenario(BASE).to_dict()
    text = json.dumps(out)
    assert json.loads(text)["passed"] is True
    assert out["scenario"] == "base" and out["requirements"] == ["PSC-PM-001"]
    summary = out["trace_summary"]
    assert summary["ticks"] == 101 and summary["final"]["power_mode"] == "PROPULSION_ACTIVE"
    assert summary["power_mode_transitions"][0] == {
        "time_s": 0.1,
        "from": "OFF",
        "to": "CHECKS",
        "trigger": "key_on",
    }
    assert out["wall_time_s"] > 0

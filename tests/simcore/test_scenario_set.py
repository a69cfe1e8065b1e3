"""The shipped scenario set: every scenario passes, names known requirements, and together they
visit every state and take every transition of both machines."""

import json
from pathlib import Path

import pytest

from simcore import powermode
from simcore.scenario_run import coverage_universe, run_scenario

FIXTURES = Path(__file__).resolve().parents[2] / "fixtures"
SCENARIOS = sorted((FIXTURES / "scenarios").glob("*.json"))
REQUIREMENTS = json.loads((FIXTURES / "requirements" / "psc_requirements.json").read_text())
REQUIREMENT_IDS = {r["identifier"] for r in REQUIREMENTS["requirements"]}


def test_the_set_is_there():
    assert len(SCENARIOS) >= 50


@pytest.mark.parametrize("path", SCENARIOS, ids=lambda p: p.stem)
def test_the_shipped_scenario_passes(path):
    result = run_scenario(path)
    failed = [e for e in result.expectations if not e["passed"]]
    assert result.passed, failed
    assert result.scenario.name == path.stem
    assert set(result.scenario.requirements) <= REQUIREMENT_IDS


def test_every_test_level_requirement_of_power_moding_and_etrs_is_verified_by_a_scenario():
    named = {r for path in SCENARIOS for r in json.loads(path.read_text())["requirements"]}
    wanted = {
        r["identifier"]
        for r in REQUIREMENTS["requirements"]
        if r["identifier"].startswith(("PSC-PM-", "PSC-ETRS-"))
        and r["verification_method"] == "test"
    } | {"PSC-TQ-007"}
    assert wanted <= named, sorted(wanted - named)


def test_the_scenarios_cover_every_state_and_transition():
    universe = coverage_universe()
    seen = {key: set() for key in universe}
    for path in SCENARIOS:
        for key, items in run_scenario(path).coverage.items():
            seen[key].update(items)
    total = sum(len(v) for v in universe.values())
    covered = sum(len(set(universe[k]) & seen[k]) for k in universe)
    for key in universe:
        print(f"{key}: {len(set(universe[key]) & seen[key])}/{len(universe[key])}")
    print(f"PSC scenario coverage: {covered}/{total} = {100 * covered / total:.1f} %")
    for key in universe:
        assert set(universe[key]) <= seen[key], (key, sorted(set(universe[key]) - seen[key]))
    assert covered == total


def test_the_set_catches_a_power_down_in_the_wrong_order(monkeypatch):
    # Opening the battery contactors together with the HV bus contactors must fail scenarios.
    commands = dict(powermode._COMMANDS)
    commands[powermode.PowerMode.HV_BUS_OPENING] = (False, False, False, False)
    monkeypatch.setattr(powermode, "_COMMANDS", commands)
    failing = [p.stem for p in SCENARIOS if not run_scenario(p).passed]
    assert "pm_power_down_nominal" in failing


def test_the_set_catches_an_ignored_isolation_fault(monkeypatch):
    decide = powermode.PowerModeMachine._decide

    def deaf(self, x):
        if self.state is powermode.PowerMode.PROPULSION_ACTIVE and not x.isolation_ok:
            return None
        return decide(self, x)

    monkeypatch.setattr(powermode.PowerModeMachine, "_decide", deaf)
    assert not run_scenario(
        FIXTURES / "scenarios" / "pm_isolation_fault_in_propulsion_active.json"
    ).passed

"""A test case that names a PSC logic scenario is verified by running it: the verdict, the
expectations, the file's SHA-256 and simcore's version are kept, and editing the file or a new
simcore makes the evidence stale."""

import json
import shutil
from pathlib import Path

import pytest
from django.core.exceptions import ValidationError

import simcore
from requirements_db.choices import Verdict, VerificationStatus
from requirements_db.models import Requirement, TestCase, TestLeg, Verification
from requirements_db.scenarios import sha256_of
from requirements_db.status import all_requirement_statuses, requirement_status, staleness
from requirements_db.verification import verify_scenarios, verify_with_scenario

SCENARIOS = Path(__file__).resolve().parents[2] / "fixtures" / "scenarios"


@pytest.fixture
def scenario_dir(tmp_path, settings):
    """A private copy of two shipped scenarios, so a test may edit them."""
    for name in ("pm_power_up_nominal", "pm_isolation_fault_inhibits_power_up"):
        shutil.copy(SCENARIOS / f"{name}.json", tmp_path / f"{name}.json")
    settings.PSC_SCENARIO_DIR = tmp_path
    return tmp_path


@pytest.fixture
def power_up(db, scenario_dir):
    leg = TestLeg.objects.create(identifier="TL-SAFE", name="Safety", kind="systems_safety")
    requirement = Requirement.objects.create(
        identifier="PSC-PM-001", title="Power-up order", text="In order.", category="safety"
    )
    case = TestCase.objects.create(
        identifier="TC-SAFE-001", title="Power-up", leg=leg, scenario="pm_power_up_nominal"
    )
    case.requirements.add(requirement)
    return case


def test_it_stores_the_verdict_the_results_the_hash_and_the_version(power_up, scenario_dir):
    verification = verify_with_scenario(power_up)
    assert verification.verdict == Verdict.PASSED
    assert verification.source == "scenario"
    assert verification.scenario == "pm_power_up_nominal"
    assert verification.scenario_sha256 == sha256_of(scenario_dir / "pm_power_up_nominal.json")
    assert verification.simcore_version == simcore.__version__
    assert verification.results["passed"] is True
    assert verification.results["expectations"][0]["observed_time_s"] is not None
    assert (verification.run, verification.test_log, verification.metric) == (None, None, "")
    assert staleness(verification) == []


def test_it_verifies_the_linked_requirement(power_up):
    requirement = power_up.requirements.get()
    assert requirement_status(requirement).status == VerificationStatus.NOT_VERIFIED
    verify_with_scenario(power_up)
    assert requirement_status(requirement).status == VerificationStatus.VERIFIED


def test_it_fails_the_case_when_an_expectation_fails(power_up, scenario_dir):
    path = scenario_dir / "pm_power_up_nominal.json"
    document = json.loads(path.read_text())
    document["expect"][0]["value"] = "OFF"  # the first expectation can no longer hold
    path.write_text(json.dumps(document))
    verification = verify_with_scenario(power_up)
    assert verification.verdict == Verdict.FAILED
    assert requirement_status(power_up.requirements.get()).status == VerificationStatus.FAILED


def test_it_goes_stale_when_the_scenario_file_changes(power_up, scenario_dir):
    verification = verify_with_scenario(power_up)
    path = scenario_dir / "pm_power_up_nominal.json"
    document = json.loads(path.read_text())
    document["description"] += " (edited)"
    path.write_text(json.dumps(document))
    assert staleness(verification) == ["scenario pm_power_up_nominal changed after the verdict"]
    assert requirement_status(power_up.requirements.get()).status == VerificationStatus.STALE


def test_it_goes_stale_when_the_file_is_gone(power_up, scenario_dir):
    verification = verify_with_scenario(power_up)
    (scenario_dir / "pm_power_up_nominal.json").unlink()
    assert staleness(verification) == ["scenario file pm_power_up_nominal.json is gone"]


def test_it_goes_stale_with_another_simcore_version(power_up, monkeypatch):
    verification = verify_with_scenario(power_up)
    monkeypatch.setattr(simcore, "__version__", "99.0.0")
    reasons = staleness(verification)
    assert len(reasons) == 1 and "simcore changed after the scenario run" in reasons[0]


def test_it_refuses_a_test_case_without_a_scenario(power_up):
    power_up.scenario = ""
    with pytest.raises(ValidationError) as raised:
        verify_with_scenario(power_up)
    assert "scenario" in raised.value.message_dict
    assert Verification.objects.count() == 0


def test_it_refuses_to_name_a_scenario_that_does_not_exist(power_up):
    for name in ("no_such_scenario", "../pm_power_up_nominal", "pm_power_up_nominal.json"):
        power_up.scenario = name
        with pytest.raises(ValidationError) as raised:
            power_up.full_clean()
        assert list(raised.value.message_dict) == ["scenario"]


def test_it_runs_only_outdated_scenarios_a_second_time(power_up, scenario_dir):
    assert len(verify_scenarios()) == 1
    assert verify_scenarios() == []
    path = scenario_dir / "pm_power_up_nominal.json"
    path.write_text(path.read_text() + "\n")
    assert [v.test_case for v in verify_scenarios()] == [power_up]


def test_the_batch_statuses_agree_with_requirement_status(power_up, scenario_dir):
    verify_with_scenario(power_up)
    path = scenario_dir / "pm_power_up_nominal.json"
    path.write_text(path.read_text() + "\n")
    batch = all_requirement_statuses()
    for requirement in Requirement.objects.all():
        single = requirement_status(requirement)
        assert batch[requirement.pk].status == single.status == VerificationStatus.STALE
        assert [c.stale_reasons for c in batch[requirement.pk].cases] == [
            c.stale_reasons for c in single.cases
        ]


def test_the_shipped_test_plan_verifies_every_software_safety_requirement(db, settings):
    from requirements_db.reference_data import load_reference_data

    load_reference_data(Path(settings.BASE_DIR) / "fixtures")
    assert TestCase.objects.get(identifier="TC-SAFE-001").scenario == "pm_power_up_nominal"
    made = verify_scenarios()
    assert made and all(v.verdict == Verdict.PASSED for v in made)
    statuses = all_requirement_statuses()
    for identifier in ("PSC-PM-000", "PSC-ETRS-000", "PSC-PM-005", "PSC-TQ-007"):
        requirement = Requirement.objects.get(identifier=identifier)
        assert statuses[requirement.pk].status == VerificationStatus.VERIFIED, identifier
    # Every software and systems-safety requirement about power moding and range selection
    # is verified, by a scenario or through its children.
    for requirement in Requirement.objects.filter(identifier__regex=r"^PSC-(PM|ETRS)-"):
        assert statuses[requirement.pk].status == VerificationStatus.VERIFIED, requirement

"""The compliance matrix judges each simulated test case on each architecture's own figure:
the shipped IVM-60 requirement is met by architecture 1 and missed by architecture 2 in the
same matrix, with signed margins; a sweep point does not change a cell; a spec change makes the
cell stale (shown, never a pass); no run is "not run"; scenario and validation test cases stay
out, counted."""

from __future__ import annotations

from pathlib import Path

import pytest
from django.conf import settings

from requirements_db.compliance import compliance, margin_to
from requirements_db.models import TestCase
from requirements_db.reference_data import load_reference_data
from tradestudy.jobs import runs as run_jobs
from tradestudy.models import Architecture, Run, Sweep

pytestmark = pytest.mark.django_db


@pytest.fixture
def reference():
    load_reference_data(Path(settings.BASE_DIR) / "fixtures")
    arch1 = Architecture.objects.get(name__startswith="Architecture 1")
    arch2 = Architecture.objects.get(name__startswith="Architecture 2")
    return arch1, arch2


def simulate(architecture: Architecture, test: str = "ivm60") -> Run:
    run = run_jobs.execute_run(run_jobs.queue_run(architecture, test).id)
    assert run.status == "succeeded", run.error
    return run


def matrix_of(*architectures):
    return compliance(TestCase.objects.all(), architectures)


def row(matrix, identifier: str):
    (found,) = [r for r in matrix.rows if r.test_case.identifier == identifier]
    return found


def test_it_judges_psc_perf_001_pass_on_architecture_1_and_fail_on_architecture_2(reference):
    arch1, arch2 = reference
    run1, run2 = simulate(arch1), simulate(arch2)
    matrix = matrix_of(arch1, arch2)

    ivm = row(matrix, "TC-PERF-001")
    assert [r.identifier for r in ivm.requirements] == ["PSC-PERF-001"]
    assert ivm.criterion == "IVM to 60 mph <= 6.5 s"
    one, two = ivm.cells
    assert 5.5 < one.value < 6.5 < two.value < 8.0
    assert (one.status, one.verdict, one.run) == ("passed", "passed", run1)
    assert (two.status, two.verdict, two.run) == ("failed", "failed", run2)
    # positive: meets it with room; for <= the margin is threshold - value
    assert one.margin == pytest.approx(6.5 - one.value) and one.margin > 0
    assert two.margin == pytest.approx(6.5 - two.value) and two.margin < 0
    assert one.margin_pct == pytest.approx(100 * one.margin / 6.5)
    assert one.text == f"{one.value:.2f} s" and one.margin_text.startswith("+")
    assert two.margin_text.startswith(f"{two.margin:.2f} s")

    group = next(g for g in matrix.groups if g.requirement.identifier == "PSC-PERF-001")
    assert [r.test_case.identifier for r in group.rows] == ["TC-PERF-001"]
    first, second = matrix.summaries
    assert (first.passed, first.failed) == (1, 0) and (second.passed, second.failed) == (0, 1)
    # every other simulated test case has no run yet
    assert first.not_run == second.not_run == len(matrix.rows) - 1


def test_it_signs_the_margin_so_that_positive_meets_with_room():
    assert margin_to(5.9, "<=", 6.5) == pytest.approx(0.6)
    assert margin_to(5.9, "<", 6.5) == pytest.approx(0.6)
    assert margin_to(240.0, ">=", 250.0) == pytest.approx(-10.0)
    assert margin_to(260.0, ">", 250.0) == pytest.approx(10.0)
    assert margin_to(1.5, "==", 2.0) == pytest.approx(-0.5)


def test_it_is_not_changed_by_a_sweep_point_with_a_better_value(reference):
    arch1, arch2 = reference
    simulate(arch2)
    before = row(matrix_of(arch2), "TC-PERF-001").cells[0]
    sweep = Sweep.objects.create(
        name="lighter",
        architecture=arch2,
        parameters=[{"path": "body.mass_kg", "values": [1800, 1900]}],
        tests=["ivm60"],
        objectives=[],
    )
    Run.objects.create(
        architecture=arch2,
        sweep=sweep,
        point_index=0,
        test="ivm60",
        status="succeeded",
        spec=arch2.to_spec(),
        simcore_version=before.run.simcore_version,
        results={"ivm60_s": 5.0},
        finished_at=before.run.finished_at.replace(year=before.run.finished_at.year + 1),
    )
    after = row(matrix_of(arch2), "TC-PERF-001").cells[0]
    assert (after.value, after.status, after.run) == (before.value, "failed", before.run)


def test_it_marks_a_cell_stale_after_the_spec_changes_and_never_counts_it_a_pass(reference):
    arch1, _ = reference
    run = simulate(arch1)
    arch1.controller = {**(arch1.controller or {}), "regen": not arch1.regen}
    arch1.save()

    matrix = matrix_of(arch1)
    cell = row(matrix, "TC-PERF-001").cells[0]
    assert cell.value == pytest.approx(run.results["ivm60_s"]) and cell.run == run
    assert cell.status == "stale" and not cell.current
    assert cell.verdict == "passed"  # provisional: what the old spec gave
    assert "the spec changed after the run: controller.regen" in cell.stale_reasons[0]
    (summary,) = matrix.summaries
    assert (summary.passed, summary.stale) == (0, 1)


def test_it_marks_a_cell_stale_after_the_body_changes(reference):
    _, arch2 = reference
    simulate(arch2)
    body = arch2.body
    body.mass_kg += 300
    body.save()
    cell = row(matrix_of(Architecture.objects.get(pk=arch2.pk)), "TC-PERF-001").cells[0]
    assert cell.status == "stale" and "body.mass_kg" in cell.stale_reasons[0]


def test_it_says_not_run_for_a_test_case_without_a_run(reference):
    arch1, _ = reference
    simulate(arch1)  # ivm60 only: braking has no run
    cell = row(matrix_of(arch1), "TC-PERF-003").cells[0]
    assert (cell.status, cell.value, cell.verdict, cell.margin, cell.run) == (
        "not_run",
        None,
        None,
        None,
        None,
    )
    assert cell.text == "\u2014"


def test_it_leaves_out_scenario_and_validation_test_cases_and_counts_them(reference):
    arch1, _ = reference
    scenario_cases = TestCase.objects.exclude(scenario="").count()
    case = TestCase.objects.get(identifier="TC-PERF-002")
    TestCase.objects.create(
        identifier="TC-VAL-X",
        title="Model correlation",
        leg=case.leg,
        metric="nccp_min",
        comparator=">=",
        threshold=0.85,
        test="udds",
    )
    matrix = matrix_of(arch1)
    identifiers = {r.test_case.identifier for r in matrix.rows}
    assert "TC-VAL-X" not in identifiers
    assert not any(r.test_case.scenario for r in matrix.rows)
    assert matrix.left_out.scenario == scenario_cases > 0
    # TC-VAL-X and the shipped model-correlation case, TC-CAL-001
    assert matrix.left_out.validation == 2
    assert identifiers == {
        "TC-PERF-001",
        "TC-PERF-002",
        "TC-PERF-003",
        "TC-ENERGY-001",
        "TC-ENERGY-002",
        "TC-ENERGY-003",
        "TC-ENERGY-004",
    }


def test_a_current_run_that_never_reaches_the_figure_fails_it(reference):
    import simcore

    arch1, _ = reference
    run = Run.objects.create(
        architecture=arch1,
        test="ivm60",
        status="succeeded",
        results={"ivm60_s": None},  # 60 mph never reached
        spec=arch1.to_spec(),
        simcore_version=simcore.__version__,
    )
    cell = row(matrix_of(arch1), "TC-PERF-001").cells[0]
    assert (cell.status, cell.verdict, cell.text, cell.run) == ("failed", "failed", "no value", run)

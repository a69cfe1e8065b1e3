"""Rows the tests of several apps share: the IVM-60 performance requirement and its test case."""

from requirements_db.models import Requirement, TestCase, TestLeg


def ivm60_requirement_and_case(threshold_s: float = 6.5) -> tuple[Requirement, TestCase]:
    """PSC-PERF-001 (IVM-60 <= threshold) and TC-PERF-001 judging it on an ivm60 run."""
    requirement = Requirement.objects.create(
        identifier="PSC-PERF-001",
        title="IVM-60",
        text=f"IVM-60 at most {threshold_s:g} s",
        category="performance",
        metric="ivm60_s",
        comparator="<=",
        threshold=threshold_s,
        unit="s",
    )
    leg = TestLeg.objects.create(identifier="TL-PERF", name="Performance", kind="performance")
    case = TestCase.objects.create(
        identifier="TC-PERF-001",
        title="IVM-60",
        leg=leg,
        test="ivm60",
        metric="ivm60_s",
        comparator="<=",
        threshold=threshold_s,
        unit="s",
    )
    case.requirements.set([requirement])
    return requirement, case

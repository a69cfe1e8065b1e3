"""Shared fixtures of the requirements_db tests."""

import pytest

from requirements_db.models import Requirement, TestCase, TestLeg


@pytest.fixture
def requirement(db):
    return Requirement.objects.create(
        identifier="PSC-PERF-001",
        title="Acceleration IVM to 60 mph",
        text="IVM-60 at most 6.5 s.",
        category="performance",
        metric="ivm60_s",
        comparator="<=",
        threshold=6.5,
        unit="s",
    )


@pytest.fixture
def leg(db):
    return TestLeg.objects.create(identifier="TL-PERF", name="Performance", kind="performance")


@pytest.fixture
def test_case(leg):
    return TestCase.objects.create(
        identifier="TC-PERF-001",
        title="IVM to 60 mph",
        leg=leg,
        test="ivm60",
        metric="ivm60_s",
        comparator="<=",
        threshold=6.5,
        unit="s",
    )

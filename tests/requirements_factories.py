"""Rows the tests of several apps share: the IVM-60 performance requirement and its test case,
architectures by name and succeeded runs with given figures."""

from django.utils import timezone

import simcore
from requirements_db.models import Requirement, TestCase, TestLeg
from tests.tradestudy.jobs.conftest import vehicle_document
from tradestudy.architectures.services import architecture_from_spec
from tradestudy.models import Run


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


def architecture_named(name: str, project=None):
    """An architecture of ``project`` (the default project) built from the arch1 vehicle."""
    document = vehicle_document()
    document["name"] = name
    return architecture_from_spec(document, project=project)


def succeeded_run(architecture, results: dict, *, test: str = "ivm60", **fields):
    """A succeeded run of ``architecture`` with the given figures, current (its spec is the
    architecture's and simcore's version is this one), without simulating anything."""
    return Run.objects.create(
        architecture=architecture,
        test=test,
        status="succeeded",
        progress=100,
        spec=architecture.to_spec(),
        simcore_version=simcore.__version__,
        results=results,
        finished_at=fields.pop("finished_at", None) or timezone.now(),
        **fields,
    )

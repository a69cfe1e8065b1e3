"""Verification: a test case's verdict from its measurable criterion, and the evidence
(a Verification) that links it to a succeeded run, an uploaded test log, a run of the PSC logic
scenario it names or a succeeded model validation (NCCP and r on a logged drive). The verdict is
the criterion applied to the value measured, or the scenario's own pass/fail. Evidence names the
architecture of its source (a scenario verdict names none). Whether evidence is current, and a
requirement's status, are :mod:`requirements_db.status`'s."""

from __future__ import annotations

import hashlib
import json
import math
from typing import Any

from django.core.exceptions import ValidationError
from django.db import transaction

import simcore
from requirements_db.choices import (
    VALIDATION_METRICS,
    Comparator,
    Verdict,
)
from requirements_db.models import (
    TestCase,
    TestLog,
    Verification,
)
from requirements_db.scenarios import ScenarioNotFoundError, scenario_path
from requirements_db.status import case_evidence, shared_case_evidence
from simcore.reporting import json_safe
from tradestudy.figures import figures_for

_COMPARE = {
    Comparator.LE: lambda value, threshold: value <= threshold,
    Comparator.LT: lambda value, threshold: value < threshold,
    Comparator.GE: lambda value, threshold: value >= threshold,
    Comparator.GT: lambda value, threshold: value > threshold,
    # Results are floats; "equal" means equal to within rounding noise.
    Comparator.EQ: lambda value, threshold: math.isclose(value, threshold, rel_tol=1e-9),
}


def meets(value: float, comparator: str, threshold: float) -> bool:
    """Whether ``value comparator threshold`` holds, e.g. ``meets(6.1, "<=", 6.5)``."""
    try:
        compare = _COMPARE[Comparator(comparator)]
    except ValueError:
        raise ValueError(f"comparator must be one of {', '.join(Comparator.values)}") from None
    if value is None or not math.isfinite(value):
        return False
    return compare(float(value), float(threshold))


def verdict(test_case: TestCase, results: dict[str, Any]) -> bool | None:
    """Pass/fail of a measurable test case on a result dict; None if it cannot be judged."""
    if not test_case.is_measurable or results.get(test_case.metric) is None:
        return None
    return meets(results[test_case.metric], test_case.comparator, test_case.threshold)


def measured_value(test_case: TestCase, results: dict[str, Any]) -> float | None:
    """The test case's metric in a result dict: at the top, or under the test case's test
    (``all`` and ``range`` results are keyed by test)."""
    metric = test_case.metric
    value = results.get(metric)
    if value is None and test_case.test and isinstance(results.get(test_case.test), dict):
        value = results[test_case.test].get(metric)
    if isinstance(value, bool) or not isinstance(value, (int, float)):
        return None
    return float(value)


# ---------------------------------------------------------------------------------------------
# Test logs


# ---------------------------------------------------------------------------------------------
# Verification


def _judge(test_case: TestCase, value: float) -> str:
    return (
        Verdict.PASSED
        if meets(value, test_case.comparator, test_case.threshold)
        else (Verdict.FAILED)
    )


def _check_measurable(test_case: TestCase) -> None:
    if not test_case.is_measurable:
        raise ValidationError(
            {"test_case": f"{test_case.identifier} has no metric, comparator and threshold"}
        )


@transaction.atomic
def verify_with_run(
    test_case: TestCase, run: Any, *, user: Any = None, note: str = ""
) -> Verification:
    """Attach a succeeded run to a test case and judge it (ValidationError names the field)."""
    _check_measurable(test_case)
    if run.status != "succeeded":
        raise ValidationError({"run": f"has not succeeded (it is {run.status})"})
    value = measured_value(test_case, run.results or {})
    if value is None:
        raise ValidationError(
            {"run": f"a {run.test} run has no {test_case.metric} result for {test_case.identifier}"}
        )
    return _create(test_case, value, run=run, user=user, note=note)


@transaction.atomic
def verify_with_test_log(
    test_case: TestCase, test_log: TestLog, *, user: Any = None, note: str = ""
) -> Verification:
    """Attach an uploaded test log to a test case and judge it."""
    _check_measurable(test_case)
    value = measured_value(test_case, test_log.values or {})
    if value is None:
        raise ValidationError({"test_log": f"has no {test_case.metric} value"})
    return _create(test_case, value, test_log=test_log, user=user, note=note)


def validation_value(metric: str, figures: dict[str, Any]) -> float | None:
    """A validation metric in a model validation's figures: ``nccp_min`` at the top,
    ``nccp.battery_current_a`` under the signal (None when that signal was not logged)."""
    if "." in metric:
        figure, signal = metric.split(".", 1)
        value = ((figures.get("signals") or {}).get(signal) or {}).get(figure)
    else:
        value = figures.get(metric)
    if isinstance(value, bool) or not isinstance(value, (int, float)) or not math.isfinite(value):
        return None
    return float(value)


@transaction.atomic
def verify_with_validation(
    test_case: TestCase, validation: Any, *, user: Any = None, note: str = ""
) -> Verification:
    """Attach a succeeded model validation to a test case whose metric is one of its figures
    (``nccp_min >= 0.85``, ``nccp.battery_current_a >= 0.9``) and judge it."""
    _check_measurable(test_case)
    if validation.status != "succeeded":
        raise ValidationError({"validation": f"has not succeeded (it is {validation.status})"})
    if test_case.metric not in VALIDATION_METRICS:
        raise ValidationError(
            {
                "validation": f"{test_case.identifier} judges {test_case.metric}, not a "
                f"validation figure (one of {', '.join(VALIDATION_METRICS)})"
            }
        )
    value = validation_value(test_case.metric, validation.figures)
    if value is None:
        raise ValidationError(
            {"validation": f"has no {test_case.metric} (the signal was not logged)"}
        )
    return _create(test_case, value, validation=validation, user=user, note=note)


@transaction.atomic
def verify_with_scenario(test_case: TestCase, *, user: Any = None, note: str = "") -> Verification:
    """Run the PSC logic scenario the test case names and store its verdict as evidence.

    The file is read once: the bytes hashed are the bytes run, so the stored SHA-256 always
    describes the scenario that produced the verdict. A scenario that is not valid
    (simcore.scenario.ScenarioError) is refused with the message on ``scenario``.
    """
    if not test_case.scenario:
        raise ValidationError({"scenario": f"{test_case.identifier} names no scenario"})
    try:
        path = scenario_path(test_case.scenario)
    except ScenarioNotFoundError as exc:
        raise ValidationError({"scenario": str(exc)}) from None
    data = path.read_bytes()
    try:
        result = simcore.run_scenario(json.loads(data))
    except json.JSONDecodeError as exc:
        raise ValidationError({"scenario": f"{path.name}: line {exc.lineno}: {exc.msg}"}) from None
    except simcore.SimcoreInputError as exc:
        raise ValidationError({"scenario": f"{path.name}: {exc}"}) from None
    verification = Verification(
        test_case=test_case,
        architecture=None,  # the PSC logic alone: the verdict counts for every architecture
        scenario=test_case.scenario,
        scenario_sha256=hashlib.sha256(data).hexdigest(),
        simcore_version=simcore.__version__,
        results=json_safe(result.to_dict()),
        verdict=Verdict.PASSED if result.passed else Verdict.FAILED,
        created_by=user if getattr(user, "is_authenticated", False) else None,
        note=note,
    )
    verification.full_clean()
    verification.save()
    return verification


def verify_scenarios(
    *, user: Any = None, only_outdated: bool = True, test_cases: Any = None
) -> list[Verification]:
    """Run the scenario of every test case (of ``test_cases``, a queryset, when given) that
    names one; return the new evidence.

    With ``only_outdated`` a test case whose newest evidence that names no architecture (the
    kind a scenario verdict is, which counts for every architecture) is a current verdict of its
    scenario is skipped, so running this twice in a row runs nothing the second time; evidence of
    one architecture's run neither hides nor replaces it.
    """
    made = []
    base = TestCase.objects.all() if test_cases is None else test_cases
    for test_case in base.exclude(scenario="").order_by("identifier"):
        if only_outdated:
            evidence = shared_case_evidence(test_case)
            current = evidence.verification is not None and not evidence.stale_reasons
            if current and evidence.verification.scenario == test_case.scenario:
                continue
        made.append(verify_with_scenario(test_case, user=user))
    return made


def verify_with_reference_runs(
    architecture: Any, *, user: Any = None, only_outdated: bool = True
) -> list[Verification]:
    """Judge every simulated test case of the architecture's project by the architecture's own
    current figure (tradestudy.figures: the newest succeeded run of its current spec with the
    spec's own strategy and regen setting, never a sweep point).

    With ``only_outdated`` a test case whose newest evidence for this architecture is current is
    skipped, so a second call after an unchanged reference study judges nothing again.
    """
    made = []
    figures = figures_for(architecture)
    cases = TestCase.objects.filter(scenario="", leg__project_id=architecture.project_id)
    cases = cases.exclude(test="").exclude(metric="")
    for test_case in cases.order_by("identifier"):
        if only_outdated:
            evidence = case_evidence(test_case, architecture)
            if evidence.verification is not None and not evidence.stale_reasons:
                continue
        standing = figures.standing(test_case.test, key=test_case.metric)
        # only a current figure is evidence: a stale run describes an older spec
        if standing.current:
            made.append(verify_with_run(test_case, standing.run, user=user, note="reference study"))
    return made


def _create(test_case: TestCase, value: float, *, user: Any, note: str, **source: Any):
    # the one source (a run, a test log or a validation) names the architecture judged, if any
    (source_object,) = source.values()
    verification = Verification(
        architecture_id=source_object.architecture_id,
        test_case=test_case,
        metric=test_case.metric,
        comparator=test_case.comparator,
        threshold=test_case.threshold,
        unit=test_case.unit,
        measured_value=value,
        verdict=_judge(test_case, value),
        created_by=user if getattr(user, "is_authenticated", False) else None,
        note=note,
        **source,
    )
    verification.full_clean()
    verification.save()
    return verification

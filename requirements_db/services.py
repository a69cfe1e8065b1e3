"""Requirement services: verdicts from measurable criteria, verification evidence and the
status roll-up, test-log parsing, and loading a requirement set.

Evidence (a Verification) links a test case to a succeeded run, an uploaded test log, a run
of the PSC logic scenario the test case names or a succeeded model validation (NCCP and r on a
logged drive); its verdict is the test case's criterion applied to the value measured, or the
scenario's own pass/fail. It goes stale when, after it was judged, the architecture's spec no
longer equals the spec the run (or validation) simulated, simcore's version differs from the
run's (or from the one that ran the scenario or the validation), the scenario file's SHA-256
differs, or
the test case or one of its requirements changed (their change history says so). A
requirement's status rolls up from the newest evidence of each of its test cases (and of its
child requirements): failed if any current evidence failed, stale if any is stale, verified if
every test case has passing current evidence, else not verified.

The requirement-set file (fixtures/requirements/*.json) holds ``requirements``, ``test_legs``
and ``test_cases``; loading it is keyed by identifier and saves only rows that differ, so
loading the same file twice changes nothing (and writes no history).
"""

from __future__ import annotations

import csv
import hashlib
import io
import json
import math
from collections.abc import Iterable
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from django.contrib.contenttypes.models import ContentType
from django.core.exceptions import ValidationError
from django.db import transaction
from django.db.models import Max, OuterRef, Subquery

import simcore
from evstudy.projects.models import Project, default_project
from evstudy.sync import sync_row
from requirements_db.choices import (
    METRICS,
    VALIDATION_METRICS,
    Comparator,
    Verdict,
    VerificationStatus,
)
from requirements_db.history import acting_as
from requirements_db.models import (
    ChangeRecord,
    Requirement,
    TestCase,
    TestLeg,
    TestLog,
    Verification,
)
from requirements_db.scenarios import ScenarioNotFoundError, scenario_path, sha256_of
from simcore.reporting import json_safe
from tradestudy.models import Run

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


class TestLogError(ValueError):
    """A test log file is invalid; ``line`` is the 1-based line at fault (0 if none)."""

    __test__ = False

    def __init__(self, message: str, line: int = 0):
        self.line = line
        self.message = message
        super().__init__(f"line {line}: {message}" if line else message)


def _log_value(metric: Any, value: Any, line: int) -> tuple[str, float]:
    if metric not in METRICS:
        raise TestLogError(f"unknown metric {metric!r} (one of {', '.join(METRICS)})", line)
    try:
        number = float(value)
    except (TypeError, ValueError):
        raise TestLogError(f"{metric}: {value!r} is not a number", line) from None
    if isinstance(value, bool) or not math.isfinite(number):
        raise TestLogError(f"{metric}: {value!r} is not a finite number", line)
    return metric, number


def parse_test_log(text: str, file_name: str = "") -> dict[str, float]:
    """metric -> value of a test log: a CSV with header ``metric,value`` (more columns, such
    as ``unit``, are allowed and ignored) or a JSON object ``{metric: value}`` (or
    ``{"metrics": {...}}``). Raises TestLogError naming the line at fault."""
    stripped = text.lstrip()
    if file_name.lower().endswith(".json") or stripped.startswith(("{", "[")):
        try:
            data = json.loads(text)
        except json.JSONDecodeError as exc:
            raise TestLogError(f"not valid JSON ({exc.msg})", exc.lineno) from None
        if isinstance(data, dict) and isinstance(data.get("metrics"), dict):
            data = data["metrics"]
        if not isinstance(data, dict) or not data:
            raise TestLogError("must be a JSON object of metric: value")
        return dict(_log_value(metric, value, 0) for metric, value in data.items())
    rows = list(csv.reader(io.StringIO(text)))
    if not rows:
        raise TestLogError("is empty")
    header = [cell.strip() for cell in rows[0]]
    if "metric" not in header or "value" not in header:
        raise TestLogError("header must name the columns metric and value", 1)
    metric_at, value_at = header.index("metric"), header.index("value")
    values: dict[str, float] = {}
    for line, row in enumerate(rows[1:], start=2):
        if not any(cell.strip() for cell in row):
            continue
        if len(row) < len(header):
            raise TestLogError(f"has {len(row)} columns, the header {len(header)}", line)
        metric, value = _log_value(row[metric_at].strip(), row[value_at].strip(), line)
        if metric in values:
            raise TestLogError(f"{metric} given twice", line)
        values[metric] = value
    if not values:
        raise TestLogError("has no values")
    return values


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

    With ``only_outdated`` a test case whose newest evidence is a current scenario verdict is
    skipped, so running this twice in a row runs nothing the second time.
    """
    made = []
    base = TestCase.objects.all() if test_cases is None else test_cases
    for test_case in base.exclude(scenario="").order_by("identifier"):
        if only_outdated:
            evidence = case_evidence(test_case)
            current = evidence.verification is not None and not evidence.stale_reasons
            if current and evidence.verification.scenario == test_case.scenario:
                continue
        made.append(verify_with_scenario(test_case, user=user))
    return made


def verify_with_reference_runs(
    architecture: Any, *, user: Any = None, only_outdated: bool = True
) -> list[Verification]:
    """Judge every simulated test case of the architecture's project by the newest succeeded
    run of ``architecture`` on its test (the spec's own strategy and regen setting, as the
    reference study runs them).

    With ``only_outdated`` a test case whose newest evidence is current is skipped, so a second
    call after an unchanged reference study judges nothing again.
    """
    made = []
    cases = TestCase.objects.filter(scenario="", leg__project_id=architecture.project_id)
    cases = cases.exclude(test="").exclude(metric="")
    for test_case in cases.order_by("identifier"):
        if only_outdated:
            evidence = case_evidence(test_case)
            if evidence.verification is not None and not evidence.stale_reasons:
                continue
        run = (
            Run.objects.filter(
                architecture=architecture,
                test=test_case.test,
                status="succeeded",
                strategy="",
                regen__isnull=True,
            )
            .order_by("-finished_at")
            .first()
        )
        if run is not None and measured_value(test_case, run.results or {}) is not None:
            made.append(verify_with_run(test_case, run, user=user, note="reference study"))
    return made


def _create(test_case: TestCase, value: float, *, user: Any, note: str, **source: Any):
    verification = Verification(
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


def _changed_after(instances: Iterable[Any], moment: Any) -> list[Any]:
    """Those of ``instances`` whose change history has an entry after ``moment``."""
    instances = list(instances)
    if not instances:
        return []
    content_type = ContentType.objects.get_for_model(type(instances[0]))
    changed = set(
        ChangeRecord.objects.filter(
            content_type=content_type,
            object_id__in=[str(i.pk) for i in instances],
            changed_at__gt=moment,
        ).values_list("object_id", flat=True)
    )
    return [i for i in instances if str(i.pk) in changed]


class EvidenceIndex:
    """What staleness needs to know, looked up once: architecture specs, scenario file hashes
    and the time of the last change of each requirement and test case.

    A page judging every requirement would otherwise query the same rows once per evidence.
    """

    def __init__(self) -> None:
        self._specs: dict[int, dict] = {}
        self._hashes: dict[str, str | None] = {}
        self._last_change: dict[tuple[int, str], Any] | None = None

    def spec_of(self, architecture: Any) -> dict:
        if architecture.pk not in self._specs:
            self._specs[architecture.pk] = architecture.to_spec()
        return self._specs[architecture.pk]

    def scenario_sha256(self, name: str) -> str | None:
        """The scenario file's hash now; None when the file is gone."""
        if name not in self._hashes:
            try:
                self._hashes[name] = sha256_of(scenario_path(name))
            except ScenarioNotFoundError:
                self._hashes[name] = None
        return self._hashes[name]

    def changed_after(self, instances: Iterable[Any], moment: Any) -> list[Any]:
        instances = list(instances)
        if not instances:
            return []
        if self._last_change is None:
            types = ContentType.objects.get_for_models(Requirement, TestCase).values()
            rows = (
                ChangeRecord.objects.filter(content_type__in=list(types))
                .values("content_type_id", "object_id")
                .annotate(last=Max("changed_at"))
            )
            self._last_change = {
                (row["content_type_id"], row["object_id"]): row["last"] for row in rows
            }
        content_type = ContentType.objects.get_for_model(type(instances[0]))
        return [
            i
            for i in instances
            if (last := self._last_change.get((content_type.pk, str(i.pk)))) is not None
            and last > moment
        ]


class _DirectLookups(EvidenceIndex):
    """Staleness of a single piece of evidence: query the change history directly."""

    def changed_after(self, instances: Iterable[Any], moment: Any) -> list[Any]:
        return _changed_after(instances, moment)


def staleness(verification: Verification, index: EvidenceIndex | None = None) -> list[str]:
    """Why a piece of evidence is no longer current (empty when it is current)."""

    index = index or _DirectLookups()
    reasons = []
    run = verification.run
    if run is not None:
        if index.spec_of(run.architecture) != run.spec:
            reasons.append(f"architecture {run.architecture.name!r} changed after the run")
        if run.simcore_version != simcore.__version__:
            reasons.append(
                f"simcore changed after the run ({run.simcore_version or 'unknown'} -> "
                f"{simcore.__version__})"
            )
    validation = verification.validation
    if validation is not None:
        # like a run: the validation simulated the spec frozen when it was queued
        if index.spec_of(validation.architecture) != validation.spec:
            reasons.append(
                f"architecture {validation.architecture.name!r} changed after the validation"
            )
        if validation.simcore_version != simcore.__version__:
            reasons.append(
                f"simcore changed after the validation ({validation.simcore_version or 'unknown'}"
                f" -> {simcore.__version__})"
            )
    if verification.scenario:
        now = index.scenario_sha256(verification.scenario)
        if now is None:
            reasons.append(f"scenario file {verification.scenario}.json is gone")
        elif now != verification.scenario_sha256:
            reasons.append(f"scenario {verification.scenario} changed after the verdict")
        if verification.simcore_version != simcore.__version__:
            reasons.append(
                f"simcore changed after the scenario run "
                f"({verification.simcore_version or 'unknown'} -> {simcore.__version__})"
            )
    test_case = verification.test_case
    if index.changed_after([test_case], verification.judged_at):
        reasons.append(f"test case {test_case.identifier} changed after the verdict")
    for requirement in index.changed_after(test_case.requirements.all(), verification.judged_at):
        reasons.append(f"requirement {requirement.identifier} changed after the verdict")
    return reasons


@dataclass
class CaseEvidence:
    """A test case with its newest evidence and what that evidence says."""

    test_case: TestCase
    verification: Verification | None
    stale_reasons: list[str] = field(default_factory=list)

    @property
    def status(self) -> str:
        if self.verification is None:
            return VerificationStatus.NOT_VERIFIED
        if self.stale_reasons:
            return VerificationStatus.STALE
        if self.verification.verdict == Verdict.FAILED:
            return VerificationStatus.FAILED
        return VerificationStatus.VERIFIED


@dataclass
class RequirementStatus:
    requirement: Requirement
    status: str
    cases: list[CaseEvidence]
    children: list[RequirementStatus]


def roll_up(statuses: Iterable[str]) -> str:
    """failed > stale > not verified > verified; nothing to go on is not verified."""
    statuses = list(statuses)
    for status in (VerificationStatus.FAILED, VerificationStatus.STALE):
        if status in statuses:
            return status
    if not statuses or VerificationStatus.NOT_VERIFIED in statuses:
        return VerificationStatus.NOT_VERIFIED
    return VerificationStatus.VERIFIED


def case_evidence(test_case: TestCase) -> CaseEvidence:
    newest = (
        test_case.verifications.select_related(
            "run__architecture", "test_log", "validation__architecture"
        )
        .order_by("-judged_at", "-id")
        .first()
    )
    return CaseEvidence(test_case, newest, staleness(newest) if newest else [])


def requirement_status(
    requirement: Requirement, _seen: frozenset = frozenset()
) -> RequirementStatus:
    """The requirement's status from its test cases' newest evidence and its children's."""
    seen = _seen | {requirement.pk}
    cases = [case_evidence(tc) for tc in requirement.test_cases.order_by("identifier")]
    children = [
        requirement_status(child, seen)
        for child in requirement.children.order_by("identifier")
        if child.pk not in seen
    ]
    status = roll_up([c.status for c in cases] + [c.status for c in children])
    return RequirementStatus(requirement, status, cases, children)


def status_counts(requirements: Iterable[Requirement] | None = None) -> dict[str, int]:
    """How many requirements are in each status (every status listed, zeros included)."""
    counts = {status: 0 for status in VerificationStatus.values}
    for requirement in requirements if requirements is not None else Requirement.objects.all():
        counts[requirement_status(requirement).status] += 1
    return counts


def all_requirement_statuses(requirements: Any = None) -> dict[int, RequirementStatus]:
    """requirement_status of every requirement (of ``requirements``, a queryset, when given:
    one project's), computed together in a fixed number of queries.

    The same rule as requirement_status (the tests hold the two equal); the dashboard and the
    traceability matrix use this so that their cost does not grow with one query per row.
    """
    index = EvidenceIndex()
    case_rows = TestCase.objects.all()
    if requirements is None:
        requirements = Requirement.objects.all()
    else:
        case_rows = case_rows.filter(requirements__in=requirements).distinct()
    requirements = {r.pk: r for r in requirements.order_by("identifier")}
    newest = Verification.objects.filter(test_case=OuterRef("pk")).order_by("-judged_at", "-id")
    cases = list(
        case_rows.order_by("identifier")
        .annotate(newest_id=Subquery(newest.values("id")[:1]))
        .prefetch_related("requirements")
    )
    verifications = Verification.objects.select_related(
        "run__architecture__body",
        "run__architecture__battery",
        "run__architecture__front_drive_unit",
        "run__architecture__rear_drive_unit",
        "test_log",
        "validation__architecture__body",
        "validation__architecture__battery",
        "validation__architecture__front_drive_unit",
        "validation__architecture__rear_drive_unit",
    ).in_bulk([c.newest_id for c in cases if c.newest_id])
    evidence_of: dict[int, list[CaseEvidence]] = {pk: [] for pk in requirements}
    for case in cases:
        verification = verifications.get(case.newest_id)
        if verification is not None:
            verification.test_case = case  # the prefetched requirements come along
        reasons = staleness(verification, index) if verification else []
        evidence = CaseEvidence(case, verification, reasons)
        for requirement in case.requirements.all():
            if requirement.pk in evidence_of:
                evidence_of[requirement.pk].append(evidence)
    children: dict[int | None, list[Requirement]] = {}
    for requirement in requirements.values():
        children.setdefault(requirement.parent_id, []).append(requirement)
    statuses: dict[int, RequirementStatus] = {}

    def resolve(requirement: Requirement, seen: frozenset) -> RequirementStatus:
        if requirement.pk in statuses and not seen:
            return statuses[requirement.pk]
        seen = seen | {requirement.pk}
        kids = [
            resolve(child, seen)
            for child in children.get(requirement.pk, [])
            if child.pk not in seen
        ]
        cases_ = evidence_of[requirement.pk]
        status = roll_up([c.status for c in cases_] + [c.status for c in kids])
        return RequirementStatus(requirement, status, cases_, kids)

    for requirement in requirements.values():
        statuses[requirement.pk] = resolve(requirement, frozenset())
    return statuses


REQUIREMENT_FIELDS = (
    "title",
    "text",
    "category",
    "verification_method",
    "vmodel_level",
    "metric",
    "comparator",
    "threshold",
    "unit",
)
TEST_LEG_FIELDS = ("name", "kind", "description", "order")
TEST_CASE_FIELDS = (
    "title",
    "description",
    "required_signals",
    "procedure",
    "post_processing",
    "passing_criteria",
    "test",
    "scenario",
    "metric",
    "comparator",
    "threshold",
    "unit",
)


def _defaults(item: dict, fields: tuple[str, ...], model: type) -> dict[str, Any]:
    values = {}
    for name in fields:
        field = model._meta.get_field(name)
        if name in item:
            values[name] = item[name]
        elif field.has_default():
            values[name] = field.get_default()
        else:
            values[name] = None if field.null else ""
    return values


class RequirementSetError(ValueError):
    """A requirement set refused as a whole: ``where`` names the item at fault (a file line, a
    ReqIF element, or ``test_cases[3]``), the message the field and the problem."""

    def __init__(self, where: str, message: str):
        self.where = where
        self.message = message
        super().__init__(f"{where}: {message}" if where else message)


def _messages(error: ValidationError) -> str:
    if hasattr(error, "error_dict"):
        return "; ".join(
            f"{field}: {' '.join(messages)}" for field, messages in error.message_dict.items()
        )
    return " ".join(error.messages)


def load_requirement_set(path: str | Path, *, actor: str = "load_requirement_set") -> dict:
    """Create or update the requirements, legs and cases of a file; return change counts."""
    data = json.loads(Path(path).read_text(encoding="utf-8"))
    return apply_requirement_set(data, actor=actor)


@transaction.atomic
def apply_requirement_set(
    data: dict,
    *,
    actor: str = "load_requirement_set",
    user: Any = None,
    where: Any = None,
    project: Any = None,
) -> dict:
    """Create or update the requirements, legs and cases of a requirement-set dict (the
    fixture file's shape), keyed by identifier; return change counts.

    ``project`` (a Project or an id; None: the default project): identifiers are the
    project's, looked up and created there; another project may use the same ones.

    All or nothing: a row that is refused (full_clean) or a reference to an identifier that is
    neither in the set nor in the database raises RequirementSetError, naming the item by
    ``where(kind, index)`` (default ``requirements[3]``), and nothing is written. Rows not in
    the set are left as they are.
    """
    counts = {"created": 0, "changed": 0}
    where = where or (lambda kind, index: f"{kind}[{index}]")

    def note(created: bool, changed: bool) -> None:
        counts["created" if created else "changed"] += int(created or changed)

    if project is None:
        owner = default_project()
    else:
        owner = project if isinstance(project, Project) else Project.objects.get(pk=project)

    def synced(kind: str, index: int, model: type, item: dict, values: dict):
        if model.project_path == "project":
            values = {**values, "project": owner}
        among = model.objects.filter(**{model.project_path: owner})
        try:
            return sync_row(model, {"identifier": item["identifier"]}, values, among=among)
        except ValidationError as exc:
            raise RequirementSetError(where(kind, index), _messages(exc)) from None

    def lookup(kind: str, index: int, model: type, known: dict, identifier: str, field: str):
        rows = model.objects.filter(identifier=identifier, **{model.project_path: owner})
        row = known.get(identifier) or rows.first()
        if row is None:
            raise RequirementSetError(
                where(kind, index), f"{field}: no {model._meta.verbose_name} {identifier!r}"
            )
        return row

    with acting_as(user, actor):
        requirements = {}
        for index, item in enumerate(data.get("requirements", [])):
            values = _defaults(item, REQUIREMENT_FIELDS, Requirement)
            req, created, changed = synced("requirements", index, Requirement, item, values)
            requirements[req.identifier] = req
            note(created, changed)
        # Parents after every requirement exists, so a file may list them in any order.
        for index, item in enumerate(data.get("requirements", [])):
            parent = None
            if item.get("parent"):
                parent = lookup(
                    "requirements", index, Requirement, requirements, item["parent"], "parent"
                )
            _, created, changed = synced(
                "requirements", index, Requirement, item, {"parent": parent}
            )
            note(created, changed)
        legs = {}
        for index, item in enumerate(data.get("test_legs", [])):
            values = _defaults(item, TEST_LEG_FIELDS, TestLeg)
            leg, created, changed = synced("test_legs", index, TestLeg, item, values)
            legs[leg.identifier] = leg
            note(created, changed)
        for index, item in enumerate(data.get("test_cases", [])):
            values = _defaults(item, TEST_CASE_FIELDS, TestCase)
            values["leg"] = lookup("test_cases", index, TestLeg, legs, item.get("leg", ""), "leg")
            case, created, changed = synced("test_cases", index, TestCase, item, values)
            note(created, changed)
            wanted = {
                lookup("test_cases", index, Requirement, requirements, ident, "requirements").pk
                for ident in item.get("requirements", [])
            }
            if set(case.requirements.values_list("pk", flat=True)) != wanted:
                case.requirements.set(wanted)
                counts["changed"] += int(not created)
    return counts

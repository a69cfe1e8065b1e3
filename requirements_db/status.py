"""Whether evidence is current, and a requirement's status for one architecture.

Evidence goes stale when, after it was judged, the architecture's spec no longer equals the spec
the run (or validation) simulated, simcore's version differs from the run's (or from the one that
ran the scenario or the validation), the scenario file's SHA-256 differs, or the test case or one
of its requirements changed (their change history says so).

A status is computed for one architecture: a test case's evidence is its newest evidence that
names that architecture or names none (a scenario verdict, a test log of no architecture: these
count for every architecture), so another architecture's evidence never replaces it. Asked for
no architecture (``architecture=None``), the newest evidence of any architecture counts. The
pages and the API ask for each project's design of record (``design_of_record_statuses``), and
for no architecture when a project has none.

A requirement's status rolls up from that evidence of each of its test cases (and from its child
requirements): failed if any current evidence failed, stale if any is stale, verified if every
test case has passing current evidence, else not verified.
"""

from __future__ import annotations

from collections.abc import Iterable
from dataclasses import dataclass, field
from typing import Any

from django.contrib.contenttypes.models import ContentType
from django.db.models import Max, Model, OuterRef, Q, QuerySet, Subquery

import simcore
from evstudy.projects.models import Project
from requirements_db.choices import (
    Verdict,
    VerificationStatus,
)
from requirements_db.models import (
    ChangeRecord,
    Requirement,
    TestCase,
    Verification,
)
from requirements_db.scenarios import ScenarioNotFoundError, scenario_path, sha256_of
from tradestudy.figures import staleness as staleness_of_job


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
    # a run or a validation simulated the spec frozen when it was queued: the rule of
    # tradestudy.figures decides whether it still describes its architecture
    for what, job in (("run", verification.run), ("validation", verification.validation)):
        if job is not None:
            subject = f"architecture {job.architecture.name!r}"
            current = index.spec_of(job.architecture)
            reasons.extend(staleness_of_job(job.spec, job.simcore_version, current, what, subject))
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


# An architecture, or its id; None: no architecture chosen (evidence of any architecture).
ArchitectureRef = Model | int | None


def evidence_for(verifications: QuerySet, architecture: ArchitectureRef) -> QuerySet:
    """The evidence among ``verifications`` that counts for ``architecture``: the evidence
    naming it and the evidence naming none; all of it when ``architecture`` is None."""
    if architecture is None:
        return verifications
    return verifications.filter(Q(architecture=architecture) | Q(architecture__isnull=True))


def _newest_evidence(test_case: TestCase, verifications: QuerySet) -> CaseEvidence:
    newest = (
        verifications.select_related(
            "architecture", "run__architecture", "test_log", "validation__architecture"
        )
        .order_by("-judged_at", "-id")
        .first()
    )
    return CaseEvidence(test_case, newest, staleness(newest) if newest else [])


def case_evidence(test_case: TestCase, architecture: ArchitectureRef = None) -> CaseEvidence:
    """The test case's newest evidence for ``architecture`` (see the module's docstring) and
    whether it is current."""
    return _newest_evidence(test_case, evidence_for(test_case.verifications.all(), architecture))


def shared_case_evidence(test_case: TestCase) -> CaseEvidence:
    """The test case's newest evidence that names no architecture (a scenario verdict, a test
    log of no architecture), which counts for every architecture."""
    return _newest_evidence(test_case, test_case.verifications.filter(architecture__isnull=True))


def requirement_status(
    requirement: Requirement,
    *,
    architecture: ArchitectureRef = None,
    _seen: frozenset = frozenset(),
) -> RequirementStatus:
    """The requirement's status for ``architecture`` from its test cases' newest evidence for
    it and its children's."""
    seen = _seen | {requirement.pk}
    cases = [
        case_evidence(tc, architecture) for tc in requirement.test_cases.order_by("identifier")
    ]
    children = [
        requirement_status(child, architecture=architecture, _seen=seen)
        for child in requirement.children.order_by("identifier")
        if child.pk not in seen
    ]
    status = roll_up([c.status for c in cases] + [c.status for c in children])
    return RequirementStatus(requirement, status, cases, children)


def status_counts(
    requirements: Iterable[Requirement] | None = None, *, architecture: ArchitectureRef = None
) -> dict[str, int]:
    """How many requirements are in each status for ``architecture`` (every status listed,
    zeros included)."""
    counts = {status: 0 for status in VerificationStatus.values}
    for requirement in requirements if requirements is not None else Requirement.objects.all():
        counts[requirement_status(requirement, architecture=architecture).status] += 1
    return counts


def all_requirement_statuses(
    requirements: Any = None, architecture: ArchitectureRef = None
) -> dict[int, RequirementStatus]:
    """requirement_status for ``architecture`` of every requirement (of ``requirements``, a
    queryset, when given: one project's), computed together in a fixed number of queries.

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
    newest = evidence_for(
        Verification.objects.filter(test_case=OuterRef("pk")), architecture
    ).order_by("-judged_at", "-id")
    cases = list(
        case_rows.order_by("identifier")
        .annotate(newest_id=Subquery(newest.values("id")[:1]))
        .prefetch_related("requirements")
    )
    verifications = Verification.objects.select_related(
        "architecture",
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


def design_of_record_statuses(requirements: QuerySet) -> dict[int, RequirementStatus]:
    """all_requirement_statuses of ``requirements``, each project's for its design of record
    (for no architecture - evidence of any - where the project has none): what the dashboard,
    the traceability matrix and the API show. One round of queries per project."""
    statuses: dict[int, RequirementStatus] = {}
    projects = Project.objects.filter(pk__in=requirements.values("project")).select_related(
        "design_of_record"
    )
    for project in projects:
        statuses.update(
            all_requirement_statuses(
                requirements.filter(project=project), architecture=project.design_of_record
            )
        )
    return statuses

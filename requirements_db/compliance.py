"""The compliance matrix: each criterion-bearing test case judged on each candidate
architecture's own figure.

A cell is the architecture's figure for the test case's ``(test, metric)`` as
:mod:`tradestudy.figures` chooses it (the newest succeeded run of the current spec with the
spec's own strategy and regen setting, never a sweep point), the verdict of the test case's
criterion on it and the margin to the threshold. Nothing is attached by hand: the matrix
follows from the runs. A figure from a run of an older spec is shown as stale with the reasons;
its verdict is provisional and never counts as a pass.

Test cases judged by a PSC logic scenario or by a model validation figure are not architecture
figures, and test cases without a criterion on a simulated test cannot be judged: both are left
out and counted.
"""

from __future__ import annotations

from collections.abc import Iterable
from dataclasses import dataclass, field
from datetime import datetime

from django.db.models import Prefetch, QuerySet

from requirements_db.choices import VALIDATION_METRICS, Comparator, Verdict
from requirements_db.models import Requirement, TestCase
from requirements_db.verification import meets
from simcore import procedures
from tradestudy.figures import FigureValue, figures_of
from tradestudy.formatting import figure_definition
from tradestudy.models import Architecture, Run

PASSED, FAILED, STALE, NOT_RUN = "passed", "failed", "stale", "not_run"
STATUSES = (PASSED, FAILED, STALE, NOT_RUN)
STATUS_LABELS = {PASSED: "pass", FAILED: "fail", STALE: "stale", NOT_RUN: "not run"}
# The status colours the traceability matrix and the badges use (web/app.css)
STATUS_CSS = {PASSED: "verified", FAILED: "failed", STALE: "stale", NOT_RUN: "not_verified"}


def margin_to(value: float, comparator: str, threshold: float) -> float:
    """How far ``value`` is from ``threshold``, positive when it meets the criterion with room:
    ``threshold - value`` for ``<=``/``<``, ``value - threshold`` for ``>=``/``>``, and minus
    the distance for ``==`` (0 when equal)."""
    if comparator in (Comparator.LE, Comparator.LT):
        return threshold - value
    if comparator in (Comparator.GE, Comparator.GT):
        return value - threshold
    return -abs(value - threshold)


def _signed(number: float, decimals: int) -> str:
    text = f"{number:+,.{decimals}f}"
    # "-0.00" would read as a miss: a margin that rounds to zero is shown without a sign
    return text[1:] if float(text.replace(",", "")) == 0 else text


@dataclass(frozen=True)
class Cell:
    """One test case judged on one architecture's figure."""

    architecture: Architecture
    figure: FigureValue
    unit: str
    comparator: str
    threshold: float

    @property
    def value(self) -> float | None:
        return self.figure.value

    @property
    def no_value(self) -> bool:
        """The current run has no value for the figure: the vehicle never got there (a
        60 mph never reached has no IVM-60), which fails the criterion."""
        return self.figure.value is None and self.figure.standing.current

    @property
    def run(self) -> Run | None:
        standing = self.figure.standing
        return standing.run if self.value is not None or self.no_value else None

    @property
    def finished_at(self) -> datetime | None:
        return self.run.finished_at if self.run is not None else None

    @property
    def current(self) -> bool:
        return self.figure.current

    @property
    def stale_reasons(self) -> tuple[str, ...]:
        return self.figure.standing.stale_reasons if self.run is not None else ()

    @property
    def verdict(self) -> str | None:
        """passed or failed on the value (provisional when stale), None when not run."""
        if self.no_value:
            return Verdict.FAILED
        if self.value is None:
            return None
        passed = meets(self.value, self.comparator, self.threshold)
        return Verdict.PASSED if passed else Verdict.FAILED

    @property
    def status(self) -> str:
        """passed, failed, stale (a value from a run of an older spec) or not_run."""
        if self.no_value:
            return FAILED
        if self.value is None:
            return NOT_RUN
        if not self.current:
            return STALE
        return PASSED if self.verdict == Verdict.PASSED else FAILED

    @property
    def css(self) -> str:
        return STATUS_CSS[self.status]

    @property
    def label(self) -> str:
        return STATUS_LABELS[self.status]

    @property
    def verdict_label(self) -> str:
        return "pass" if self.verdict == Verdict.PASSED else "fail" if self.verdict else ""

    @property
    def decimals(self) -> int:
        return self.figure.figure.decimals

    @property
    def number(self) -> str:
        """The value with the figure's decimals, without the unit."""
        return self.figure.number

    @property
    def text(self) -> str:
        """The value with the figure's decimals and the unit (an em dash when not run)."""
        if self.no_value:
            return "no value"
        if self.value is None:
            return "\u2014"
        return f"{self.number} {self.unit}".strip()

    @property
    def margin(self) -> float | None:
        if self.value is None:
            return None
        return margin_to(self.value, self.comparator, self.threshold)

    @property
    def margin_pct(self) -> float | None:
        """The margin as a percentage of the threshold (None for a zero threshold)."""
        if self.margin is None or self.threshold == 0:
            return None
        return 100.0 * self.margin / abs(self.threshold)

    @property
    def margin_text(self) -> str:
        """``+0.57 s (+8.8 %)``, or an empty string when not run."""
        if self.margin is None:
            return ""
        text = f"{_signed(self.margin, self.decimals)} {self.unit}".strip()
        if self.margin_pct is not None:
            text += f" ({_signed(self.margin_pct, 1)} %)"
        return text


@dataclass(frozen=True)
class Row:
    """One test case across the architectures."""

    test_case: TestCase
    requirements: tuple[Requirement, ...]
    figure: procedures.Figure
    cells: tuple[Cell, ...]

    @property
    def unit(self) -> str:
        return self.test_case.unit or self.figure.unit

    @property
    def criterion(self) -> str:
        """The criterion as the row header reads it: ``IVM to 60 mph <= 6.5 s``."""
        case = self.test_case
        return f"{self.figure.label} {case.comparator} {case.threshold:g} {self.unit}".strip()


@dataclass(frozen=True)
class Group:
    """A requirement (None: test cases linked to no requirement) and its test cases' rows."""

    requirement: Requirement | None
    rows: tuple[Row, ...]


@dataclass(frozen=True)
class Summary:
    """How many of the test cases one architecture passes, fails, has stale or has not run."""

    architecture: Architecture
    passed: int
    failed: int
    stale: int
    not_run: int

    def as_dict(self) -> dict[str, int]:
        return {
            PASSED: self.passed,
            FAILED: self.failed,
            STALE: self.stale,
            NOT_RUN: self.not_run,
        }


@dataclass(frozen=True)
class LeftOut:
    """The test cases not in the matrix, by why."""

    scenario: int = 0  # judged by a PSC logic scenario, the same for every architecture
    validation: int = 0  # judged on a model validation figure (NCCP, r)
    no_criterion: int = 0  # no metric, comparator and threshold on a simulated test

    @property
    def total(self) -> int:
        return self.scenario + self.validation + self.no_criterion

    def as_dict(self) -> dict[str, int]:
        return {
            "scenario": self.scenario,
            "validation": self.validation,
            "no_criterion": self.no_criterion,
        }


@dataclass(frozen=True)
class Compliance:
    """The matrix: rows (one per test case), the same rows grouped by requirement, and one
    summary per architecture."""

    architectures: tuple[Architecture, ...]
    rows: tuple[Row, ...]
    groups: tuple[Group, ...]
    summaries: tuple[Summary, ...]
    left_out: LeftOut = field(default_factory=LeftOut)


def _why_left_out(test_case: TestCase) -> str | None:
    if test_case.scenario:
        return "scenario"
    if test_case.metric in VALIDATION_METRICS:
        return "validation"
    if not test_case.is_measurable or not test_case.test or test_case.threshold is None:
        return "no_criterion"
    return None


def compliance(test_cases: Iterable[TestCase], architectures: Iterable[Architecture]) -> Compliance:
    """Judge each criterion-bearing test case of ``test_cases`` on each architecture's own
    figure; the rows in identifier order, grouped under each requirement they verify."""
    architectures = tuple(architectures)
    if isinstance(test_cases, QuerySet):
        test_cases = test_cases.prefetch_related(
            Prefetch("requirements", queryset=Requirement.objects.select_related("project"))
        )
    left_out: dict[str, int] = {"scenario": 0, "validation": 0, "no_criterion": 0}
    judged: list[TestCase] = []
    for test_case in sorted(test_cases, key=lambda c: (c.identifier, c.pk)):
        reason = _why_left_out(test_case)
        if reason is None:
            judged.append(test_case)
        else:
            left_out[reason] += 1

    entries = figures_of(architectures)
    rows = []
    for test_case in judged:
        definition = figure_definition(test_case.test, test_case.metric)
        unit = test_case.unit or definition.unit
        cells = tuple(
            Cell(
                architecture=entry.architecture,
                figure=entry.figure(test_case.test, test_case.metric),
                unit=unit,
                comparator=test_case.comparator,
                threshold=test_case.threshold,
            )
            for entry in entries
        )
        requirements = tuple(
            sorted(test_case.requirements.all(), key=lambda r: (r.identifier, r.pk))
        )
        rows.append(
            Row(
                test_case=test_case,
                requirements=requirements,
                figure=definition,
                cells=cells,
            )
        )

    by_requirement: dict[int, tuple[Requirement, list[Row]]] = {}
    unlinked: list[Row] = []
    for row in rows:
        for requirement in row.requirements:
            by_requirement.setdefault(requirement.pk, (requirement, []))[1].append(row)
        if not row.requirements:
            unlinked.append(row)
    groups = [
        Group(requirement, tuple(grouped))
        for requirement, grouped in sorted(
            by_requirement.values(), key=lambda item: (item[0].identifier, item[0].pk)
        )
    ]
    if unlinked:
        groups.append(Group(None, tuple(unlinked)))

    summaries = []
    for index, architecture in enumerate(architectures):
        statuses = [row.cells[index].status for row in rows]
        summaries.append(
            Summary(
                architecture=architecture,
                passed=statuses.count(PASSED),
                failed=statuses.count(FAILED),
                stale=statuses.count(STALE),
                not_run=statuses.count(NOT_RUN),
            )
        )
    return Compliance(
        architectures=architectures,
        rows=tuple(rows),
        groups=tuple(groups),
        summaries=tuple(summaries),
        left_out=LeftOut(**left_out),
    )

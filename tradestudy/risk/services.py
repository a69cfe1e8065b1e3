"""Risk and trade-off: an architecture's total RPN per matrix, the trade-off matrix's scores
(simulated figures, risk totals, the team's ratings), and the shipped matrix files."""

from __future__ import annotations

from dataclasses import dataclass

from django.db import transaction

from evstudy.projects.models import default_project
from evstudy.sync import sync_row
from tradestudy.choices import CriterionKind
from tradestudy.figures import figures_of
from tradestudy.models import (
    Architecture,
    RiskCase,
    RiskMatrix,
    RiskRating,
    TradeOffCriterion,
    TradeOffMatrix,
    TradeOffScore,
)
from tradestudy.risk import scoring


@dataclass(frozen=True)
class RiskSummary:
    """A risk matrix evaluated: RPN per case and architecture, totals, ranking, preferred."""

    matrix: RiskMatrix
    architectures: list[Architecture]
    rpn: dict[tuple[int, int], int]  # (risk case id, architecture id) -> RPN
    totals: dict[Architecture, int]
    ranking: list[scoring.Ranked]
    preferred: Architecture | None
    missing: list[tuple[RiskCase, Architecture]]


def risk_summary(matrix: RiskMatrix) -> RiskSummary:
    """RPN = S x O x D of every rating, totals per architecture, ranking and the preferred one.

    An architecture with an unrated risk case cannot be ranked fairly; the unrated pairs are
    listed in ``missing`` and those architectures are left out of the ranking.
    """
    architectures = list(matrix.architectures.order_by("name"))
    cases = list(matrix.risk_cases.all())
    ratings = RiskRating.objects.filter(risk_case__matrix=matrix).select_related("risk_case")
    by_pair = {(r.risk_case_id, r.architecture_id): r for r in ratings}
    rpn = {pair: r.rpn for pair, r in by_pair.items()}
    missing = [(c, a) for a in architectures for c in cases if (c.id, a.id) not in by_pair]
    incomplete = {a.id for _, a in missing}
    table = {
        arch: {
            case.id: (
                by_pair[(case.id, arch.id)].severity,
                by_pair[(case.id, arch.id)].occurrence,
                by_pair[(case.id, arch.id)].detection,
            )
            for case in cases
        }
        for arch in architectures
        if arch.id not in incomplete
    }
    totals = scoring.rpn_totals(table)
    ranking = scoring.rank_by_total(totals)
    return RiskSummary(
        matrix=matrix,
        architectures=architectures,
        rpn=rpn,
        totals=totals,
        ranking=ranking,
        preferred=scoring.preferred(totals),
        missing=missing,
    )


@transaction.atomic
def load_risk_matrix(data: dict, architectures: dict[str, Architecture]) -> int:
    """Create or update a risk matrix from fixture data; return how many rows it wrote.

    ``data``: ``{"name", "description", "architectures": [key...], "risk_cases": [{"name",
    "category", "description", "ratings": {key: {"severity", "occurrence", "detection",
    "rationale"}}}]}`` with keys resolved through ``architectures``.
    """
    writes = 0
    matrix, created, changed = sync_row(
        RiskMatrix,
        {"name": data["name"]},
        {"description": data.get("description", "")},
        among=RiskMatrix.objects.filter(project=default_project()),
    )
    writes += created or changed
    wanted = {architectures[key].pk for key in data["architectures"]}
    if set(matrix.architectures.values_list("pk", flat=True)) != wanted:
        matrix.architectures.set(wanted)
        writes += 1
    for order, item in enumerate(data["risk_cases"], start=1):
        case, created, changed = sync_row(
            RiskCase,
            {"matrix": matrix, "name": item["name"]},
            {
                "category": item.get("category", "other"),
                "description": item.get("description", ""),
                "order": order,
            },
        )
        writes += created or changed
        for key, rating in item["ratings"].items():
            _, created, changed = sync_row(
                RiskRating,
                {"risk_case": case, "architecture": architectures[key]},
                {
                    "severity": rating["severity"],
                    "occurrence": rating["occurrence"],
                    "detection": rating["detection"],
                    "rationale": rating.get("rationale", ""),
                },
            )
            writes += created or changed
    return writes


@dataclass(frozen=True)
class TradeOffSummary:
    matrix: TradeOffMatrix
    architectures: list[Architecture]
    criteria: list[TradeOffCriterion]
    raw: dict[str, dict[Architecture, float | None]]
    result: scoring.TradeOff | None
    missing: list[tuple[TradeOffCriterion, Architecture]]


def trade_off_raw_scores(matrix: TradeOffMatrix) -> dict[str, dict[Architecture, float | None]]:
    """Each criterion's raw figure per architecture: the team's score, the total RPN of the
    linked risk matrix, or the architecture's own current figure (tradestudy.figures; a stale
    or missing figure leaves the score missing)."""
    architectures = list(
        matrix.architectures.select_related(
            "body", "battery", "front_drive_unit", "rear_drive_unit"
        ).order_by("name")
    )
    figures = {entry.architecture.pk: entry for entry in figures_of(architectures)}
    criteria = list(matrix.criteria.all())
    stored = {
        (s.criterion_id, s.architecture_id): s.value
        for s in TradeOffScore.objects.filter(criterion__matrix=matrix)
    }
    rpn_totals = risk_summary(matrix.risk_matrix).totals if matrix.risk_matrix else {}
    raw: dict[str, dict[Architecture, float | None]] = {}
    for c in criteria:
        row: dict[Architecture, float | None] = {}
        for arch in architectures:
            value = stored.get((c.id, arch.id))
            if value is None and c.kind == CriterionKind.RISK:
                value = rpn_totals.get(arch)
            if value is None and c.kind == CriterionKind.SIMULATED and c.test:
                own = figures[arch.pk].figure(c.test, c.metric)
                value = own.value if own.current else None
            row[arch] = value
        raw[c.name] = row
    return raw


def trade_off_summary(matrix: TradeOffMatrix) -> TradeOffSummary:
    """Normalised scores and weighted totals; ``result`` is None while any score is missing."""
    architectures = list(matrix.architectures.order_by("name"))
    criteria = list(matrix.criteria.all())
    raw = trade_off_raw_scores(matrix)
    missing = [(c, a) for c in criteria for a in architectures if raw[c.name][a] is None]
    result = None
    if not missing:
        result = scoring.weighted_totals(
            [scoring.Criterion(c.name, c.weight, c.direction) for c in criteria],
            raw,
            architectures,
            matrix.normalisation,
        )
    return TradeOffSummary(matrix, architectures, criteria, raw, result, missing)


@transaction.atomic
def load_trade_off_matrix(
    data: dict, architectures: dict[str, Architecture], risk_matrices: dict[str, RiskMatrix]
) -> int:
    """Create or update a trade-off matrix with its criteria and the team's scores."""
    writes = 0
    risk_matrix = risk_matrices.get(data.get("risk_matrix", ""))
    matrix, created, changed = sync_row(
        TradeOffMatrix,
        among=TradeOffMatrix.objects.filter(project=default_project()),
        lookup={"name": data["name"]},
        values={
            "description": data.get("description", ""),
            "risk_matrix": risk_matrix,
            "normalisation": data.get("normalisation", "min_max"),
        },
    )
    writes += created or changed
    wanted = {architectures[key].pk for key in data["architectures"]}
    if set(matrix.architectures.values_list("pk", flat=True)) != wanted:
        matrix.architectures.set(wanted)
        writes += 1
    for order, item in enumerate(data["criteria"], start=1):
        criterion, created, changed = sync_row(
            TradeOffCriterion,
            {"matrix": matrix, "name": item["name"]},
            {
                "kind": item.get("kind", CriterionKind.MANUAL),
                "metric": item.get("metric", ""),
                "test": item.get("test", ""),
                "unit": item.get("unit", ""),
                "direction": item["direction"],
                "weight": item["weight"],
                "order": order,
            },
        )
        writes += created or changed
        for key, value in item.get("scores", {}).items():
            _, created, changed = sync_row(
                TradeOffScore,
                {"criterion": criterion, "architecture": architectures[key]},
                {"value": value},
            )
            writes += created or changed
    return writes

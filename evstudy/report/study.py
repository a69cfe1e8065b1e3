"""One comparison gathered for its exports: the comparison page's tables (tradestudy.comparison),
the compliance matrix, the risk and trade-off matrices holding the candidates, and every run a
figure is cited from, numbered in the order they are first cited (R1, R2, ...).

Which run stands for a figure is tradestudy.figures's rule, reached only through the comparison's
tables and ``ArchitectureFigures``: a stale run is cited as stale, a sweep point never.
"""

from __future__ import annotations

import hashlib
import json
from dataclasses import dataclass, field
from datetime import datetime
from typing import Any

from django.utils import timezone

from evstudy.projects import access
from requirements_db.compliance import Compliance, compliance
from requirements_db.models import TestCase
from tradestudy.choices import CriterionKind
from tradestudy.comparison import (
    ENERGY_KEY,
    STRATEGY_CYCLES,
    figure_rows,
    loss_breakdown,
    range_rows,
    spec_rows,
    strategy_table,
)
from tradestudy.figures import (
    ArchitectureFigures,
    figures_of,
    physics_of,
    spec_regen,
    spec_strategy,
)
from tradestudy.models import Architecture, RiskMatrix, RiskRating, Run, TradeOffMatrix
from tradestudy.risk.display import raw_text, score_text, source_text
from tradestudy.risk.services import risk_summary, trade_off_summary


def spec_hash(document: Any) -> str:
    """SHA-256 of a spec document's canonical JSON (sorted keys, no spaces, UTF-8) without its
    labels (``name``, ``notes``): two runs with the same hash simulated the same vehicle, and a
    run whose hash is the architecture's current one ran its current spec."""
    canonical = json.dumps(
        physics_of(document), sort_keys=True, separators=(",", ":"), ensure_ascii=False
    )
    return hashlib.sha256(canonical.encode("utf-8")).hexdigest()


@dataclass
class CitedRun:
    """A run some figure of the study comes from."""

    number: int
    run: Run
    entry: ArchitectureFigures

    @property
    def label(self) -> str:
        return f"R{self.number}"

    @property
    def spec_hash(self) -> str:
        return spec_hash(self.run.spec)

    @property
    def strategy(self) -> str:
        """The strategy the run simulated (a blank one: its spec's own)."""
        return (self.run.strategy or spec_strategy(self.run.spec)).upper()

    @property
    def regen(self) -> bool:
        return spec_regen(self.run.spec) if self.run.regen is None else self.run.regen

    @property
    def stale_reasons(self) -> tuple[str, ...]:
        return self.entry.stale_reasons(self.run)


@dataclass
class TradeStudy:
    """Everything the exports of one comparison show."""

    architectures: list[Architecture]
    user: Any
    cycle: str
    baseline: Architecture | None
    table: list[ArchitectureFigures]
    spec_rows: list[tuple[str, list[str]]]
    figure_rows: list[dict]
    strategy_table: list[dict]
    strategy_columns: list[tuple[str, bool]]
    range_rows: list[dict]
    losses: list[dict]
    compliance: Compliance
    risk: list[dict]
    trade_off: list[dict]
    created_at: datetime = field(default_factory=timezone.now)
    runs: dict[Any, CitedRun] = field(default_factory=dict)
    # per compliance row, the citation of each cell's run (None: not run)
    compliance_cites: list[list[CitedRun | None]] = field(default_factory=list)

    @property
    def projects(self) -> list[str]:
        return sorted({a.project.name for a in self.architectures})

    @property
    def entries(self) -> dict[int, ArchitectureFigures]:
        return {entry.architecture.pk: entry for entry in self.table}

    def current_spec_hash(self, architecture: Architecture) -> str:
        return spec_hash(self.entries[architecture.pk].spec)

    def cite(self, run: Run | None) -> CitedRun | None:
        """The run's citation (numbered on its first)."""
        if run is None:
            return None
        if run.pk not in self.runs:
            entry = self.entries[run.architecture_id]
            own = next((r for r in entry.runs if r.pk == run.pk), run)
            self.runs[run.pk] = CitedRun(len(self.runs) + 1, own, entry)
        return self.runs[run.pk]


def gather(
    architectures: list[Architecture], user, cycle: str = "udds", baseline: int = 0
) -> TradeStudy:
    """The study of ``architectures`` (deltas against the ``baseline``-th) as ``user`` sees it;
    ``cycle`` chooses the loss breakdown's cycle as on the comparison page."""
    table = figures_of(architectures)
    breakdown_cycle = cycle if cycle in STRATEGY_CYCLES else STRATEGY_CYCLES[0]
    losses = []
    for regen in (False, True):
        item = loss_breakdown(table, breakdown_cycle, regen)
        item.update(cycle=breakdown_cycle, regen=regen)
        losses.append(item)
    study = TradeStudy(
        architectures=architectures,
        user=user,
        cycle=cycle,
        baseline=architectures[baseline] if 0 <= baseline < len(architectures) else None,
        table=table,
        spec_rows=spec_rows(architectures),
        figure_rows=figure_rows(table, baseline),
        strategy_table=strategy_table(table),
        strategy_columns=[(c, regen) for c in STRATEGY_CYCLES for regen in (True, False)],
        range_rows=range_rows(table),
        losses=losses,
        compliance=_compliance(architectures, user),
        risk=_risk_matrices(architectures, user),
        trade_off=_trade_off_matrices(architectures, user),
    )
    _cite_everything(study)
    return study


def _compliance(architectures: list[Architecture], user) -> Compliance:
    """The compliance matrix of the test cases of the candidates' projects the user sees (as
    the comparison page's compliance section)."""
    projects = {a.project_id for a in architectures}
    test_cases = access.visible(TestCase.objects.all(), user).filter(leg__project__in=projects)
    return compliance(test_cases, architectures)


def _held(architectures: list[Architecture], among: list[Architecture]) -> list[Architecture]:
    """The candidates a matrix holds, in the comparison's order."""
    ids = {a.pk for a in among}
    return [a for a in architectures if a.pk in ids]


def _risk_matrices(architectures: list[Architecture], user) -> list[dict]:
    """Each risk matrix the user sees that rates a candidate: its ratings of the candidates,
    their total RPN and their rank among all the matrix's architectures."""
    out = []
    matrices = RiskMatrix.objects.filter(architectures__in=architectures).distinct()
    for matrix in access.visible(matrices, user).order_by("name"):
        summary = risk_summary(matrix)
        held = _held(architectures, summary.architectures)
        ratings = {
            (r.risk_case_id, r.architecture_id): r
            for r in RiskRating.objects.filter(risk_case__matrix=matrix)
        }
        ranks = {r.architecture.pk: r.rank for r in summary.ranking}
        totals = {a.pk: total for a, total in summary.totals.items()}
        out.append(
            {
                "matrix": matrix,
                "summary": summary,
                "architectures": held,
                "rows": [
                    {"case": case, "cells": [ratings.get((case.id, a.pk)) for a in held]}
                    for case in matrix.risk_cases.all()
                ],
                "totals": [(a, totals.get(a.pk), ranks.get(a.pk)) for a in held],
                "preferred": summary.preferred,
                "unrated": sorted({a.name for _, a in summary.missing}),
            }
        )
    return out


def _trade_off_matrices(architectures: list[Architecture], user) -> list[dict]:
    """Each trade-off matrix the user sees that holds a candidate: raw and normalised scores of
    the candidates, their weighted totals and ranks (normalised over all the matrix's
    architectures)."""
    out = []
    matrices = TradeOffMatrix.objects.filter(architectures__in=architectures).distinct()
    for matrix in access.visible(matrices, user).order_by("name"):
        summary = trade_off_summary(matrix)
        result = summary.result
        held = _held(architectures, summary.architectures)
        rows = []
        for criterion in summary.criteria:
            raw = {a.pk: v for a, v in summary.raw[criterion.name].items()}
            normalised = (
                {a.pk: v for a, v in result.normalised[criterion.name].items()} if result else {}
            )
            rows.append(
                {
                    "criterion": criterion,
                    "simulated": criterion.kind == CriterionKind.SIMULATED and criterion.test,
                    "cells": [(raw.get(a.pk), normalised.get(a.pk)) for a in held],
                }
            )
        totals = {a.pk: t for a, t in result.totals.items()} if result else {}
        ranks = {r.architecture.pk: r.rank for r in result.ranking} if result else {}
        out.append(
            {
                "matrix": matrix,
                "summary": summary,
                "architectures": held,
                "rows": rows,
                "totals": [(a, totals.get(a.pk), ranks.get(a.pk)) for a in held],
                "best": result.best if result else None,
                "weight_sum": sum(c.weight for c in summary.criteria),
                "missing": sorted({f"{c.name} of {a.name}" for c, a in summary.missing}),
            }
        )
    return out


def _cite_everything(study: TradeStudy) -> None:
    """Number the runs of every figure shown, in reading order, and note each figure's
    citation beside it (``cite`` in a figure cell, a loss row and a compliance cell)."""
    runs = {run.pk: run for entry in study.table for run in entry.runs}
    entries = study.entries

    def cite_cell(cell: dict) -> None:
        cited = study.cite(runs.get(cell["run"])) if cell.get("run") else None
        cell["cite"] = cited.label if cited else ""
        cell["run_id"] = str(cited.run.pk) if cited else ""

    for row in study.figure_rows:
        for cell in row["cells"]:
            cite_cell(cell)
    for item in study.strategy_table:
        for row in item["rows"]:
            for cell in row["cells"]:
                cite_cell(cell)
    for row in study.range_rows:
        for key in ("udds", "hwfet", "combined", "adjusted"):
            cite_cell(row[key])
    for item in study.losses:
        for row in item["rows"]:
            entry = entries[row["architecture"].pk]
            standing = entry.standing(item["cycle"], row["strategy"], item["regen"], key=ENERGY_KEY)
            cited = study.cite(standing.run)
            row["run"] = cited.run
            row["cite"] = cited.label
            row["loss_breakdown"] = (cited.run.results or {}).get("loss_breakdown") or {}
    study.compliance_cites = [
        [study.cite(cell.run) for cell in row.cells] for row in study.compliance.rows
    ]
    for item in study.trade_off:
        for row in item["rows"]:
            criterion = row["criterion"]
            row["cites"] = []
            for architecture, (raw, _) in zip(item["architectures"], row["cells"], strict=True):
                cited = None
                if row["simulated"] and raw is not None:
                    own = entries[architecture.pk].figure(criterion.test, criterion.metric)
                    # the figure stands in for the score only when the team gave none
                    if own.current and own.value == raw:
                        cited = study.cite(own.standing.run)
                row["cites"].append(cited)
            # as the trade-off page writes them
            row["source"] = source_text(criterion)
            row["entries"] = [
                (raw_text(criterion, raw), score_text(score), cited)
                for (raw, score), cited in zip(row["cells"], row["cites"], strict=True)
            ]

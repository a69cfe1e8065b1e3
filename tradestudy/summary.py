"""Who wins a comparison: the best architecture per headline figure, and the preferred one of
each risk matrix and trade-off matrix holding the candidates. (Which candidates pass each
requirement is the requirements app's section of the page.)"""

from __future__ import annotations

from typing import Any

from evstudy.projects import access
from tradestudy.models import Architecture, RiskMatrix, TradeOffMatrix
from tradestudy.risk.services import risk_summary, trade_off_summary


def _best_of(values: dict[Architecture, float], lower: bool) -> Architecture | None:
    if not values:
        return None
    pick = min if lower else max
    return pick(values, key=lambda a: values[a])


def figure_winners(architectures: list[Architecture], figure_rows: list[dict]) -> list[dict]:
    """Per headline figure with a best current value: the architectures holding it."""
    out = []
    for row in figure_rows:
        best = [a for a, c in zip(architectures, row["cells"], strict=True) if c.get("best")]
        if best:
            value = next(c for c in row["cells"] if c.get("best"))["text"]
            out.append({"label": row["label"], "architectures": best, "text": value})
    return out


def risk_verdicts(architectures: list[Architecture], user: Any) -> list[dict]:
    """The preferred candidate (lowest total RPN) of each risk matrix rating them; among the
    compared architectures only."""
    chosen = set(architectures)
    out = []
    matrices = RiskMatrix.objects.filter(architectures__in=architectures).distinct()
    for matrix in access.visible(matrices, user):
        summary = risk_summary(matrix)
        totals = {a: t for a, t in summary.totals.items() if a in chosen}
        unrated = sorted({a.name for _, a in summary.missing if a in chosen})
        best = _best_of(totals, lower=True)
        out.append(
            {
                "matrix": matrix,
                "preferred": best,
                "total": totals.get(best) if best else None,
                "unrated": unrated,
            }
        )
    return out


def trade_off_verdicts(architectures: list[Architecture], user: Any) -> list[dict]:
    """The best candidate (highest weighted total) of each trade-off matrix holding them; a
    matrix still missing a figure says which."""
    chosen = set(architectures)
    out = []
    matrices = TradeOffMatrix.objects.filter(architectures__in=architectures).distinct()
    for matrix in access.visible(matrices, user):
        summary = trade_off_summary(matrix)
        missing = sorted({f"{c.name} of {a.name}" for c, a in summary.missing if a in chosen})
        totals = {}
        if summary.result is not None:
            totals = {a: t for a, t in summary.result.totals.items() if a in chosen}
        best = _best_of(totals, lower=False)
        out.append(
            {
                "matrix": matrix,
                "preferred": best,
                "total": totals.get(best) if best else None,
                "missing": missing,
            }
        )
    return out

"""The risk (RPN) and trade-off matrix pages."""

from __future__ import annotations

from django.contrib.auth.decorators import login_required
from django.shortcuts import get_object_or_404, render

from evstudy.projects import access
from tradestudy.formatting import heading, number
from tradestudy.models import RiskMatrix, RiskRating, TradeOffMatrix
from tradestudy.risk import display
from tradestudy.risk.services import risk_summary, trade_off_summary


@login_required
def risk_list(request):
    return render(
        request,
        "tradestudy/risk_list.html",
        {
            "risk_matrices": access.visible(
                RiskMatrix.objects.select_related("project"), request.user
            ),
            "trade_off_matrices": access.visible(
                TradeOffMatrix.objects.select_related("project"), request.user
            ),
        },
    )


@login_required
def risk_detail(request, pk):
    matrix = get_object_or_404(
        access.visible(RiskMatrix.objects.select_related("project"), request.user), pk=pk
    )
    summary = risk_summary(matrix)
    ratings = {
        (r.risk_case_id, r.architecture_id): r
        for r in RiskRating.objects.filter(risk_case__matrix=matrix)
    }
    rows = [
        {"case": case, "cells": [ratings.get((case.id, a.id)) for a in summary.architectures]}
        for case in matrix.risk_cases.all()
    ]
    ranks = {r.architecture: r.rank for r in summary.ranking}
    return render(
        request,
        "tradestudy/risk_detail.html",
        {
            "matrix": matrix,
            "summary": summary,
            "rows": rows,
            "totals": [(a, summary.totals.get(a), ranks.get(a)) for a in summary.architectures],
        },
    )


@login_required
def trade_off_detail(request, pk):
    matrix = get_object_or_404(
        access.visible(TradeOffMatrix.objects.select_related("project"), request.user), pk=pk
    )
    summary = trade_off_summary(matrix)
    result = summary.result
    rows = []
    for criterion in summary.criteria:
        raw = summary.raw[criterion.name]
        normalised = result.normalised[criterion.name] if result else {}
        rows.append(
            {
                "criterion": criterion,
                "heading": heading(criterion.name, criterion.unit),
                "source": display.source_text(criterion),
                "weight": number(criterion.weight, display.WEIGHT_DECIMALS),
                "cells": [
                    (display.raw_text(criterion, raw.get(a)), display.score_text(normalised.get(a)))
                    for a in summary.architectures
                ],
            }
        )
    ranks = {r.architecture: r.rank for r in result.ranking} if result else {}
    totals = [
        (a, display.score_text(result.totals.get(a) if result else None), ranks.get(a))
        for a in summary.architectures
    ]
    return render(
        request,
        "tradestudy/trade_off_detail.html",
        {
            "matrix": matrix,
            "summary": summary,
            "rows": rows,
            "totals": totals,
            "best": result.best if result else None,
            "weight_sum": number(sum(c.weight for c in summary.criteria), display.WEIGHT_DECIMALS),
        },
    )

"""Trade-off matrices in the database: team scores, total RPN and simulated figures combined."""

import itertools
from datetime import timedelta

import pytest
from django.utils import timezone

import simcore
from tradestudy.architectures.services import architecture_from_spec
from tradestudy.models import (
    RiskCase,
    RiskMatrix,
    RiskRating,
    Run,
    TradeOffCriterion,
    TradeOffMatrix,
    TradeOffScore,
)
from tradestudy.risk.services import trade_off_summary

pytestmark = pytest.mark.django_db


@pytest.fixture
def candidates(spec_document):
    out = []
    for name in ("arch A", "arch B"):
        spec_document["name"] = name
        out.append(architecture_from_spec(spec_document))
    return out


_seconds = itertools.count()


def succeeded_run(architecture, test, results):
    """A succeeded run, finished one second after the previous one."""
    return Run.objects.create(
        architecture=architecture,
        test=test,
        status="succeeded",
        results=results,
        spec=architecture.to_spec(),
        simcore_version=simcore.__version__,
        finished_at=timezone.now() + timedelta(seconds=next(_seconds)),
    )


@pytest.fixture
def matrix(candidates):
    a, b = candidates
    risk = RiskMatrix.objects.create(name="risk")
    risk.architectures.set(candidates)
    case = RiskCase.objects.create(matrix=risk, name="cost")
    RiskRating.objects.create(risk_case=case, architecture=a, severity=5, occurrence=4, detection=2)
    RiskRating.objects.create(risk_case=case, architecture=b, severity=5, occurrence=2, detection=2)

    matrix = TradeOffMatrix.objects.create(name="selection", risk_matrix=risk)
    matrix.architectures.set(candidates)
    cost = TradeOffCriterion.objects.create(
        matrix=matrix, name="Cost", direction="lower", weight=2, order=1
    )
    TradeOffScore.objects.create(criterion=cost, architecture=a, value=18000)
    TradeOffScore.objects.create(criterion=cost, architecture=b, value=26000)
    TradeOffCriterion.objects.create(
        matrix=matrix, name="Total RPN", kind="risk", direction="lower", weight=1, order=2
    )
    TradeOffCriterion.objects.create(
        matrix=matrix,
        name="Range",
        kind="simulated",
        test="range",
        metric="range_adjusted_mi",
        direction="higher",
        weight=1,
        order=3,
    )
    return matrix


def test_it_waits_for_the_simulated_figures(matrix, candidates):
    summary = trade_off_summary(matrix)
    assert summary.result is None
    assert [(c.name, a) for c, a in summary.missing] == [
        ("Range", candidates[0]),
        ("Range", candidates[1]),
    ]


def test_it_combines_scores_rpn_and_the_newest_run(matrix, candidates):
    a, b = candidates
    succeeded_run(a, "range", {"range_adjusted_mi": 250.0})
    succeeded_run(b, "range", {"range_adjusted_mi": 200.0})
    succeeded_run(b, "range", {"range_adjusted_mi": 300.0})  # newer: this one counts

    summary = trade_off_summary(matrix)
    assert summary.raw == {
        "Cost": {a: 18000, b: 26000},
        "Total RPN": {a: 40, b: 20},
        "Range": {a: 250.0, b: 300.0},
    }
    # Weights 2, 1, 1. a: cost 1, rpn 0, range 0 -> 2/4; b: cost 0, rpn 1, range 1 -> 2/4.
    assert summary.result.totals == {a: pytest.approx(0.5), b: pytest.approx(0.5)}
    TradeOffCriterion.objects.filter(name="Cost").update(weight=3)
    summary = trade_off_summary(matrix)
    assert summary.result.totals == {a: pytest.approx(3 / 5), b: pytest.approx(2 / 5)}
    assert summary.result.best == a


def test_it_ignores_failed_runs_and_runs_with_overridden_settings(matrix, candidates):
    a, b = candidates
    succeeded_run(a, "range", {"range_adjusted_mi": 250.0})
    succeeded_run(b, "range", {"range_adjusted_mi": 300.0})
    failed = succeeded_run(a, "range", {"range_adjusted_mi": 999.0})
    failed.status = "failed"
    failed.save()
    other = succeeded_run(a, "range", {"range_adjusted_mi": 999.0})
    other.strategy = "TA"
    other.save()
    assert trade_off_summary(matrix).raw["Range"] == {a: 250.0, b: 300.0}

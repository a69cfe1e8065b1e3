"""RPN, totals, ranking, normalisation and weighted totals (pure functions)."""

import pytest

from tradestudy.risk.scoring import (
    Criterion,
    normalise,
    preferred,
    rank_by_total,
    rpn,
    rpn_totals,
    weighted_totals,
)


def test_it_multiplies_severity_occurrence_and_detection():
    assert rpn(7, 3, 4) == 84
    assert rpn(1, 1, 1) == 1
    assert rpn(10, 10, 10) == 1000


@pytest.mark.parametrize(
    ("ratings", "message"),
    [
        ((0, 5, 5), "severity must be within 1-10 (got 0)"),
        ((5, 11, 5), "occurrence must be within 1-10 (got 11)"),
        ((5, 5, 2.5), "detection must be an integer 1-10 (got 2.5)"),
        ((True, 5, 5), "severity must be an integer 1-10 (got True)"),
    ],
)
def test_it_refuses_a_rating_outside_1_10(ratings, message):
    with pytest.raises(ValueError) as caught:
        rpn(*ratings)
    assert str(caught.value) == message


def test_it_totals_the_rpn_per_architecture():
    ratings = {
        "arch1": {"cost": (5, 4, 2), "thermal": (6, 3, 4)},
        "arch2": {"cost": (5, 3, 2), "thermal": (6, 6, 4)},
    }
    assert rpn_totals(ratings) == {"arch1": 40 + 72, "arch2": 30 + 144}


def test_it_ranks_from_the_lowest_total_and_shares_ranks_on_ties():
    ranking = rank_by_total({"a": 300, "b": 100, "c": 300, "d": 500})
    assert [(r.architecture, r.total, r.rank) for r in ranking] == [
        ("b", 100, 1),
        ("a", 300, 2),
        ("c", 300, 2),
        ("d", 500, 4),
    ]


def test_it_prefers_the_minimum_total():
    assert preferred({"arch1": 903, "arch2": 1049, "arch3": 1106}) == "arch1"
    assert preferred({"x": 10, "y": 10}) == "x"  # first given wins a tie
    assert preferred({}) is None


def test_it_normalises_min_max_with_direction():
    assert normalise({"a": 10, "b": 20, "c": 15}, "lower") == {"a": 1.0, "b": 0.0, "c": 0.5}
    assert normalise({"a": 10, "b": 20, "c": 15}, "higher") == {"a": 0.0, "b": 1.0, "c": 0.5}
    assert normalise({"a": 7, "b": 7}, "lower") == {"a": 1.0, "b": 1.0}


def test_it_normalises_as_a_ratio_to_the_best():
    assert normalise({"a": 5.0, "b": 10.0}, "lower", "best_ratio") == {"a": 1.0, "b": 0.5}
    assert normalise({"a": 200.0, "b": 250.0}, "higher", "best_ratio") == {"a": 0.8, "b": 1.0}
    with pytest.raises(ValueError):
        normalise({"a": 0.0, "b": 1.0}, "lower", "best_ratio")


def test_it_refuses_an_unknown_direction_or_method():
    with pytest.raises(ValueError):
        normalise({"a": 1}, "sideways")
    with pytest.raises(ValueError):
        normalise({"a": 1}, "lower", "z_score")


def test_it_weights_the_normalised_criteria():
    criteria = [
        Criterion("cost", 2.0, "lower"),
        Criterion("range", 1.0, "higher"),
        Criterion("ivm60", 1.0, "lower"),
    ]
    scores = {
        "cost": {"a": 100, "b": 200},
        "range": {"a": 250, "b": 300},
        "ivm60": {"a": 6.0, "b": 5.0},
    }
    result = weighted_totals(criteria, scores, ["a", "b"])
    assert result.normalised["cost"] == {"a": 1.0, "b": 0.0}
    assert result.totals == {"a": pytest.approx(2 / 4), "b": pytest.approx(2 / 4)}
    scores["cost"]["b"] = 150
    result = weighted_totals(criteria, scores, ["a", "b"], "best_ratio")
    assert result.totals["a"] == pytest.approx((2 * 1 + 250 / 300 + 5 / 6) / 4)
    assert result.totals["b"] == pytest.approx((2 * 100 / 150 + 1 + 1) / 4)
    assert result.best == "a"  # 0.917 against 0.833
    assert [r.rank for r in result.ranking] == [1, 2]


def test_it_refuses_a_missing_score():
    with pytest.raises(ValueError) as caught:
        weighted_totals([Criterion("cost", 1, "lower")], {"cost": {"a": 1}}, ["a", "b"])
    assert str(caught.value) == "criterion 'cost' has no score for b"


def test_it_refuses_weights_that_sum_to_zero():
    with pytest.raises(ValueError):
        weighted_totals([Criterion("cost", 0, "lower")], {"cost": {"a": 1}}, ["a"])

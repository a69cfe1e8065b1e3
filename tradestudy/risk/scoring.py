"""Risk priority numbers and weighted trade-off totals, as pure functions (no Django).

RPN = severity x occurrence x detection, each rated 1-10; an architecture's total RPN is the sum
over the risk cases; the preferred architecture is the one with the lowest total. A trade-off
matrix normalises each criterion over the candidates (the best gets 1) and sums the normalised
scores weighted by the criterion weights (divided by the sum of the weights, so the total is in
[0, 1] whatever the weights add up to).
"""

from __future__ import annotations

from collections.abc import Hashable, Mapping, Sequence
from dataclasses import dataclass
from typing import TypeVar

K = TypeVar("K", bound=Hashable)

RATING_MIN = 1
RATING_MAX = 10
HIGHER_IS_BETTER = "higher"
LOWER_IS_BETTER = "lower"
MIN_MAX = "min_max"
BEST_RATIO = "best_ratio"


def rpn(severity: int, occurrence: int, detection: int) -> int:
    """S x O x D; each rating must be an integer 1-10 (ValueError names the bad one)."""
    for name, value in (
        ("severity", severity),
        ("occurrence", occurrence),
        ("detection", detection),
    ):
        if isinstance(value, bool) or not isinstance(value, int):
            raise ValueError(f"{name} must be an integer 1-10 (got {value!r})")
        if not RATING_MIN <= value <= RATING_MAX:
            raise ValueError(f"{name} must be within 1-10 (got {value})")
    return severity * occurrence * detection


def rpn_totals(ratings: Mapping[K, Mapping[Hashable, tuple[int, int, int]]]) -> dict[K, int]:
    """Total RPN per architecture from ``{architecture: {risk case: (S, O, D)}}``."""
    return {arch: sum(rpn(*sod) for sod in cases.values()) for arch, cases in ratings.items()}


@dataclass(frozen=True)
class Ranked:
    """One architecture's place: rank 1 is the lowest total RPN; equal totals share a rank."""

    architecture: Hashable
    total: float
    rank: int


def rank_by_total(totals: Mapping[K, float]) -> list[Ranked]:
    """Architectures from the lowest total to the highest (standard competition ranking)."""
    ordered = sorted(totals.items(), key=lambda item: item[1])  # stable: ties keep input order
    ranked: list[Ranked] = []
    for position, (arch, total) in enumerate(ordered, start=1):
        rank = ranked[-1].rank if ranked and ranked[-1].total == total else position
        ranked.append(Ranked(arch, total, rank))
    return ranked


def preferred(totals: Mapping[K, float]) -> K | None:
    """The architecture with the lowest total RPN (the first given on a tie); None if empty."""
    ranked = rank_by_total(totals)
    return ranked[0].architecture if ranked else None


def normalise(values: Mapping[K, float], direction: str, method: str = MIN_MAX) -> dict[K, float]:
    """Scores in [0, 1] with the best candidate at 1.

    ``min_max``: (v - worst) / (best - worst), so the worst gets 0; all equal gives 1 each.
    ``best_ratio``: best / v for lower-is-better, v / best for higher-is-better; needs v > 0.
    """
    if direction not in (HIGHER_IS_BETTER, LOWER_IS_BETTER):
        raise ValueError(f"direction must be {HIGHER_IS_BETTER!r} or {LOWER_IS_BETTER!r}")
    if not values:
        return {}
    lower = direction == LOWER_IS_BETTER
    best = min(values.values()) if lower else max(values.values())
    worst = max(values.values()) if lower else min(values.values())
    if method == MIN_MAX:
        if best == worst:
            return {key: 1.0 for key in values}
        return {key: (value - worst) / (best - worst) for key, value in values.items()}
    if method == BEST_RATIO:
        for key, value in values.items():
            if value <= 0:
                raise ValueError(f"best_ratio needs positive values ({key}: {value})")
        if lower:
            return {key: best / value for key, value in values.items()}
        return {key: value / best for key, value in values.items()}
    raise ValueError(f"method must be {MIN_MAX!r} or {BEST_RATIO!r} (got {method!r})")


@dataclass(frozen=True)
class Criterion:
    name: str
    weight: float
    direction: str


@dataclass(frozen=True)
class TradeOff:
    """Normalised scores ``{criterion: {architecture: score}}`` and the weighted totals."""

    normalised: dict[str, dict[Hashable, float]]
    totals: dict[Hashable, float]
    ranking: list[Ranked]

    @property
    def best(self) -> Hashable | None:
        return self.ranking[0].architecture if self.ranking else None


def weighted_totals(
    criteria: Sequence[Criterion],
    scores: Mapping[str, Mapping[K, float]],
    architectures: Sequence[K],
    method: str = MIN_MAX,
) -> TradeOff:
    """Normalise each criterion's raw scores and combine them with the weights.

    Every architecture needs a score on every criterion; a missing one is a ValueError naming
    both, because leaving it out would silently favour that architecture.
    """
    weight_sum = sum(c.weight for c in criteria)
    if any(c.weight < 0 for c in criteria):
        raise ValueError("criterion weights must be >= 0")
    if criteria and weight_sum <= 0:
        raise ValueError("the criterion weights sum to 0")
    normalised: dict[str, dict[Hashable, float]] = {}
    for c in criteria:
        raw = scores.get(c.name, {})
        missing = [arch for arch in architectures if raw.get(arch) is None]
        if missing:
            raise ValueError(f"criterion {c.name!r} has no score for {missing[0]}")
        normalised[c.name] = normalise({a: raw[a] for a in architectures}, c.direction, method)
    totals = {
        arch: (sum(c.weight * normalised[c.name][arch] for c in criteria) / weight_sum)
        if criteria
        else 0.0
        for arch in architectures
    }
    # Highest weighted total first: rank on the negated total so ties share a rank.
    ranking = [
        Ranked(r.architecture, -r.total, r.rank)
        for r in rank_by_total({arch: -total for arch, total in totals.items()})
    ]
    return TradeOff(normalised=normalised, totals=totals, ranking=ranking)

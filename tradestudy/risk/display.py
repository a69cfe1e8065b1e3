"""How the risk and trade-off matrices write their numbers: an RPN and a sum of money are whole
numbers, a simulated criterion has its figure's decimals, a normalised score and a weighted
total three decimals (never ``-0.000``). The pages and the report share these."""

from __future__ import annotations

import re
from typing import Any

from tradestudy.choices import CriterionKind
from tradestudy.formatting import capitalised, figure_definition, number
from tradestudy.models import TradeOffCriterion

SCORE_DECIMALS = 3
WEIGHT_DECIMALS = 2
RPN_DECIMALS = 0
# Units of money: whole amounts, grouped ("18,000"); cents say nothing at a choice of design.
MONEY_UNITS = frozenset({"usd", "eur", "gbp", "jpy", "cny", "chf", "$", "€", "£", "¥"})


def is_money(unit: str) -> bool:
    """Whether a unit is a currency, or thousands or millions of one ("USD", "kEUR", "$")."""
    words = re.findall(r"[a-z$€£¥]+", unit.lower())
    return any(w in MONEY_UNITS or (w[:1] in "km" and w[1:] in MONEY_UNITS) for w in words)


def criterion_decimals(criterion: TradeOffCriterion) -> int | None:
    """The decimals of a criterion's raw values; None: four significant digits (a rating)."""
    if criterion.kind == CriterionKind.RISK:
        return RPN_DECIMALS
    if criterion.kind == CriterionKind.SIMULATED and criterion.metric:
        return figure_definition(criterion.test, criterion.metric).decimals
    if is_money(criterion.unit):
        return 0
    return None


def raw_text(criterion: TradeOffCriterion, value: Any) -> str:
    """A criterion's raw value as the matrix shows it, without its unit (the header has it)."""
    return number(value, criterion_decimals(criterion))


def score_text(value: Any) -> str:
    """A normalised score or a weighted total: ``0.768``, ``0.000``."""
    return number(value, SCORE_DECIMALS)


def source_text(criterion: TradeOffCriterion) -> str:
    """Where a criterion's values come from: "Simulated figure: IVM to 60 mph (s)"."""
    kind = criterion.get_kind_display()
    if criterion.kind != CriterionKind.SIMULATED or not criterion.metric:
        return kind
    definition = figure_definition(criterion.test, criterion.metric)
    unit = f" ({definition.unit})" if definition.unit else ""
    return f"{kind}: {capitalised(definition.label)}{unit}"

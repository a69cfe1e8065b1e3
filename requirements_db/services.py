"""Requirement services: verdicts from measurable criteria, and loading a requirement set.

The requirement-set file (fixtures/requirements/*.json) holds ``requirements``, ``test_legs``
and ``test_cases``; loading it is keyed by identifier and saves only rows that differ, so
loading the same file twice changes nothing (and writes no history).
"""

from __future__ import annotations

import json
import math
from pathlib import Path
from typing import Any

from django.db import transaction

from evstudy.sync import sync_row
from requirements_db.choices import Comparator
from requirements_db.history import acting_as
from requirements_db.models import Requirement, TestCase, TestLeg

_COMPARE = {
    Comparator.LE: lambda value, threshold: value <= threshold,
    Comparator.LT: lambda value, threshold: value < threshold,
    Comparator.GE: lambda value, threshold: value >= threshold,
    Comparator.GT: lambda value, threshold: value > threshold,
    # Results are floats; "equal" means equal to within rounding noise.
    Comparator.EQ: lambda value, threshold: math.isclose(value, threshold, rel_tol=1e-9),
}


def meets(value: float, comparator: str, threshold: float) -> bool:
    """Whether ``value comparator threshold`` holds, e.g. ``meets(6.1, "<=", 6.5)``."""
    try:
        compare = _COMPARE[Comparator(comparator)]
    except ValueError:
        raise ValueError(f"comparator must be one of {', '.join(Comparator.values)}") from None
    if value is None or not math.isfinite(value):
        return False
    return compare(float(value), float(threshold))


def verdict(test_case: TestCase, results: dict[str, Any]) -> bool | None:
    """Pass/fail of a measurable test case on a result dict; None if it cannot be judged."""
    if not test_case.is_measurable or results.get(test_case.metric) is None:
        return None
    return meets(results[test_case.metric], test_case.comparator, test_case.threshold)


REQUIREMENT_FIELDS = (
    "title",
    "text",
    "category",
    "verification_method",
    "vmodel_level",
    "metric",
    "comparator",
    "threshold",
    "unit",
)
TEST_LEG_FIELDS = ("name", "kind", "description", "order")
TEST_CASE_FIELDS = (
    "title",
    "description",
    "required_signals",
    "procedure",
    "post_processing",
    "passing_criteria",
    "test",
    "metric",
    "comparator",
    "threshold",
    "unit",
)


def _defaults(item: dict, fields: tuple[str, ...], model: type) -> dict[str, Any]:
    values = {}
    for name in fields:
        field = model._meta.get_field(name)
        if name in item:
            values[name] = item[name]
        elif field.has_default():
            values[name] = field.get_default()
        else:
            values[name] = None if field.null else ""
    return values


@transaction.atomic
def load_requirement_set(path: str | Path, *, actor: str = "load_requirement_set") -> dict:
    """Create or update the requirements, legs and cases of a file; return change counts."""
    data = json.loads(Path(path).read_text(encoding="utf-8"))
    counts = {"created": 0, "changed": 0}

    def note(created: bool, changed: bool) -> None:
        counts["created" if created else "changed"] += int(created or changed)

    with acting_as(None, actor):
        requirements = {}
        for item in data["requirements"]:
            values = _defaults(item, REQUIREMENT_FIELDS, Requirement)
            req, created, changed = sync_row(
                Requirement, {"identifier": item["identifier"]}, values
            )
            requirements[req.identifier] = req
            note(created, changed)
        # Parents after every requirement exists, so a file may list them in any order.
        for item in data["requirements"]:
            parent = requirements[item["parent"]] if item.get("parent") else None
            req = requirements[item["identifier"]]
            _, created, changed = sync_row(
                Requirement, {"identifier": req.identifier}, {"parent": parent}
            )
            note(created, changed)
        legs = {}
        for item in data["test_legs"]:
            values = _defaults(item, TEST_LEG_FIELDS, TestLeg)
            leg, created, changed = sync_row(TestLeg, {"identifier": item["identifier"]}, values)
            legs[leg.identifier] = leg
            note(created, changed)
        for item in data["test_cases"]:
            values = _defaults(item, TEST_CASE_FIELDS, TestCase)
            values["leg"] = legs[item["leg"]]
            case, created, changed = sync_row(TestCase, {"identifier": item["identifier"]}, values)
            note(created, changed)
            wanted = {requirements[ident].pk for ident in item.get("requirements", [])}
            if set(case.requirements.values_list("pk", flat=True)) != wanted:
                case.requirements.set(wanted)
                counts["changed"] += int(not created)
    return counts

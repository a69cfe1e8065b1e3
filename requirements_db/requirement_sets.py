"""The requirement-set file (fixtures/requirements/*.json): requirements, test_legs and test_cases;
loading it is keyed by identifier and saves only rows that differ, so loading the same file
twice changes nothing (and writes no history)."""

from __future__ import annotations

import json
from pathlib import Path
from typing import Any

from django.core.exceptions import ValidationError
from django.db import transaction

from evstudy.projects.models import Project, default_project
from evstudy.sync import sync_row
from requirements_db.history import acting_as
from requirements_db.models import (
    Requirement,
    TestCase,
    TestLeg,
)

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
    "scenario",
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


class RequirementSetError(ValueError):
    """A requirement set refused as a whole: ``where`` names the item at fault (a file line, a
    ReqIF element, or ``test_cases[3]``), the message the field and the problem."""

    def __init__(self, where: str, message: str):
        self.where = where
        self.message = message
        super().__init__(f"{where}: {message}" if where else message)


def _messages(error: ValidationError) -> str:
    if hasattr(error, "error_dict"):
        return "; ".join(
            f"{field}: {' '.join(messages)}" for field, messages in error.message_dict.items()
        )
    return " ".join(error.messages)


def load_requirement_set(path: str | Path, *, actor: str = "load_requirement_set") -> dict:
    """Create or update the requirements, legs and cases of a file; return change counts."""
    data = json.loads(Path(path).read_text(encoding="utf-8"))
    return apply_requirement_set(data, actor=actor)


@transaction.atomic
def apply_requirement_set(
    data: dict,
    *,
    actor: str = "load_requirement_set",
    user: Any = None,
    where: Any = None,
    project: Any = None,
) -> dict:
    """Create or update the requirements, legs and cases of a requirement-set dict (the
    fixture file's shape), keyed by identifier; return change counts.

    ``project`` (a Project or an id; None: the default project): identifiers are the
    project's, looked up and created there; another project may use the same ones.

    All or nothing: a row that is refused (full_clean) or a reference to an identifier that is
    neither in the set nor in the database raises RequirementSetError, naming the item by
    ``where(kind, index)`` (default ``requirements[3]``), and nothing is written. Rows not in
    the set are left as they are.
    """
    counts = {"created": 0, "changed": 0}
    where = where or (lambda kind, index: f"{kind}[{index}]")

    def note(created: bool, changed: bool) -> None:
        counts["created" if created else "changed"] += int(created or changed)

    if project is None:
        owner = default_project()
    else:
        owner = project if isinstance(project, Project) else Project.objects.get(pk=project)

    def synced(kind: str, index: int, model: type, item: dict, values: dict):
        if model.project_path == "project":
            values = {**values, "project": owner}
        among = model.objects.filter(**{model.project_path: owner})
        try:
            return sync_row(model, {"identifier": item["identifier"]}, values, among=among)
        except ValidationError as exc:
            raise RequirementSetError(where(kind, index), _messages(exc)) from None

    def lookup(kind: str, index: int, model: type, known: dict, identifier: str, field: str):
        rows = model.objects.filter(identifier=identifier, **{model.project_path: owner})
        row = known.get(identifier) or rows.first()
        if row is None:
            raise RequirementSetError(
                where(kind, index), f"{field}: no {model._meta.verbose_name} {identifier!r}"
            )
        return row

    with acting_as(user, actor):
        requirements = {}
        for index, item in enumerate(data.get("requirements", [])):
            values = _defaults(item, REQUIREMENT_FIELDS, Requirement)
            req, created, changed = synced("requirements", index, Requirement, item, values)
            requirements[req.identifier] = req
            note(created, changed)
        # Parents after every requirement exists, so a file may list them in any order.
        for index, item in enumerate(data.get("requirements", [])):
            parent = None
            if item.get("parent"):
                parent = lookup(
                    "requirements", index, Requirement, requirements, item["parent"], "parent"
                )
            _, created, changed = synced(
                "requirements", index, Requirement, item, {"parent": parent}
            )
            note(created, changed)
        legs = {}
        for index, item in enumerate(data.get("test_legs", [])):
            values = _defaults(item, TEST_LEG_FIELDS, TestLeg)
            leg, created, changed = synced("test_legs", index, TestLeg, item, values)
            legs[leg.identifier] = leg
            note(created, changed)
        for index, item in enumerate(data.get("test_cases", [])):
            values = _defaults(item, TEST_CASE_FIELDS, TestCase)
            values["leg"] = lookup("test_cases", index, TestLeg, legs, item.get("leg", ""), "leg")
            case, created, changed = synced("test_cases", index, TestCase, item, values)
            note(created, changed)
            wanted = {
                lookup("test_cases", index, Requirement, requirements, ident, "requirements").pk
                for ident in item.get("requirements", [])
            }
            if set(case.requirements.values_list("pk", flat=True)) != wanted:
                case.requirements.set(wanted)
                counts["changed"] += int(not created)
    return counts

"""Record every change to requirements and test cases as a ChangeRecord.

Signal handlers compare a row with its stored state before each save and write one record with
the changed fields (old -> new); linked-requirement changes of a test case are recorded too. The
acting user comes from a context variable that HistoryUserMiddleware sets per request and that
scripts set with ``acting_as(user=None, name="load_reference_data")``; a signal cannot see the
request, and passing the user through every save call would miss changes made elsewhere.
"""

from __future__ import annotations

import datetime
import decimal
import uuid
from collections.abc import Callable, Iterator
from contextlib import contextmanager
from contextvars import ContextVar
from typing import Any

from django.contrib.contenttypes.models import ContentType
from django.db import models
from django.db.models.signals import m2m_changed, post_delete, post_save, pre_save
from django.http import HttpRequest, HttpResponse

from requirements_db.choices import ChangeAction
from requirements_db.models import ChangeRecord, Requirement, TestCase

TRACKED_MODELS = (Requirement, TestCase)
# Bookkeeping columns whose change is not a change of the requirement itself.
UNTRACKED_FIELDS = {"id", "created_at", "updated_at"}

_actor: ContextVar[tuple[Any, str] | None] = ContextVar("history_actor", default=None)


@contextmanager
def acting_as(user: Any = None, name: str = "") -> Iterator[None]:
    """Attribute the changes made inside the block to ``user`` (or to ``name``)."""
    token = _actor.set((user, name or getattr(user, "username", "")))
    try:
        yield
    finally:
        _actor.reset(token)


class HistoryUserMiddleware:
    """Attribute changes made while serving a request to the signed-in user."""

    def __init__(self, get_response: Callable[[HttpRequest], HttpResponse]):
        self.get_response = get_response

    def __call__(self, request: HttpRequest) -> HttpResponse:
        user = getattr(request, "user", None)
        if user is None or not user.is_authenticated:
            return self.get_response(request)
        with acting_as(user):
            return self.get_response(request)


def _plain(value: Any) -> Any:
    """A JSON-friendly copy of a field value."""
    if isinstance(value, (datetime.date, datetime.time, decimal.Decimal, uuid.UUID)):
        return str(value)
    return value


def tracked_values(instance: models.Model) -> dict[str, Any]:
    """The tracked fields of a row; a foreign key as the related row's text."""
    values = {}
    for field in instance._meta.concrete_fields:
        if field.name in UNTRACKED_FIELDS:
            continue
        if field.is_relation:
            related_id = getattr(instance, field.attname)
            values[field.name] = None if related_id is None else str(getattr(instance, field.name))
        else:
            values[field.name] = _plain(field.value_from_object(instance))
    return values


def _record(instance: models.Model, action: str, changes: dict[str, list[Any]]) -> None:
    actor = _actor.get()
    user, name = actor if actor else (None, "")
    ChangeRecord.objects.create(
        content_type=ContentType.objects.get_for_model(type(instance)),
        object_id=str(instance.pk),
        object_repr=str(instance)[:300],
        action=action,
        changes=changes,
        changed_by=user if getattr(user, "pk", None) else None,
        changed_by_name=name[:150],
    )


def _before_save(sender: type[models.Model], instance: models.Model, **kwargs: Any) -> None:
    if kwargs.get("raw") or instance.pk is None:
        instance._history_before = None
        return
    stored = sender._default_manager.filter(pk=instance.pk).first()
    instance._history_before = tracked_values(stored) if stored is not None else None


def _after_save(
    sender: type[models.Model], instance: models.Model, created: bool, **kwargs: Any
) -> None:
    if kwargs.get("raw"):
        return
    before = getattr(instance, "_history_before", None)
    after = tracked_values(instance)
    if created or before is None:
        changes = {name: [None, value] for name, value in after.items() if value not in (None, "")}
        _record(instance, ChangeAction.CREATED, changes)
        return
    changes = {
        name: [before[name], value] for name, value in after.items() if before[name] != value
    }
    if changes:  # a save that changes nothing is not a change
        _record(instance, ChangeAction.CHANGED, changes)


def _after_delete(sender: type[models.Model], instance: models.Model, **kwargs: Any) -> None:
    before = tracked_values(instance)
    _record(instance, ChangeAction.DELETED, {n: [v, None] for n, v in before.items()})


def _linked_identifiers(test_case: TestCase) -> list[str]:
    return sorted(test_case.requirements.values_list("identifier", flat=True))


def _requirement_links_changed(
    sender: Any, instance: models.Model, action: str, reverse: bool, pk_set: set | None, **kw: Any
) -> None:
    """Record the change of a test case's linked requirements, from either side of the link."""
    if action not in (
        "pre_add",
        "pre_remove",
        "pre_clear",
        "post_add",
        "post_remove",
        "post_clear",
    ):
        return
    if not reverse:
        test_cases = [instance]
    elif pk_set is not None:
        test_cases = list(TestCase.objects.filter(pk__in=pk_set))
    else:  # clearing from the requirement's side: every test case linked to it
        test_cases = list(instance.test_cases.all()) if action == "pre_clear" else []
    if action.startswith("pre_"):
        pending = {tc.pk: _linked_identifiers(tc) for tc in test_cases}
        instance._history_links = pending
        return
    pending = getattr(instance, "_history_links", {})
    for tc_pk, before in pending.items():
        test_case = TestCase.objects.get(pk=tc_pk)
        after = _linked_identifiers(test_case)
        if after != before:
            _record(test_case, ChangeAction.CHANGED, {"requirements": [before, after]})
    instance._history_links = {}


def connect() -> None:
    """Connect the handlers (called once from the app's ready())."""
    for model in TRACKED_MODELS:
        uid = f"history-{model.__name__}"
        pre_save.connect(_before_save, sender=model, dispatch_uid=f"{uid}-pre")
        post_save.connect(_after_save, sender=model, dispatch_uid=f"{uid}-post")
        post_delete.connect(_after_delete, sender=model, dispatch_uid=f"{uid}-delete")
    m2m_changed.connect(
        _requirement_links_changed,
        sender=TestCase.requirements.through,
        dispatch_uid="history-testcase-requirements",
    )


def history_of(instance: models.Model) -> models.QuerySet[ChangeRecord]:
    """The change records of one row, newest first."""
    return ChangeRecord.objects.filter(
        content_type=ContentType.objects.get_for_model(type(instance)), object_id=str(instance.pk)
    )

"""Create-or-update of one row that saves only when something differs.

Reference-data loaders use it so that a second load writes nothing: no new rows, no bumped
``updated_at``, no change-history entries.
"""

from __future__ import annotations

from typing import Any

from django.db import models


def _differs(instance: models.Model, name: str, value: Any) -> bool:
    field = instance._meta.get_field(name)
    if field.is_relation:
        return getattr(instance, field.attname) != (value.pk if value is not None else None)
    return getattr(instance, name) != value


def sync_row(
    model: type[models.Model],
    lookup: dict[str, Any],
    values: dict[str, Any],
    *,
    among: models.QuerySet | None = None,
) -> tuple[models.Model, bool, bool]:
    """Get the row matching ``lookup`` (among the rows of ``among``, default all) and give it
    ``values``; return (row, created, changed).

    The row is validated with full_clean() before it is written, so bad reference data fails
    with the field at fault instead of reaching the database.
    """
    rows = model._default_manager.all() if among is None else among
    instance = rows.filter(**lookup).first()
    if instance is None:
        instance = model(**lookup, **values)
        instance.full_clean()
        instance.save()
        return instance, True, False
    changed = [name for name, value in values.items() if _differs(instance, name, value)]
    if not changed:
        return instance, False, False
    for name in changed:
        setattr(instance, name, values[name])
    instance.full_clean()
    instance.save()
    return instance, False, True

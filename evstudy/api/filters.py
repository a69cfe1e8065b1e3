"""Declarative query-parameter filters for list endpoints.

A viewset lists its filters as ``query_filters = {"status": Filter("status", choices=...),
"architecture": Filter("architecture_id", int)}``; the backend applies them, refuses a bad
value with a 400 naming the parameter, and describes them in the OpenAPI schema. A handful of
exact-match filters is all the API needs, which is not worth a dependency.
"""

from __future__ import annotations

import uuid
from collections.abc import Callable, Sequence
from dataclasses import dataclass
from typing import Any

from rest_framework import exceptions
from rest_framework.filters import BaseFilterBackend

from evstudy.projects import access

TRUE = ("true", "1", "yes")
FALSE = ("false", "0", "no")


def parse_boolean(value: str) -> bool:
    if value.lower() in TRUE:
        return True
    if value.lower() in FALSE:
        return False
    raise ValueError("must be true or false")


def _integer(value: str) -> int:
    try:
        number = int(value)
    except ValueError:
        raise ValueError("must be a whole number") from None
    # ids are 64-bit: a larger number matches nothing, and SQLite cannot even compare it
    if not -(2**63) <= number < 2**63:
        raise ValueError("is out of range")
    return number


def _uuid(value: str) -> uuid.UUID:
    try:
        return uuid.UUID(value)
    except ValueError:
        raise ValueError("must be a UUID") from None


PARSERS: dict[type, Callable[[str], Any]] = {str: str, int: _integer, bool: parse_boolean}
SCHEMA_TYPES = {str: "string", int: "integer", bool: "boolean", uuid.UUID: "string"}
PARSERS[uuid.UUID] = _uuid


@dataclass(frozen=True)
class Filter:
    """One exact-match filter: the ORM lookup, the value type, optional allowed values."""

    lookup: str
    kind: type = str
    choices: Sequence[str] = ()
    description: str = ""

    def parse(self, raw: str) -> Any:
        if "\x00" in raw:
            # PostgreSQL cannot compare text with a NUL character in it.
            raise ValueError("must not contain NUL characters")
        if self.choices and raw not in self.choices:
            raise ValueError(f"must be one of {', '.join(self.choices)}")
        return PARSERS[self.kind](raw)


class QueryParamFilterBackend(BaseFilterBackend):
    def filter_queryset(self, request, queryset, view):
        filters: dict[str, Filter] = getattr(view, "query_filters", {})
        errors: dict[str, list[str]] = {}
        for name, spec in filters.items():
            raw = request.query_params.get(name)
            if raw is None or raw == "":
                continue
            try:
                queryset = queryset.filter(**{spec.lookup: spec.parse(raw)})
            except ValueError as exc:
                errors[name] = [str(exc)]
        if errors:
            raise exceptions.ValidationError(errors)
        return queryset

    def get_schema_operation_parameters(self, view):
        parameters = []
        for name, spec in getattr(view, "query_filters", {}).items():
            schema: dict[str, Any] = {"type": SCHEMA_TYPES[spec.kind]}
            if spec.kind is uuid.UUID:
                schema["format"] = "uuid"
            if spec.choices:
                schema["enum"] = list(spec.choices)
            parameters.append(
                {
                    "name": name,
                    "required": False,
                    "in": "query",
                    "description": spec.description or f"only rows whose {name} equals this",
                    "schema": schema,
                }
            )
        return parameters


class ProjectFilterBackend(BaseFilterBackend):
    """Only what the user may see: every list and every object lookup (``get_object``) of a
    project-owned model goes through this, so an outsider's request for an object is a 404."""

    def filter_queryset(self, request, queryset, view):
        if access.is_scoped(queryset.model):
            return access.visible(queryset, request.user)
        return queryset

"""Bridge between the vehicle-spec/1 schema (simcore.spec) and the library models.

simcore.spec.SCHEMA is the one authority on the spec's keys, defaults and bounds. This module
derives model-field validators and help texts from it, and holds the mixin that turns a library
row into its spec fragment and back. A column that is NULL means "the key is absent from the
document" (simcore then applies its default), which is what makes the round trip lossless.
"""

from __future__ import annotations

import copy
import re
from typing import Any

from django.core.exceptions import ValidationError
from django.db import models
from django.utils.deconstruct import deconstructible

from simcore.errors import SpecError
from simcore.spec import SCHEMA, SCHEMA_ID, Field, parse_spec

# Where each library model's fragment sits in a document.
SECTIONS = {"body": "body", "battery": "battery", "drive_unit": "drive_units"}


def schema_field(section: str, key: str) -> Field:
    """The schema's Field for ``key`` of a section ("body", "battery" or "drive_unit")."""
    return SCHEMA[SECTIONS[section]].children[key]


def _bound_text(f: Field) -> str:
    parts = []
    if f.minimum is not None:
        parts.append(f"{'>' if f.exclusive_minimum else '>='} {f.minimum:g}")
    if f.maximum is not None:
        parts.append(f"{'<' if f.exclusive_maximum else '<='} {f.maximum:g}")
    return " and ".join(parts)


@deconstructible
class SpecBoundValidator:
    """Refuse a number outside the bounds simcore.spec.SCHEMA gives its key.

    The bounds are looked up when validating, not copied into the migration, so a change of
    the schema applies here at once.
    """

    def __init__(self, section: str, key: str):
        self.section = section
        self.key = key

    def __call__(self, value: Any) -> None:
        if value is None:
            return
        f = schema_field(self.section, self.key)
        low_bad = f.minimum is not None and (
            value <= f.minimum if f.exclusive_minimum else value < f.minimum
        )
        high_bad = f.maximum is not None and (
            value >= f.maximum if f.exclusive_maximum else value > f.maximum
        )
        if low_bad or high_bad:
            raise ValidationError(
                "%(key)s must be %(bounds)s (got %(value)s)",
                code="out_of_bounds",
                params={"key": self.key, "bounds": _bound_text(f), "value": f"{value:g}"},
            )

    def __eq__(self, other: object) -> bool:
        return isinstance(other, SpecBoundValidator) and (self.section, self.key) == (
            other.section,
            other.key,
        )


def spec_help(section: str, key: str) -> str:
    """Help text from the schema: its doc, bounds and default."""
    f = schema_field(section, key)
    parts = [f.doc] if f.doc else []
    bounds = _bound_text(f)
    if bounds:
        parts.append(f"must be {bounds}")
    if f.default is not None:
        parts.append(f"blank: simcore default {f.default!r}")
    elif not f.required:
        parts.append("blank: left to simcore")
    return "; ".join(parts)


def spec_number(section: str, key: str, **kwargs: Any) -> models.FloatField:
    """A FloatField for a numeric spec key; NULL unless the key is required.

    The help text is not set here but by the admin (spec_help) so that editing a doc string in
    the schema does not call for a migration.
    """
    required = schema_field(section, key).required
    return models.FloatField(
        null=not required,
        blank=not required,
        validators=[SpecBoundValidator(section, key)],
        **kwargs,
    )


def spec_object(section: str, key: str) -> models.JSONField:
    """A JSONField holding a nested spec object verbatim (checked by parse_spec in clean())."""
    return models.JSONField(null=True, blank=True)


def notes_field() -> models.JSONField:
    return models.JSONField(
        null=True, blank=True, help_text="provenance: a string or an object; kept, never used"
    )


def extra_field() -> models.JSONField:
    # Keys the schema has but this model has no column for yet (or keys given as null), kept
    # so that a document still comes back exactly as it was given.
    return models.JSONField(default=dict, blank=True, help_text="other spec keys, kept verbatim")


# A body and a drive unit that parse_spec accepts, to validate one fragment on its own.
_MINIMAL_BODY = {
    "mass_kg": 1000,
    "road_load": {"epa_A_lbf": 0, "epa_B_lbf_per_mph": 0, "epa_C_lbf_per_mph2": 0},
}
_MINIMAL_DRIVE_UNIT = {"axle": "rear", "peak_power_kw": 100}


def document_for_fragment(section: str, fragment: dict) -> tuple[dict, str]:
    """A minimal document holding ``fragment``, and the path prefix of its errors."""
    doc: dict[str, Any] = {"schema": SCHEMA_ID, "name": "fragment check", "body": _MINIMAL_BODY}
    if section == "body":
        doc["body"] = fragment
        doc["drive_units"] = [_MINIMAL_DRIVE_UNIT]
        return doc, "body"
    if section == "battery":
        doc["battery"] = fragment
        doc["drive_units"] = [_MINIMAL_DRIVE_UNIT]
        return doc, "battery"
    doc["drive_units"] = [{"axle": "front", **fragment}]
    return doc, "drive_units[0]"


_FIRST_KEY = re.compile(r"^\.?([A-Za-z_][A-Za-z0-9_]*)(.*)$")


def split_error_path(path: str, prefix: str) -> tuple[str | None, str]:
    """The first key below ``prefix`` in a SpecError path, and the rest of the path."""
    if not path.startswith(prefix):
        return None, path
    match = _FIRST_KEY.match(path[len(prefix) :])
    if not match:
        return None, path
    return match.group(1), match.group(2).lstrip(".")


class SpecFragmentModel(models.Model):
    """A library row that is one object of a vehicle-spec/1 document (body, battery, unit).

    Subclasses set ``spec_section`` and declare one column per schema key (``spec_number`` /
    ``spec_object``), plus ``notes`` and ``extra``.
    """

    spec_section = ""
    # Keys that belong to the row but not to its spec fragment (library labels, timestamps).
    non_spec_fields: tuple[str, ...] = ()

    class Meta:
        abstract = True

    @classmethod
    def spec_keys(cls) -> list[str]:
        """The schema keys that have a column on this model."""
        children = SCHEMA[SECTIONS[cls.spec_section]].children
        names = {f.name for f in cls._meta.get_fields()}
        return [key for key in children if key in names and key not in cls.non_spec_fields]

    @classmethod
    def values_from_fragment(cls, fragment: dict) -> dict[str, Any]:
        """Column values for a (validated) spec fragment; absent keys become NULL."""
        keys = cls.spec_keys()
        values: dict[str, Any] = {key: None for key in keys}
        values["notes"] = None
        values["extra"] = {}
        for key, value in fragment.items():
            if key == "notes":
                values["notes"] = copy.deepcopy(value)
            elif key in keys and value is not None:
                values[key] = copy.deepcopy(value)
            else:
                values["extra"][key] = copy.deepcopy(value)
        return values

    def to_spec_fragment(self) -> dict[str, Any]:
        """This row as its object of a vehicle-spec/1 document, with only the keys it has."""
        fragment: dict[str, Any] = {}
        for key in self.spec_keys():
            value = getattr(self, key)
            if value is not None:
                fragment[key] = copy.deepcopy(value)
        if self.notes is not None:
            fragment["notes"] = copy.deepcopy(self.notes)
        for key, value in (self.extra or {}).items():
            fragment[key] = copy.deepcopy(value)
        return fragment

    def _error_field(self, key: str | None) -> str:
        if key == "notes" or key in self.spec_keys():
            return key
        return "extra" if key else "__all__"

    def clean(self) -> None:
        super().clean()
        if not isinstance(self.extra, dict):
            raise ValidationError({"extra": "must be an object"})
        doc, prefix = document_for_fragment(self.spec_section, self.to_spec_fragment())
        try:
            parse_spec(doc)
        except SpecError as exc:
            key, rest = split_error_path(exc.field, prefix)
            field = self._error_field(key)
            if field in self.spec_keys() and self._has_own_error(field):
                return  # the column's own validator already reported it
            message = f"{rest}: {exc.message}" if rest else exc.message
            raise ValidationError({field: message}) from None

    def _has_own_error(self, name: str) -> bool:
        field = self._meta.get_field(name)
        value = getattr(self, name)
        if value is None:
            return not field.null
        try:
            field.run_validators(value)
        except ValidationError:
            return True
        return False

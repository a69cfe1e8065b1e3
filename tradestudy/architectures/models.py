"""A candidate powertrain architecture: one vehicle-spec/1 document built from library rows."""

from __future__ import annotations

import copy
from typing import Any

from django.core.exceptions import ValidationError
from django.db import models

from evstudy.projects.models import project_field, unique_in_project
from simcore.errors import SpecError
from simcore.spec import SCHEMA, SCHEMA_ID, parse_spec
from tradestudy.choices import Axle, DriveUnitOrder
from tradestudy.library.models import Battery, DriveUnit, VehicleBody
from tradestudy.spec_fields import extra_field, notes_field, split_error_path


class Architecture(models.Model):
    """Body + battery + optional front and rear drive units + controller calibration.

    ``controller`` and ``environment`` hold the spec's objects verbatim; a NULL battery,
    controller or environment means the document leaves them to simcore's defaults.
    """

    name = models.CharField(max_length=200, help_text="the spec's name; unique in the project")
    body = models.ForeignKey(VehicleBody, on_delete=models.PROTECT, related_name="architectures")
    battery = models.ForeignKey(
        Battery,
        on_delete=models.PROTECT,
        null=True,
        blank=True,
        related_name="architectures",
        help_text="blank: simcore's default battery",
    )
    front_drive_unit = models.ForeignKey(
        DriveUnit,
        on_delete=models.PROTECT,
        null=True,
        blank=True,
        related_name="front_of_architectures",
    )
    rear_drive_unit = models.ForeignKey(
        DriveUnit,
        on_delete=models.PROTECT,
        null=True,
        blank=True,
        related_name="rear_of_architectures",
    )
    drive_unit_order = models.CharField(
        max_length=20, choices=DriveUnitOrder, default=DriveUnitOrder.FRONT_FIRST
    )
    controller = models.JSONField(
        null=True,
        blank=True,
        help_text="controller calibration (strategy, regen, pedal map, derates, driver); "
        "blank: simcore defaults",
    )
    environment = models.JSONField(
        null=True, blank=True, help_text="ambient temperature, pressure, wind, grade"
    )
    notes = notes_field()
    extra = extra_field()
    # A calibration saves its fit as a new architecture; the original is never overwritten.
    derived_from = models.ForeignKey(
        "self",
        on_delete=models.SET_NULL,
        null=True,
        blank=True,
        related_name="derived_versions",
        help_text="the architecture this one is a calibrated version of",
    )
    created_at = models.DateTimeField(auto_now_add=True)
    updated_at = models.DateTimeField(auto_now=True)

    project = project_field()

    project_path = "project"

    class Meta:
        ordering = ["name"]
        constraints = [
            models.UniqueConstraint(
                fields=["project", "name"], name="architecture_name_per_project"
            ),
            models.CheckConstraint(
                condition=models.Q(front_drive_unit__isnull=False)
                | models.Q(rear_drive_unit__isnull=False),
                name="architecture_has_a_drive_unit",
                violation_error_message="An architecture needs a front or a rear drive unit.",
            ),
        ]

    def __str__(self) -> str:
        return self.name

    # -----------------------------------------------------------------------------------------
    # The spec document

    def drive_units_by_axle(self) -> list[tuple[str, DriveUnit]]:
        """The (axle, drive unit) pairs in the document's order."""
        pairs = [(Axle.FRONT, self.front_drive_unit), (Axle.REAR, self.rear_drive_unit)]
        if self.drive_unit_order == DriveUnitOrder.REAR_FIRST:
            pairs.reverse()
        return [(str(axle), unit) for axle, unit in pairs if unit is not None]

    def to_spec(self) -> dict[str, Any]:
        """This architecture as a vehicle-spec/1 document, holding only the keys it was given."""
        document: dict[str, Any] = {"schema": SCHEMA_ID, "name": self.name}
        document["body"] = self.body.to_spec_fragment()
        if self.battery is not None:
            document["battery"] = self.battery.to_spec_fragment()
        document["drive_units"] = [
            {"axle": axle, **unit.to_spec_fragment()} for axle, unit in self.drive_units_by_axle()
        ]
        if self.controller is not None:
            document["controller"] = copy.deepcopy(self.controller)
        if self.environment is not None:
            document["environment"] = copy.deepcopy(self.environment)
        if self.notes is not None:
            document["notes"] = copy.deepcopy(self.notes)
        for key, value in (self.extra or {}).items():
            document[key] = copy.deepcopy(value)
        return document

    @property
    def strategy(self) -> str:
        """The torque-distribution strategy the spec selects (simcore's default if unset)."""
        value = (self.controller or {}).get("strategy")
        return value.upper() if value else SCHEMA["controller"].children["strategy"].default

    @property
    def regen(self) -> bool:
        value = (self.controller or {}).get("regen")
        return SCHEMA["controller"].children["regen"].default if value is None else value

    @property
    def layout(self) -> str:
        """AWD, FWD or RWD."""
        if self.front_drive_unit_id and self.rear_drive_unit_id:
            return "AWD"
        return "FWD" if self.front_drive_unit_id else "RWD"

    def clean(self) -> None:
        super().clean()
        unique_in_project(self, "name")
        if self.front_drive_unit_id is None and self.rear_drive_unit_id is None:
            raise ValidationError(
                {"front_drive_unit": "an architecture needs a front or a rear drive unit (or both)"}
            )
        if self.controller is not None and not isinstance(self.controller, dict):
            raise ValidationError({"controller": "must be an object"})
        if self.environment is not None and not isinstance(self.environment, dict):
            raise ValidationError({"environment": "must be an object"})
        if not isinstance(self.extra, dict):
            raise ValidationError({"extra": "must be an object"})
        if self.body_id is None:
            return  # the body field reports itself as required
        try:
            parse_spec(self.to_spec())
        except SpecError as exc:
            raise ValidationError({self._field_for_error(exc.field): str(exc)}) from None

    def _field_for_error(self, path: str) -> str:
        """The form field a spec error belongs to."""
        top, rest = split_error_path(path, "")
        if top == "drive_units":
            order = [axle for axle, _ in self.drive_units_by_axle()]
            index = rest[1:].split("]", 1)[0] if rest.startswith("[") else ""
            if index.isdigit() and int(index) < len(order):
                return f"{order[int(index)]}_drive_unit"
            return "front_drive_unit"
        if top in ("name", "body", "battery", "controller", "environment", "notes"):
            return top
        return "extra" if top else "__all__"

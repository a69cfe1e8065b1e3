"""Trade-study services: architectures from and to vehicle-spec/1, drive cycles, risk and
trade-off matrices from the database.

Views, admin actions, commands and tasks call these; the arithmetic of RPN and trade-off totals
is in tradestudy.risk (pure functions).
"""

from __future__ import annotations

import copy
import json
from pathlib import Path

from django.db import transaction
from django.db.models import Q

from evstudy.projects.models import Project, default_project
from simcore.spec import parse_spec
from tradestudy.choices import Axle, DriveUnitOrder
from tradestudy.models import (
    Architecture,
    Battery,
    DriveUnit,
    VehicleBody,
)
from tradestudy.spec_fields import SpecFragmentModel

# ---------------------------------------------------------------------------------------------
# Architectures <-> vehicle-spec/1


def library_row(
    model: type[SpecFragmentModel],
    fragment: dict,
    label: str | None = None,
    project: int | None = None,
) -> SpecFragmentModel:
    """The library row whose spec fragment equals ``fragment``; created if there is none.

    Rows are shared: the same drive unit in two architectures is one row. A difference in any
    key (or in the notes) makes a separate row, so each architecture keeps its exact document.
    Only rows of ``project`` (an id) or of the shared library are candidates; a new row goes to
    ``project`` (the shared library when None).
    """
    values = model.values_from_fragment(fragment)
    # Narrow the candidates on one indexed-enough column, then compare whole fragments.
    key = {"drive_unit": "peak_power_kw", "body": "mass_kg", "battery": "capacity_kwh"}[
        model.spec_section
    ]
    candidates = model.objects.filter(Q(project_id=project) | Q(project__isnull=True))
    for row in candidates.filter(**{key: values[key]}).order_by("id"):
        if row.to_spec_fragment() == fragment:
            return row
    if label is not None:
        values["name"] = label
    row = model(**values, project_id=project)
    row.full_clean()
    row.save()
    return row


def _document_extra(document: dict) -> dict:
    """Top-level keys without a column of their own, kept verbatim.

    parse_spec has already refused unknown keys, so these are schema keys newer than this
    model, or a block given explicitly as null (which simcore reads as absent).
    """
    columns = {"schema", "name", "body", "battery", "drive_units", "controller", "environment"}
    return {
        key: copy.deepcopy(value)
        for key, value in document.items()
        if key != "notes" and (key not in columns or value is None)
    }


@transaction.atomic
def architecture_from_spec(
    document: dict,
    *,
    architecture: Architecture | None = None,
    project: Project | int | None = None,
) -> Architecture:
    """Create an architecture from a vehicle-spec/1 document (or replace ``architecture``'s).

    The document is validated with simcore.spec.parse_spec first (SpecError names the field);
    body, battery and drive units reuse identical library rows of the project or the shared
    library, or create new ones in the project. The document is not modified, and
    ``to_spec()`` of the result returns an equal document. ``project``: where a new
    architecture goes (the default project when None; its library rows then go to the shared
    library); a replaced one keeps its project.
    """
    parse_spec(document)
    if isinstance(project, Project):
        project = project.pk
    if architecture is not None:
        project = architecture.project_id
    name = document["name"]
    body = library_row(VehicleBody, document["body"], label=name, project=project)
    battery = None
    if "battery" in document and document["battery"] is not None:
        battery = library_row(
            Battery, document["battery"], label=f"{name} battery", project=project
        )
    units: dict[str, DriveUnit] = {}
    for item in document["drive_units"]:
        fragment = {k: v for k, v in item.items() if k != "axle"}
        units[item["axle"]] = library_row(DriveUnit, fragment, project=project)
    axles = [item["axle"] for item in document["drive_units"]]
    order = (
        DriveUnitOrder.REAR_FIRST
        if axles and axles[0] == Axle.REAR and len(axles) > 1
        else DriveUnitOrder.FRONT_FIRST
    )
    values = {
        "name": name,
        "body": body,
        "battery": battery,
        "front_drive_unit": units.get(Axle.FRONT),
        "rear_drive_unit": units.get(Axle.REAR),
        "drive_unit_order": order,
        "controller": copy.deepcopy(document.get("controller")),
        "environment": copy.deepcopy(document.get("environment")),
        "notes": copy.deepcopy(document.get("notes")),
        "extra": _document_extra(document),
    }
    if architecture is None:
        architecture = Architecture(**values)
        if project is not None:
            architecture.project_id = project
    else:
        for field, value in values.items():
            setattr(architecture, field, value)
    architecture.full_clean()
    architecture.save()
    return architecture


def load_architecture_file(path: str | Path) -> tuple[Architecture, bool]:
    """Create or update the architecture of a spec file; return it and whether it changed.

    Keyed by the spec's name; an architecture whose document already equals the file's is
    left untouched.
    """
    document = json.loads(Path(path).read_text(encoding="utf-8"))
    existing = Architecture.objects.filter(
        project=default_project(), name=document.get("name")
    ).first()
    if existing is not None and existing.to_spec() == document:
        return existing, False
    return architecture_from_spec(document, architecture=existing), True


# ---------------------------------------------------------------------------------------------
# Drive cycles


# ---------------------------------------------------------------------------------------------
# Risk (RPN) matrix


# ---------------------------------------------------------------------------------------------
# Trade-off matrix


# ---------------------------------------------------------------------------------------------
# Studies and runs executed in this process (tradestudy.jobs submits them to workers)

"""Changing who is in a project, and its design of record: the rules the API and the pages
share."""

from __future__ import annotations

from django.core.exceptions import ValidationError
from django.db import transaction

from .models import Membership, Project, Role, design_of_record_error

LAST_OWNER = "a project keeps at least one owner: make another member owner first"


@transaction.atomic
def create_project(user, name: str, description: str = "") -> Project:
    """A new project whose creator is its owner."""
    project = Project(name=name, description=description)
    project.full_clean()
    project.save()
    Membership.objects.create(project=project, user=user, role=Role.OWNER)
    return project


@transaction.atomic
def choose_design_of_record(project: Project, architecture) -> Project:
    """Make ``architecture`` (one of the project's, or None) its design of record
    (ValidationError on design_of_record for another project's)."""
    problem = design_of_record_error(project, architecture)
    if problem:
        raise ValidationError({"design_of_record": problem})
    project.design_of_record = architecture
    project.save(update_fields=["design_of_record"])
    return project


def _is_last_owner(membership: Membership) -> bool:
    if membership.role != Role.OWNER:
        return False
    owners = Membership.objects.select_for_update().filter(
        project_id=membership.project_id, role=Role.OWNER
    )
    return not owners.exclude(pk=membership.pk).exists()


@transaction.atomic
def change_role(membership: Membership, role: str) -> Membership:
    """Give a member another role; the last owner keeps theirs (ValidationError on role)."""
    if role not in Role.values:
        raise ValidationError({"role": f"must be one of {', '.join(Role.values)}"})
    if role != Role.OWNER and _is_last_owner(membership):
        raise ValidationError({"role": LAST_OWNER})
    membership.role = role
    membership.save(update_fields=["role"])
    return membership


@transaction.atomic
def remove_member(membership: Membership) -> None:
    """Take a member out of the project; not its last owner (ValidationError on role)."""
    if _is_last_owner(membership):
        raise ValidationError({"role": LAST_OWNER})
    membership.delete()

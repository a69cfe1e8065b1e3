"""Project memberships for test users."""

from __future__ import annotations

from evstudy.projects.models import Membership, Role, default_project


def join(user, role: str = Role.EDITOR, project=None):
    """Make ``user`` a member of ``project`` (the default project) with ``role``; returns it."""
    Membership.objects.update_or_create(
        project=project or default_project(), user=user, defaults={"role": role}
    )
    return user

"""The project roles on the pages: what a view needs besides ``access.visible`` (detail pages
fetch from a visible queryset, so an outsider gets a 404) and ``access.require_object`` (an
action on an object needs the editor role there, else a 403)."""

from __future__ import annotations

from functools import wraps

from django.core.exceptions import PermissionDenied

from evstudy.projects import access

VIEWER_NOTE = "viewers cannot change this project"


def editor_somewhere(view):
    """A page whose POST creates something: that needs the editor role in a project (403
    otherwise, before any form is read); the form then checks the project concerned."""

    @wraps(view)
    def wrapped(request, *args, **kwargs):
        if request.method == "POST" and not may_create(request.user):
            raise PermissionDenied(
                "creating it needs the editor role in a project (you are an editor in none)"
            )
        return view(request, *args, **kwargs)

    return wrapped


def may_create(user) -> bool:
    return access.projects_for(user, access.WRITE).exists()


def may_edit(user, obj) -> bool:
    """Whether ``user`` is an editor of ``obj``'s project (an owner, a superuser)."""
    return access.has_role(user, access.project_id_of(obj), access.WRITE)

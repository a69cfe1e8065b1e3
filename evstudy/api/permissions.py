"""Permissions of the API: the project roles (evstudy.projects.access).

Reading needs membership, which the querysets already enforce (evstudy.api.filters
ProjectFilterBackend: an outsider gets 404). Any other method on an object needs the editor
role in its project; a job or a piece of evidence (``delete_own = True`` on its viewset) is
deleted by its creator or an owner. New objects are checked where the project they go to is
known: evstudy.api.serializers.ScopedModelSerializer and each submission endpoint.
"""

from __future__ import annotations

from rest_framework import exceptions, permissions

from evstudy.projects import access


class ProjectRole(permissions.BasePermission):
    def has_object_permission(self, request, view, obj) -> bool:
        if request.method in permissions.SAFE_METHODS or not access.is_scoped(type(obj)):
            return True
        user = request.user
        if request.method == "DELETE" and getattr(view, "delete_own", False):
            access.require_object(user, obj, access.READ)
            if user.is_superuser or access.may_delete_own(user, obj):
                return True
            project_id = access.project_id_of(obj)
            raise exceptions.PermissionDenied(
                f"deleting it needs the owner role in {access.describe(project_id)}, or to be "
                f"its creator with the editor role (you: {access.role_in(user, project_id)})"
            )
        access.require_object(user, obj, getattr(view, "write_role", access.WRITE))
        return True

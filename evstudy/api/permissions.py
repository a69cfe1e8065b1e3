"""Permissions: every signed-in user reads and submits; a job or a piece of evidence is
deleted only by whoever made it, or by staff."""

from rest_framework import permissions


class DeleteOwnOrStaff(permissions.BasePermission):
    message = "only its creator or staff may delete it"

    def has_object_permission(self, request, view, obj) -> bool:
        if request.method != "DELETE":
            return True
        owner_id = getattr(obj, "created_by_id", None)
        return bool(request.user.is_staff or (owner_id and owner_id == request.user.id))

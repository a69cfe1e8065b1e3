"""The API's error bodies: every 4xx names what it is about.

Validation errors already map field -> messages (DRF). Authentication errors also name the
``Authorization`` header, a refusal by the project roles (403) says which role in which project
is needed, a deletion refused because other rows depend on the object answers 409 naming them,
and a model ValidationError raised below a serializer keeps its fields.
"""

from __future__ import annotations

from django.core.exceptions import PermissionDenied as DjangoPermissionDenied
from django.core.exceptions import ValidationError as DjangoValidationError
from django.db.models import ProtectedError
from django.http import JsonResponse
from django.views import defaults
from rest_framework import exceptions, status
from rest_framework.response import Response
from rest_framework.views import exception_handler as drf_exception_handler

from evstudy.projects.access import ProjectChoiceError


def validation_error_body(error: DjangoValidationError) -> dict[str, list[str]]:
    """field -> messages of a Django ValidationError (``non_field_errors`` for the rest)."""
    if hasattr(error, "error_dict"):
        return {
            ("non_field_errors" if field == "__all__" else field): messages
            for field, messages in error.message_dict.items()
        }
    return {"non_field_errors": list(error.messages)}


def exception_handler(exc, context):
    if isinstance(exc, DjangoValidationError):
        exc = exceptions.ValidationError(validation_error_body(exc))
    if isinstance(exc, ProjectChoiceError):
        exc = exceptions.ValidationError({"project": [str(exc)]})
    if isinstance(exc, DjangoPermissionDenied):
        # the role rules' message says which role in which project is needed
        exc = exceptions.PermissionDenied(str(exc) or None)
    if isinstance(exc, ProtectedError):
        blocking = sorted({str(obj._meta.verbose_name_plural) for obj in exc.protected_objects})
        return Response(
            {"detail": f"in use by {', '.join(blocking)}; delete those first"},
            status=status.HTTP_409_CONFLICT,
        )
    response = drf_exception_handler(exc, context)
    if response is not None and isinstance(
        exc, (exceptions.NotAuthenticated, exceptions.AuthenticationFailed)
    ):
        response.data = {"detail": str(exc.detail), "Authorization": [str(exc.detail)]}
    return response


def not_found(request, exception=None):
    """handler404: a URL under /api/ that matches no route answers JSON like the API's own 404s
    (e.g. /api/v1/runs/not-a-uuid/); pages keep Django's page."""
    if request.path.startswith("/api/"):
        return JsonResponse({"detail": "Not found."}, status=404)
    return defaults.page_not_found(request, exception)

"""Who may see and change what: the one place the role rules are applied.

Every project-owned model names the way to its project in ``project_path`` (``"project"`` on
the models that hold the key, ``"architecture__project"`` on a run...); library models also set
``project_shared = True``: no project means the shared library. Everything here works from
those two attributes, for the API and the pages alike.
"""

from __future__ import annotations

from collections.abc import Iterable

from django.core.exceptions import PermissionDenied
from django.db import connection
from django.db.models import Model, Q, QuerySet
from django.db.models.expressions import RawSQL

from .models import RANK, Membership, Project, Role

READ, WRITE, MANAGE = Role.VIEWER, Role.EDITOR, Role.OWNER


def is_scoped(model) -> bool:
    return hasattr(model, "project_path")


def roles(user) -> dict[int, str]:
    """project id -> the user's role there (every project as owner for a superuser)."""
    if user is None or not user.is_authenticated:
        return {}
    if user.is_superuser:
        return dict.fromkeys(Project.objects.values_list("pk", flat=True), Role.OWNER)
    return dict(Membership.objects.filter(user=user).values_list("project_id", "role"))


def role_in(user, project_id: int | None) -> str | None:
    """The user's role in one project; None for an outsider."""
    if user is None or not user.is_authenticated or project_id is None:
        return None
    if user.is_superuser:
        return Role.OWNER
    return (
        Membership.objects.filter(user=user, project_id=project_id)
        .values_list("role", flat=True)
        .first()
    )


def has_role(user, project_id: int | None, role: str) -> bool:
    held = role_in(user, project_id)
    return held is not None and RANK[held] >= RANK[role]


def projects_for(user, role: str = READ) -> QuerySet[Project]:
    """The projects in which ``user`` holds ``role`` or better."""
    if user.is_superuser:
        return Project.objects.all()
    allowed = [r for r, rank in RANK.items() if rank >= RANK[role]]
    return Project.objects.filter(memberships__user=user, memberships__role__in=allowed)


def _member_of(user, role: str) -> RawSQL:
    """SELECT the ids of the projects where ``user`` holds ``role`` or better. Written out:
    this runs on every request, and building it as a queryset cost more than the query."""
    quote = connection.ops.quote_name
    sql = (
        f"SELECT {quote('project_id')} FROM {quote(Membership._meta.db_table)} "
        f"WHERE {quote('user_id')} = %s"
    )
    params: list = [user.pk]
    allowed = [r.value for r, rank in RANK.items() if rank >= RANK[role]]
    if len(allowed) < len(RANK):
        sql += f" AND {quote('role')} IN ({', '.join(['%s'] * len(allowed))})"
        params += allowed
    return RawSQL(sql, params)


def visible(queryset: QuerySet, user, role: str = READ) -> QuerySet:
    """The rows of ``queryset`` that ``user`` may see (or, with ``role``, act on as that role).
    Shared library rows are seen by every signed-in user and changed by superusers only."""
    model = queryset.model
    if user.is_superuser:
        return queryset
    if not user.is_authenticated:
        return queryset.none()
    path = model.project_path
    condition = Q(**{f"{path}__in": _member_of(user, role)})
    if getattr(model, "project_shared", False) and role == READ:
        condition |= Q(**{f"{path}__isnull": True})
    return queryset.filter(condition)


def project_id_of(obj: Model) -> int | None:
    """The id of the project ``obj`` belongs to (None for the shared library)."""
    if isinstance(obj, Project):
        return obj.pk
    *hops, last = type(obj).project_path.split("__")
    for hop in hops:
        obj = getattr(obj, hop)
        if obj is None:
            return None
    return getattr(obj, f"{last}_id")


def describe(project_id: int | None) -> str:
    if project_id is None:
        return "the shared library"
    name = Project.objects.filter(pk=project_id).values_list("name", flat=True).first()
    return f"project {name!r}" if name else f"project {project_id}"


def require(user, project_id: int | None, role: str = WRITE, what: str = "") -> None:
    """PermissionDenied unless ``user`` holds ``role`` in the project (superusers always do;
    only they change the shared library)."""
    if user.is_superuser:
        return
    if project_id is None:
        raise PermissionDenied("the shared library is read-only; only administrators change it")
    held = role_in(user, project_id)
    if held is not None and RANK[held] >= RANK[role]:
        return
    action = what or {WRITE: "changing it", MANAGE: "managing the project"}.get(role, "this")
    shown = held or "not a member"
    raise PermissionDenied(
        f"{action} needs the {role} role in {describe(project_id)} (you: {shown})"
    )


def require_object(user, obj: Model, role: str = WRITE, what: str = "") -> None:
    require(user, project_id_of(obj), role, what)


def may_delete_own(user, obj: Model) -> bool:
    """A job or a piece of evidence: its creator while an editor, or an owner."""
    project_id = project_id_of(obj)
    if has_role(user, project_id, MANAGE):
        return True
    creator = getattr(obj, "created_by_id", None) or getattr(obj, "uploaded_by_id", None)
    return bool(creator and creator == user.pk and has_role(user, project_id, WRITE))


class ProjectChoiceError(ValueError):
    """The project of a new object cannot be chosen: message for the ``project`` field."""


def target_project(user, project: Project | int | None = None, *, related: Iterable = ()) -> int:
    """The project a new object goes to, as an id, checked for the editor role.

    ``project``: the one asked for. Without one, the project of the related objects
    (``related``: the architectures of a study...) when they agree, else the one project the
    user may write to. Raises PermissionDenied (a role too low) or ProjectChoiceError.
    """
    if isinstance(project, Project):
        project = project.pk
    if project is None:
        from_related = {project_id_of(obj) for obj in related} - {None}
        if len(from_related) == 1:
            project = from_related.pop()
        elif len(from_related) > 1:
            raise ProjectChoiceError("its related objects belong to different projects")
    if project is None:
        writable = list(projects_for(user, WRITE).values_list("pk", flat=True)[:2])
        if not writable:
            raise PermissionDenied("creating it needs the editor role in a project (you: none)")
        if len(writable) > 1:
            raise ProjectChoiceError("required: you may write to more than one project")
        project = writable[0]
    if role_in(user, project) is None or not Project.objects.filter(pk=project).exists():
        raise ProjectChoiceError(f"no project {project} among yours")
    require(user, project, WRITE, "creating it")
    return project


def check_same_project(project_id: int, related: dict[str, object]) -> dict[str, list[str]]:
    """field -> error for every related object that belongs to another project (shared
    library objects may be used from any project)."""
    errors: dict[str, list[str]] = {}
    for field, value in related.items():
        values = value if isinstance(value, (list, tuple, set, QuerySet)) else [value]
        for obj in values:
            if obj is None or not is_scoped(type(obj)):
                continue
            other = project_id_of(obj)
            if other is not None and other != project_id:
                errors[field] = [f"{obj} belongs to {describe(other)}, not to this one"]
                break
    return errors

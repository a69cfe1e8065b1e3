"""Serializer pieces every app's API uses."""

from __future__ import annotations

import copy

from django.core.exceptions import ValidationError as DjangoValidationError
from django.db.models import QuerySet
from rest_framework import serializers
from rest_framework.relations import ManyRelatedField

from evstudy.projects import access
from evstudy.projects.models import Project

from .exceptions import validation_error_body


def _user(serializer_field) -> object | None:
    request = serializer_field.context.get("request")
    return getattr(request, "user", None)


class ScopedPrimaryKeyRelatedField(serializers.PrimaryKeyRelatedField):
    """A primary key that only finds what the requesting user may see: another project's
    object is "does not exist", exactly like a missing one."""

    def get_queryset(self):
        queryset = super().get_queryset()
        user = _user(self)
        if not isinstance(queryset, QuerySet):
            return queryset
        if user is None:
            return queryset.none()  # no request, no user: nothing to find
        if queryset.model is Project:
            return queryset.filter(pk__in=access.projects_for(user).values("pk"))
        if access.is_scoped(queryset.model):
            return access.visible(queryset, user)
        return queryset


def _related_values(serializer, attrs) -> dict[str, object]:
    """field -> the related object(s) ``attrs`` holds for every relation to a scoped model."""
    related = {}
    for name, field in serializer.fields.items():
        if name not in attrs or name == "project" or field.read_only:
            continue
        target = field.child_relation if isinstance(field, ManyRelatedField) else field
        queryset = getattr(target, "queryset", None)
        if queryset is not None and access.is_scoped(queryset.model):
            related[name] = attrs[name]
    return related


def check_project(serializer, attrs: dict, model: type) -> dict:
    """The project rules for a write through ``serializer``: the target project (asked for,
    the related objects', or the user's only writable one) needs the editor role, the project
    of an existing object does not change, and every related object is of the same project
    (or of the shared library). Sets ``attrs["project"]`` on create for models that hold it."""
    user = _user(serializer)
    if user is None or not access.is_scoped(model):
        return attrs
    related = _related_values(serializer, attrs)
    instance = serializer.instance
    path = model.project_path
    if path == "project":
        asked = attrs.get("project")
        if instance is not None:
            if "project" in attrs and (asked.pk if asked else None) != instance.project_id:
                raise serializers.ValidationError({"project": ["cannot be changed"]})
            project_id = instance.project_id
        elif getattr(model, "project_shared", False) and "project" in attrs and asked is None:
            access.require(user, None, access.WRITE)  # the shared library: superusers only
            project_id = None
        else:
            objects = [
                obj
                for value in related.values()
                for obj in (value if isinstance(value, list) else [value])
            ]
            try:
                project_id = access.target_project(user, asked, related=objects)
            except access.ProjectChoiceError as exc:
                raise serializers.ValidationError({"project": [str(exc)]}) from None
            attrs["project"] = Project.objects.get(pk=project_id)
    else:
        first, _ = path.split("__", 1)
        parent = attrs.get(first, getattr(instance, first, None))
        if parent is None:
            return attrs
        project_id = access.project_id_of(parent)
        access.require(user, project_id, access.WRITE, "adding to it")
    errors = access.check_same_project(project_id, related) if project_id is not None else {}
    if errors:
        raise serializers.ValidationError(errors)
    return attrs


class ScopedModelSerializer(serializers.ModelSerializer):
    """A ModelSerializer whose relations only find what the user may see and whose writes
    follow the project rules (check_project)."""

    serializer_related_field = ScopedPrimaryKeyRelatedField

    def validate(self, attrs):
        attrs = super().validate(attrs)
        return check_project(self, attrs, self.Meta.model)


def project_field() -> ScopedPrimaryKeyRelatedField:
    """The ``project`` of a model serializer whose rows hold one (chosen by check_project when
    it is left out), declared where a name or an identifier is unique in the project: with
    ``Meta.validators = []``, as the unique-together validator DRF would make wants the project
    before it is chosen; the model's clean() checks the name once it is."""
    return ScopedPrimaryKeyRelatedField(
        queryset=Project.objects.all(),
        required=False,
        help_text="the project (default: your only project with the editor role)",
    )


class BuiltOnceFieldsMixin:
    """For a read-only ModelSerializer on a hot path: the fields it builds from the model (the
    introspection is half of what serialising a run costs) are built once per class and copied
    for each use. Only for serializers whose fields depend on nothing but their Meta."""

    def get_fields(self):
        cls = type(self)
        built = cls.__dict__.get("_built_fields")
        if built is None:
            built = super().get_fields()
            cls._built_fields = built
        return copy.deepcopy(built)


class ModelCleanSerializer(ScopedModelSerializer):
    """A ScopedModelSerializer that also runs the model's ``full_clean()``.

    DRF validates fields but not ``Model.clean()``; running it here makes the API refuse what
    the admin refuses (spec bounds, cycle series, all-or-nothing criteria), with the same
    field names, before anything is written.
    """

    def validate(self, attrs):
        attrs = super().validate(attrs)
        model = self.Meta.model
        many = {f.name for f in model._meta.many_to_many}
        plain = {name: value for name, value in attrs.items() if name not in many}
        if self.instance is not None:
            instance = copy.copy(self.instance)
            for name, value in plain.items():
                setattr(instance, name, value)
        else:
            instance = model(**plain)
        try:
            # Uniqueness is checked by the serializer's own validators.
            instance.full_clean(validate_unique=False, validate_constraints=False)
        except DjangoValidationError as exc:
            raise serializers.ValidationError(validation_error_body(exc)) from None
        return attrs


def project_choice_field(**kwargs) -> ScopedPrimaryKeyRelatedField:
    """The optional ``project`` of a submission: one of the user's projects; without it, the
    project of what it refers to, or the user's only writable project."""
    return ScopedPrimaryKeyRelatedField(
        queryset=Project.objects.all(),
        required=False,
        allow_null=True,
        default=None,
        help_text="the project it goes to (default: its architecture's, or your only project)",
        **kwargs,
    )


def asked_project(request) -> Project | None:
    """The project named by ``?project=<id>`` (one of the user's projects), or None."""
    from .filters import Filter

    raw = request.query_params.get("project")
    if raw in (None, ""):
        return None
    try:
        pk = Filter("pk", int).parse(raw)
    except ValueError as exc:
        raise serializers.ValidationError({"project": [str(exc)]}) from None
    project = access.projects_for(request.user).filter(pk=pk).first()
    if project is None:
        raise serializers.ValidationError({"project": [f"no project {pk} among yours"]})
    return project


def target_project_id(request, project: Project | None = None, *, related=()) -> int:
    """access.target_project for an API request (403 for a role too low, 400 naming
    ``project`` when it cannot be chosen)."""
    try:
        return access.target_project(request.user, project, related=related)
    except access.ProjectChoiceError as exc:
        raise serializers.ValidationError({"project": [str(exc)]}) from None

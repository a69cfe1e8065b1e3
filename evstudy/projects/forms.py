"""Forms of the project pages, and what every form that creates or acts on a project's objects
shares: the ``project`` choice and choice fields scoped to the user's roles.

Scoped choice fields accept every row the user may see but offer only the rows the user may act
on: a row of a project where the user is a viewer is then refused with a 403 (``access.require``
raises PermissionDenied out of ``is_valid()``), not as an unknown choice; a row the user may not
see at all is an unknown choice, as if it did not exist.
"""

from __future__ import annotations

import copy

from django import forms
from django.contrib.auth import get_user_model
from django.core.exceptions import ValidationError
from django.db.models import QuerySet

from . import access
from .models import Membership, Project, Role


def offer(field: forms.ModelChoiceField, shown: QuerySet) -> None:
    """Let ``field`` accept its queryset but list only ``shown`` (a subset of it)."""
    # A copy of the field shares its widget; giving the copy the smaller queryset points the
    # widget's choices at it, while the field itself still validates against the larger one.
    twin = copy.copy(field)
    twin.queryset = shown


def scope(field: forms.ModelChoiceField, user, *, act: bool = True, label=None) -> None:
    """Accept the rows of ``field``'s queryset that ``user`` sees; with ``act``, list only
    those of projects where the user is an editor. ``label``: how a row is shown."""
    queryset = field.queryset
    field.queryset = access.visible(queryset, user)
    if label is not None:
        field.label_from_instance = label
    if act:
        offer(field, access.visible(queryset, user, access.WRITE))


def several_projects(user) -> bool:
    """Whether ``user`` sees more than one project (labels then name the project)."""
    return access.projects_for(user).count() > 1


def with_project(name_of, user):
    """A label function: the row's name, followed by its project's when the user has several."""
    if not several_projects(user):
        return name_of

    def label(obj):
        project = getattr(obj, "project", None)
        where = project.name if project is not None else "shared library"
        return f"{name_of(obj)} ({where})"

    return label


class ProjectChoiceMixin:
    """A ``project`` field for a form that creates a top-level object.

    Offered: the projects where the user is an editor; with only one it is hidden and chosen.
    Left blank, the project of the related objects is taken (``access.target_project``); the
    error of a choice that cannot be made is reported on the field. A project where the user
    is a viewer, or no project to write to at all, raises PermissionDenied (403).
    """

    project_help = "the project it belongs to"

    def setup_project(self, user) -> None:
        self.user = user
        field = forms.ModelChoiceField(
            queryset=access.projects_for(user).order_by("name"),
            required=False,
            help_text=self.project_help,
            empty_label="choose a project",
        )
        writable = access.projects_for(user, access.WRITE).order_by("name")
        offer(field, writable)
        only = list(writable[:2])
        self.single_project = only[0] if len(only) == 1 else None
        if self.single_project is not None:
            field.widget = forms.HiddenInput()
            field.initial = self.single_project.pk
        # first among the fields, so that it is seen before the rest is filled in
        self.fields = {"project": field, **self.fields}

    def clean_project_choice(self, related=()) -> Project | None:
        """The project of the new object (also set in cleaned_data), or None after reporting
        the error on the field. Call from ``clean()``."""
        if self.has_error("project"):
            return None
        chosen = self.cleaned_data.get("project")
        try:
            pk = access.target_project(self.user, chosen, related=related)
        except access.ProjectChoiceError as exc:
            self.add_error("project", str(exc))
            return None
        project = chosen if chosen is not None and chosen.pk == pk else Project.objects.get(pk=pk)
        self.cleaned_data["project"] = project
        return project

    def same_project_errors(self, project: Project, related: dict) -> None:
        """Report each related object of another project on its field."""
        for field, errors in access.check_same_project(project.pk, related).items():
            self.add_error(field if field in self.fields else None, errors)


# ---------------------------------------------------------------------------------------------
# The project pages


class ProjectForm(forms.ModelForm):
    class Meta:
        model = Project
        fields = ["name", "description"]
        widgets = {"description": forms.Textarea(attrs={"rows": 2})}


ROLE_CHOICES = [(Role.VIEWER, "viewer"), (Role.EDITOR, "editor"), (Role.OWNER, "owner")]


class AddMemberForm(forms.Form):
    username = forms.CharField(max_length=150)
    role = forms.ChoiceField(choices=ROLE_CHOICES, initial=Role.VIEWER)

    def __init__(self, project: Project, *args, **kwargs):
        super().__init__(*args, **kwargs)
        self.project = project

    def clean_username(self):
        username = self.cleaned_data["username"].strip()
        user = get_user_model().objects.filter(username=username).first()
        if user is None:
            raise ValidationError(f"no user named {username!r}")
        held = self.project.memberships.filter(user=user).values_list("role", flat=True).first()
        if held is not None:
            raise ValidationError(f"{username} is a member already ({held})")
        self.member = user
        return username

    def save(self) -> Membership:
        return Membership.objects.create(
            project=self.project, user=self.member, role=self.cleaned_data["role"]
        )


class RoleForm(forms.Form):
    """A member's new role (evstudy.projects.services.change_role keeps the last owner)."""

    role = forms.ChoiceField(choices=ROLE_CHOICES)

    def __init__(self, membership: Membership, *args, **kwargs):
        kwargs.setdefault("initial", {"role": membership.role})
        kwargs.setdefault("prefix", f"member-{membership.pk}")
        super().__init__(*args, **kwargs)
        self.membership = membership

"""The project pages: the user's projects with their role (and a form to create one, whose
creator becomes its owner), and each project's members, whom its owners add, change and
remove. An outsider gets a 404 on a project's page; a non-owner a 403 on its actions."""

from __future__ import annotations

from django.contrib import messages
from django.contrib.auth.decorators import login_required
from django.core.exceptions import ValidationError
from django.db.models import Count
from django.shortcuts import get_object_or_404, redirect, render
from django.views.decorators.http import require_POST

from . import access, services
from .forms import AddMemberForm, ProjectForm, RoleForm
from .models import Membership, Project


def projects_with_roles(user) -> list[tuple[Project, str]]:
    """The user's projects by name, each with the user's role there."""
    held = access.roles(user)
    projects = (
        Project.objects.filter(pk__in=held)
        .annotate(member_count=Count("memberships"))
        .order_by("name")
    )
    return [(project, held[project.pk]) for project in projects]


@login_required
def project_list(request):
    form = ProjectForm(request.POST or None)
    if request.method == "POST" and form.is_valid():
        data = form.cleaned_data
        try:
            project = services.create_project(request.user, data["name"], data["description"])
        except ValidationError as exc:  # the same name taken since the form checked it
            form.add_error(None, exc)
        else:
            messages.success(request, f"project {project.name} created; you are its owner")
            return redirect("projects:project-detail", project.pk)
    return render(
        request,
        "projects/project_list.html",
        {"projects": projects_with_roles(request.user), "form": form},
        status=400 if request.method == "POST" else 200,
    )


def _project(request, pk) -> Project:
    """The project ``pk`` if the user is a member (else 404)."""
    return get_object_or_404(access.projects_for(request.user).distinct(), pk=pk)


def _page(request, project, *, add_form=None, role_forms=None, edit_form=None, errors=None):
    """The project page; the bound form that failed, if any, keeps its errors (400)."""
    owner = access.has_role(request.user, project.pk, access.MANAGE)
    members = []
    for membership in project.memberships.select_related("user").order_by("user__username"):
        bound = (role_forms or {}).get(membership.pk)
        members.append(
            {
                "membership": membership,
                "form": bound or (RoleForm(membership) if owner else None),
                "remove_error": (errors or {}).get(membership.pk, ""),
            }
        )
    failed = any(f is not None for f in (add_form, edit_form)) or bool(role_forms or errors)
    return render(
        request,
        "projects/project_detail.html",
        {
            "project": project,
            "role": access.role_in(request.user, project.pk),
            "is_owner": owner,
            "members": members,
            "add_form": add_form or (AddMemberForm(project) if owner else None),
            "edit_form": edit_form or (ProjectForm(instance=project) if owner else None),
        },
        status=400 if failed else 200,
    )


@login_required
def project_detail(request, pk):
    return _page(request, _project(request, pk))


def _owned(request, pk, what: str = "managing its members") -> Project:
    """The project ``pk`` if the user is a member (else 404) and an owner (else 403)."""
    project = _project(request, pk)
    access.require(request.user, project.pk, access.MANAGE, what)
    return project


@login_required
@require_POST
def project_edit(request, pk):
    project = _owned(request, pk, "changing the project")
    form = ProjectForm(request.POST, instance=project)
    if not form.is_valid():
        project.refresh_from_db()
        return _page(request, project, edit_form=form)
    form.save()
    messages.success(request, f"project {project.name} saved")
    return redirect("projects:project-detail", project.pk)


@login_required
@require_POST
def member_add(request, pk):
    project = _owned(request, pk)
    form = AddMemberForm(project, request.POST)
    if not form.is_valid():
        return _page(request, project, add_form=form)
    membership = form.save()
    messages.success(request, f"{membership.user.username} added as {membership.role}")
    return redirect("projects:project-detail", project.pk)


def _membership(project, member_pk) -> Membership:
    return get_object_or_404(project.memberships.select_related("user"), pk=member_pk)


def _messages(exc: ValidationError) -> list[str]:
    return [m for ms in exc.message_dict.values() for m in ms]


@login_required
@require_POST
def member_role(request, pk, member_pk):
    project = _owned(request, pk)
    membership = _membership(project, member_pk)
    form = RoleForm(membership, request.POST)
    if form.is_valid():
        try:
            services.change_role(membership, form.cleaned_data["role"])
        except ValidationError as exc:
            membership.refresh_from_db()
            form.add_error("role", _messages(exc))
    if form.errors:
        return _page(request, project, role_forms={membership.pk: form})
    messages.success(request, f"{membership.user.username} is now {membership.role}")
    return redirect("projects:project-detail", project.pk)


@login_required
@require_POST
def member_remove(request, pk, member_pk):
    project = _owned(request, pk)
    membership = _membership(project, member_pk)
    try:
        services.remove_member(membership)
    except ValidationError as exc:
        return _page(request, project, errors={membership.pk: "; ".join(_messages(exc))})
    messages.success(request, f"{membership.user.username} removed from {project.name}")
    if not access.role_in(request.user, project.pk):
        return redirect("projects:project-list")
    return redirect("projects:project-detail", project.pk)

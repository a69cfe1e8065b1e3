"""The role rules of evstudy.projects.access and .services, on the models directly."""

from __future__ import annotations

import pytest
from django.contrib.auth import get_user_model
from django.core.exceptions import PermissionDenied, ValidationError
from django.core.management import call_command
from django.core.management.base import CommandError

from evstudy.projects import access, services
from evstudy.projects.models import Membership, Project, Role, default_project
from tests.members import join
from tests.tradestudy.jobs.conftest import vehicle_document
from tradestudy.architectures.services import architecture_from_spec
from tradestudy.models import Architecture, DriveUnit, Run

pytestmark = pytest.mark.django_db


@pytest.fixture
def projects():
    return Project.objects.create(name="P"), Project.objects.create(name="Q")


def user(name: str, **extra):
    return get_user_model().objects.create_user(name, **extra)


def architecture_in(project, name="car"):
    document = vehicle_document()
    document["name"] = name
    return architecture_from_spec(document, project=project)


def test_visible_follows_the_path_to_the_project(projects):
    p, q = projects
    car_p, car_q = architecture_in(p, "p-car"), architecture_in(q, "q-car")
    run_p = Run.objects.create(architecture=car_p, test="udds", spec={})
    Run.objects.create(architecture=car_q, test="udds", spec={})
    viewer = join(user("v"), Role.VIEWER, p)
    assert list(access.visible(Architecture.objects.all(), viewer)) == [car_p]
    assert list(access.visible(Run.objects.all(), viewer)) == [run_p]
    # the viewer cannot act as an editor anywhere
    assert not access.visible(Run.objects.all(), viewer, access.WRITE).exists()
    assert access.visible(Run.objects.all(), user("admin", is_superuser=True)).count() == 2


def test_library_rows_of_a_project_stay_in_it_and_shared_ones_are_seen_by_all(projects):
    p, q = projects
    car_p = architecture_in(p, "p-car")
    unit = car_p.rear_drive_unit
    assert unit.project_id == p.pk
    shared = DriveUnit.objects.create(name="shared", peak_power_kw=100)
    outsider = join(user("o"), Role.EDITOR, q)
    seen = set(access.visible(DriveUnit.objects.all(), outsider))
    assert shared in seen and unit not in seen
    # an identical drive unit in another project is a row of that project, not P's
    car_q = architecture_in(q, "q-car")
    assert car_q.rear_drive_unit_id != unit.pk
    assert car_q.rear_drive_unit.project_id == q.pk
    with pytest.raises(PermissionDenied, match="shared library is read-only"):
        access.require_object(outsider, shared)


def test_target_project_rules(projects):
    p, q = projects
    editor = join(user("e"), Role.EDITOR, p)
    assert access.target_project(editor) == p.pk  # the only writable project
    join(editor, Role.EDITOR, q)
    with pytest.raises(access.ProjectChoiceError, match="more than one"):
        access.target_project(editor)
    car_q = architecture_in(q)
    assert access.target_project(editor, related=[car_q]) == q.pk
    viewer = join(user("v"), Role.VIEWER, p)
    with pytest.raises(PermissionDenied, match="editor role in project 'P' \\(you: viewer\\)"):
        access.target_project(viewer, p)
    with pytest.raises(access.ProjectChoiceError, match="among yours"):
        access.target_project(viewer, q)
    with pytest.raises(PermissionDenied, match="you: none"):
        access.target_project(viewer)


def test_may_delete_own(projects):
    p, _ = projects
    alice, bob = join(user("alice"), Role.EDITOR, p), join(user("bob"), Role.EDITOR, p)
    boss = join(user("boss"), Role.OWNER, p)
    run = Run.objects.create(
        architecture=architecture_in(p), test="udds", spec={}, created_by=alice
    )
    assert access.may_delete_own(alice, run)
    assert not access.may_delete_own(bob, run)
    assert access.may_delete_own(boss, run)
    Membership.objects.filter(user=alice).update(role=Role.VIEWER)
    assert not access.may_delete_own(alice, run)  # a viewer no longer deletes even their own


def test_the_last_owner_keeps_the_role(projects):
    p, _ = projects
    first = services.create_project(user("founder"), "R")
    assert first.memberships.get().role == Role.OWNER
    only = first.memberships.get()
    with pytest.raises(ValidationError, match="at least one owner"):
        services.change_role(only, Role.EDITOR)
    with pytest.raises(ValidationError, match="at least one owner"):
        services.remove_member(only)
    second = Membership.objects.create(project=first, user=user("heir"), role=Role.OWNER)
    services.change_role(only, Role.VIEWER)
    services.remove_member(only)
    assert list(first.memberships.all()) == [second]


def test_add_member_command(projects):
    user("carol")
    call_command("add_member", "carol", "viewer", "--project", "P")
    assert (
        access.role_in(get_user_model().objects.get(username="carol"), projects[0].pk) == "viewer"
    )
    call_command("add_member", "carol", "editor")
    assert default_project().memberships.get().role == Role.EDITOR
    with pytest.raises(CommandError, match="no user 'nobody'"):
        call_command("add_member", "nobody", "viewer")

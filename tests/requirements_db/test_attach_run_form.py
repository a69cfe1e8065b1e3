"""The attach form tells runs apart: architecture, test, strategy, regen, the figure the test
case judges with its unit, and the date; a sweep's points are listed only when asked for."""

import datetime as dt

import pytest
from django.contrib.auth import get_user_model
from django.test import Client
from django.utils import timezone

from requirements_db.forms import AttachRunForm
from requirements_db.models import Verification
from tests.members import join
from tests.requirements_factories import (
    architecture_named,
    ivm60_requirement_and_case,
    succeeded_run,
)
from tradestudy.models import Sweep

pytestmark = pytest.mark.django_db

FINISHED = timezone.make_aware(dt.datetime(2026, 3, 4, 5, 6))


@pytest.fixture
def plan():
    return ivm60_requirement_and_case(6.5)


@pytest.fixture
def arch1():
    return architecture_named("Arch 1")


@pytest.fixture
def sweep_point(arch1):
    sweep = Sweep.objects.create(
        name="mass sweep",
        architecture=arch1,
        parameters=[{"path": "body.mass_kg", "values": [2400, 2600]}],
        tests=["ivm60"],
        objectives=[],
    )
    return succeeded_run(arch1, {"ivm60_s": 6.9}, sweep=sweep, point_index=1)


def labels(form) -> list[str]:
    return [label for value, label in form.fields["run"].choices if value != ""]


def test_it_labels_each_run_with_what_tells_it_apart(plan, arch1):
    _, case = plan
    arch2 = architecture_named("Arch 2")
    succeeded_run(arch1, {"ivm60_s": 6.123}, strategy="TA", regen=True, finished_at=FINISHED)
    succeeded_run(arch2, {"ivm60_s": 7.5}, regen=False, finished_at=FINISHED)
    succeeded_run(arch2, {"udds": {"mpge": 100}}, test="all", finished_at=FINISHED)
    when = f"{timezone.localtime(FINISHED):%Y-%m-%d %H:%M}"
    assert sorted(labels(AttachRunForm(case))) == sorted(
        [
            f"Arch 1 / IVM to 60 mph / TA / regen on / 6.12 s / {when}",
            f"Arch 2 / IVM to 60 mph / spec strategy / regen off / 7.50 s / {when}",
            f"Arch 2 / All tests / spec strategy / spec regen / no IVM to 60 mph / {when}",
        ]
    )


def test_it_lists_sweep_points_only_when_asked(plan, arch1, sweep_point):
    _, case = plan
    alone = succeeded_run(arch1, {"ivm60_s": 6.0})
    assert [r.pk for r in AttachRunForm(case).fields["run"].queryset] == [alone.pk]
    with_points = AttachRunForm(case, include_sweep_points=True).fields["run"].queryset
    assert {r.pk for r in with_points} == {alone.pk, sweep_point.pk}
    assert any(
        label.endswith("/ sweep point 1")
        for label in labels(AttachRunForm(case, include_sweep_points=True))
    )


def test_it_lists_and_attaches_a_sweep_point_from_the_page_when_ticked(plan, sweep_point):
    requirement, case = plan
    client = Client()
    client.force_login(join(get_user_model().objects.create_user("editor")))
    page = client.get(f"/requirements/{requirement.pk}/").content.decode()
    assert "include sweep points" in page and str(sweep_point.pk) not in page
    ticked = client.get(f"/requirements/{requirement.pk}/", {"sweep_points": "1"})
    assert str(sweep_point.pk) in ticked.content.decode()

    url = f"/requirements/{requirement.pk}/test-cases/{case.pk}/attach-run/"
    prefix = f"case-{case.pk}"
    refused = client.post(url, {f"{prefix}-run": sweep_point.pk})
    assert refused.status_code == 400 and not Verification.objects.exists()
    attached = client.post(
        url, {f"{prefix}-run": sweep_point.pk, f"{prefix}-include_sweep_points": "True"}
    )
    assert attached.status_code == 302
    assert Verification.objects.get().run == sweep_point

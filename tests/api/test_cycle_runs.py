"""A run on a library cycle: POST /api/v1/runs/ with test "cycle" and the cycle's id."""

from __future__ import annotations

import pytest

from evstudy.projects.models import Project, default_project
from simcore.cycles import builtin_cycle
from tradestudy.models import DriveCycle, Run

pytestmark = pytest.mark.django_db


def udds_copy(name: str = "UDDS copy", project=None) -> DriveCycle:
    udds = builtin_cycle("udds")
    return DriveCycle.objects.create(
        name=name,
        time_s=udds.time_s.tolist(),
        speed_mps=udds.speed_mps.tolist(),
        project=project or default_project(),
    )


def submit(api, **body):
    return api.post("/api/v1/runs/", body, format="json")


def test_a_copy_of_udds_gives_the_udds_figures(api, architecture, runner):
    cycle = udds_copy()
    on_cycle = submit(api, architecture=architecture.pk, test="cycle", cycle=cycle.pk)
    assert on_cycle.status_code == 202, on_cycle.content
    on_udds = submit(api, architecture=architecture.pk, test="udds")
    assert runner.join(timeout_s=60)
    mine, reference = (api.get(r["Location"]).json() for r in (on_cycle, on_udds))
    assert mine["status"] == "succeeded", mine["error"]
    assert (mine["test"], mine["cycle"], mine["results"]["test"]) == ("cycle", cycle.pk, "cycle")
    for key in ("energy_kwh_per_100mi", "distance_mi", "max_speed_error_mph"):
        assert mine["results"][key] == pytest.approx(reference["results"][key], rel=1e-12)
    # the series are there like any energy run's
    series = api.get(mine["links"]["series"]).json()
    assert len(series["parts"][0]["series"]["time_s"]) == len(cycle.time_s)


def test_the_trace_is_frozen_at_submission(api, architecture, no_dispatch):
    cycle = udds_copy()
    submit(api, architecture=architecture.pk, test="cycle", cycle=cycle.pk)
    response = api.patch(
        f"/api/v1/cycles/{cycle.pk}/", {"speed_mps": [0.0] * len(cycle.time_s)}, format="json"
    )
    assert response.status_code == 200, response.content
    run = Run.objects.get()
    assert run.cycle_trace["speed_mps"] == builtin_cycle("udds").speed_mps.tolist()
    assert run.cycle_trace["name"] == "UDDS copy"
    # a cycle that runs refer to is not deleted under them
    assert api.delete(f"/api/v1/cycles/{cycle.pk}/").status_code == 409


@pytest.mark.parametrize(
    "body",
    [
        {"test": "cycle"},  # no cycle
        {"test": "udds", "cycle": "CYCLE"},  # a cycle with a shipped test
        {"test": "cycle", "cycle": 999999},  # no such cycle
        {"test": "cycle", "cycle": "OTHER"},  # another project's cycle: does not exist
    ],
)
def test_it_refuses_a_bad_cycle_naming_the_field(api, architecture, no_dispatch, body):
    mine = udds_copy()
    other = udds_copy("theirs", Project.objects.create(name="elsewhere"))
    body = {**body, "architecture": architecture.pk}
    if body.get("cycle") == "CYCLE":
        body["cycle"] = mine.pk
    if body.get("cycle") == "OTHER":
        body["cycle"] = other.pk
    response = submit(api, **body)
    assert response.status_code == 400
    assert "cycle" in response.json(), response.json()
    assert not Run.objects.exists()


def test_a_study_does_not_take_the_cycle_test(api, architecture, no_dispatch):
    response = api.post(
        "/api/v1/studies/",
        {"architectures": [architecture.pk], "tests": ["cycle"]},
        format="json",
    )
    assert response.status_code == 400
    assert "tests" in response.json()

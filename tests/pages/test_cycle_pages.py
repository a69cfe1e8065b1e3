"""The drive-cycle pages: upload a speed trace (a bad line named next to the file field, nothing
saved), see it drawn, run an architecture on it and find the run's figures; in a real browser
and through the test client."""

from __future__ import annotations

import pytest
from django.core.files.uploadedfile import SimpleUploadedFile

from evstudy.projects.models import Role, default_project
from simcore.cycles import builtin_cycle
from tests.tradestudy.jobs.conftest import vehicle_document
from tradestudy.architectures.services import architecture_from_spec
from tradestudy.models import Architecture, DriveCycle, Run

from .conftest import assert_charts_drawn, shoot
from .team import user

MPH = 0.44704


def trace_csv(*, bad_line: int | None = None) -> str:
    """A 400 s trace in mph: two trapezoids up to 30 and 55 mph; ``bad_line``: a time that
    goes back on that line of the file (the header is line 1)."""
    rows = ["time_s,speed_mph"]
    for t in range(401):
        first = min(t / 10, 3.0, (180 - t) / 10) * 10 if t <= 180 else 0.0
        second = min((t - 200) / 10, 5.5, (400 - t) / 10) * 10 if t >= 200 else 0.0
        rows.append(f"{t},{max(first, second, 0.0):.3f}")
    if bad_line is not None:
        rows[bad_line - 1] = "3," + rows[bad_line - 1].split(",")[1]
    return "\n".join(rows) + "\n"


def upload(client, text: str, name: str = "Track loop"):
    return client.post(
        "/cycles/",
        {"name": name, "file": SimpleUploadedFile("loop.csv", text.encode(), "text/csv")},
    )


@pytest.mark.django_db(transaction=True)
def test_an_editor_uploads_a_cycle_and_runs_an_architecture_on_it(client, runner):
    engineer = user("editor", Role.EDITOR, default_project())
    architecture = architecture_from_spec(vehicle_document())
    client.force_login(engineer)
    refused = upload(client, trace_csv(bad_line=10))
    assert refused.status_code == 400
    assert "line 10" in " ".join(refused.context["form"].errors["file"])
    assert not DriveCycle.objects.exists()

    response = upload(client, trace_csv())
    cycle = DriveCycle.objects.get(name="Track loop")
    assert response.status_code == 302 and response["Location"] == f"/cycles/{cycle.pk}/"
    assert cycle.project == default_project() and len(cycle.time_s) == 401
    assert max(cycle.speed_mps) == pytest.approx(55 * MPH)
    page = client.get(f"/cycles/{cycle.pk}/")
    assert page.status_code == 200 and 'id="cycle-run-form"' in page.content.decode()

    response = client.post(
        f"/cycles/{cycle.pk}/run/", {"architecture": architecture.pk, "strategy": "TA"}
    )
    run = Run.objects.get()
    assert response["Location"] == f"/runs/{run.pk}/"
    assert runner.join(timeout_s=60)
    run.refresh_from_db()
    assert (run.status, run.test, run.cycle, run.strategy) == ("succeeded", "cycle", cycle, "TA")
    # the run covers the trace's own distance (it tracks the trace) and reports energy
    assert run.results["distance_mi"] * 1609.344 == pytest.approx(cycle.distance_m, rel=0.01)
    assert run.results["max_speed_error_mph"] <= 2.0
    assert run.results["energy_kwh_per_100mi"] > 0
    html = client.get(f"/cycles/{cycle.pk}/").content.decode()
    assert (
        f"/runs/{run.pk}/" in html
        and "Track loop" in client.get(f"/runs/{run.pk}/").content.decode()
    )


@pytest.mark.django_db(transaction=True)
def test_a_shared_cycle_runs_from_any_project_and_a_viewer_may_not_run(client, no_dispatch):
    udds = builtin_cycle("udds")
    shared = DriveCycle.objects.create(
        name="UDDS shared", time_s=udds.time_s.tolist(), speed_mps=udds.speed_mps.tolist()
    )
    architecture = architecture_from_spec(vehicle_document())
    viewer = user("viewer", Role.VIEWER, default_project())
    client.force_login(viewer)
    assert 'id="cycle-run-form"' not in client.get(f"/cycles/{shared.pk}/").content.decode()
    assert (
        client.post(f"/cycles/{shared.pk}/run/", {"architecture": architecture.pk}).status_code
        == 403
    )
    client.force_login(user("editor", Role.EDITOR, default_project()))
    response = client.post(f"/cycles/{shared.pk}/run/", {"architecture": architecture.pk})
    assert response.status_code == 302
    assert Run.objects.get().cycle_trace["name"] == "UDDS shared"


@pytest.mark.django_db(transaction=True)
def test_in_a_browser_the_cycle_is_drawn_and_its_run_has_figures(page, tmp_path):
    architecture = Architecture.objects.get(name__startswith="Architecture 2")
    path = tmp_path / "loop.csv"
    path.write_text(trace_csv(bad_line=7))
    page.goto(f"{page.base}/cycles/")
    assert page.locator("tr[data-cycle=udds]").count() == 1  # the shipped cycles are listed
    page.fill("#id_name", "Browser loop")
    page.set_input_files("#id_file", str(path))
    page.click("#cycle-form button[type=submit]")
    assert "line 7" in page.inner_text("#field-file .error")
    path.write_text(trace_csv())
    page.set_input_files("#id_file", str(path))
    page.click("#cycle-form button[type=submit]")
    page.wait_for_url("**/cycles/*/")
    assert_charts_drawn(page, {"chart-cycle"})
    shoot(page, "cycle-detail")
    page.select_option("#id_architecture", str(architecture.pk))
    page.click("#cycle-run-form button[type=submit]")
    page.wait_for_url("**/runs/*/")
    # the run page follows the run and reloads itself when it has finished
    page.wait_for_selector("#job[data-status=succeeded][data-poll=false]", timeout=60_000)
    run = Run.objects.get(cycle__name="Browser loop")
    assert run.status == "succeeded", run.error
    assert "cycle Browser loop" in page.inner_text("h1")
    assert "kWh/100 mi" in page.inner_text("table.run-figures")
    assert_charts_drawn(page)
    shoot(page, "cycle-run")

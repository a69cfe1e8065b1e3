"""In a real browser: define a two-parameter sweep in the form (its errors next to the fields),
watch its progress finish, and see the results table, a chart per figure (a line per value of
the second parameter) and the Pareto front of the two chosen objectives; the shipped LYRIQ
mass sweep is on the list and runs from its page."""

from __future__ import annotations

import pytest

from tradestudy.models import Architecture, Sweep

from .conftest import assert_charts_drawn, shoot

pytestmark = pytest.mark.django_db(transaction=True)


def test_it_defines_a_sweep_and_draws_its_figures_and_pareto_front(page, settings):
    architecture = Architecture.objects.get(name__startswith="Architecture 2")
    page.goto(f"{page.base}/sweeps/")
    shipped = page.locator("tr[data-sweep^='Stock LYRIQ RWD: mass sensitivity']")
    assert shipped.count() == 1
    assert "defined, not run" in shipped.inner_text()

    page.goto(f"{page.base}/sweeps/new/")
    page.fill("#id_name", "Browser mass x gear")
    page.select_option("#id_architecture", str(architecture.pk))
    page.select_option("#id_parameter_1", "body.mass_kg")
    page.fill("#id_start_1", "2300")
    page.fill("#id_stop_1", "2700")
    page.select_option("#id_parameter_2", "drive_units[front].gear_ratio")
    page.fill("#id_values_2", "9, x")
    page.click("#sweep-form button[type=submit]")
    assert "start, stop and num" in page.inner_text("#field-num_1 .error")
    assert page.locator("#field-values_2 .error").count() == 1
    assert page.locator("#field-tests .error").count() == 1
    page.fill("#id_num_1", "3")
    page.fill("#id_values_2", "16, 20")
    page.check("#sweep-form input[name=tests][value=ivm60]")
    page.check("#sweep-form input[name=tests][value=udds]")
    page.fill("#id_objective_1", "ivm60_s")
    page.select_option("#id_sense_1", "min")
    page.fill("#id_objective_2", "udds.mpge")
    page.select_option("#id_sense_2", "max")
    page.click("#sweep-form button[type=submit]")
    # the architecture has no front unit: said on parameter 2, nothing saved
    assert "front" in page.inner_text("#field-parameter_2 .error")
    assert not Sweep.objects.filter(name="Browser mass x gear").exists()
    shoot(page, "sweep-form-errors")

    page.select_option("#id_parameter_2", "drive_units[rear].gear_ratio")
    settings.EVSTUDY_TEST_RUN_DELAY_S = 0.1
    page.click("#sweep-form button[type=submit]")
    page.wait_for_url("**/sweeps/*/")
    initial = page.get_attribute("#job", "data-status")
    assert initial in ("queued", "running", "succeeded")
    page.wait_for_selector("#job[data-status=succeeded]", timeout=120_000)
    settings.EVSTUDY_TEST_RUN_DELAY_S = 0.0
    counts = assert_charts_drawn(page)
    assert "chart-pareto" in counts
    assert counts["chart-pareto"] == 2  # every point, and the front connected
    figure_charts = [c for c in counts if c.startswith("chart-figure-")]
    assert figure_charts and all(counts[c] == 2 for c in figure_charts)  # a line per gear
    sweep = Sweep.objects.get(name="Browser mass x gear")
    assert sweep.points == 6 and sweep.status == "succeeded"
    assert page.locator("#sweep-table tr").count() == 7
    assert page.locator("#sweep-table tr.pareto").count() >= 1
    assert page.inner_text(".job-progress") == "100%"
    shoot(page, "sweep")


def test_it_runs_the_shipped_lyriq_mass_sweep_from_its_page(page):
    sweep = Sweep.objects.get(name__startswith="Stock LYRIQ RWD: mass sensitivity")
    page.goto(f"{page.base}/sweeps/{sweep.uuid}/")
    page.click("#sweep-submit")
    page.wait_for_selector("#job[data-status=succeeded]", timeout=120_000)
    counts = assert_charts_drawn(page)
    assert any(c.startswith("chart-figure-") for c in counts)
    assert page.locator("#sweep-table tr").count() == 12
    shoot(page, "sweep-lyriq-mass")

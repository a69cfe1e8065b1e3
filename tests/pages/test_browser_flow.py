"""In a real browser: log in, build an architecture in the form (its errors next to the
fields), run a study and watch its progress finish without a reload, compare architectures
with every chart drawn, and turn requirements verified by attaching a run and by running a
scenario. A screenshot of each page goes to artifacts/."""

from __future__ import annotations

import pytest

from requirements_db.models import Requirement
from tradestudy.models import Architecture, Run, Study

from .conftest import assert_charts_drawn, shoot

pytestmark = pytest.mark.django_db(transaction=True)

COMPARE_CHARTS = {
    "chart-speed",
    "chart-torque",
    "chart-soc",
    "chart-energy",
    "chart-envelopes",
    "chart-pedal",
    "chart-pedal-torque",
    "chart-losses-on",
    "chart-losses-off",
    "chart-uo-map-0",
    "chart-uo-map-1",
}


def wait_for_study(tab, timeout_ms: int = 60_000) -> None:
    tab.wait_for_selector("#study[data-status=succeeded]", timeout=timeout_ms)


def test_it_builds_an_architecture_runs_studies_and_draws_every_chart(page, settings):
    arch1 = Architecture.objects.get(name__startswith="Architecture 1")
    page.goto(f"{page.base}/architectures/new/")

    # No drive unit: refused, with the error next to the drive-unit fields.
    page.fill("#id_name", "Browser AWD")
    page.select_option("#id_body", str(arch1.body_id))
    page.select_option("#id_battery", str(arch1.battery_id))
    page.click("#architecture-form button[type=submit]")
    error = page.locator("#field-front_drive_unit .error")
    assert "front or a rear drive unit" in error.inner_text()
    assert page.locator("#field-rear_drive_unit .error").count() == 1
    shoot(page, "architecture-form-errors")

    page.select_option("#id_front_drive_unit", str(arch1.front_drive_unit_id))
    page.select_option("#id_rear_drive_unit", str(arch1.rear_drive_unit_id))
    page.select_option("#id_strategy", "TA")
    page.check("#id_regen")
    for test in ("ivm60", "udds"):
        page.check(f"#architecture-form input[name=tests][value='{test}']")
    # Each run waits a little, so the page sees the study queued and running first.
    settings.EVSTUDY_TEST_RUN_DELAY_S = 0.4
    page.click("#architecture-form button[type=submit]")
    page.wait_for_url("**/studies/*/")
    page.evaluate("window.notReloaded = true")
    initial = page.get_attribute("#study", "data-status")
    wait_for_study(page)
    assert initial in ("queued", "running")
    assert page.evaluate("window.notReloaded") is True  # the bars moved without a reload
    assert page.inner_text(".study-progress") == "100%"
    assert page.locator("tr[data-status=succeeded]").count() == 2
    shoot(page, "study-from-architecture-form")
    settings.EVSTUDY_TEST_RUN_DELAY_S = 0.0

    new = Architecture.objects.get(name="Browser AWD")
    assert (new.layout, new.strategy, new.regen) == ("AWD", "TA", True)

    # A study through its own form: errors first, then the two architectures x strategies.
    page.goto(f"{page.base}/studies/new/")
    page.click("#study-form button[type=submit]")
    assert page.locator("#field-architectures .error").count() == 1
    assert page.locator("#field-tests .error").count() == 1
    page.fill("#id_name", "Browser strategies")
    for pk in (new.pk, arch1.pk):
        page.check(f"#study-form input[name=architectures][value='{pk}']")
    for test in ("udds", "hwfet"):
        page.check(f"#study-form input[name=tests][value='{test}']")
    for strategy in ("FR", "TA"):
        page.check(f"#study-form input[name=strategies][value='{strategy}']")
    for regen in ("on", "off"):
        page.check(f"#study-form input[name=regen][value='{regen}']")
    shoot(page, "study-form")
    page.click("#study-form button[type=submit]")
    page.wait_for_url("**/studies/*/")
    wait_for_study(page)
    assert page.locator("tr[data-status=succeeded]").count() == 16
    shoot(page, "study")
    study = Study.objects.get(name="Browser strategies")
    assert study.runs.filter(status="succeeded").count() == 16

    page.goto(f"{page.base}/studies/")
    assert page.locator("text=Browser strategies").count() == 1
    shoot(page, "study-list")

    # The comparison: every table filled from the runs, every chart drawn.
    page.goto(f"{page.base}/architectures/compare/?architectures={new.pk}&architectures={arch1.pk}")
    counts = assert_charts_drawn(page, COMPARE_CHARTS)
    assert counts["chart-torque"] >= 4  # front and rear of two AWD architectures
    assert counts["chart-energy"] >= 4  # per architecture, cycle and regen setting
    figures = page.locator("table.figures").inner_text()
    assert "IVM to 60 mph" in figures and "-" in figures  # the new one's IVM-60 is there
    assert page.locator("table.strategies").count() == 2
    # why they differ: each strategy's losses, idle times and switches, UDDS regen on and off
    losses = page.locator("table.losses")
    assert losses.count() == 2
    assert losses.first.locator("tr").count() == 1 + 2 * 2  # two architectures x FR, TA
    assert counts["chart-losses-off"] >= 8  # front and rear copper, iron, ... stacked
    assert page.locator("#run-missing").count() == 1
    shoot(page, "compare")

    # A single architecture is refused next to the field.
    page.goto(f"{page.base}/architectures/compare/?architectures={new.pk}")
    assert "choose 2 to 5" in page.locator("#field-architectures .error").inner_text()

    run = Run.objects.filter(architecture=new, test="udds", status="succeeded").first()
    page.goto(f"{page.base}/runs/{run.pk}/")
    assert_charts_drawn(page, {"chart-run"})
    shoot(page, "run")


def test_it_turns_requirements_verified_by_a_run_and_by_a_scenario(page):
    from tradestudy.jobs.runs import execute_run, queue_run

    arch3 = Architecture.objects.get(name__startswith="Architecture 3")
    run = execute_run(queue_run(arch3, "ivm60").id)
    assert run.status == "succeeded" and run.results["ivm60_s"] <= 6.5

    # Attach a run: TC-PERF-001 (IVM-60 <= 6.5 s) verifies PSC-PERF-001.
    perf = Requirement.objects.get(identifier="PSC-PERF-001")
    page.goto(f"{page.base}/requirements/{perf.pk}/")
    assert page.inner_text("#requirement-status") == "Not verified"
    form = page.locator("form.attach-run[data-case='TC-PERF-001']")
    form.locator("select").select_option(str(run.pk))
    form.locator("button[type=submit]").click()
    page.wait_for_selector("#requirement-status.verified")
    assert page.inner_text("#requirement-status") == "Verified"
    assert "measured" in page.inner_text(".verification")
    assert_charts_drawn(page)  # the run's chart in the evidence chain
    shoot(page, "requirement-run-evidence")

    # Run a scenario: TC-SAFE-002 verifies PSC-PM-002 with its expectations shown.
    safety = Requirement.objects.get(identifier="PSC-PM-002")
    page.goto(f"{page.base}/requirements/{safety.pk}/")
    assert page.inner_text("#requirement-status") == "Not verified"
    page.click("button.run-scenario[data-case='TC-SAFE-002']")
    page.wait_for_selector("#requirement-status.verified")
    expectations = page.locator("table.expectations")
    assert expectations.locator("text=passed").count() >= 1
    assert "pm_isolation_fault_inhibits_power_up" in page.inner_text(".verification")
    shoot(page, "requirement-scenario-evidence")

    # The dashboard counts both, and the filters find them.
    page.goto(f"{page.base}/requirements/")
    verified = int(page.inner_text("a.count.verified strong"))
    assert verified >= 2
    page.click("#run-all-scenarios")
    page.wait_for_selector(".messages")
    assert int(page.inner_text("a.count.verified strong")) > verified
    shoot(page, "requirements-dashboard")
    page.select_option("#id_status", "verified")
    page.select_option("#id_category", "performance")
    page.click("#requirement-filters button[type=submit]")
    rows = page.locator("table.requirements tr[data-identifier]")
    assert [rows.nth(i).get_attribute("data-identifier") for i in range(rows.count())] == [
        "PSC-PERF-001"
    ]
    shoot(page, "requirements-filtered")

    page.goto(f"{page.base}/requirements/matrix/")
    assert page.locator("table.matrix td.verified").count() >= 3
    shoot(page, "traceability-matrix")


def test_it_shows_the_risk_and_trade_off_matrices(page):
    page.goto(f"{page.base}/")
    shoot(page, "home")
    page.goto(f"{page.base}/risk/")
    page.click("main a[href^='/risk/']")
    preferred = page.inner_text("#preferred")
    assert "Preferred architecture" in preferred
    assert page.locator("table.risk th.preferred").count() == 1
    assert page.locator("table.ranking tr.preferred").count() == 1
    shoot(page, "risk-matrix")
    page.goto(f"{page.base}/risk/")
    page.click("main a[href^='/trade-off/']")
    assert page.locator("table.trade-off").count() == 1
    assert "Weighted total" in page.inner_text("table.trade-off")
    shoot(page, "trade-off-matrix")

"""In a real browser: a study's results table fills as its runs finish (figures and wall time,
without a reload) and sorts by a header, numbers as numbers and blanks last; an ``all`` run's
page draws a chart of each part. Screenshots at 1440 and 390 px go to artifacts/."""

from __future__ import annotations

import pytest

from simcore import procedures
from tradestudy.jobs.runs import execute_run, queue_run
from tradestudy.models import Architecture
from tradestudy.studies.services import create_study

from .conftest import assert_charts_drawn, shoot

pytestmark = pytest.mark.django_db(transaction=True)

ENERGY = "udds.energy_kwh_per_100mi"


def shoot_widths(tab, name: str) -> None:
    for width in (1440, 390):
        tab.set_viewport_size({"width": width, "height": 1000})
        tab.wait_for_timeout(600)  # the charts follow the window's size
        shoot(tab, f"{name}-{width}")
    tab.set_viewport_size({"width": 1400, "height": 1000})


def column_texts(tab, key: str) -> list[str]:
    return tab.eval_on_selector_all(
        f"table.runs tbody td[data-figure='{key}']", "cells => cells.map(c => c.textContent)"
    )


def test_the_study_table_fills_live_and_sorts_and_an_all_run_draws_each_part(page, settings):
    arch1 = Architecture.objects.get(name__startswith="Architecture 1")
    lyriq = Architecture.objects.get(name__startswith="2023 Cadillac LYRIQ")
    # Each run waits a little, so the page sees the study queued and running first.
    settings.EVSTUDY_TEST_RUN_DELAY_S = 0.3
    study = create_study(
        project_id=arch1.project_id,
        name="Browser table",
        architectures=[arch1, lyriq],
        tests=["ivm60", "udds"],
        strategies=["FR", "TA"],
    )
    page.goto(f"{page.base}/studies/{study.uuid}/")
    page.evaluate("window.notReloaded = true")
    initial = page.get_attribute("#study", "data-status")
    page.wait_for_selector("#study[data-status=succeeded]", timeout=60_000)
    assert initial in ("queued", "running")
    assert page.evaluate("window.notReloaded") is True
    assert page.locator("tr[data-status=succeeded]").count() == 8
    # every run got its wall time and its test's figures live
    walls = page.eval_on_selector_all("td.run-wall-time", "cells => cells.map(c => c.textContent)")
    assert len(walls) == 8 and all(w and w != "\u2014" for w in walls), walls
    energies = [t for t in column_texts(page, ENERGY) if t]
    assert len(energies) == 4 and all(float(t) > 10 for t in energies), energies
    assert page.inner_text(".run-status >> nth=0") == "Succeeded"

    # sorting: the header is a button (keyboard: Enter), numbers ascending, blanks last
    header = page.locator(f"table.runs th[data-figure='{ENERGY}']")
    header.locator("button").focus()
    page.keyboard.press("Enter")
    assert header.get_attribute("aria-sort") == "ascending"
    texts = column_texts(page, ENERGY)
    values = [float(t) for t in texts if t]
    assert values == sorted(values) and texts[4:] == [""] * 4, texts
    header.locator("button").click()
    assert header.get_attribute("aria-sort") == "descending"
    texts = column_texts(page, ENERGY)
    values = [float(t) for t in texts if t]
    assert values == sorted(values, reverse=True) and texts[4:] == [""] * 4, texts
    assert page.locator("table.runs th[aria-sort]").count() == 1
    shoot_widths(page, "study-table")
    settings.EVSTUDY_TEST_RUN_DELAY_S = 0.0

    run = execute_run(queue_run(arch1, "all").id)
    assert run.status == "succeeded", run.error
    page.goto(f"{page.base}/runs/{run.pk}/")
    assert_charts_drawn(page, {f"chart-run-{part}" for part in procedures.parts_of("all")})
    assert page.locator("table.run-figures tbody").count() == len(procedures.parts_of("all")) + 1
    shoot_widths(page, "run-all")

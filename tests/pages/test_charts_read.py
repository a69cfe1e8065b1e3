"""Charts that read, in a real browser at 1440 and 390 px: no legend covers an axis title, a tick
label or a panel's title (nor scrolls), a name with markup is drawn as text, and a chart
downloads as PNG, SVG and its data as CSV."""

from __future__ import annotations

import csv
import io
from pathlib import Path
from xml.etree import ElementTree

import pytest

from tests.requirements_factories import architecture_named
from tradestudy.jobs.runs import execute_run, queue_run
from tradestudy.models import Architecture

from .conftest import assert_charts_drawn, shoot

pytestmark = pytest.mark.django_db(transaction=True)

WIDTHS = (1440, 390)
MARKUP = '<a href="https://example.com/">x</a>'
SVG = "{http://www.w3.org/2000/svg}"

# Per chart: what the legend covers (axis and panel titles, the chart's title, tick labels), and
# whether the legend scrolls or leaves the chart.
LEGEND_TROUBLE = """() => {
  const hit = (a, b) => a.left < b.right - 1 && b.left < a.right - 1
    && a.top < b.bottom - 1 && b.top < a.bottom - 1;
  const out = [];
  for (const div of document.querySelectorAll("div.chart")) {
    const legend = div.querySelector(".legend");
    if (!legend) continue;
    const box = legend.getBoundingClientRect();
    const svg = div.querySelector("svg.main-svg").getBoundingClientRect();
    const texts = div.querySelectorAll(
      ".infolayer text[class$=title]:not(.legendtitletext), .annotation-text, .xtick text");
    for (const text of texts) {
      if (hit(box, text.getBoundingClientRect())) out.push(`${div.id}: ${text.textContent}`);
    }
    const scrollbar = legend.querySelector(".scrollbar");
    if (scrollbar && scrollbar.getBoundingClientRect().height > 0) out.push(`${div.id}: scrolls`);
    if (box.bottom > svg.bottom + 1 || box.right > svg.right + 1) out.push(`${div.id}: outside`);
  }
  return out;
}"""


def runs_of(*architectures, test="udds"):
    return [execute_run(queue_run(arch, test).id) for arch in architectures]


def test_it_keeps_every_legend_off_the_axis_titles_at_wide_and_narrow_widths(page):
    archs = [Architecture.objects.get(name__startswith=f"Architecture {n}") for n in (1, 2, 3)]
    cycle, *_ = runs_of(*archs)
    (launch,) = runs_of(archs[2], test="ivm60")
    compare = "&".join(f"architectures={a.pk}" for a in archs)
    pages = {
        "compare": f"/architectures/compare/?{compare}",
        "run-udds": f"/runs/{cycle.pk}/",
        "run-ivm60": f"/runs/{launch.pk}/",
    }
    for width in WIDTHS:
        page.set_viewport_size({"width": width, "height": 900})
        for name, path in pages.items():
            page.goto(page.base + path)
            charts = set(assert_charts_drawn(page))
            assert page.evaluate(LEGEND_TROUBLE) == [], (name, width)
            shoot(page, f"charts-{name}-{width}")
            if name == "compare":
                assert {"chart-speed", "chart-torque", "chart-pedal-torque"} <= charts
    # a performance test is plotted from its launch (the last page)
    axis = page.locator("#chart-run .xtitle").text_content()
    assert axis == "time from launch (s)"
    first = page.evaluate("() => document.getElementById('chart-run').data[0].x[0]")
    assert first == pytest.approx(-2.0, abs=0.11)


def download(tab, chart: str, title: str) -> Path:
    tab.locator(f"#{chart} .nsewdrag").first.hover()  # the mode bar shows over a hovered chart
    with tab.expect_download() as info:
        tab.click(f"#{chart} .modebar-btn[data-title='{title}']")
    return Path(info.value.path())


def csv_rows(tab, chart: str) -> list[list[str]]:
    text = download(tab, chart, "Download data as CSV").read_text()
    return list(csv.reader(io.StringIO(text)))


def test_it_draws_a_name_with_markup_as_text_and_downloads_png_svg_and_csv(page):
    marked = architecture_named(MARKUP)
    other = Architecture.objects.get(name__startswith="Architecture 1")
    (run, _) = runs_of(marked, other)

    compare = f"architectures={marked.pk}&architectures={other.pk}"
    page.goto(f"{page.base}/architectures/compare/?{compare}")
    assert_charts_drawn(page)
    assert page.locator("div.chart svg a").count() == 0
    legend = page.locator("#chart-speed .legendtext").all_text_contents()
    assert MARKUP in legend
    rows = csv_rows(page, "chart-speed")
    assert rows[0] == ["panel", "series", "time (s)", "y"]
    names = {MARKUP, other.name, "UDDS reference"}
    assert {row[1] for row in rows[1:]} == names | {f"{MARKUP} error", f"{other.name} error"}
    assert len(rows) > 4 * 1300  # every drawn point

    page.goto(f"{page.base}/runs/{run.pk}/")
    assert_charts_drawn(page, {"chart-run"})
    assert page.locator("div.chart svg a").count() == 0
    assert MARKUP in page.locator("#chart-run .gtitle").text_content()
    png = download(page, "chart-run", "Download plot as a PNG").read_bytes()
    assert png.startswith(b"\x89PNG")
    svg = ElementTree.fromstring(download(page, "chart-run", "Download plot as an SVG").read_text())
    assert svg.tag == f"{SVG}svg" and not svg.findall(f".//{SVG}a")
    assert any(MARKUP in "".join(text.itertext()) for text in svg.iter(f"{SVG}text"))
    rows = csv_rows(page, "chart-run")
    assert rows[0] == ["panel", "series", "time (s)", "y"]
    assert {(row[0], row[1]) for row in rows[1:]} == {
        ("speed", "speed"),
        ("speed", "reference"),
        ("speed error: vehicle minus reference", "speed error"),
    }

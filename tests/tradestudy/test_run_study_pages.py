"""The run page shows every figure of every part of its test (label, value with the figure's
decimals, unit), its limits and loss breakdown, and a chart of each part; the study page has a
results table with a column per headline figure of its tests, filled from its runs."""

from __future__ import annotations

import html as html_lib
import json
import re

import pytest
from django.contrib.auth import get_user_model

from simcore import procedures
from tests.api.conftest import no_dispatch  # noqa: F401  (a fixture)
from tests.members import join
from tests.tradestudy.jobs.conftest import vehicle_document
from tradestudy.architectures.services import architecture_from_spec
from tradestudy.formatting import figure_definition, number
from tradestudy.jobs.runs import execute_run, queue_run
from tradestudy.models import Study
from tradestudy.studies.services import create_study

pytestmark = pytest.mark.django_db

SETTINGS = ("test", "strategy", "regen")


@pytest.fixture
def architecture(db):
    return architecture_from_spec(vehicle_document("arch1_efad_idm190_awd"))


@pytest.fixture
def member(client, db):
    client.force_login(join(get_user_model().objects.create_user("member")))
    return client


def page_text(html: str) -> str:
    """What a reader sees: the page without its scripts and tags."""
    body = re.sub(r"<script.*?</script>", " ", html, flags=re.S)
    return html_lib.unescape(re.sub(r"<[^>]+>", " ", body))


def figure_rows(html: str) -> dict[str, tuple[str, str, str]]:
    """``{"udds.mpge": ("UDDS", "133", "MPGe")}``: the figures table's rows."""
    rows = re.findall(
        r'<tr data-figure="([^"]+)"><th scope="row">(.*?)</th><td class="num">(.*?)</td>'
        r'<td class="unit">(.*?)</td></tr>',
        html,
    )
    return {key: tuple(html_lib.unescape(c) for c in cells) for key, *cells in rows}


def chart_ids(html: str) -> list[str]:
    specs = re.search(r'<script id="chart-specs"[^>]*>(.*?)</script>', html, re.S)
    return [chart["id"] for chart in json.loads(specs.group(1))]


def assert_every_figure_shown(rows: dict, part: str, results: dict) -> None:
    for key, value in results.items():
        if key in SETTINGS or isinstance(value, dict):
            continue
        definition = figure_definition(part, key)
        label, shown, unit = rows[f"{part}.{key}"]
        assert (shown, unit) == (number(value, definition.decimals), definition.unit), key
        assert "_" not in label, label
    for axle, seconds in (results.get("unit_idle_s") or {}).items():
        idle = (f"Idle time, {axle} unit", f"{seconds:,.0f}", "s")
        assert rows[f"{part}.unit_idle_s.{axle}"] == idle


def test_it_shows_every_figure_of_every_part_of_an_all_run(member, architecture):
    run = execute_run(queue_run(architecture, "all").id)
    assert run.status == "succeeded", run.error
    html = member.get(f"/runs/{run.pk}/").content.decode()
    rows = figure_rows(html)
    tests = (*procedures.parts_of("all"), "range")
    for part in tests:
        assert_every_figure_shown(rows, part, run.results[part])
    udds, ivm60 = run.results["udds"], run.results["ivm60"]
    energy = f"{udds['energy_kwh_per_100mi']:.1f}"
    assert rows["udds.energy_kwh_per_100mi"] == ("UDDS energy", energy, "kWh/100 mi")
    assert rows["udds.mpge"] == ("UDDS", f"{udds['mpge']:.0f}", "MPGe")
    assert rows["ivm60.ivm60_s"] == ("IVM to 60 mph", f"{ivm60['ivm60_s']:.2f}", "s")
    assert rows["range.range_combined_mi"][1:] == (
        f"{run.results['range']['range_combined_mi']:.0f}",
        "mi",
    )
    # one group per test, in the registry's order, each headed by the test's label
    assert re.findall(r'<tbody data-test="([^"]+)">', html) == list(tests)
    text = page_text(html)
    for label in ("IVM to 60 mph", "60-0 mph braking", "WLTC 3b", "Range (UDDS + HWFET)"):
        assert f">{label}</th>" in html
    # the limits of the performance tests (%), the loss terms of the energy tests
    limits = re.search(r'<table class="run-limits".*?</table>', html, re.S).group(0)
    assert "Adhesion" in limits and "60-0 mph braking" in limits
    share = 100 * run.results["braking"]["active_limits"]["adhesion"]
    assert f"{share:.1f}" in limits
    losses = page_text(re.search(r'<table class="run-losses".*?</table>', html, re.S).group(0))
    assert "Term (kWh/100 mi)" in losses and "Rear unit: copper" in losses
    assert f"{udds['loss_breakdown']['road_load']:.2f}" in losses
    # labels, never keys or raw choice values
    assert "Succeeded" in text and "All tests" in text
    assert re.search(r"FR: Fixed ratio \(the spec's own\)", text)
    for raw in ("energy_kwh_per_100mi", "wall_time_s", "succeeded", "motor_envelope", "udds"):
        assert raw not in text, raw
    # a chart of each part, and a part alone on request
    assert chart_ids(html) == [f"chart-run-{part}" for part in procedures.parts_of("all")]
    one = member.get(f"/runs/{run.pk}/?part=hwfet").content.decode()
    assert chart_ids(one) == ["chart-run"] and 'aria-current="page">HWFET</a>' in one


def test_a_range_run_shows_both_parts_and_its_own_figures(member, architecture):
    run = execute_run(queue_run(architecture, "range", strategy="PO", regen=False).id)
    assert run.status == "succeeded", run.error
    html = member.get(f"/runs/{run.pk}/").content.decode()
    rows = figure_rows(html)
    assert re.findall(r'<tbody data-test="([^"]+)">', html) == ["udds", "hwfet", "range"]
    for part in ("udds", "hwfet"):
        assert_every_figure_shown(rows, part, run.results[part])
    assert_every_figure_shown(rows, "range", run.results)
    assert chart_ids(html) == ["chart-run-udds", "chart-run-hwfet"]
    text = page_text(html)
    assert "PO: Penalised optimal" in text and "(the spec's own)" not in text
    assert re.search(r"Regen\s+off", text)
    losses = re.search(r'<table class="run-losses".*?</table>', html, re.S).group(0)
    assert ">UDDS</th>" in losses and ">HWFET</th>" in losses
    assert "run-limits" not in html  # an energy test reports no torque limits


@pytest.mark.usefixtures("no_dispatch")
def test_the_study_page_has_a_column_per_headline_figure(member, architecture):
    study = create_study(
        project_id=architecture.project_id,
        name="Figures",
        architectures=[architecture],
        tests=["ivm60", "udds"],
    )
    for run in study.runs.all():
        assert execute_run(run.id).status == "succeeded"
    study = Study.objects.get(pk=study.pk)
    html = member.get(f"/studies/{study.uuid}/").content.decode()
    table = re.search(r'<table class="runs sortable".*?</table>', html, re.S).group(0)
    headers = [
        html_lib.unescape(h) for h in re.findall(r"<th scope=\"col\"[^>]*>(.*?)</th>", table)
    ]
    assert headers[6:] == [
        "IVM to 60 mph (s)",
        "UDDS energy (kWh/100 mi)",
        "UDDS (MPGe)",
        "Wall time (s)",
        "Error",
    ]
    ivm60, udds = (study.runs.get(test=test) for test in ("ivm60", "udds"))

    def cells(run) -> dict[str, str]:
        row = re.search(rf'<tr id="run-{run.pk}".*?</tr>', table, re.S).group(0)
        return dict(re.findall(r'data-figure="([^"]+)"[^>]*>(.*?)</td>', row))

    assert cells(ivm60) == {
        "ivm60.ivm60_s": f"{ivm60.results['ivm60_s']:.2f}",
        "udds.energy_kwh_per_100mi": "",
        "udds.mpge": "",
    }
    assert cells(udds) == {
        "ivm60.ivm60_s": "",
        "udds.energy_kwh_per_100mi": f"{udds.results['energy_kwh_per_100mi']:.1f}",
        "udds.mpge": f"{udds.results['mpge']:.0f}",
    }
    assert f"{udds.wall_time_s:.3f}" in table
    text = page_text(html)
    assert "Succeeded" in text and "UDDS" in text and "IVM to 60 mph" in text
    for raw in ("succeeded", "queued", "ivm60", "udds"):
        assert raw not in text, raw
    # the live update reads the same figures from the study's API resource
    body = member.get(f"/api/v1/studies/{study.uuid}/").json()
    shown = {run["id"]: run for run in body["runs"]}
    assert shown[str(udds.pk)]["headline_figures"] == {
        "udds.energy_kwh_per_100mi": pytest.approx(udds.results["energy_kwh_per_100mi"]),
        "udds.mpge": pytest.approx(udds.results["mpge"]),
    }
    assert shown[str(ivm60.pk)]["wall_time_s"] == pytest.approx(ivm60.wall_time_s)

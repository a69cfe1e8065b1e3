"""The architecture pages: the list with each architecture's own headline figures, and one
architecture with its spec, figures (stale ones marked), studies, sweeps and versions."""

import re

import pytest
from django.contrib.auth import get_user_model

from evstudy.projects.models import Project, Role
from tests.members import join
from tests.pages.conftest import ARTIFACTS, PASSWORD
from tradestudy.jobs.runs import execute_run, queue_run
from tradestudy.models import Architecture

LYRIQ = "2023 Cadillac LYRIQ RWD (stock)"


@pytest.fixture
def signed_in(client, reference_data):
    user = join(get_user_model().objects.create_user("eng", password=PASSWORD), Role.EDITOR)
    client.force_login(user)
    return client


def cell_text(html: str, figure: str) -> str:
    row = re.search(rf'<tr data-figure="{re.escape(figure)}"[^>]*>(.*?)</tr>', html, re.S)
    assert row, f"no row {figure}"
    return re.sub(r"<[^>]+>", "", row.group(1))


def test_it_lists_every_architecture_with_its_own_figures(signed_in, no_dispatch):
    lyriq = Architecture.objects.get(name=LYRIQ)
    run = execute_run(queue_run(lyriq, "ivm60").id)
    html = signed_in.get("/architectures/").content.decode()
    for architecture in Architecture.objects.all():
        assert f'href="/architectures/{architecture.pk}/"' in html
    row = re.search(rf'<tr data-architecture="{lyriq.pk}">(.*?)</tr>', html, re.S).group(1)
    assert f"{run.results['ivm60_s']:.2f}" in row and "RWD" in row and "2,681" in row


def test_the_detail_page_marks_a_figure_of_an_older_spec_stale(signed_in, no_dispatch):
    lyriq = Architecture.objects.get(name=LYRIQ)
    run = execute_run(queue_run(lyriq, "ivm60").id)
    value = f"{run.results['ivm60_s']:.2f}"
    html = signed_in.get(f"/architectures/{lyriq.pk}/").content.decode()
    assert value in cell_text(html, "ivm60.ivm60_s") and "stale" not in cell_text(
        html, "ivm60.ivm60_s"
    )
    assert "Mass (kg)" in html and "2,681" in html  # the spec, readable
    assert f'href="/architectures/{lyriq.pk}/edit/"' in html
    lyriq.controller = {**(lyriq.controller or {}), "pedal_exponent": 1.7}
    lyriq.save()
    html = signed_in.get(f"/architectures/{lyriq.pk}/").content.decode()
    text = cell_text(html, "ivm60.ivm60_s")
    assert value in text and "stale" in text and "controller.pedal_exponent" in text
    assert 'id="run-missing"' in html


def test_an_outsider_gets_404(client, reference_data):
    outsider = get_user_model().objects.create_user("out", password=PASSWORD)
    join(outsider, Role.OWNER, Project.objects.create(name="elsewhere"))
    client.force_login(outsider)
    lyriq = Architecture.objects.get(name=LYRIQ)
    assert client.get(f"/architectures/{lyriq.pk}/").status_code == 404
    assert LYRIQ not in client.get("/architectures/").content.decode()


def test_in_a_browser_the_architecture_pages_read_at_both_widths(page):
    lyriq = Architecture.objects.get(name=LYRIQ)
    execute_run(queue_run(lyriq, "ivm60").id)
    ARTIFACTS.mkdir(exist_ok=True)
    for width in (1440, 390):
        page.set_viewport_size({"width": width, "height": 900})
        page.goto(f"{page.base}/architectures/")
        assert page.locator(f'tr[data-architecture="{lyriq.pk}"]').count() == 1
        page.screenshot(path=str(ARTIFACTS / f"architecture-list-{width}.png"), full_page=True)
        page.goto(f"{page.base}/architectures/{lyriq.pk}/")
        assert "s" in page.inner_text('tr[data-figure="ivm60.ivm60_s"]')
        page.screenshot(path=str(ARTIFACTS / f"architecture-detail-{width}.png"), full_page=True)
        overflow = page.evaluate("document.documentElement.scrollWidth - window.innerWidth")
        assert overflow <= 1, f"the page scrolls sideways by {overflow} px at {width} px"


def test_the_compare_page_says_who_wins_and_takes_deltas_against_the_baseline(signed_in):
    from tests.tradestudy.architectures.test_own_figures import a_run

    one = Architecture.objects.get(name__startswith="Architecture 1")
    two = Architecture.objects.get(name__startswith="Architecture 2")
    a_run(one, "ivm60", {"ivm60_s": 6.15})
    a_run(two, "ivm60", {"ivm60_s": 7.38})
    url = f"/architectures/compare/?architectures={one.pk}&architectures={two.pk}"
    html = signed_in.get(url).content.decode()
    summary = re.search(r'<section class="summary" id="summary">(.*?)</section>', html, re.S)
    assert re.search(r"IVM to 60 mph</strong>: Architecture 1[^<]*\(6\.15 s\)", summary.group(1))
    row = re.search(r'<tr data-figure="ivm60.ivm60_s">(.*?)</tr>', html, re.S).group(1)
    cells = re.findall(r'<td class="num([^"]*)"[^>]*>(.*?)</td>', row, re.S)
    assert [c[0].strip() for c in cells] == ["best", ""]
    assert "+1.23" in cells[1][1]
    html = signed_in.get(f"{url}&baseline={two.pk}").content.decode()
    row = re.search(r'<tr data-figure="ivm60.ivm60_s">(.*?)</tr>', html, re.S).group(1)
    assert "-1.23" in row and "+1.23" not in row


def test_a_run_page_says_when_the_run_no_longer_stands_for_its_architecture(signed_in):
    from tests.tradestudy.architectures.test_own_figures import a_run
    from tradestudy.models import Sweep

    lyriq = Architecture.objects.get(name=LYRIQ)
    run = a_run(lyriq, "ivm60", {"ivm60_s": 5.81})
    assert 'id="run-standing"' not in signed_in.get(f"/runs/{run.pk}/").content.decode()
    lyriq.body.mass_kg = 2900.0
    lyriq.body.save()
    html = signed_in.get(f"/runs/{run.pk}/").content.decode()
    assert re.search(r'id="run-standing">.*stale.*body\.mass_kg 2681 -&gt; 2900', html, re.S)
    sweep = Sweep.objects.get(architecture=lyriq)
    point = a_run(lyriq, "ivm60", {"ivm60_s": 7.18}, sweep=sweep, point_values={"m": 3300})
    html = signed_in.get(f"/runs/{point.pk}/").content.decode()
    assert "its figures belong to the sweep" in html


def test_compare_with_others_opens_the_form_with_the_architecture_ticked(signed_in):
    lyriq = Architecture.objects.get(name=LYRIQ)
    detail = signed_in.get(f"/architectures/{lyriq.pk}/").content.decode()
    link = re.search(r'href="([^"]+)" id="compare-with-others"', detail).group(1)
    html = signed_in.get(link.replace("&amp;", "&")).content.decode()
    assert "choose 2 to 5 architectures" not in html
    assert re.search(rf'value="{lyriq.pk}"[^>]*checked', html)
    html = signed_in.get(f"/architectures/compare/?architectures={lyriq.pk}").content
    assert "choose 2 to 5 architectures" in html.decode()  # a submitted form is judged

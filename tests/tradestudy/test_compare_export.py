"""The comparison's exports: the XLSX and CSV files hold the compare page's own figures (the
stored run values, units in the headers, stale values marked, each with its run), no cell runs
as a formula, the trade-study report (HTML and PDF) has every section and cites every run's
simcore version and spec hash, and bad or foreign choices answer 4xx."""

import csv
import io
import re
import zipfile
from pathlib import Path

import pytest
from django.conf import settings
from django.contrib.auth import get_user_model
from openpyxl import load_workbook

import simcore
from evstudy.exports import safe_cell
from evstudy.projects.models import Project, Role
from evstudy.report import views
from evstudy.report.study import spec_hash
from evstudy.report.views import pdf_document
from requirements_db.reference_data import load_reference_data
from tests.members import join
from tests.tradestudy.architectures.test_own_figures import a_run
from tests.tradestudy.jobs.conftest import vehicle_document
from tradestudy.architectures.services import architecture_from_spec
from tradestudy.models import Architecture, Run

pytestmark = pytest.mark.django_db

EXPORT = "/architectures/compare/export/"
REPORT = "/architectures/compare/report/"
SECTIONS = (
    "Summary",
    "Specification",
    "Headline figures",
    "Energy per strategy",
    "Range",
    "Loss breakdown",
    "Compliance matrix",
    "Risk matrix",
    "Trade-off matrix",
    "Appendix: runs cited",
)


def with_runs(three: list[Architecture]) -> list[Architecture]:
    """Each architecture with an IVM-60 run and a UDDS run; the second's UDDS run is of an
    older spec."""
    for index, (arch, ivm60) in enumerate(zip(three, (6.15342937305736, 7.3755, 4.2401))):
        a_run(arch, "ivm60", {"ivm60_s": ivm60})
        spec = arch.to_spec()
        if index == 1:
            spec["body"]["mass_kg"] += 100.0  # a stale run: the architecture changed since
        a_run(arch, "udds", {"energy_kwh_per_100mi": 22.81234 + index, "mpge": 133.4}, spec=spec)
    return three


@pytest.fixture
def candidates(db):
    """The reference architectures 1-3, with their risk and trade-off matrices and the test
    plan, and runs."""
    load_reference_data(Path(settings.BASE_DIR) / "fixtures")
    return with_runs(
        list(Architecture.objects.filter(name__startswith="Architecture ").order_by("name"))
    )


@pytest.fixture
def three(db):
    """The same three architectures and runs, without the reference data."""
    names = ("arch1_efad_idm190_awd", "arch2_aam_rwd", "arch3_dual_idm190_awd")
    return with_runs([architecture_from_spec(vehicle_document(name)) for name in names])


@pytest.fixture
def member(client):
    user = join(get_user_model().objects.create_user("member", first_name="Ada"), Role.VIEWER)
    client.force_login(user)
    return user


def query(architectures, **more) -> str:
    ids = ",".join(str(a.pk) for a in architectures)
    return "?architectures=" + ids + "".join(f"&{k}={v}" for k, v in more.items())


def sheet_rows(book, name) -> list[dict]:
    rows = list(book[name].iter_rows())
    header = [c.value for c in rows[0]]
    return [dict(zip(header, row)) for row in rows[1:]]


def test_it_exports_the_figures_the_compare_page_shows(client, member, candidates):
    repeated = "&".join(f"architectures={a.pk}" for a in candidates)
    page = client.get(f"/architectures/compare/?{repeated}")
    assert 'class="exports"' in page.content.decode()
    shown = {(r["test"], r["key"]): r for r in page.context["figure_rows"]}

    response = client.get(EXPORT + query(candidates, format="xlsx"))
    assert response.status_code == 200
    assert response["Content-Type"].startswith("application/vnd.openxmlformats")
    book = load_workbook(io.BytesIO(response.content))
    assert {"spec", "figures", "strategies", "range", "losses", "risk", "trade-off"} <= set(
        book.sheetnames
    )
    assert {"compliance", "runs"} <= set(book.sheetnames)
    figures = {(r["Test"].value, r["Key"].value): r for r in sheet_rows(book, "figures")}
    assert figures.keys() == shown.keys()
    for key, row in shown.items():
        for arch, value in zip(candidates, row["values"]):
            cell = figures[key][arch.name]
            assert cell.value == value  # the stored value itself, not the rounded text
    ivm60 = figures[("ivm60", "ivm60_s")]
    assert ivm60["Figure"].value == "IVM to 60 mph (s)"  # the unit in the header
    assert ivm60[candidates[0].name].number_format == "#,##0.00"  # the figure's 2 decimals
    assert ivm60[candidates[0].name].value == 6.15342937305736
    assert [ivm60[f"{a.name}: status"].value for a in candidates] == ["current", "current", "best"]
    udds = figures[("udds", "energy_kwh_per_100mi")]
    assert udds[f"{candidates[1].name}: status"].value == "stale"
    assert udds[f"{candidates[1].name}: delta vs {candidates[0].name}"].value is None

    runs = {r["Run"].value: r for r in sheet_rows(book, "runs")}
    stale_run = Run.objects.get(architecture=candidates[1], test="udds")
    assert udds[f"{candidates[1].name}: run"].value == str(stale_run.pk)
    cited = runs[str(stale_run.pk)]
    assert (
        cited["Spec hash"].value == spec_hash(stale_run.spec) != spec_hash(candidates[1].to_spec())
    )
    assert (cited["simcore version"].value, cited["Status"].value) == (simcore.__version__, "stale")
    assert "body.mass_kg" in cited["Stale because"].value
    # the matrices of the reference data are there, with numbers as numbers
    risk = sheet_rows(book, "risk")
    assert any(r["Risk case"].value == "Total RPN" for r in risk)
    assert all(isinstance(r[f"{candidates[0].name}: RPN"].value, int) for r in risk[:3])


def test_no_text_cell_runs_as_a_formula_and_numbers_stay_numbers(client, member, three):
    candidates = three
    first = candidates[0]
    first.name = "=1+2"
    first.save()
    response = client.get(EXPORT + query(candidates, format="csv"))
    assert (response.status_code, response["Content-Type"]) == (200, "application/zip")
    archive = zipfile.ZipFile(io.BytesIO(response.content))
    assert {"figures.csv", "runs.csv", "compliance.csv"} <= set(archive.namelist())
    rows = list(csv.DictReader(io.StringIO(archive.read("figures.csv").decode())))
    assert "'=1+2" in rows[0]  # the architecture's column header, escaped
    ivm60 = next(r for r in rows if r["Key"] == "ivm60_s")
    # a negative difference is written as a number, not escaped
    delta = ivm60[f"{candidates[2].name}: delta vs =1+2"]
    assert float(delta) == pytest.approx(4.2401 - 6.15342937305736)
    assert not delta.startswith("'")
    book = load_workbook(io.BytesIO(client.get(EXPORT + query(candidates)).content))
    assert book["spec"]["B1"].value == "'=1+2"
    assert [safe_cell(v) for v in ("+1", "@x", "\tx", "\rx", "a=b", -1.5, None)] == [
        "'+1",
        "'@x",
        "'\tx",
        "'\rx",
        "a=b",
        -1.5,
        None,
    ]


def test_the_report_has_every_section_and_cites_every_run(client, member, candidates):
    response = client.get(REPORT + query(candidates))
    assert response.status_code == 200
    html = response.content.decode()
    for heading in SECTIONS:
        assert f"<h2>{heading}</h2>" in html
    assert "Ada" in html and "<svg" in html
    rows = re.findall(r'<tr id="R\d+".*?</tr>', html, flags=re.S)
    assert len(rows) == Run.objects.count() == 6  # every run is cited once in the appendix
    for run in Run.objects.all():
        (row,) = [r for r in rows if str(run.pk) in r]
        assert spec_hash(run.spec) in row and f"<td>{run.simcore_version}</td>" in row


def test_the_pdf_is_the_report_on_a4_pages(client, member, three, monkeypatch):
    pages = []

    def counted(html, base_url=None):
        document = pdf_document(html, base_url)
        pages.append(len(document.pages))
        return document

    monkeypatch.setattr(views, "pdf_document", counted)
    pdf = client.get(REPORT + query(three[:2], format="pdf"))
    assert pdf.status_code == 200 and pdf["Content-Type"] == "application/pdf"
    assert pdf.content.startswith(b"%PDF")
    assert pages[0] >= 2  # a title page and more


def test_it_answers_4xx_for_a_bad_or_foreign_choice(client, member, three):
    candidates = three
    other = Project.objects.create(name="Other programme")
    foreign = architecture_from_spec(vehicle_document("arch2_aam_rwd"), project=other)
    for url in (EXPORT, REPORT):
        assert client.get(url + query([candidates[0], foreign])).status_code == 404
        assert client.get(url + "?architectures=1,99999999999999999999999").status_code == 404
        for bad in ("", "?architectures=", "?architectures=x,1", query(candidates[:1])):
            response = client.get(url + bad)
            assert response.status_code == 400, bad
        assert client.get(url + query(candidates, format="docx")).status_code == 400
    response = client.get(EXPORT + query(candidates, format="docx"))
    assert response.context["message"] == "unknown format 'docx': choose xlsx or csv"
    client.logout()
    assert client.get(EXPORT + query(candidates)).status_code == 302

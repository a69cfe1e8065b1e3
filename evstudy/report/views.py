"""The comparison's exports: its tables as a file (``/architectures/compare/export/``, XLSX or a
zip of CSV files) and the trade-study report (``/architectures/compare/report/``, a printable
page or the same page as an A4 PDF).

Both take the comparison page's query: ``architectures`` (``=1,2,3`` or repeated), ``cycle`` and
``baseline``. An unknown ``format`` or a bad choice answers 400 with a page saying what is wrong;
an architecture outside the user's projects answers 404.
"""

from __future__ import annotations

import logging
import time

from django.contrib.auth.decorators import login_required
from django.contrib.staticfiles import finders
from django.http import Http404, HttpResponse, QueryDict
from django.shortcuts import render
from django.template.loader import render_to_string
from django.urls import reverse
from django.utils import timezone

import simcore
from evstudy.projects import access
from evstudy.report import charts, files
from evstudy.report.study import TradeStudy, gather
from evstudy.report.tables import loss_figures, tables
from tradestudy import summary
from tradestudy.architectures.forms import CompareForm, chosen_ids
from tradestudy.comparison import ENERGY_KEY
from tradestudy.formatting import figure_definition, number
from tradestudy.models import Architecture

log = logging.getLogger(__name__)
# WeasyPrint logs every layout step at INFO (a line per page and pass); its warnings still show.
logging.getLogger("weasyprint.progress").setLevel(logging.WARNING)

FILE_FORMATS = {
    "xlsx": (
        files.xlsx_bytes,
        "application/vnd.openxmlformats-officedocument.spreadsheetml.sheet",
        "xlsx",
    ),
    "csv": (files.csv_zip_bytes, "application/zip", "zip"),
}
REPORT_FORMATS = ("html", "pdf")
REPORT_CSS = "tradestudy/report.css"
LARGEST_ID = 2**63 - 1  # a bigger number names no row (and overflows a database integer)
ARCHITECTURE_PARTS = ("body", "battery", "front_drive_unit", "rear_drive_unit", "project")


class BadChoiceError(Exception):
    """What the query asks for cannot be exported; the message says why."""

    def __init__(self, message: str, form: CompareForm | None = None) -> None:
        super().__init__(message)
        self.form = form


def _study(request) -> TradeStudy:
    """The comparison the query names, as the user sees it (404: an architecture outside the
    user's projects; BadChoiceError: none given, not ids, or not what the comparison takes)."""
    ids = chosen_ids(request.GET)
    if not ids:
        raise BadChoiceError("choose the architectures: ?architectures=1,2,3")
    bad = [i for i in ids if not (i.isascii() and i.isdigit())]
    if bad:
        raise BadChoiceError(f"architectures are given by id: {bad[0]!r} is not one")
    wanted = {int(i) for i in ids}
    visible = access.visible(Architecture.objects.all(), request.user)
    if max(wanted) > LARGEST_ID or visible.filter(pk__in=wanted).count() != len(wanted):
        raise Http404("no such architecture in your projects")
    data = QueryDict(mutable=True)
    data.setlist("architectures", [str(i) for i in wanted])
    for key in ("cycle", "baseline"):
        if request.GET.get(key):
            data[key] = request.GET[key]
    form = CompareForm(data, user=request.user)
    if not form.is_valid():
        raise BadChoiceError("the comparison cannot be made", form)
    architectures = list(form.cleaned_data["architectures"].select_related(*ARCHITECTURE_PARTS))
    baseline = form.cleaned_data["baseline"]
    index = next((i for i, a in enumerate(architectures) if a.pk == baseline), 0)
    return gather(architectures, request.user, form.cleaned_data["cycle"], index)


def _bad_request(request, error: BadChoiceError) -> HttpResponse:
    return render(
        request,
        "tradestudy/report_error.html",
        {"message": str(error), "form": error.form, "compare_url": reverse("tradestudy:compare")},
        status=400,
    )


def _format(request, allowed, default: str) -> str:
    chosen = request.GET.get("format") or default
    if chosen not in allowed:
        raise BadChoiceError(f"unknown format {chosen!r}: choose {' or '.join(allowed)}")
    return chosen


def _file_name(study: TradeStudy, extension: str) -> str:
    ids = "-".join(str(a.pk) for a in study.architectures)
    return f"trade-study-{ids}-{study.created_at:%Y%m%d-%H%M}.{extension}"


@login_required
def compare_export(request):
    """The comparison's tables as ``?format=xlsx`` (one sheet per table) or ``csv`` (a zip of
    one CSV file per table)."""
    try:
        chosen = _format(request, tuple(FILE_FORMATS), "xlsx")
        study = _study(request)
    except BadChoiceError as error:
        return _bad_request(request, error)
    write, content_type, extension = FILE_FORMATS[chosen]
    response = HttpResponse(write(tables(study)), content_type=content_type)
    response["Content-Disposition"] = f'attachment; filename="{_file_name(study, extension)}"'
    return response


@login_required
def compare_report(request):
    """The trade-study report: the printable page, or with ``?format=pdf`` the same page as
    an A4 PDF."""
    try:
        chosen = _format(request, REPORT_FORMATS, "html")
        study = _study(request)
    except BadChoiceError as error:
        return _bad_request(request, error)
    context = report_context(study, request, pdf=chosen == "pdf")
    if chosen == "html":
        return render(request, "tradestudy/report.html", context)
    html = render_to_string("tradestudy/report.html", context, request=request)
    started = time.perf_counter()
    try:
        document = pdf_document(html, base_url=request.build_absolute_uri("/"))
    except PdfUnavailableError as error:
        log.error("trade-study report PDF: %s", error)
        page = {"message": str(error), "compare_url": reverse("tradestudy:compare")}
        return render(request, "tradestudy/report_error.html", page, status=503)
    pdf = document.write_pdf()
    log.info(
        "trade-study report PDF: %d pages, %d bytes in %.2f s",
        len(document.pages),
        len(pdf),
        time.perf_counter() - started,
    )
    response = HttpResponse(pdf, content_type="application/pdf")
    response["Content-Disposition"] = f'inline; filename="{_file_name(study, "pdf")}"'
    return response


class PdfUnavailableError(Exception):
    """WeasyPrint cannot run here (a system library it loads is missing)."""


def pdf_document(html: str, base_url: str | None = None):
    """The report page laid out on A4 pages by WeasyPrint, ready for ``write_pdf()``.

    WeasyPrint is imported here, not with the module: importing it loads pango, harfbuzz and
    fontconfig, which a server without them lacks (PdfUnavailableError then)."""
    try:
        from weasyprint import CSS, HTML
        from weasyprint.urls import URLFetcher
    except OSError as exc:
        raise PdfUnavailableError(
            "this server cannot make PDFs (WeasyPrint needs pango and fontconfig): print the "
            "report page to PDF from the browser instead"
        ) from exc

    # the page is self-contained: its charts are data URLs, its stylesheet is read from disk
    fetcher = URLFetcher(allowed_protocols={"data"})
    stylesheet = CSS(filename=finders.find(REPORT_CSS), url_fetcher=fetcher)
    page = HTML(string=html, base_url=base_url, url_fetcher=fetcher)
    return page.render(stylesheets=[stylesheet])


def report_context(study: TradeStudy, request, pdf: bool = False) -> dict:
    query = "&".join(f"architectures={a.pk}" for a in study.architectures)
    if study.baseline is not None:
        query += f"&baseline={study.baseline.pk}"
    query += f"&cycle={study.cycle}"
    user = study.user

    def chart(element: str, description: str) -> str:
        return charts.as_image(element, description) if pdf else element

    return {
        "study": study,
        "pdf": pdf,
        "title": "Architecture trade study",
        "author": user.get_full_name() or user.get_username(),
        "date": timezone.localtime(study.created_at),
        "simcore_version": simcore.__version__,
        "query": query,
        "winners": summary.figure_winners(study.architectures, study.figure_rows),
        "headline_chart": chart(
            charts.headline_chart(study.architectures, study.figure_rows),
            "The headline figures of each candidate as bars, grouped by unit",
        ),
        "losses": [_loss_section(item, chart) for item in study.losses],
        "compliance_rows": [
            (row, list(zip(row.cells, cites, strict=True)))
            for row, cites in zip(study.compliance.rows, study.compliance_cites, strict=True)
        ],
        "energy_unit": figure_definition(study.cycle, ENERGY_KEY).unit,
        "runs_by_architecture": _runs_by_architecture(study),
    }


def _loss_section(item: dict, chart) -> dict:
    """One loss breakdown as the report shows it: the chart, and each row's figures as text."""
    figures = loss_figures(item["cycle"])
    lines = []
    for row in item["rows"]:
        texts = [number(row[key], decimals) for _, key, decimals in figures]
        lines.append({"row": row, "texts": texts, "span": 0})
    # the architecture named once beside its strategies' rows
    for line in lines:
        group = [x for x in lines if x["row"]["architecture"].pk == line["row"]["architecture"].pk]
        group[0]["span"] = len(group)
    return {
        **item,
        "svg": chart(charts.loss_chart(item), item["title"]),
        "headings": [name for name, _, _ in figures],
        "lines": lines,
    }


def _runs_by_architecture(study: TradeStudy) -> list[dict]:
    groups = {a.pk: [] for a in study.architectures}
    for cited in study.runs.values():
        groups[cited.entry.architecture.pk].append(cited)
    return [
        {"architecture": a, "spec_hash": study.current_spec_hash(a), "runs": groups[a.pk]}
        for a in study.architectures
    ]

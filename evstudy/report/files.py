"""The tables of a trade study written as files: an XLSX workbook (one sheet per table) and a
zip of CSV files (one per table, named after its sheet, UTF-8 with a header row).

Numbers are written as numbers: in the workbook with their figure's decimals as the cell's
number format, in a CSV at full precision. Every text cell goes through evstudy.exports's
``safe_cell``, so no cell runs as a formula.
"""

from __future__ import annotations

import io
import zipfile
from datetime import datetime

from openpyxl import Workbook
from openpyxl.comments import Comment
from openpyxl.styles import Alignment, Font, PatternFill
from openpyxl.utils import get_column_letter

from evstudy.exports import csv_writer, safe_cell
from evstudy.report.tables import Num, Table

HEADER_FONT = Font(bold=True)
STALE_FILL = PatternFill("solid", fgColor="F8E6B8")  # the pages' stale colour
BEST_FILL = PatternFill("solid", fgColor="CDECCB")
DATE_FORMAT = "yyyy-mm-dd hh:mm:ss"
MAX_WIDTH = 60


def number_format(decimals: int | None) -> str:
    """The spreadsheet number format of ``decimals`` (None: General, as stored)."""
    if decimals is None:
        return "General"
    return "#,##0" + ("." + "0" * decimals if decimals > 0 else "")


def _plain(value):
    """A cell's value as the files hold it (a Num's number, text as it is)."""
    return value.value if isinstance(value, Num) else value


def xlsx_bytes(tables: list[Table]) -> bytes:
    """A workbook with one sheet per table: the header row frozen, numbers with their
    decimals, a status cell "stale" shaded and its value's cell with it."""
    book = Workbook()
    book.remove(book.active)
    for table in tables:
        sheet = book.create_sheet(table.name[:31])
        sheet.append([safe_cell(c) for c in table.columns])
        for cell in sheet[1]:
            cell.font = HEADER_FONT
            cell.alignment = Alignment(wrap_text=True, vertical="top")
        for values in table.rows:
            sheet.append([safe_cell(_plain(v)) for v in values])
            row = sheet.max_row
            for column, value in enumerate(values, start=1):
                cell = sheet.cell(row=row, column=column)
                if isinstance(value, Num):
                    cell.number_format = number_format(value.decimals)
                elif isinstance(value, datetime):
                    cell.number_format = DATE_FORMAT
            _shade_statuses(sheet, table, row)
        sheet.freeze_panes = "B2"
        _fit_columns(sheet, table)
    buffer = io.BytesIO()
    book.save(buffer)
    return buffer.getvalue()


def _shade_statuses(sheet, table: Table, row: int) -> None:
    """Shade each "stale" and "best" status cell of a row and the value it qualifies (the
    column named before it: "<architecture>: status" follows "<architecture>")."""
    for column, name in enumerate(table.columns, start=1):
        if not name.endswith(": status"):
            continue
        status = sheet.cell(row=row, column=column).value
        fill = {"stale": STALE_FILL, "best": BEST_FILL}.get(status)
        if fill is None:
            continue
        value = sheet.cell(row=row, column=column - 1)
        for cell in (value, sheet.cell(row=row, column=column)):
            cell.fill = fill
        if status == "stale":
            value.comment = Comment("stale: from a run of an older spec or simcore", "evstudy")


def _fit_columns(sheet, table: Table) -> None:
    for index, name in enumerate(table.columns, start=1):
        longest = max(
            [min(len(name), 28)] + [len(str(_plain(r[index - 1]) or "")) for r in table.rows],
        )
        sheet.column_dimensions[get_column_letter(index)].width = min(longest + 2, MAX_WIDTH)


def csv_text(table: Table) -> str:
    buffer = io.StringIO()
    writer = csv_writer(buffer)
    writer.writerow(table.columns)
    writer.writerows([_csv_value(v) for v in values] for values in table.rows)
    return buffer.getvalue()


def _csv_value(value):
    value = _plain(value)
    if isinstance(value, datetime):
        return value.isoformat(sep=" ")
    return value


def csv_zip_bytes(tables: list[Table]) -> bytes:
    """A zip holding ``<table>.csv`` for every table."""
    buffer = io.BytesIO()
    with zipfile.ZipFile(buffer, "w", zipfile.ZIP_DEFLATED) as archive:
        for table in tables:
            archive.writestr(f"{table.name}.csv", csv_text(table))
    return buffer.getvalue()

"""Cells of the files a user downloads and opens in a spreadsheet (CSV, XLSX).

A spreadsheet runs a text cell starting with ``=``, ``+``, ``-`` or ``@`` as a formula (and
some read a leading tab or carriage return the same way), so a name such as ``=HYPERLINK(...)``
typed into the app would run on the reader's machine. Every text cell written to a CSV or XLSX
file goes through :func:`safe_cell`, which prefixes such text with ``'``; numbers are written as
they are (a negative number stays a number).
"""

from __future__ import annotations

import csv
from collections.abc import Iterable
from typing import Any

FORMULA_STARTS = ("=", "+", "-", "@", "\t", "\r")


def safe_cell(value: Any) -> Any:
    """``value`` as a spreadsheet may hold it: text that a spreadsheet would run as a formula
    gets a leading ``'``; numbers, booleans, dates and None are returned unchanged."""
    if isinstance(value, str) and value.startswith(FORMULA_STARTS):
        return "'" + value
    return value


def safe_row(row: Iterable[Any]) -> list[Any]:
    return [safe_cell(value) for value in row]


class SafeWriter:
    """A ``csv.writer`` whose every text cell goes through :func:`safe_cell`."""

    def __init__(self, file, **options: Any) -> None:
        options.setdefault("lineterminator", "\n")
        self._writer = csv.writer(file, **options)

    def writerow(self, row: Iterable[Any]) -> Any:
        return self._writer.writerow(safe_row(row))

    def writerows(self, rows: Iterable[Iterable[Any]]) -> None:
        for row in rows:
            self.writerow(row)


def csv_writer(file, **options: Any) -> SafeWriter:
    """``csv.writer(file, **options)`` that escapes formula text (``lineterminator`` "\\n"
    unless given)."""
    return SafeWriter(file, **options)

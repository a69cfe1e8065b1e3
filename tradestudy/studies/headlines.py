"""The headline figures of a study's runs: the columns of the study's results table (each test's
headline figures, simcore.procedures) and each run's value in them, for the page and its live
update through the study's API resource."""

from __future__ import annotations

from dataclasses import dataclass

from simcore import procedures
from simcore.procedures import PROCEDURES
from tradestudy.figures import part_results
from tradestudy.formatting import as_number, figure_heading
from tradestudy.models import Run


@dataclass(frozen=True)
class Column:
    """One headline figure of one test."""

    test: str
    figure: procedures.Figure

    @property
    def key(self) -> str:
        """``udds.energy_kwh_per_100mi``: the column's name in the page and the API."""
        return f"{self.test}.{self.figure.key}"

    @property
    def heading(self) -> str:
        return figure_heading(self.test, self.figure.key)


def columns(tests: list[str]) -> list[Column]:
    """The headline figures of the tests (``all``: of every test), in the study's order."""
    names: list[str] = []
    for test in tests:
        names.extend(PROCEDURES.names() if test == procedures.ALL else [test])
    return [
        Column(name, figure)
        for name in dict.fromkeys(names)
        if name in PROCEDURES
        for figure in PROCEDURES[name].figures
        if figure.headline
    ]


def values(run: Run, of: list[Column]) -> dict[str, float | None]:
    """The run's value in each column it has results for (its own test, or a part of it)."""
    out = {}
    for column in of:
        results = part_results(run, column.test)
        if results is not None:
            out[column.key] = as_number(results.get(column.figure.key))
    return out


def run_columns(run: Run) -> list[Column]:
    """The headline figures of the run's own test."""
    return columns([run.test])

"""How the requirements pages write what the database stores: a criterion as its figure's label,
sign, threshold and unit ("IVM to 60 mph ≤ 6.50 s"), statuses and verdicts by their labels, a
test by its procedure's name, and a PSC logic scenario's expectations as sentences.

Numbers go through :mod:`tradestudy.formatting` (a figure's decimals and unit come from its
definition in :mod:`simcore.procedures`); a model validation's figures (NCCP, r), which no
procedure reports, are defined here.
"""

from __future__ import annotations

from collections.abc import Iterable
from typing import Any

from requirements_db.choices import (
    VALIDATION_METRICS,
    Comparator,
    Verdict,
    VerificationStatus,
)
from simcore import procedures
from tradestudy.choices import CYCLE_TEST, RUN_TEST_CHOICES
from tradestudy.formatting import DASH, choice_label, figure_definition, number, quantity
from tradestudy.validation.views import SIGNAL_TITLES

SIGNS = {
    Comparator.LE: "\u2264",
    Comparator.LT: "<",
    Comparator.GE: "\u2265",
    Comparator.GT: ">",
    Comparator.EQ: "=",
}

# NCCP and r are ratios: three decimals tell 0.905 from 0.899
VALIDATION_DECIMALS = 3


def sign(comparator: str) -> str:
    """``<=`` as ``≤``, ``>=`` as ``≥``, ``==`` as ``=``."""
    return SIGNS.get(comparator, comparator)


def status_label(value: str) -> str:
    """A requirement's or test case's status by its label ("Not verified")."""
    return choice_label(VerificationStatus, value)


def verdict_label(value: str) -> str:
    return choice_label(Verdict, value)


def test_label(test: str) -> str:
    """A simcore test by its procedure's name ("IVM to 60 mph"); blank for none."""
    return choice_label(RUN_TEST_CHOICES, test) if test else ""


def run_test_label(run: Any) -> str:
    """What a run simulated: its test's name, or for a library cycle the cycle's."""
    return run.test_label if run.test == CYCLE_TEST else test_label(run.test)


def _validation_figure(metric: str) -> procedures.Figure:
    figure, _, signal = metric.partition(".")
    what = "NCCP" if figure.startswith("nccp") else "correlation coefficient r"
    if signal:
        label = f"{what} of {SIGNAL_TITLES.get(signal, signal).lower()}"
    else:
        label = f"lowest {what} over the signals"
    return procedures.Figure(metric, label, "", VALIDATION_DECIMALS)


def figure(test: str, metric: str) -> procedures.Figure:
    """The definition of ``metric`` as ``test`` reports it (a validation figure's for NCCP and
    r)."""
    if metric in VALIDATION_METRICS:
        return _validation_figure(metric)
    return figure_definition(test or "", metric)


def metric_label(test: str, metric: str) -> str:
    """A figure's label, capitalised as a sentence starts ("Largest speed error")."""
    label = figure(test, metric).label
    return label[:1].upper() + label[1:]


def criterion(
    metric: str, comparator: str, threshold: float | None, unit: str = "", test: str = ""
) -> str:
    """``Largest speed error ≤ 2.00 mph``: the figure's label, the sign and the threshold with
    the figure's decimals and the criterion's unit (the figure's when it names none); blank for
    no metric."""
    if not metric:
        return ""
    definition = figure(test, metric)
    limit = quantity(threshold, unit or definition.unit, definition.decimals)
    return f"{metric_label(test, metric)} {sign(comparator)} {limit}"


def value_text(test: str, metric: str, value: Any, unit: str = "") -> str:
    """A value of ``metric`` with the figure's decimals and unit (``unit`` when given)."""
    definition = figure(test, metric)
    return quantity(value, unit or definition.unit, definition.decimals)


def requirement_test(requirement: Any, test_cases: Iterable[Any]) -> str:
    """The test a requirement's figure is taken on: that of its first test case judging the same
    metric on a test ("hwfet" for an MPGe requirement verified on the highway cycle)."""
    for case in test_cases:
        case = getattr(case, "test_case", case)  # a status's CaseEvidence holds its test case
        if case.metric == requirement.metric and case.test:
            return case.test
    return ""


def criterion_of(item: Any, test_cases: Iterable[Any] = ()) -> str:
    """The criterion of a requirement (its figure as ``test_cases`` measure it), a test case or
    a piece of evidence (as it was judged)."""
    if getattr(item, "scenario", "") and hasattr(item, "scenario_sha256"):
        return f"scenario {item.scenario} passes"
    if hasattr(item, "test_case"):  # evidence: the criterion copied when judged
        test = item.test_case.test
    elif hasattr(item, "leg_id"):  # a test case
        test = item.test
    else:
        test = requirement_test(item, test_cases)
    return criterion(item.metric, item.comparator, item.threshold, item.unit, test)


def measured(verification: Any) -> str:
    """The value a piece of evidence measured, with its figure's decimals and unit."""
    return value_text(
        verification.test_case.test,
        verification.metric,
        verification.measured_value,
        verification.unit,
    )


# ---------------------------------------------------------------------------------------------
# A PSC logic scenario's expectations (simcore.scenario_run.evaluate)

# The unit a trace signal's name ends with (simcore's naming: the unit in every name).
SIGNAL_UNITS = {
    "_nm": "N\u00b7m",
    "_v": "V",
    "_a": "A",
    "_kph": "km/h",
    "_mps": "m/s",
    "_s": "s",
}
CHECKS = {
    "becomes": "becomes",
    "holds": "holds",
    "never": "never takes",
}


def signal_value(signal: str, value: Any) -> str:
    """A trace signal's value as a scenario file writes it (true, false, none, a name), a number
    with the unit the signal's name ends with."""
    if isinstance(value, bool):
        return "true" if value else "false"
    if value is None:
        return "none"
    if isinstance(value, (int, float)):
        unit = next((u for end, u in SIGNAL_UNITS.items() if signal.endswith(end)), "")
        return quantity(value, unit)
    return str(value)


def anchor_text(after: Any) -> str:
    """What an expectation's window is counted from: the start, an input's label, or the first
    tick a signal takes a value."""
    if not after:
        return "the start"
    if isinstance(after, dict):
        signal = after.get("signal", "")
        return f"{signal} becoming {signal_value(signal, after.get('value'))}"
    return f"input {after}"


def expectations(results: dict | None) -> list[dict]:
    """The expectations of a scenario's stored result, each as the page's row writes it."""
    rows = []
    for item in (results or {}).get("expectations") or []:
        signal = item.get("signal", "")
        window = item.get("window_s") or (None, None)
        observed_s = item.get("observed_s")
        rows.append(
            {
                "signal": signal,
                "check": CHECKS.get(item.get("check"), item.get("check", "")),
                "value": signal_value(signal, item.get("value")),
                "anchor": anchor_text(item.get("after")),
                "window": f"{number(window[0], 3)} \u2013 {number(window[1], 3)}"
                if window[0] is not None
                else DASH,
                "observed_at": number(item.get("observed_time_s"), 3),
                "after_anchor": f"+{number(observed_s, 3)}" if observed_s is not None else DASH,
                "passed": bool(item.get("passed")),
                "message": item.get("message", ""),
            }
        )
    return rows

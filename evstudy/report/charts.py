"""The report's charts, drawn on the server as SVG (matplotlib's SVG backend) and put inline in
the page, so the browser and WeasyPrint both draw them as vectors: the headline figures as bars
(one panel per unit) and each loss breakdown as stacked bars.

The figures are matplotlib ``Figure`` objects, not pyplot's: no global figure state, nothing
for a server's threads to share. Text stays text in the SVG (``svg.fonttype: none``).
"""

from __future__ import annotations

import base64
import io
from html import escape

import matplotlib
from matplotlib.figure import Figure
from matplotlib.patches import Patch

from tradestudy.comparison import ARCHITECTURE_COLOURS, OTHER_LOSS_TERMS, UNIT_LOSS_TERMS
from tradestudy.formatting import as_number, number

matplotlib.use("Agg")

WIDTH_IN = 6.7  # the text width of an A4 page with the report's margins
STYLE = {
    "svg.fonttype": "none",
    "svg.hashsalt": "evstudy-report",
    "font.family": "DejaVu Sans",
    "font.size": 7.5,
    "axes.spines.top": False,
    "axes.spines.right": False,
    "axes.titlesize": 8,
    "axes.titleweight": "bold",
    "legend.frameon": False,
    "hatch.linewidth": 0.6,
}
FIGURES_PER_ROW = 7


def svg(figure: Figure) -> str:
    """The figure as an inline ``<svg>`` element (no XML prolog, no creation date)."""
    buffer = io.StringIO()
    with matplotlib.rc_context(STYLE):
        figure.savefig(buffer, format="svg", metadata={"Date": None})
    text = buffer.getvalue()
    text = text[text.index("<svg") :]
    return text.replace("<svg ", '<svg class="chart-svg" ', 1)


def as_image(element: str, description: str) -> str:
    """An inline ``<svg>`` as an ``<img>`` holding it in a data URL: what the PDF embeds, so that
    WeasyPrint draws the SVG with its SVG renderer (still vectors) instead of cascading the
    page's CSS into every path of it."""
    if not element:
        return ""
    data = base64.b64encode(element.encode("utf-8")).decode("ascii")
    alt = escape(description)
    return f'<img class="chart-svg" alt="{alt}" src="data:image/svg+xml;base64,{data}">'


def _colour(index: int) -> str:
    """An architecture's colour, the comparison page's."""
    return ARCHITECTURE_COLOURS[index % len(ARCHITECTURE_COLOURS)]


def _new_figure(height_in: float) -> Figure:
    with matplotlib.rc_context(STYLE):
        return Figure(figsize=(WIDTH_IN, height_in), layout="constrained")


def headline_chart(architectures, figure_rows: list[dict]) -> str:
    """The headline figures as bars, one panel per unit (figures without any value left out);
    a stale value drawn hatched and pale, the best of a row with its value in bold."""
    panels: dict[str, list[dict]] = {}
    for row in figure_rows:
        if any(c["value"] is not None for c in row["cells"]):
            panels.setdefault(row["unit"], []).append(row)
    if not panels:
        return ""
    lines: list[list[str]] = [[]]
    for unit, rows in panels.items():
        if lines[-1] and sum(len(panels[u]) for u in lines[-1]) + len(rows) > FIGURES_PER_ROW:
            lines.append([])
        lines[-1].append(unit)
    with matplotlib.rc_context(STYLE):
        figure = _new_figure(2.1 * len(lines) + 0.35)
        grids = figure.subfigures(len(lines), 1, squeeze=False)[:, 0]
        for grid, units in zip(grids, lines, strict=True):
            axes = grid.subplots(
                1, len(units), squeeze=False, width_ratios=[len(panels[u]) + 0.5 for u in units]
            )[0]
            for ax, unit in zip(axes, units, strict=True):
                _headline_panel(ax, architectures, panels[unit], unit)
        handles = [Patch(color=_colour(i), label=a.name) for i, a in enumerate(architectures)]
        handles.append(
            Patch(facecolor="white", edgecolor="#555", hatch="////", label="stale value")
        )
        figure.legend(handles=handles, loc="outside lower center", ncols=min(len(handles), 3))
        return svg(figure)


def _headline_panel(ax, architectures, rows: list[dict], unit: str) -> None:
    count = len(architectures)
    width = 0.8 / count
    for index, row in enumerate(rows):
        for i, cell in enumerate(row["cells"]):
            value = cell["value"]
            if value is None:
                continue
            x = index - 0.4 + width * (i + 0.5)
            colour = _colour(i)
            stale = cell["stale"]
            ax.bar(
                x,
                value,
                width * 0.92,
                color=colour,
                alpha=0.45 if stale else 1.0,
                hatch="////" if stale else None,
                edgecolor="#555" if stale else colour,
                linewidth=0.4,
            )
            ax.annotate(
                cell["number"],
                (x, value),
                xytext=(0, 1.5),
                textcoords="offset points",
                ha="center",
                va="bottom",
                rotation=90 if count > 2 else 0,
                fontsize=5.5,
                fontweight="bold" if cell.get("best") else "normal",
            )
    ax.set_xticks(range(len(rows)), [_short_label(row["label"], unit) for row in rows])
    ax.tick_params(axis="x", length=0, labelsize=6.5)
    ax.set_ylabel(unit, fontsize=7)
    ax.margins(y=0.22)
    ax.set_xlim(-0.55, len(rows) - 0.45)


def _short_label(label: str, unit: str) -> str:
    """A bar group's label: the figure without the unit's word ("UDDS energy" -> "UDDS")."""
    for word in (" energy",):
        label = label.replace(word, "")
    return label.replace(" ", "\n", 1) if len(label) > 10 else label


def loss_chart(item: dict) -> str:
    """One loss breakdown (a cycle and regen setting) as horizontal stacked bars: per
    architecture and strategy the front unit's terms in blues, the rear's in oranges, then the
    battery's resistance and the auxiliary load, in kWh/100 mi."""
    rows = item["rows"]
    if not rows:
        return ""
    terms = []  # (label, colour, values)
    for axle_index, axle in enumerate(("front", "rear")):
        for key, label, *colours in UNIT_LOSS_TERMS:
            values = [
                as_number((row["loss_breakdown"].get(axle) or {}).get(key)) or 0.0 for row in rows
            ]
            if any(values):
                terms.append((f"{axle} {label}", colours[axle_index], values))
    for key, label, colour in OTHER_LOSS_TERMS:
        values = [as_number(row["loss_breakdown"].get(key)) or 0.0 for row in rows]
        terms.append((label, colour, values))
    labels = [f"{row['architecture'].name} · {row['strategy']}" for row in rows]
    with matplotlib.rc_context(STYLE):
        figure = _new_figure(0.2 * len(rows) + 1.3)
        ax = figure.subplots()
        left = [0.0] * len(rows)
        for label, colour, values in terms:
            ax.barh(range(len(rows)), values, 0.7, left=left, color=colour, label=label)
            left = [a + b for a, b in zip(left, values, strict=True)]
        for y, total in enumerate(left):
            ax.annotate(
                number(total, 2),
                (total, y),
                xytext=(2, 0),
                textcoords="offset points",
                va="center",
                fontsize=6,
            )
        ax.set_yticks(range(len(rows)), labels, fontsize=6.5)
        ax.invert_yaxis()
        ax.set_xlabel("loss (kWh/100 mi)")
        ax.margins(x=0.08)
        figure.legend(loc="outside lower center", ncols=4, fontsize=6)
        return svg(figure)

"""A trade study as plain tables, one per sheet of the workbook and file of the CSV zip.

Numbers stay numbers (the stored run values, never rounded): a :class:`Num` carries the
decimals the figure is shown with, which the workbook uses as the cell's number format. Units
are in the headers (``formatting.heading``). Beside each value of a figure stands its status
(``best``, ``current`` or ``stale``: a run of an older spec or simcore) and the run it comes from;
the ``runs`` table tells each run's test, settings, simcore version, spec hash and finish time.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from datetime import UTC, datetime
from typing import Any

import simcore
from evstudy.report.study import TradeStudy
from tradestudy.comparison import ENERGY_KEY, HEADLINE, OTHER_LOSS_TERMS, UNIT_LOSS_TERMS
from tradestudy.formatting import (
    RUN_FIGURES,
    as_number,
    capitalised,
    figure_definition,
    figure_heading,
    heading,
)
from tradestudy.risk.display import WEIGHT_DECIMALS, criterion_decimals, source_text

# Loss terms are shares of the energy figure (kWh/100 mi), small enough to need a decimal more.
LOSS_DECIMALS = 2
SCORE_DECIMALS = 3
RANGE_FIGURES = (
    ("udds", "udds", "range_mi"),
    ("hwfet", "hwfet", "range_mi"),
    ("combined", "range", "range_combined_mi"),
    ("adjusted", "range", "range_adjusted_mi"),
)


@dataclass(frozen=True)
class Num:
    """A number and the decimals it is shown with (None: as it is)."""

    value: float | int | None
    decimals: int | None = None


@dataclass
class Table:
    """One sheet of the workbook (and one file of the CSV zip): ``name`` is the sheet's and
    the file's name, ``columns`` the header row."""

    name: str
    title: str
    columns: list[str]
    rows: list[list[Any]] = field(default_factory=list)


def status(cell: dict) -> str:
    """A figure cell's status: best, current, stale, or empty when there is no value."""
    if cell["value"] is None:
        return ""
    if cell["stale"]:
        return "stale"
    return "best" if cell.get("best") else "current"


def _utc(moment: datetime | None) -> datetime | None:
    """A moment as naive UTC (what a spreadsheet cell holds); headers say "(UTC)"."""
    return None if moment is None else moment.astimezone(UTC).replace(tzinfo=None)


def about(study: TradeStudy) -> Table:
    rows = [
        ["Title", "Architecture trade study"],
        ["Project", ", ".join(study.projects)],
        ["Architectures", ", ".join(a.name for a in study.architectures)],
        ["Baseline of the deltas", study.baseline.name if study.baseline else ""],
        ["Exported at (UTC)", _utc(study.created_at)],
        ["Exported by", study.user.get_full_name() or study.user.get_username()],
        ["simcore version", simcore.__version__],
        [
            "Status",
            "best: the best current value of its row; current: from a run of the "
            "architecture's current spec and simcore; stale: from a run of an older spec or "
            "simcore (never best, no delta); empty: no run yet",
        ],
        [
            "Runs",
            "each value names its run; the runs sheet gives its simcore version and spec hash",
        ],
        ["Spec hash", "SHA-256 of the spec's canonical JSON without its name and notes"],
    ]
    return Table("about", "About this export", ["Item", "Value"], rows)


def spec(study: TradeStudy) -> Table:
    """The spec of each architecture: one row per property, one column per architecture."""
    archs = study.architectures

    def numbers(label: str, unit: str, read) -> list[Any]:
        return [heading(label, unit), *[Num(read(a)) for a in archs]]

    rows = [
        ["Project", *[a.project.name for a in archs]],
        ["Layout", *[a.layout for a in archs]],
        ["Body", *[a.body.name for a in archs]],
        numbers("Mass", "kg", lambda a: a.body.mass_kg),
        numbers("Drag coefficient", "", lambda a: a.body.drag_coefficient),
        numbers("Frontal area", "m²", lambda a: a.body.frontal_area_m2),
        [
            "Battery",
            *[(a.battery.name if a.battery else "simcore's default battery") for a in archs],
        ],
        numbers("Battery capacity", "kWh", lambda a: a.battery.capacity_kwh if a.battery else None),
    ]
    for axle in ("front", "rear"):
        units = [getattr(a, f"{axle}_drive_unit") for a in archs]
        rows.append(
            [
                f"{axle.capitalize()} drive unit",
                *[(u.name or "generic") if u else "none" for u in units],
            ]
        )
        for label, unit, attr in (
            ("peak power", "kW", "peak_power_kw"),
            ("peak torque", "N·m", "peak_torque_nm"),
            ("gear ratio", "", "gear_ratio"),
        ):
            values = [Num(getattr(u, attr) if u else None) for u in units]
            rows.append([heading(f"{axle.capitalize()} {label}", unit), *values])
    rows += [
        ["Strategy", *[a.strategy for a in archs]],
        ["Regen", *["on" if a.regen else "off" for a in archs]],
        ["Spec hash", *[study.current_spec_hash(a) for a in archs]],
    ]
    return Table("spec", "Specification", ["Property", *[a.name for a in archs]], rows)


def figures(study: TradeStudy) -> Table:
    """The headline figures as on the comparison page: per architecture the value, its status,
    its difference from the baseline (both current) and its run."""
    base = study.baseline.name if study.baseline else "the first"
    columns = ["Figure", "Test", "Key", "Better"]
    for a in study.architectures:
        columns += [a.name, f"{a.name}: status", f"{a.name}: delta vs {base}", f"{a.name}: run"]
    rows = []
    base_index = study.architectures.index(study.baseline) if study.baseline else 0
    for (proc, fig), row in zip(HEADLINE, study.figure_rows, strict=True):
        line = [heading(row["label"], row["unit"]), proc.name, fig.key, fig.better]
        base_value = row["cells"][base_index]["value"]
        for cell in row["cells"]:
            # a delta only where the page shows one (both values current)
            delta = cell["value"] - base_value if cell.get("delta") else None
            line += [
                Num(cell["value"], fig.decimals),
                status(cell),
                Num(delta, fig.decimals),
                cell["run_id"],
            ]
        rows.append(line)
    return Table("figures", "Headline figures", columns, rows)


def strategies(study: TradeStudy) -> Table:
    """Energy per strategy, cycle and regen setting (rows without any figure left out)."""
    columns = ["Architecture", "Strategy"]
    definitions = []
    for cycle, regen in study.strategy_columns:
        definition = figure_definition(cycle, ENERGY_KEY)
        label = f"{cycle.upper()} regen {'on' if regen else 'off'} energy"
        columns += [heading(label, definition.unit), f"{label}: status", f"{label}: run"]
        definitions.append(definition)
    rows = []
    for item in study.strategy_table:
        for row in item["rows"]:
            line = [item["architecture"].name, row["strategy"]]
            for cell, definition in zip(row["cells"], definitions, strict=True):
                line += [Num(cell["value"], definition.decimals), status(cell), cell["run_id"]]
            rows.append(line)
    return Table("strategies", "Energy per strategy", columns, rows)


def ranges(study: TradeStudy) -> Table:
    columns = ["Architecture", heading("Battery", "kWh")]
    for _, test, key in RANGE_FIGURES:
        name = figure_heading(test, key)
        columns += [name, f"{name}: status", f"{name}: run"]
    rows = []
    for row in study.range_rows:
        line = [row["architecture"].name, Num(row["capacity_kwh"])]
        for attr, test, key in RANGE_FIGURES:
            cell = row[attr]
            line += [
                Num(cell["value"], figure_definition(test, key).decimals),
                status(cell),
                cell["run_id"],
            ]
        rows.append(line)
    return Table("range", "Range", columns, rows)


def loss_figures(cycle: str) -> list[tuple[str, str, int]]:
    """(heading, key of a loss row, decimals) of the figures a loss row gives beside its
    terms."""
    energy = figure_definition(cycle, ENERGY_KEY)
    idle = RUN_FIGURES["unit_idle_s"]
    switches = figure_definition(cycle, "unit_switches")
    cost = figure_definition(cycle, "penalised_cost_kj")
    return [
        (heading("Energy", energy.unit), "energy", energy.decimals),
        (heading("Front idle time", idle.unit), "idle_front_s", idle.decimals),
        (heading("Rear idle time", idle.unit), "idle_rear_s", idle.decimals),
        (heading("Unit switches", switches.unit), "switches", switches.decimals),
        (heading("Penalised cost", cost.unit), "penalised_cost_kj", cost.decimals),
    ]


def _loss_terms(breakdowns: list[dict]) -> list[tuple[str, Any]]:
    """(heading, read(loss_breakdown)) of every term the runs report: each unit's terms (the
    comparison's named ones first), then the battery's, the auxiliary load and the rest of the
    energy balance."""
    terms = []
    for axle in ("front", "rear"):
        named = [key for key, *_ in UNIT_LOSS_TERMS]
        labels = {key: label for key, label, *_ in UNIT_LOSS_TERMS}
        reported = {key for b in breakdowns for key in (b.get(axle) or {})}
        for key in named + sorted(reported - set(named)):
            if any(as_number((b.get(axle) or {}).get(key)) for b in breakdowns):
                label = f"{axle.capitalize()} {labels.get(key, key.replace('_', ' '))}"
                terms.append(
                    (heading(label, "kWh/100 mi"), lambda b, a=axle, k=key: (b.get(a) or {}).get(k))
                )
    named = [key for key, *_ in OTHER_LOSS_TERMS]
    labels = {key: label for key, label, _ in OTHER_LOSS_TERMS}
    reported = {key for b in breakdowns for key, v in b.items() if not isinstance(v, dict)}
    for key in named + sorted(reported - set(named)):
        label = labels.get(key, key.replace("_", " "))
        terms.append((heading(capitalised(label), "kWh/100 mi"), lambda b, k=key: b.get(k)))
    return terms


def losses(study: TradeStudy) -> Table:
    """Where each strategy's energy goes (current runs reporting it): the energy, each unit's
    idle time, the unit switches, the penalised cost and every term of the run's loss
    breakdown."""
    every_row = [row for item in study.losses for row in item["rows"]]
    terms = _loss_terms([row["loss_breakdown"] for row in every_row])
    figures_ = loss_figures(study.losses[0]["cycle"])
    columns = ["Cycle", "Regen", "Architecture", "Strategy"]
    columns += [name for name, _, _ in figures_] + [name for name, _ in terms] + ["Run"]
    rows = []
    for item in study.losses:
        for row in item["rows"]:
            rows.append(
                [
                    item["cycle"].upper(),
                    "on" if item["regen"] else "off",
                    row["architecture"].name,
                    row["strategy"],
                    *[Num(as_number(row[key]), decimals) for _, key, decimals in figures_],
                    *[
                        Num(as_number(read(row["loss_breakdown"])), LOSS_DECIMALS)
                        for _, read in terms
                    ],
                    str(row["run"].pk),
                ]
            )
    return Table("losses", "Loss breakdown", columns, rows)


def risk(study: TradeStudy) -> Table:
    """Each risk matrix rating the candidates: S, O, D and RPN per candidate, the total RPN
    and the rank among the matrix's architectures."""
    names = []
    for item in study.risk:
        names += [a.name for a in item["architectures"] if a.name not in names]
    columns = ["Matrix", "Risk case", "Category"]
    for name in names:
        columns += [f"{name}: S", f"{name}: O", f"{name}: D", f"{name}: RPN"]
    rows = []
    for item in study.risk:
        index = {a.name: i for i, a in enumerate(item["architectures"])}
        matrix = item["matrix"].name

        def spread(values: dict[str, list[Any]]) -> list[Any]:
            line = []
            for name in names:
                line += values.get(name, [None] * 4)
            return line

        for row in item["rows"]:
            values = {}
            for name, i in index.items():
                r = row["cells"][i]
                values[name] = (
                    [r.severity, r.occurrence, r.detection, r.rpn]
                    if r
                    else ["not rated"] + [None] * 3
                )
            rows.append(
                [matrix, row["case"].name, row["case"].get_category_display(), *spread(values)]
            )
        totals = {a.name: [None, None, None, total] for a, total, _ in item["totals"]}
        rows.append([matrix, "Total RPN", "", *spread(totals)])
        ranks = {a.name: [None, None, None, rank] for a, _, rank in item["totals"]}
        rows.append([matrix, "Rank (lowest total RPN first)", "", *spread(ranks)])
    return Table("risk", "Risk (RPN)", columns, rows)


def trade_off(study: TradeStudy) -> Table:
    """Each trade-off matrix holding the candidates: per criterion the raw figure and the
    normalised score of each candidate, the weighted total and the rank."""
    names = []
    for item in study.trade_off:
        names += [a.name for a in item["architectures"] if a.name not in names]
    columns = ["Matrix", "Criterion", "Source", "Better", "Weight"]
    for name in names:
        columns += [f"{name}: raw", f"{name}: score", f"{name}: run"]
    rows = []
    for item in study.trade_off:
        matrix = item["matrix"].name
        index = {a.name: i for i, a in enumerate(item["architectures"])}

        def spread(values: dict[str, list[Any]]) -> list[Any]:
            line = []
            for name in names:
                line += values.get(name, [None] * 3)
            return line

        for row in item["rows"]:
            c = row["criterion"]
            decimals = criterion_decimals(c)
            values = {}
            for name, i in index.items():
                raw, score = row["cells"][i]
                cited = row["cites"][i]
                values[name] = [
                    Num(raw, decimals),
                    Num(score, SCORE_DECIMALS),
                    str(cited.run.pk) if cited else "",
                ]
            rows.append(
                [
                    matrix,
                    heading(c.name, c.unit),
                    source_text(c),
                    c.get_direction_display(),
                    Num(c.weight, WEIGHT_DECIMALS),
                    *spread(values),
                ]
            )
        totals = {a.name: [None, Num(t, SCORE_DECIMALS), ""] for a, t, _ in item["totals"]}
        rows.append([matrix, "Weighted total", "", "", Num(item["weight_sum"]), *spread(totals)])
        ranks = {a.name: [None, rank, ""] for a, _, rank in item["totals"]}
        rows.append([matrix, "Rank (highest total first)", "", "", None, *spread(ranks)])
    return Table("trade-off", "Trade-off", columns, rows)


def compliance(study: TradeStudy) -> Table:
    """Each criterion-bearing test case judged on each candidate's own figure: the value, the
    status (pass, fail, stale, not run), the margin to the threshold and the run."""
    matrix = study.compliance
    columns = ["Requirements", "Test case", "Criterion", "Test", "Metric", "Comparator"]
    columns += ["Threshold", "Unit"]
    for a in matrix.architectures:
        columns += [a.name, f"{a.name}: status", f"{a.name}: margin", f"{a.name}: run"]
    rows = []
    for row, cites in zip(matrix.rows, study.compliance_cites, strict=True):
        case = row.test_case
        line = [
            " ".join(r.identifier for r in row.requirements),
            case.identifier,
            row.criterion,
            case.test,
            case.metric,
            case.comparator,
            Num(case.threshold),
            row.unit,
        ]
        for cell, cited in zip(row.cells, cites, strict=True):
            line += [
                Num(cell.value, cell.decimals),
                cell.label,
                Num(cell.margin, cell.decimals),
                str(cited.run.pk) if cited else "",
            ]
        rows.append(line)
    return Table("compliance", "Compliance", columns, rows)


def runs(study: TradeStudy) -> Table:
    """Every run a value of the export comes from."""
    columns = ["Citation", "Run", "Architecture", "Test", "Strategy", "Regen"]
    columns += ["simcore version", "Spec hash", "Finished (UTC)", "Status", "Stale because"]
    rows = []
    for cited in study.runs.values():
        run = cited.run
        reasons = cited.stale_reasons
        rows.append(
            [
                cited.label,
                str(run.pk),
                cited.entry.architecture.name,
                run.test_label,
                cited.strategy,
                "on" if cited.regen else "off",
                run.simcore_version,
                cited.spec_hash,
                _utc(run.finished_at),
                "stale" if reasons else "current",
                "; ".join(reasons),
            ]
        )
    return Table("runs", "Runs cited", columns, rows)


def tables(study: TradeStudy) -> list[Table]:
    """The study's tables, in the order of the workbook's sheets."""
    return [
        about(study),
        spec(study),
        figures(study),
        strategies(study),
        ranges(study),
        losses(study),
        risk(study),
        trade_off(study),
        compliance(study),
        runs(study),
    ]

"""Which run stands for an architecture's figure.

One rule, used by every page, the trade-off matrix, the risk page, the compliance matrix and the
API: the figure of (architecture, test, strategy, regen, cycle) comes from the newest succeeded
run of the architecture's *current* spec with those settings. Sweep points are not the
architecture's figures (they are runs of other documents, kept on the sweep's pages); a
calibration's evaluations are never stored as runs, and its fit is a new architecture.

A run of an older spec (or of another simcore version) is *stale*: it is returned only when no
current run exists, always with the reasons (what changed, and when the run finished), and it
never counts as current. A strategy and regen setting left blank on a run mean the spec's own,
read from the run's frozen spec, so a run keeps the settings it was simulated with after the
architecture's controller changes.

The comparison of specs leaves out what does not change a figure: the name and the free-text
``notes`` of any object.
"""

from __future__ import annotations

from collections.abc import Iterable, Iterator
from dataclasses import dataclass, field
from typing import Any

import numpy as np

import simcore
from simcore import procedures
from simcore.spec import SCHEMA
from tradestudy.choices import CYCLE_TEST, RunStatus
from tradestudy.formatting import exact, figure_definition, number, quantity
from tradestudy.models import Architecture, Run

# Keys of a spec (at any depth) that label it without changing what it simulates.
LABEL_KEYS = frozenset({"name", "notes"})
CHANGES_SHOWN = 4


def physics_of(document: Any) -> Any:
    """The document without its labels (``name``, ``notes``), for comparing what it simulates."""
    if isinstance(document, dict):
        # an empty object is the same as none: simcore's defaults
        kept = {k: physics_of(v) for k, v in document.items() if k not in LABEL_KEYS}
        return {k: v for k, v in kept.items() if v != {}}
    if isinstance(document, list):
        return [physics_of(v) for v in document]
    return document


def leaves(value: Any, path: str = "") -> Iterator[tuple[str, Any]]:
    """(dotted path, value) of every leaf of a document; lists of numbers are leaves."""
    if isinstance(value, dict):
        for key in sorted(value):
            yield from leaves(value[key], f"{path}.{key}" if path else key)
    elif isinstance(value, list) and value and any(isinstance(v, (dict, list)) for v in value):
        for index, item in enumerate(value):
            yield from leaves(item, f"{path}[{index}]")
    else:
        yield path, value


def _text(value: Any) -> str:
    if value is _ABSENT:
        return "unset"
    if isinstance(value, (int, float)) and not isinstance(value, bool):
        # every digit given, ungrouped: "body.mass_kg 2681 -> 2900", "... 3.9 × 10⁻⁷ -> ..."
        return exact(value, grouping=False)
    if isinstance(value, list) and len(value) > 4:
        return f"[{len(value)} values]"
    return str(value)


_ABSENT = object()


def spec_changes(old: Any, new: Any) -> list[str]:
    """What differs between two spec documents, leaf by leaf: ``"body.mass_kg 2681 -> 3300"``."""
    before = dict(leaves(physics_of(old)))
    after = dict(leaves(physics_of(new)))
    changes = []
    for path in sorted(before.keys() | after.keys()):
        was, now = before.get(path, _ABSENT), after.get(path, _ABSENT)
        if was != now:
            changes.append(f"{path} {_text(was)} -> {_text(now)}")
    return changes


def staleness(
    spec: Any, version: str, current_spec: Any, what: str = "run", subject: str = "the spec"
) -> tuple[str, ...]:
    """Why a job (``what``: a run, a validation) that simulated ``spec`` with simcore
    ``version`` no longer describes an architecture whose spec is now ``current_spec`` (empty:
    it still does). Labels (name, notes) do not count. ``subject`` names what changed."""
    reasons = []
    if physics_of(spec) != physics_of(current_spec):
        changes = spec_changes(spec, current_spec)
        shown = "; ".join(changes[:CHANGES_SHOWN])
        if len(changes) > CHANGES_SHOWN:
            shown += f"; and {len(changes) - CHANGES_SHOWN} more"
        reasons.append(f"{subject} changed after the {what}: {shown}")
    if version != simcore.__version__:
        reasons.append(
            f"simcore changed after the {what} ({version or 'unknown'} -> {simcore.__version__})"
        )
    return tuple(reasons)


def cycle_staleness(run: Run) -> tuple[str, ...]:
    """A cycle run's reason to be stale: its library cycle changed after the run."""
    cycle, trace = run.cycle, run.cycle_trace or {}
    same = (
        list(cycle.time_s) == list(trace.get("time_s") or [])
        and list(cycle.speed_mps) == list(trace.get("speed_mps") or [])
        and (list(cycle.grade) if cycle.grade else None) == trace.get("grade")
    )
    return () if same else (f"the cycle {cycle.name} changed after the run",)


def spec_strategy(document: dict) -> str:
    """The strategy a spec document selects (simcore's default when it selects none)."""
    value = (document.get("controller") or {}).get("strategy")
    return value.upper() if value else SCHEMA["controller"].children["strategy"].default


def spec_regen(document: dict) -> bool:
    value = (document.get("controller") or {}).get("regen")
    return SCHEMA["controller"].children["regen"].default if value is None else bool(value)


def _number(value: Any) -> float | None:
    if isinstance(value, bool) or not isinstance(value, (int, float)):
        return None
    return float(value) if np.isfinite(value) else None


def _newest_first(run: Run):
    return (run.finished_at is not None, run.finished_at, run.created_at)


@dataclass(frozen=True)
class Standing:
    """The run standing for one figure (None: never run), and why it is stale (empty: it is
    current)."""

    run: Run | None
    stale_reasons: tuple[str, ...] = ()

    @property
    def current(self) -> bool:
        return self.run is not None and not self.stale_reasons

    @property
    def stale(self) -> bool:
        return self.run is not None and bool(self.stale_reasons)


@dataclass(frozen=True)
class FigureValue:
    """One figure of one architecture: its definition, value and the run it comes from."""

    test: str
    figure: procedures.Figure
    value: float | None
    standing: Standing

    @property
    def current(self) -> bool:
        return self.value is not None and self.standing.current

    @property
    def text(self) -> str:
        """The value with its decimals and unit (an em dash when there is none)."""
        return quantity(self.value, self.figure.unit, self.figure.decimals)

    @property
    def number(self) -> str:
        """The value with its decimals, without the unit."""
        return number(self.value, self.figure.decimals)

    def cell(self) -> dict[str, Any]:
        """What a page's table cell shows of the figure."""
        run = self.standing.run
        return {
            "value": self.value,
            "number": self.number,
            "text": self.text,
            "current": self.current,
            "stale": self.value is not None and self.standing.stale,
            "reasons": "; ".join(self.standing.stale_reasons),
            "run": run.pk if run is not None and self.value is not None else None,
            "finished_at": run.finished_at if run is not None else None,
        }


def part_results(run: Run, test: str) -> dict | None:
    """The results of ``test`` inside ``run``: the run's own test, a part of a composite
    (``range`` holds ``udds`` and ``hwfet``), or one test of an ``all`` run."""
    results = run.results or {}
    if run.test == test:
        return results
    if run.test == procedures.ALL or test in procedures.parts_of(run.test):
        part = results.get(test)
        return part if isinstance(part, dict) else None
    return None


def holds(run_test: str, test: str) -> bool:
    """Whether a run of ``run_test`` has results for ``test``."""
    if run_test == test:
        return True
    if run_test == procedures.ALL:
        return test in procedures.PROCEDURES
    return test in procedures.parts_of(run_test)


@dataclass
class ArchitectureFigures:
    """The runs that may stand for one architecture's figures, and the rule choosing them."""

    architecture: Architecture
    runs: list[Run] = field(default_factory=list)

    def __post_init__(self) -> None:
        self.spec = self.architecture.to_spec()
        self._reasons: dict[Any, tuple[str, ...]] = {}

    @property
    def strategy(self) -> str:
        return self.architecture.strategy

    @property
    def regen(self) -> bool:
        return self.architecture.regen

    def stale_reasons(self, run: Run) -> tuple[str, ...]:
        """Why ``run`` no longer stands for the architecture as it is (empty: it does)."""
        if run.pk not in self._reasons:
            reasons = staleness(run.spec, run.simcore_version, self.spec, "run")
            if run.test == CYCLE_TEST and run.cycle_id is not None:
                reasons += cycle_staleness(run)
            self._reasons[run.pk] = reasons
        return self._reasons[run.pk]

    def candidates(
        self,
        test: str,
        strategy: str | None = None,
        regen: bool | None = None,
        cycle: int | None = None,
    ) -> Iterator[Run]:
        """The runs holding ``test`` with these settings (None: the spec's own), newest first."""
        own = strategy is None and regen is None
        wanted_strategy = (strategy or self.strategy).upper()
        wanted_regen = self.regen if regen is None else regen
        for run in self.runs:
            if not holds(run.test, test):
                continue
            if test == CYCLE_TEST and run.cycle_id != cycle:
                continue
            if own and run.strategy == "" and run.regen is None:
                yield run  # the spec's own settings, whatever the spec said when it ran
                continue
            run_strategy = (run.strategy or spec_strategy(run.spec)).upper()
            run_regen = spec_regen(run.spec) if run.regen is None else run.regen
            if run_strategy == wanted_strategy and run_regen == wanted_regen:
                yield run

    def standing(
        self,
        test: str,
        strategy: str | None = None,
        regen: bool | None = None,
        cycle: int | None = None,
        key: str | None = None,
    ) -> Standing:
        """The run standing for ``test``: the newest current one (whether or not it has a
        value for ``key``: a vehicle that never reaches 60 mph has no IVM-60), else the newest
        stale one (given ``key``, the newest stale one having that figure) with its reasons,
        else none."""
        stale: Standing | None = None
        for run in self.candidates(test, strategy, regen, cycle):
            reasons = self.stale_reasons(run)
            if not reasons:
                return Standing(run)
            if key is not None and _number((part_results(run, test) or {}).get(key)) is None:
                continue
            if stale is None:
                stale = Standing(run, reasons)
        return stale or Standing(None)

    def figure(
        self,
        test: str,
        key: str,
        strategy: str | None = None,
        regen: bool | None = None,
        cycle: int | None = None,
    ) -> FigureValue:
        definition = figure_definition(test, key)
        standing = self.standing(test, strategy, regen, cycle, key=key)
        value = None
        if standing.run is not None:
            value = _number((part_results(standing.run, test) or {}).get(key))
        return FigureValue(test, definition, value, standing)

    def figures(
        self, strategy: str | None = None, regen: bool | None = None, headline: bool = False
    ) -> list[FigureValue]:
        """Every registered figure (or the headline ones) of the shipped tests."""
        return [
            self.figure(proc.name, fig.key, strategy, regen)
            for proc, fig in procedures.all_figures()
            if fig.headline or not headline
        ]


def eligible_runs(architectures: Iterable[Architecture]):
    """The runs that may stand for the architectures' figures: succeeded, not sweep points."""
    return Run.objects.filter(
        architecture__in=list(architectures), status=RunStatus.SUCCEEDED, sweep__isnull=True
    )


def figures_of(architectures: Iterable[Architecture]) -> list[ArchitectureFigures]:
    """The figures of each architecture, in the order given (one query for the runs)."""
    architectures = list(architectures)
    out = {arch.pk: ArchitectureFigures(arch) for arch in architectures}
    for run in eligible_runs(architectures).defer("cycle_trace").order_by():
        out[run.architecture_id].runs.append(run)
    for entry in out.values():
        entry.runs.sort(key=_newest_first, reverse=True)
    return [out[arch.pk] for arch in architectures]


def figures_for(architecture: Architecture) -> ArchitectureFigures:
    return figures_of([architecture])[0]

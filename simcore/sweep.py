"""Parameter sweeps: one or two spec parameters over ranges, a run per point, the Pareto front.

A sweep varies whitelisted dotted paths (:data:`simcore.parameters.SWEEP_PARAMETERS`: mass, gear
ratio, peak power or torque of the unit on an axle, ``controller.fr_rear_share``,
``controller.po_lambda``, the calibration parameters; aliases ``mass``, ``fr_ratio``,
``po_lambda``) over explicit values or a linspace. Two parameters give the full grid, the first
varying slowest. Each point is a complete vehicle-spec/1 document, so a point can be run
anywhere (a worker process) by :func:`run_point`, which returns the command line's figures per
test. :func:`run_sweep` runs all points in this process, with a progress callback.

The sweep file (``"schema": "sweep/1"``, see ``fixtures/sweeps/``)::

    {"schema": "sweep/1", "name": "...",
     "vehicle": "../vehicles/lyriq_stock_rwd.json",     (relative to the file; or "document")
     "parameters": [{"path": "body.mass_kg", "start": 2300, "stop": 3300, "num": 11}],
                                                          (or "values": [...])
     "tests": ["ivm60"], "strategy": null, "regen": null,
     "objectives": [["range_adjusted_mi", "max"], ["ivm60_s", "min"]]}     (optional)

Pareto front (:func:`pareto_front`): point a dominates b when it is no worse in every objective
and strictly better in at least one. A point with a missing or NaN objective (a failed run, an
IVM-60 never reached) cannot be compared and is never on the front. Points with identical
objective values do not dominate each other, so all of them stay on the front.
"""

from __future__ import annotations

import itertools
import json
import math
import time
from collections.abc import Callable, Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np

from .errors import SimcoreInputError
from .parameters import SWEEP_PARAMETERS, resolve, with_values
from .procedures import ALL, TESTS, run_test
from .reporting import json_safe
from .spec import VehicleSpec, parse_spec
from .validation import as_document

SWEEP_SCHEMA_ID = "sweep/1"
MAX_POINTS = 10000
DEFAULT_OBJECTIVES = (("range_adjusted_mi", "max"), ("ivm60_s", "min"))
SENSES = ("min", "max")


@dataclass(frozen=True)
class SweepAxis:
    """One swept parameter: its dotted path and the values it takes."""

    path: str
    values: tuple[float, ...]

    def to_dict(self) -> dict:
        return {"path": self.path, "values": list(self.values)}


def sweep_axis(
    path: str,
    values: Sequence[float] | None = None,
    start: float | None = None,
    stop: float | None = None,
    num: int | None = None,
) -> SweepAxis:
    """A sweep axis from explicit ``values`` or ``numpy.linspace(start, stop, num)``."""
    if values is not None:
        if start is not None or stop is not None or num is not None:
            raise SimcoreInputError(f"parameter {path!r}: give values or start/stop/num, not both")
        vals = list(values)
    else:
        if start is None or stop is None or num is None:
            raise SimcoreInputError(f"parameter {path!r}: give values, or start, stop and num")
        if isinstance(num, bool) or not isinstance(num, int) or num < 1:
            raise SimcoreInputError(f"parameter {path!r}: num must be a positive integer")
        vals = np.linspace(float(start), float(stop), num).tolist()
    if not vals:
        raise SimcoreInputError(f"parameter {path!r}: no values")
    for v in vals:
        if isinstance(v, bool) or not isinstance(v, (int, float)) or not math.isfinite(v):
            raise SimcoreInputError(f"parameter {path!r}: {v!r} is not a finite number")
    return SweepAxis(path, tuple(float(v) for v in vals))


@dataclass
class SweepPoint:
    """One point: its index, the swept values (path -> value) and its complete document."""

    index: int
    values: dict[str, float]
    document: dict = field(repr=False)

    def to_dict(self, include_document: bool = False) -> dict:
        out = {"index": self.index, "values": self.values}
        if include_document:
            out["document"] = self.document
        return out


def expand(document: VehicleSpec | dict, axes: Sequence[SweepAxis]) -> list[SweepPoint]:
    """The points of a sweep over one or two axes (the full grid, the first axis slowest).

    Each point's document is a deep copy of ``document`` with the swept values set; it is not
    validated here (the web app refuses a sweep whose corner points are not valid specs; here a
    value out of the schema's bounds fails when the point is run, naming the
    field). A bad path raises :class:`SimcoreInputError` naming it.
    """
    document = as_document(document)
    if not 1 <= len(axes) <= 2:
        raise SimcoreInputError(f"parameters: a sweep has one or two parameters (got {len(axes)})")
    paths = [resolve(a.path, document, SWEEP_PARAMETERS).path for a in axes]
    if len(set(paths)) != len(paths):
        raise SimcoreInputError("parameters: the same parameter is swept twice")
    n = math.prod(len(a.values) for a in axes)
    if n > MAX_POINTS:
        raise SimcoreInputError(f"parameters: {n} points exceed the limit of {MAX_POINTS}")
    points = []
    for i, combo in enumerate(itertools.product(*(a.values for a in axes))):
        values = dict(zip(paths, combo))
        points.append(SweepPoint(i, values, with_values(document, values, SWEEP_PARAMETERS)))
    return points


def run_point(
    document: VehicleSpec | dict,
    tests: Sequence[str],
    strategy: str | None = None,
    regen: bool | None = None,
) -> dict[str, dict]:
    """Run the tests on one point; the command line's figures keyed by test name.

    Parameters
    ----------
    document : dict or VehicleSpec
        The point's vehicle-spec/1 document.
    tests : sequence of str
        Test names of :func:`simcore.run_test` (``ivm60``, ``udds``, ``range`` ...).
    strategy, regen : optional
        Override the spec's controller.

    Returns
    -------
    dict
        ``{test: {figure: value}}``, the keys of the README (``ivm60_s``,
        ``range_adjusted_mi`` ...). Bad input raises :class:`SimcoreInputError`.
    """
    spec = parse_spec(as_document(document))
    out = {}
    for test in tests:
        if test == ALL:
            out.update(run_test(spec, ALL, strategy, regen))
        else:
            out[test] = run_test(spec, test, strategy, regen)
    return out


def figure_value(figures: dict, key: str) -> float:
    """A figure from a point's results: ``"test.key"``, or a bare key found in any test's
    figures (or at the top level of a flat dict); NaN when absent or not a number."""
    if key in figures and not isinstance(figures[key], dict):
        value = figures[key]
    elif "." in key and key.split(".", 1)[0] in figures:
        test, name = key.split(".", 1)
        value = figures[test].get(name) if isinstance(figures[test], dict) else None
    else:
        value = next(
            (f[key] for f in figures.values() if isinstance(f, dict) and key in f),
            None,
        )
    if isinstance(value, bool) or not isinstance(value, (int, float)):
        return float("nan")
    return float(value)


def _check_objectives(objectives) -> list[tuple[str, str]]:
    out = []
    for obj in objectives:
        if not isinstance(obj, (list, tuple)) or len(obj) != 2 or obj[1] not in SENSES:
            raise SimcoreInputError(f"objectives: {obj!r} must be [figure, 'min' or 'max']")
        out.append((str(obj[0]), obj[1]))
    if not out:
        raise SimcoreInputError("objectives: give at least one")
    return out


def pareto_front(
    points: Sequence[dict], objectives: Sequence[tuple[str, str]] = DEFAULT_OBJECTIVES
) -> list[int]:
    """Indices (into ``points``, in order) of the non-dominated points.

    Parameters
    ----------
    points : sequence of dict
        Each a point's figures: :func:`run_point`'s ``{test: {figure: value}}`` or a flat
        ``{figure: value}``.
    objectives : sequence of (figure, "min" | "max")
        Figures as :func:`figure_value` finds them.

    Notes
    -----
    A point with any objective missing or NaN is excluded; equal points are all kept.
    """
    objectives = _check_objectives(objectives)
    sign = np.array([1.0 if s == "min" else -1.0 for _, s in objectives])
    costs = (
        np.array([[figure_value(p, k) for k, _ in objectives] for p in points], float).reshape(
            len(points), len(objectives)
        )
        * sign
    )
    valid = np.all(np.isfinite(costs), axis=1)
    front = []
    for i in np.nonzero(valid)[0]:
        others = costs[valid]
        dominated = np.any(np.all(others <= costs[i], axis=1) & np.any(others < costs[i], axis=1))
        if not dominated:
            front.append(int(i))
    return front


def linear_sensitivity(x: Sequence[float], y: Sequence[float]) -> dict:
    """Least-squares slope dy/dx over the finite points, with the intercept and R^2."""
    x, y = np.asarray(x, float), np.asarray(y, float)
    ok = np.isfinite(x) & np.isfinite(y)
    if ok.sum() < 2 or np.ptp(x[ok]) == 0:
        return {"slope": float("nan"), "intercept": float("nan"), "r_squared": float("nan")}
    slope, intercept = np.polyfit(x[ok], y[ok], 1)
    fit = slope * x[ok] + intercept
    ss_tot = float(np.sum((y[ok] - y[ok].mean()) ** 2))
    r2 = 1.0 - float(np.sum((y[ok] - fit) ** 2)) / ss_tot if ss_tot > 0 else 1.0
    return {"slope": float(slope), "intercept": float(intercept), "r_squared": r2}


@dataclass
class SweepDefinition:
    """A sweep: the base document, the axes, the tests and the controller overrides."""

    name: str
    document: dict = field(repr=False)
    axes: list[SweepAxis]
    tests: list[str]
    strategy: str | None = None
    regen: bool | None = None
    objectives: list[tuple[str, str]] | None = None

    def points(self) -> list[SweepPoint]:
        return expand(self.document, self.axes)


def parse_sweep(definition: Any, base_dir: str | Path | None = None) -> SweepDefinition:
    """A :class:`SweepDefinition` from a sweep/1 object; ``vehicle`` paths are relative to
    ``base_dir``. Problems raise :class:`SimcoreInputError` naming the key."""
    if not isinstance(definition, dict):
        raise SimcoreInputError("a sweep must be a JSON object")
    known = {"schema", "name", "vehicle", "document", "parameters", "tests", "strategy", "regen"}
    known |= {"objectives", "notes"}
    unknown = sorted(set(definition) - known)
    if unknown:
        raise SimcoreInputError(f"{unknown[0]}: unknown key")
    if definition.get("schema") != SWEEP_SCHEMA_ID:
        raise SimcoreInputError(f"schema: must be {SWEEP_SCHEMA_ID!r}")
    if ("vehicle" in definition) == ("document" in definition):
        raise SimcoreInputError("vehicle: give a vehicle file or an inline document, one of them")
    if "document" in definition:
        document = definition["document"]
    else:
        path = Path(base_dir or ".") / definition["vehicle"]
        try:
            document = json.loads(path.read_text(encoding="utf-8"))
        except FileNotFoundError:
            raise SimcoreInputError(f"vehicle: {path}: no such file") from None
        except (OSError, ValueError) as exc:
            raise SimcoreInputError(f"vehicle: {path}: cannot read ({exc})") from None
    parse_spec(document)
    params = definition.get("parameters")
    if not isinstance(params, list) or not params:
        raise SimcoreInputError("parameters: must be a non-empty list")
    axes = []
    for i, p in enumerate(params):
        if not isinstance(p, dict) or "path" not in p:
            raise SimcoreInputError(f"parameters[{i}]: must be an object with a path")
        extra = sorted(set(p) - {"path", "values", "start", "stop", "num", "notes"})
        if extra:
            raise SimcoreInputError(f"parameters[{i}].{extra[0]}: unknown key")
        axes.append(
            sweep_axis(p["path"], p.get("values"), p.get("start"), p.get("stop"), p.get("num"))
        )
    tests = definition.get("tests")
    if not isinstance(tests, list) or not tests:
        raise SimcoreInputError("tests: must be a non-empty list")
    for t in tests:
        if t not in (*TESTS, ALL):
            raise SimcoreInputError(
                f"tests: unknown test {t!r} (one of {', '.join((*TESTS, ALL))})"
            )
    objectives = definition.get("objectives")
    sweep = SweepDefinition(
        name=str(definition.get("name", "sweep")),
        document=document,
        axes=axes,
        tests=list(tests),
        strategy=definition.get("strategy"),
        regen=definition.get("regen"),
        objectives=_check_objectives(objectives) if objectives is not None else None,
    )
    expand(sweep.document, sweep.axes)  # check the paths against the document now
    return sweep


def load_sweep(path: str | Path) -> SweepDefinition:
    """Read a sweep/1 file (see :func:`parse_sweep`)."""
    path = Path(path)
    try:
        definition = json.loads(path.read_text(encoding="utf-8"))
    except FileNotFoundError:
        raise SimcoreInputError(f"{path}: no such file") from None
    except (OSError, ValueError) as exc:
        raise SimcoreInputError(f"{path}: cannot read ({exc})") from None
    return parse_sweep(definition, path.parent)


@dataclass
class SweepResult:
    """The points of a sweep, each point's figures (or error) and the Pareto front."""

    name: str
    axes: list[SweepAxis]
    tests: list[str]
    points: list[SweepPoint] = field(repr=False)
    results: list[dict] = field(repr=False)  # per point: {test: figures} or {"error": message}
    objectives: list[tuple[str, str]] | None = None
    pareto: list[int] | None = None
    wall_time_s: float = 0.0

    def values(self, figure: str) -> np.ndarray:
        """One figure at every point (NaN where absent or failed)."""
        return np.array([figure_value(r, figure) for r in self.results])

    def sensitivity(self, figure: str, parameter: str) -> dict:
        """d(figure)/d(parameter) by a straight-line fit over the points (one-axis sweeps, or
        the slope along that axis pooled over the other)."""
        path = resolve(parameter, self.points[0].document, SWEEP_PARAMETERS).path
        x = [p.values[path] for p in self.points]
        return linear_sensitivity(x, self.values(figure))

    def to_dict(self) -> dict:
        """JSON-ready: axes, per point its values and figures (or error), the front."""
        return json_safe(
            {
                "name": self.name,
                "axes": [a.to_dict() for a in self.axes],
                "tests": self.tests,
                "points": [
                    {**p.to_dict(), "results": r} for p, r in zip(self.points, self.results)
                ],
                "objectives": [list(o) for o in self.objectives] if self.objectives else None,
                "pareto": self.pareto,
                "wall_time_s": self.wall_time_s,
            }
        )


def run_sweep(
    sweep: SweepDefinition,
    progress: Callable[[int, int], None] | None = None,
) -> SweepResult:
    """Run every point of ``sweep`` in this process.

    Parameters
    ----------
    sweep : SweepDefinition
        From :func:`load_sweep`, :func:`parse_sweep` or built directly.
    progress : callable, optional
        ``progress(done, total)`` after each point.

    Returns
    -------
    SweepResult
        A point whose run fails on bad input (a value out of the schema's bounds) or in a
        procedure records ``{"error": message}`` and the sweep goes on.
    """
    started = time.perf_counter()
    points = sweep.points()
    results = []
    for i, point in enumerate(points):
        try:
            results.append(run_point(point.document, sweep.tests, sweep.strategy, sweep.regen))
        except (SimcoreInputError, RuntimeError) as exc:
            results.append({"error": str(exc)})
        if progress is not None:
            progress(i + 1, len(points))
    front = pareto_front(results, sweep.objectives) if sweep.objectives else None
    return SweepResult(
        name=sweep.name,
        axes=sweep.axes,
        tests=sweep.tests,
        points=points,
        results=results,
        objectives=sweep.objectives,
        pareto=front,
        wall_time_s=time.perf_counter() - started,
    )

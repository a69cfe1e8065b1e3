"""Parameter sweeps as jobs: define a sweep, fan its points out as runs, follow their progress,
and tabulate the figures with the Pareto front of two chosen ones.

A sweep's points are simcore.sweep.expand's documents of the architecture's spec (one or two
whitelisted paths, the full grid with the first axis slowest); each point is one Run per test,
with the point's document frozen as its spec, so the workers, the claim protocol, recovery and
the run downloads are the ones every run has. The Pareto front is simcore.sweep.pareto_front
over the points' figures.
"""

from __future__ import annotations

import json
from pathlib import Path
from typing import Any

from django.core.exceptions import ValidationError
from django.db import transaction
from django.db.models import Count, Max, Min, Q
from django.dispatch import receiver
from django.utils import timezone

import simcore
from evstudy.projects.models import default_project
from evstudy.sync import sync_row
from simcore.errors import SpecError
from simcore.parameters import SWEEP_PARAMETERS, resolve
from simcore.procedures import ALL, PROCEDURES, parts_of, refusal
from simcore.spec import parse_spec
from simcore.sweep import SENSES, SweepAxis, expand, load_sweep, pareto_front, sweep_axis
from tradestudy.choices import RunStatus, test_names
from tradestudy.jobs import claims, transport
from tradestudy.jobs import runs as run_jobs
from tradestudy.jobs.runs import run_finished
from tradestudy.models import Architecture, Run, Sweep
from tradestudy.studies import services as study_services

# One request creates every run of a sweep; this bounds what one request may ask for.
MAX_SWEEP_RUNS = 5000


def _axes(parameters: Any) -> list:
    if not isinstance(parameters, list) or not 1 <= len(parameters) <= 2:
        raise ValidationError({"parameters": "give one or two parameters"})
    axes = []
    for i, item in enumerate(parameters):
        if not isinstance(item, dict) or not isinstance(item.get("path"), str):
            raise ValidationError({"parameters": f"parameters[{i}]: must be an object with a path"})
        unknown = sorted(set(item) - {"path", "values", "start", "stop", "num"})
        if unknown:
            raise ValidationError({"parameters": f"parameters[{i}]: unknown key {unknown[0]!r}"})
        try:
            axes.append(
                sweep_axis(
                    item["path"],
                    item.get("values"),
                    item.get("start"),
                    item.get("stop"),
                    item.get("num"),
                )
            )
        except simcore.SimcoreInputError as exc:
            raise ValidationError({"parameters": str(exc)}) from None
    return axes


def check_objectives(objectives: Any) -> list[list[str]] | None:
    """``[[figure, "min" | "max"], ...]`` (two for a front to plot), or None."""
    if objectives is None:
        return None
    if (
        not isinstance(objectives, list)
        or not objectives
        or any(
            not isinstance(o, list)
            or len(o) != 2
            or not isinstance(o[0], str)
            or not o[0]
            or o[1] not in SENSES
            for o in objectives
        )
    ):
        raise ValidationError(
            {"objectives": 'must be a list of [figure, "min" or "max"], e.g. [["ivm60_s", "min"]]'}
        )
    return [list(o) for o in objectives]


def reported_figures(tests: Any) -> set[str]:
    """The figures a sweep of ``tests`` reports, bare (``mpge``) and with their test
    (``udds.mpge``)."""
    reported = set()
    for test in tests:
        for name in (*parts_of(ALL), *PROCEDURES.names()) if test == ALL else (test,):
            proc = PROCEDURES.get(name)
            keys = [f.key for f in proc.figures] if proc is not None else []
            reported.update(keys, (f"{name}.{key}" for key in keys))
    return reported


def objective_problem(figure: str, tests: Any) -> str | None:
    """Why ``figure`` cannot be an objective of a sweep of ``tests`` (none of them reports
    it), or None."""
    if figure in reported_figures(tests):
        return None
    return f"{figure!r} is not a figure of the tests swept"


def strategy_problem(architecture: Architecture | None, strategy: str, tests: Any) -> str | None:
    """Why a sweep of ``tests`` cannot run ``strategy`` or, blank, the architecture's own
    (the non-causal optimum, GO, on a performance test), or None."""
    own = not strategy and architecture is not None
    chosen = architecture.strategy if own else strategy or ""
    problem = next(filter(None, (refusal(chosen, test) for test in tests)), None)
    if problem and own:
        return f"{architecture.name}: its spec's {problem}"
    return problem


def check_sweep(
    architecture: Architecture, tests: list[str], strategy: str, objectives: Any
) -> None:
    """Refuse a sweep whose strategy cannot run its tests or whose objectives they do not
    report (ValidationError naming the field)."""
    problems = {}
    problem = strategy_problem(architecture, strategy, tests)
    if problem:
        problems["strategy"] = [problem]
    wrong = [objective_problem(o[0], tests) for o in check_objectives(objectives) or []]
    if any(wrong):
        problems["objectives"] = list(filter(None, wrong))
    if problems:
        raise ValidationError(problems)


def parse_objectives_param(raw: str) -> list[list[str]]:
    """``ivm60_s:min,range_adjusted_mi:max`` (a query parameter) as objectives."""
    pairs = [item.strip().rsplit(":", 1) for item in raw.split(",") if item.strip()]
    objectives = check_objectives([p if len(p) == 2 else [p[0], ""] for p in pairs] or None)
    if not objectives:
        raise ValidationError({"objectives": "e.g. ivm60_s:min,range_adjusted_mi:max"})
    return objectives


def define_sweep(
    architecture: Architecture,
    parameters: Any,
    tests: Any,
    *,
    name: str,
    strategy: str = "",
    regen: bool | None = None,
    objectives: Any = None,
    description: str = "",
    user: Any = None,
) -> Sweep:
    """Check and save a sweep definition (not its runs); ValidationError names the field."""
    axes = _axes(parameters)
    document = architecture.to_spec()
    try:
        points = expand(document, axes)
    except simcore.SimcoreInputError as exc:
        raise ValidationError({"parameters": str(exc)}) from None
    check_corners(document, axes)
    if not isinstance(tests, list) or not tests or any(t not in test_names() for t in tests):
        raise ValidationError({"tests": f"must be a list of {', '.join(test_names())}"})
    tests = list(dict.fromkeys(tests))
    check_sweep(architecture, tests, strategy, objectives)
    if len(points) * len(tests) > MAX_SWEEP_RUNS:
        raise ValidationError(
            {
                "parameters": f"{len(points)} points x {len(tests)} tests; at most "
                f"{MAX_SWEEP_RUNS} runs per sweep"
            }
        )
    sweep = Sweep(
        name=name,
        description=description,
        architecture=architecture,
        # stored with the paths as simcore reports them and the values spelled out
        parameters=[axis.to_dict() for axis in _resolved(document, axes)],
        tests=tests,
        strategy=strategy,
        regen=regen,
        objectives=check_objectives(objectives),
        points=len(points),
        created_by=user if getattr(user, "is_authenticated", False) else None,
    )
    sweep.full_clean(exclude=["architecture", "created_by"])
    sweep.save()
    return sweep


def check_corners(document: dict, axes: list) -> None:
    """Refuse a sweep whose extreme points are not valid specs (a mass of -500 kg), naming the
    value, before any run is queued. The schema's bounds are on one value each, so the corners
    of the grid (each axis at its lowest and highest value) are the points to check."""
    extremes = [sorted({min(a.values), max(a.values)}) for a in axes]
    corners = [SweepAxis(a.path, tuple(values)) for a, values in zip(axes, extremes, strict=True)]
    for point in expand(document, corners):
        try:
            parse_spec(point.document)
        except SpecError as exc:
            at = ", ".join(f"{path} = {value:g}" for path, value in point.values.items())
            raise ValidationError({"parameters": f"the point {at}: {exc}"}) from None


def _resolved(document: dict, axes: list) -> list:
    return [SweepAxis(resolve(a.path, document, SWEEP_PARAMETERS).path, a.values) for a in axes]


def queue_sweep(sweep: Sweep, *, user: Any = None) -> list[Run]:
    """Create the sweep's runs (one per point and test), queued and not dispatched.

    The architecture's spec is read now, so the points are the sweep of the architecture as it
    is when the sweep is submitted.
    """
    document = sweep.architecture.to_spec()
    axes = [sweep_axis(p["path"], p["values"]) for p in sweep.parameters]
    points = expand(document, axes)
    version = simcore.__version__
    creator = user if getattr(user, "is_authenticated", False) else sweep.created_by
    runs = [
        Run(
            sweep=sweep,
            architecture=sweep.architecture,
            test=test,
            strategy=sweep.strategy,
            regen=sweep.regen,
            spec=point.document,
            point_index=point.index,
            point_values=point.values,
            simcore_version=version,
            created_by=creator,
        )
        for point in points
        for test in sweep.tests
    ]
    with transaction.atomic():
        Run.objects.bulk_create(runs, batch_size=500)
        Sweep.objects.filter(pk=sweep.pk).update(
            status=RunStatus.QUEUED if runs else RunStatus.SUCCEEDED,
            progress=0,
            points=len(points),
            simcore_version=version,
            submitted_at=timezone.now(),
            started_at=None,
            finished_at=None,
        )
    return runs


def submit_sweep(sweep: Sweep, *, user: Any = None) -> list[Run]:
    """Queue every run of the sweep and dispatch them as one group once the transaction
    commits (with REDIS_URL a Celery group spread over the workers)."""
    runs = queue_sweep(sweep, user=user)
    ids = [run.id for run in runs]
    if ids:
        transaction.on_commit(lambda: transport.dispatch(ids))
    return runs


def submit_defined(sweep: Sweep, *, user: Any = None) -> Sweep:
    """Queue the runs of a sweep defined but never submitted (a shipped example), once: the row
    is locked, and a sweep submitted already is refused (ValidationError)."""
    with transaction.atomic():
        locked = Sweep.objects.select_for_update(of=("self",)).get(pk=sweep.pk)
        if locked.submitted_at is not None or locked.runs.exists():
            raise ValidationError("this sweep was submitted already")
        submit_sweep(locked, user=user)
    return locked


def run_sweep_inline(sweep: Sweep) -> tuple[int, int]:
    """Run every point of a sweep in this process; (runs, failed)."""
    runs = queue_sweep(sweep)
    failed = 0
    for run in runs:
        failed += run_jobs.execute_run(run.id).status == RunStatus.FAILED
    return len(runs), failed


def refresh_sweep(sweep_id: int | None) -> None:
    """Recompute a sweep's status, progress (the share of points whose runs have all finished)
    and timing; the sweep row is locked meanwhile, as refresh_study does for a study."""
    if sweep_id is None:
        return
    with transaction.atomic():
        sweep = Sweep.objects.select_for_update().filter(pk=sweep_id).values("points").first()
        if sweep is None:
            return
        runs = Run.objects.filter(sweep_id=sweep_id)
        counts = {row["status"]: row["n"] for row in runs.values("status").annotate(n=Count("id"))}
        open_ = Count("id", filter=~Q(status__in=claims.FINISHED))
        done = runs.values("point_index").annotate(open=open_).filter(open=0).count()
        times = runs.aggregate(started=Min("started_at"), finished=Max("finished_at"), open=open_)
        points = sweep["points"] or 0
        Sweep.objects.filter(pk=sweep_id).update(
            status=study_services.study_status(counts),
            progress=100 * done // points if points else 100,
            started_at=times["started"],
            finished_at=times["finished"] if not times["open"] else None,
        )


# ---------------------------------------------------------------------------------------------
# Results


def _point_status(statuses: list[str]) -> str:
    if all(s == RunStatus.SUCCEEDED for s in statuses):
        return RunStatus.SUCCEEDED
    if all(s in claims.FINISHED for s in statuses):
        return RunStatus.FAILED
    return RunStatus.RUNNING if any(s != RunStatus.QUEUED for s in statuses) else RunStatus.QUEUED


def sweep_points(sweep: Sweep) -> list[dict]:
    """Per point, in order: index, the swept values, status, errors, and its figures keyed by
    test (as simcore.sweep.run_point gives them; an ``all`` run's tests are merged in)."""
    points: dict[int, dict] = {}
    rows = (
        Run.objects.filter(sweep=sweep)
        .order_by("point_index", "test")
        .values("id", "point_index", "point_values", "test", "status", "error", "results")
    )
    for row in rows:
        point = points.setdefault(
            row["point_index"],
            {
                "index": row["point_index"],
                "values": row["point_values"],
                "statuses": [],
                "errors": [],
                "runs": [],
                "results": {},
            },
        )
        point["statuses"].append(row["status"])
        point["runs"].append(str(row["id"]))
        if row["error"]:
            point["errors"].append(f"{row['test']}: {row['error']}")
        if row["results"]:
            if row["test"] == "all":
                point["results"].update(row["results"])
            else:
                point["results"][row["test"]] = row["results"]
    out = []
    for point in points.values():
        statuses = point.pop("statuses")
        out.append(
            {**point, "status": _point_status(statuses), "error": "; ".join(point.pop("errors"))}
        )
    return out


def sweep_front(points: list[dict], objectives: list[list[str]] | None) -> list[int]:
    """Point indices on the Pareto front of ``objectives`` (none without objectives)."""
    if not objectives:
        return []
    positions = pareto_front([p["results"] for p in points], [tuple(o) for o in objectives])
    return [points[i]["index"] for i in positions]


def flatten_figures(results: dict) -> dict[str, Any]:
    """``{"udds": {"mpge": 1}}`` -> ``{"udds.mpge": 1}``, leaving out the per-run bookkeeping."""
    flat = {}
    for test, figures in results.items():
        if isinstance(figures, dict):
            for key, value in figures.items():
                if key not in ("test", "wall_time_s") and not isinstance(value, dict):
                    flat[f"{test}.{key}"] = value
    return flat


def sweep_table(sweep: Sweep, objectives: list[list[str]] | None = None) -> dict:
    """Columns and rows of the results table (one row per point), and the front."""
    objectives = objectives if objectives is not None else sweep.objectives
    points = sweep_points(sweep)
    front = set(sweep_front(points, objectives))
    paths = [p["path"] for p in sweep.parameters]
    figures = [flatten_figures(p["results"]) for p in points]
    figure_columns = list(dict.fromkeys(key for f in figures for key in f))
    columns = ["point", *paths, "status", "pareto", *figure_columns, "error"]
    rows = [
        [
            p["index"],
            *(p["values"].get(path) for path in paths),
            p["status"],
            p["index"] in front,
            *(f.get(c) for c in figure_columns),
            p["error"],
        ]
        for p, f in zip(points, figures)
    ]
    return {"columns": columns, "rows": rows, "points": points, "front": sorted(front)}


# ---------------------------------------------------------------------------------------------
# Shipped sweeps


def load_sweep_file(path: str | Path) -> tuple[Sweep, bool]:
    """Create or update the sweep definition of a sweep/1 file (fixtures/sweeps/); its vehicle
    must be a loaded architecture (matched by the spec's name). (row, written)."""
    definition = load_sweep(path)
    name = definition.document.get("name")
    architecture = Architecture.objects.filter(project=default_project(), name=name).first()
    if architecture is None:
        raise simcore.SimcoreInputError(f"{path}: no architecture named {name!r} is loaded")
    raw = json.loads(Path(path).read_text(encoding="utf-8"))
    notes = raw.get("notes", "")
    sweep, created, changed = sync_row(
        Sweep,
        {"name": definition.name},
        {
            "description": notes if isinstance(notes, str) else json.dumps(notes),
            "architecture": architecture,
            "parameters": [a.to_dict() for a in _resolved(definition.document, definition.axes)],
            "tests": definition.tests,
            "strategy": (definition.strategy or "").upper(),
            "regen": definition.regen,
            "objectives": [list(o) for o in definition.objectives]
            if definition.objectives
            else None,
            "points": len(definition.points()),
        },
    )
    return sweep, created or changed


@receiver(run_finished)
def _refresh_on_run_finished(sender, row: dict, **kwargs) -> None:
    refresh_sweep(row.get("sweep_id"))

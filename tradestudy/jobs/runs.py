"""A simulation run: queue it with its spec frozen, simulate it, store its outcome."""

from __future__ import annotations

import time
from collections.abc import Callable
from typing import Any

import numpy as np
from django.conf import settings
from django.db import transaction
from django.dispatch import Signal

import simcore
from simcore import procedures
from simcore.cycles import Cycle
from simcore.reporting import json_safe
from simcore.spec import parse_spec
from tradestudy.jobs import transport
from tradestudy.jobs.claims import Claim, claim_run, error_text, finish, report_progress
from tradestudy.jobs.kinds import JobKind, register
from tradestudy.models import (
    Architecture,
    DriveCycle,
    Run,
    RunSeries,
    Study,
)

# Sent when a run is finished (succeeded, failed, or failed out of attempts), with ``row``: its
# study_id and sweep_id. The studies and sweeps refresh their status on it.
run_finished = Signal()


# ---------------------------------------------------------------------------------------------
# Submission


def queue_run(
    architecture: Architecture,
    test: str,
    strategy: str = "",
    regen: bool | None = None,
    study: Study | None = None,
    user: Any = None,
    cycle: DriveCycle | None = None,
) -> Run:
    """A queued run with the architecture's spec (and, for test ``cycle``, the cycle's trace)
    frozen as they are now (not dispatched)."""
    run = Run(
        study=study,
        architecture=architecture,
        test=test,
        cycle=cycle,
        cycle_trace=cycle_trace(cycle) if cycle is not None else None,
        strategy=strategy,
        regen=regen,
        spec=architecture.to_spec(),
        simcore_version=simcore.__version__,
        created_by=user if getattr(user, "is_authenticated", False) else None,
    )
    # The related rows are in hand; validating them again would only re-read them.
    run.full_clean(exclude=["architecture", "study", "created_by", "cycle"])
    run.save()
    return run


def cycle_trace(cycle: DriveCycle) -> dict[str, Any]:
    """What a run keeps of its cycle: the name and the series as they are now."""
    return {
        "name": cycle.name,
        "time_s": list(cycle.time_s),
        "speed_mps": list(cycle.speed_mps),
        "grade": list(cycle.grade) if cycle.grade else None,
    }


def simcore_cycle(trace: dict[str, Any]) -> Cycle:
    time_s = np.asarray(trace["time_s"], dtype=float)
    grade = trace.get("grade")
    return Cycle(
        name=trace["name"],
        time_s=time_s,
        speed_mps=np.asarray(trace["speed_mps"], dtype=float),
        grade=np.asarray(grade, dtype=float) if grade else np.zeros_like(time_s),
    )


def submit_run(
    architecture: Architecture,
    test: str,
    strategy: str = "",
    regen: bool | None = None,
    *,
    user: Any = None,
    cycle: DriveCycle | None = None,
) -> Run:
    """Create a queued run and dispatch it once the surrounding transaction commits."""
    run = queue_run(architecture, test, strategy, regen, user=user, cycle=cycle)
    transaction.on_commit(lambda: transport.dispatch([run.id]))
    return run


# ---------------------------------------------------------------------------------------------
# Simulation


def _series_of(result: Any) -> dict[str, Any]:
    arrays = {"time_s": result.time_s, "reference_mps": result.reference_mps}
    arrays.update(result.series)
    return arrays


def simulate(
    spec_document: dict,
    test: str,
    strategy: str | None,
    regen: bool | None,
    on_progress: Callable[[int], None] = lambda percent: None,
    cycle: dict[str, Any] | None = None,
) -> tuple[dict, dict[str, dict[str, Any]]]:
    """Figures (the command line's JSON object) and the time series of each part.

    ``all`` and ``range`` are run part by part, so progress can be reported between parts
    and each part's series kept; their figures are assembled as simcore.run_test does.
    ``cycle``: the trace of test ``cycle`` (cycle_trace's form).
    """
    spec = parse_spec(spec_document)
    parts = procedures.parts_of(test)
    figures: dict[str, dict] = {}
    series: dict[str, dict[str, Any]] = {}
    for done, part in enumerate(parts, start=1):
        out = simcore.run_test(
            spec,
            part,
            strategy=strategy,
            regen=regen,
            cycle=simcore_cycle(cycle) if cycle is not None else None,
            keep_result=True,
        )
        result = out.pop("result", None)
        if result is not None:
            series[part] = _series_of(result)
        figures[part] = out
        if done < len(parts):
            on_progress(min(99, 100 * done // len(parts)))
    if parts == (test,):  # a single test
        return json_safe(figures[test]), series
    strategy, regen = figures[parts[0]]["strategy"], figures[parts[0]]["regen"]
    if test != procedures.ALL:  # a composite (range): its parts' figures, combined
        return json_safe(procedures.combined_of(test, figures, strategy, regen)), series
    for comp in procedures.procedures(procedures.COMPOSITE):
        figures[comp.name] = procedures.combined_of(comp.name, figures, strategy, regen)
    return json_safe(figures), series


def execute_claim(claim: Claim) -> bool:
    """Simulate a claimed run and store the outcome; False if the claim was lost meanwhile."""
    run = Run.objects.get(id=claim.run_id)
    if settings.EVSTUDY_TEST_RUN_DELAY_S:
        time.sleep(settings.EVSTUDY_TEST_RUN_DELAY_S)
    try:
        results, series = simulate(
            run.spec,
            run.test,
            run.strategy or None,
            run.regen,
            on_progress=lambda percent: report_progress(claim, percent),
            cycle=run.cycle_trace,
        )
    except Exception as exc:  # a simulation bug must fail this run, not the worker or study
        return finish(Run, claim, error=error_text(exc))
    return finish(Run, claim, results=results, on_success=lambda: store_series(claim, series))


def store_series(claim: Claim, series: dict[str, dict[str, Any]]) -> dict:
    """The run's time series, one row per part (inside :func:`finish`'s transaction)."""
    RunSeries.objects.bulk_create(
        RunSeries(
            run_id=claim.run_id,
            part=part,
            samples=len(arrays["time_s"]),
            names=list(arrays),
            data=RunSeries.pack(arrays),
        )
        for part, arrays in series.items()
    )
    return {}


def execute_run(run_id: Any) -> Run:
    """Claim and simulate a run in this process; the row as it is afterwards.

    A run that is not queued (finished, or held by a live attempt) is returned untouched.
    """
    outcome = claim_run(run_id)
    if outcome.claim is not None:
        execute_claim(outcome.claim)
    return Run.objects.get(id=run_id)


register(
    JobKind(
        "run",
        Run,
        lambda claim: execute_claim(claim),  # looked up when called
        parent_fields=("study_id", "sweep_id"),
        on_finished=lambda row: run_finished.send(sender=Run, row=row),
    )
)

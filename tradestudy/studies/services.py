"""Studies: the runs of a study's combinations, its status from theirs (refreshed as each run
finishes), and the shipped study files."""

from __future__ import annotations

from collections.abc import Iterable
from typing import Any

from django.core.exceptions import NON_FIELD_ERRORS, ValidationError
from django.db import transaction
from django.db.models import Count, Max, Min, Q
from django.dispatch import receiver

import simcore
from evstudy.projects.models import default_project
from evstudy.sync import sync_row
from simcore.procedures import refusal
from tradestudy.choices import RunStatus
from tradestudy.figures import ArchitectureFigures, figures_for
from tradestudy.jobs import transport
from tradestudy.jobs.claims import FINISHED
from tradestudy.jobs.runs import execute_run, queue_run, run_finished
from tradestudy.models import (
    Architecture,
    Run,
    Study,
)

# A study's runs are created in one request; this bounds what one request may ask for.
MAX_RUNS_PER_STUDY = 1000


def study_problems(
    architectures: Iterable[Architecture],
    tests: Iterable[str],
    strategies: Iterable[str] = (),
    regen_options: Iterable[bool] = (),
) -> dict[str, list[str]]:
    """Why a study cannot be queued, by field ({} when it can): more runs than one request
    may create, or a strategy that cannot run one of its tests (the non-causal optimum, GO,
    on a performance test), chosen or, with none chosen, an architecture's own."""
    architectures = list(dict.fromkeys(architectures))
    tests = list(dict.fromkeys(tests))
    strategies = list(dict.fromkeys(strategies))
    problems: dict[str, list[str]] = {}
    count = len(architectures) * len(tests) * max(1, len(strategies))
    count *= max(1, len(set(regen_options)))
    if count > MAX_RUNS_PER_STUDY:
        problems[NON_FIELD_ERRORS] = [f"{count} runs; at most {MAX_RUNS_PER_STUDY} per study"]
    for strategy in strategies:
        problem = next(filter(None, (refusal(strategy, test) for test in tests)), None)
        if problem:
            problems.setdefault("strategies", []).append(problem)
    if not strategies:
        for architecture in architectures:
            problem = next(
                filter(None, (refusal(architecture.strategy, test) for test in tests)), None
            )
            if problem:
                problems.setdefault("architectures", []).append(
                    f"{architecture.name}: its spec's {problem}"
                )
    return problems


def create_study(
    *,
    project_id: int,
    name: str,
    architectures: Iterable[Architecture],
    tests: Iterable[str],
    strategies: Iterable[str] = (),
    regen_options: Iterable[bool] = (),
    description: str = "",
    user: Any = None,
) -> Study:
    """A new study, validated as the model validates every study (a name of its own in the
    project, known tests and strategies), saved with its architectures and its runs queued; a
    refused study (ValidationError naming the field) leaves nothing behind."""
    study = Study(
        project_id=project_id,
        name=name,
        description=description,
        tests=list(dict.fromkeys(tests)),
        strategies=list(dict.fromkeys(strategies)),
        regen_options=list(dict.fromkeys(regen_options)),
        created_by=user if getattr(user, "is_authenticated", False) else None,
    )
    architectures = list(architectures)
    problems = study_problems(architectures, study.tests, study.strategies, study.regen_options)
    if problems:
        raise ValidationError(problems)
    study.full_clean()
    with transaction.atomic():
        study.save()
        study.architectures.set(architectures)
        submit_study(study, user=user)
    return study


def submit_study(
    study: Study,
    *,
    user: Any = None,
    combinations: Iterable[tuple[Architecture, str, str, bool | None]] | None = None,
) -> list[Run]:
    """Create one queued run per combination of ``study`` and dispatch them as one group.

    ``combinations`` (architecture, test, strategy, regen) replaces the study's full product,
    e.g. to run only the figures a comparison page is missing.
    """
    if combinations is None:
        combinations = study_combinations(study)
    runs = [
        queue_run(architecture, test, strategy, regen, study=study, user=user)
        for architecture, test, strategy, regen in combinations
    ]
    Study.objects.filter(pk=study.pk).update(
        status=RunStatus.SUCCEEDED if not runs else RunStatus.QUEUED,
        progress=0 if runs else 100,
        simcore_version=simcore.__version__,
    )
    ids = [run.id for run in runs]
    if ids:
        transaction.on_commit(lambda: transport.dispatch(ids))
    return runs


def study_status(counts: dict[str, int]) -> str:
    """A study's status from the number of its runs in each status."""
    total = sum(counts.values())
    finished = counts.get(RunStatus.SUCCEEDED, 0) + counts.get(RunStatus.FAILED, 0)
    if total and finished == total:
        return RunStatus.FAILED if counts.get(RunStatus.FAILED) else RunStatus.SUCCEEDED
    if counts.get(RunStatus.RUNNING) or finished:
        return RunStatus.RUNNING
    return RunStatus.QUEUED if total else RunStatus.SUCCEEDED


def refresh_study(study_id: int | None) -> None:
    """Recompute a study's status, progress (share of runs finished) and timing.

    The study row is locked while its runs are counted, so of two runs finishing together the
    second to refresh sees both (no lost update of the progress).
    """
    if study_id is None:
        return
    with transaction.atomic():
        if not Study.objects.select_for_update().filter(pk=study_id).exists():
            return
        runs = Run.objects.filter(study_id=study_id)
        counts = {row["status"]: row["n"] for row in runs.values("status").annotate(n=Count("id"))}
        times = runs.aggregate(
            started=Min("started_at"),
            finished=Max("finished_at"),
            open=Count("id", filter=~Q(status__in=FINISHED)),
        )
        total = sum(counts.values())
        finished = counts.get(RunStatus.SUCCEEDED, 0) + counts.get(RunStatus.FAILED, 0)
        Study.objects.filter(pk=study_id).update(
            status=study_status(counts),
            progress=100 * finished // total if total else 100,
            started_at=times["started"],
            finished_at=times["finished"] if not times["open"] else None,
        )


def study_combinations(study: Study) -> list[tuple[Architecture, str, str, bool | None]]:
    """(architecture, test, strategy, regen) of every run the study asks for.

    An empty strategy list means each spec's own strategy (""), an empty regen list each
    spec's own setting (None).
    """
    strategies = list(study.strategies) or [""]
    regen_options = list(study.regen_options) or [None]
    return [
        (arch, test, strategy, regen)
        for arch in study.architectures.order_by("name")
        for test in study.tests
        for strategy in strategies
        for regen in regen_options
    ]


def run_study_inline(study: Study, *, force: bool = False) -> tuple[int, int, int]:
    """Run every combination of a study in this process; return (ran, failed, reused).

    Without ``force`` a combination whose figure already stands on a current run (the rule
    of tradestudy.figures) is not re-run.
    """
    ran = failed = reused = 0
    figures: dict[int, ArchitectureFigures] = {}
    for architecture, test, strategy, regen in study_combinations(study):
        if architecture.pk not in figures:
            figures[architecture.pk] = figures_for(architecture)
        standing = figures[architecture.pk].standing(test, strategy or None, regen)
        if not force and standing.current:
            reused += 1
            continue
        run = execute_run(queue_run(architecture, test, strategy, regen, study=study).id)
        ran += 1
        failed += run.status == RunStatus.FAILED
    return ran, failed, reused


def load_study(data: dict, architectures: dict[str, Architecture]) -> Study:
    """Create or update a study definition (not its runs) from fixture data."""
    study, _, _ = sync_row(
        Study,
        among=Study.objects.filter(project=default_project()),
        lookup={"name": data["name"]},
        values={
            "description": data.get("description", ""),
            "tests": data["tests"],
            "strategies": data.get("strategies", []),
            "regen_options": data.get("regen_options", []),
        },
    )
    wanted = {architectures[key].pk for key in data["architectures"]}
    if set(study.architectures.values_list("pk", flat=True)) != wanted:
        study.architectures.set(wanted)
    return study


@receiver(run_finished)
def _refresh_on_run_finished(sender, row: dict, **kwargs) -> None:
    refresh_study(row.get("study_id"))

"""Trade-study services: architectures from and to vehicle-spec/1, drive cycles, risk and
trade-off matrices from the database.

Views, admin actions, commands and tasks call these; the arithmetic of RPN and trade-off totals
is in tradestudy.risk (pure functions).
"""

from __future__ import annotations

import copy
import json
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from django.db import transaction
from django.db.models import Q

from evstudy.projects.models import Project, default_project
from evstudy.sync import sync_row
from simcore.cycles import BUILTIN_CYCLES, Cycle, load_cycle_csv
from simcore.spec import parse_spec
from tradestudy import risk
from tradestudy.choices import Axle, CriterionKind, CycleSource, DriveUnitOrder, RunStatus
from tradestudy.jobs import execute_run, queue_run, simcore_version
from tradestudy.models import (
    Architecture,
    Battery,
    DriveCycle,
    DriveUnit,
    RiskCase,
    RiskMatrix,
    RiskRating,
    Run,
    Study,
    TradeOffCriterion,
    TradeOffMatrix,
    TradeOffScore,
    VehicleBody,
)
from tradestudy.spec_fields import SpecFragmentModel

# ---------------------------------------------------------------------------------------------
# Architectures <-> vehicle-spec/1


def library_row(
    model: type[SpecFragmentModel],
    fragment: dict,
    label: str | None = None,
    project: int | None = None,
) -> SpecFragmentModel:
    """The library row whose spec fragment equals ``fragment``; created if there is none.

    Rows are shared: the same drive unit in two architectures is one row. A difference in any
    key (or in the notes) makes a separate row, so each architecture keeps its exact document.
    Only rows of ``project`` (an id) or of the shared library are candidates; a new row goes to
    ``project`` (the shared library when None).
    """
    values = model.values_from_fragment(fragment)
    # Narrow the candidates on one indexed-enough column, then compare whole fragments.
    key = {"drive_unit": "peak_power_kw", "body": "mass_kg", "battery": "capacity_kwh"}[
        model.spec_section
    ]
    candidates = model.objects.filter(Q(project_id=project) | Q(project__isnull=True))
    for row in candidates.filter(**{key: values[key]}).order_by("id"):
        if row.to_spec_fragment() == fragment:
            return row
    if label is not None:
        values["name"] = label
    row = model(**values, project_id=project)
    row.full_clean()
    row.save()
    return row


def _document_extra(document: dict) -> dict:
    """Top-level keys without a column of their own, kept verbatim.

    parse_spec has already refused unknown keys, so these are schema keys newer than this
    model, or a block given explicitly as null (which simcore reads as absent).
    """
    columns = {"schema", "name", "body", "battery", "drive_units", "controller", "environment"}
    return {
        key: copy.deepcopy(value)
        for key, value in document.items()
        if key != "notes" and (key not in columns or value is None)
    }


@transaction.atomic
def architecture_from_spec(
    document: dict,
    *,
    architecture: Architecture | None = None,
    project: Project | int | None = None,
) -> Architecture:
    """Create an architecture from a vehicle-spec/1 document (or replace ``architecture``'s).

    The document is validated with simcore.spec.parse_spec first (SpecError names the field);
    body, battery and drive units reuse identical library rows of the project or the shared
    library, or create new ones in the project. The document is not modified, and
    ``to_spec()`` of the result returns an equal document. ``project``: where a new
    architecture goes (the default project when None; its library rows then go to the shared
    library); a replaced one keeps its project.
    """
    parse_spec(document)
    if isinstance(project, Project):
        project = project.pk
    if architecture is not None:
        project = architecture.project_id
    name = document["name"]
    body = library_row(VehicleBody, document["body"], label=name, project=project)
    battery = None
    if "battery" in document and document["battery"] is not None:
        battery = library_row(
            Battery, document["battery"], label=f"{name} battery", project=project
        )
    units: dict[str, DriveUnit] = {}
    for item in document["drive_units"]:
        fragment = {k: v for k, v in item.items() if k != "axle"}
        units[item["axle"]] = library_row(DriveUnit, fragment, project=project)
    axles = [item["axle"] for item in document["drive_units"]]
    order = (
        DriveUnitOrder.REAR_FIRST
        if axles and axles[0] == Axle.REAR and len(axles) > 1
        else DriveUnitOrder.FRONT_FIRST
    )
    values = {
        "name": name,
        "body": body,
        "battery": battery,
        "front_drive_unit": units.get(Axle.FRONT),
        "rear_drive_unit": units.get(Axle.REAR),
        "drive_unit_order": order,
        "controller": copy.deepcopy(document.get("controller")),
        "environment": copy.deepcopy(document.get("environment")),
        "notes": copy.deepcopy(document.get("notes")),
        "extra": _document_extra(document),
    }
    if architecture is None:
        architecture = Architecture(**values)
        if project is not None:
            architecture.project_id = project
    else:
        for field, value in values.items():
            setattr(architecture, field, value)
    architecture.full_clean()
    architecture.save()
    return architecture


def load_architecture_file(path: str | Path) -> tuple[Architecture, bool]:
    """Create or update the architecture of a spec file; return it and whether it changed.

    Keyed by the spec's name; an architecture whose document already equals the file's is
    left untouched.
    """
    document = json.loads(Path(path).read_text(encoding="utf-8"))
    existing = Architecture.objects.filter(
        project=default_project(), name=document.get("name")
    ).first()
    if existing is not None and existing.to_spec() == document:
        return existing, False
    return architecture_from_spec(document, architecture=existing), True


# ---------------------------------------------------------------------------------------------
# Drive cycles

CYCLE_NAMES = {filename: name for name, filename in BUILTIN_CYCLES.items()}


def cycle_values_from_csv(path: str | Path) -> dict[str, Any]:
    """Time, speed and grade series of a cycle CSV, read by simcore (CycleError names the line)."""
    return cycle_values(load_cycle_csv(path))


def cycle_values(cycle: Cycle) -> dict[str, Any]:
    """A DriveCycle's time, speed and grade series from a simcore cycle."""
    grade = cycle.grade.tolist()
    return {
        "time_s": cycle.time_s.tolist(),
        "speed_mps": cycle.speed_mps.tolist(),
        # A cycle without a grade column comes back as zeros; store that as "no grade".
        "grade": grade if any(g != 0 for g in grade) else None,
    }


def load_builtin_cycle(path: str | Path) -> tuple[DriveCycle, bool, bool]:
    """Create or update a shipped cycle from its CSV; named as simcore names it (udds...)."""
    path = Path(path)
    name = CYCLE_NAMES.get(path.name, path.stem)
    values = cycle_values_from_csv(path)
    values["source"] = CycleSource.BUILTIN
    values["description"] = f"shipped with the project ({path.name})"
    return sync_row(DriveCycle, {"name": name}, values)


# ---------------------------------------------------------------------------------------------
# Risk (RPN) matrix


@dataclass(frozen=True)
class RiskSummary:
    """A risk matrix evaluated: RPN per case and architecture, totals, ranking, preferred."""

    matrix: RiskMatrix
    architectures: list[Architecture]
    rpn: dict[tuple[int, int], int]  # (risk case id, architecture id) -> RPN
    totals: dict[Architecture, int]
    ranking: list[risk.Ranked]
    preferred: Architecture | None
    missing: list[tuple[RiskCase, Architecture]]


def risk_summary(matrix: RiskMatrix) -> RiskSummary:
    """RPN = S x O x D of every rating, totals per architecture, ranking and the preferred one.

    An architecture with an unrated risk case cannot be ranked fairly; the unrated pairs are
    listed in ``missing`` and those architectures are left out of the ranking.
    """
    architectures = list(matrix.architectures.order_by("name"))
    cases = list(matrix.risk_cases.all())
    ratings = RiskRating.objects.filter(risk_case__matrix=matrix).select_related("risk_case")
    by_pair = {(r.risk_case_id, r.architecture_id): r for r in ratings}
    rpn = {pair: r.rpn for pair, r in by_pair.items()}
    missing = [(c, a) for a in architectures for c in cases if (c.id, a.id) not in by_pair]
    incomplete = {a.id for _, a in missing}
    table = {
        arch: {
            case.id: (
                by_pair[(case.id, arch.id)].severity,
                by_pair[(case.id, arch.id)].occurrence,
                by_pair[(case.id, arch.id)].detection,
            )
            for case in cases
        }
        for arch in architectures
        if arch.id not in incomplete
    }
    totals = risk.rpn_totals(table)
    ranking = risk.rank_by_total(totals)
    return RiskSummary(
        matrix=matrix,
        architectures=architectures,
        rpn=rpn,
        totals=totals,
        ranking=ranking,
        preferred=risk.preferred(totals),
        missing=missing,
    )


@transaction.atomic
def load_risk_matrix(data: dict, architectures: dict[str, Architecture]) -> int:
    """Create or update a risk matrix from fixture data; return how many rows it wrote.

    ``data``: ``{"name", "description", "architectures": [key...], "risk_cases": [{"name",
    "category", "description", "ratings": {key: {"severity", "occurrence", "detection",
    "rationale"}}}]}`` with keys resolved through ``architectures``.
    """
    writes = 0
    matrix, created, changed = sync_row(
        RiskMatrix,
        {"name": data["name"]},
        {"description": data.get("description", "")},
        among=RiskMatrix.objects.filter(project=default_project()),
    )
    writes += created or changed
    wanted = {architectures[key].pk for key in data["architectures"]}
    if set(matrix.architectures.values_list("pk", flat=True)) != wanted:
        matrix.architectures.set(wanted)
        writes += 1
    for order, item in enumerate(data["risk_cases"], start=1):
        case, created, changed = sync_row(
            RiskCase,
            {"matrix": matrix, "name": item["name"]},
            {
                "category": item.get("category", "other"),
                "description": item.get("description", ""),
                "order": order,
            },
        )
        writes += created or changed
        for key, rating in item["ratings"].items():
            _, created, changed = sync_row(
                RiskRating,
                {"risk_case": case, "architecture": architectures[key]},
                {
                    "severity": rating["severity"],
                    "occurrence": rating["occurrence"],
                    "detection": rating["detection"],
                    "rationale": rating.get("rationale", ""),
                },
            )
            writes += created or changed
    return writes


# ---------------------------------------------------------------------------------------------
# Trade-off matrix


@dataclass(frozen=True)
class TradeOffSummary:
    matrix: TradeOffMatrix
    architectures: list[Architecture]
    criteria: list[TradeOffCriterion]
    raw: dict[str, dict[Architecture, float | None]]
    result: risk.TradeOff | None
    missing: list[tuple[TradeOffCriterion, Architecture]]


def latest_result(architecture: Architecture, test: str, metric: str) -> float | None:
    """The metric from the newest succeeded run of ``test`` with the spec's own settings."""
    runs = Run.objects.filter(
        architecture=architecture, test=test, status=RunStatus.SUCCEEDED, strategy="", regen=None
    ).order_by("-finished_at", "-created_at")
    for run in runs:
        value = (run.results or {}).get(metric)
        if isinstance(value, (int, float)):
            return float(value)
    return None


def trade_off_raw_scores(matrix: TradeOffMatrix) -> dict[str, dict[Architecture, float | None]]:
    """Each criterion's raw figure per architecture: the team's score, the total RPN of the
    linked risk matrix, or the simulated metric of the newest run."""
    architectures = list(matrix.architectures.order_by("name"))
    criteria = list(matrix.criteria.all())
    stored = {
        (s.criterion_id, s.architecture_id): s.value
        for s in TradeOffScore.objects.filter(criterion__matrix=matrix)
    }
    rpn_totals = risk_summary(matrix.risk_matrix).totals if matrix.risk_matrix else {}
    raw: dict[str, dict[Architecture, float | None]] = {}
    for c in criteria:
        row: dict[Architecture, float | None] = {}
        for arch in architectures:
            value = stored.get((c.id, arch.id))
            if value is None and c.kind == CriterionKind.RISK:
                value = rpn_totals.get(arch)
            if value is None and c.kind == CriterionKind.SIMULATED and c.test:
                value = latest_result(arch, c.test, c.metric)
            row[arch] = value
        raw[c.name] = row
    return raw


def trade_off_summary(matrix: TradeOffMatrix) -> TradeOffSummary:
    """Normalised scores and weighted totals; ``result`` is None while any score is missing."""
    architectures = list(matrix.architectures.order_by("name"))
    criteria = list(matrix.criteria.all())
    raw = trade_off_raw_scores(matrix)
    missing = [(c, a) for c in criteria for a in architectures if raw[c.name][a] is None]
    result = None
    if not missing:
        result = risk.weighted_totals(
            [risk.Criterion(c.name, c.weight, c.direction) for c in criteria],
            raw,
            architectures,
            matrix.normalisation,
        )
    return TradeOffSummary(matrix, architectures, criteria, raw, result, missing)


@transaction.atomic
def load_trade_off_matrix(
    data: dict, architectures: dict[str, Architecture], risk_matrices: dict[str, RiskMatrix]
) -> int:
    """Create or update a trade-off matrix with its criteria and the team's scores."""
    writes = 0
    risk_matrix = risk_matrices.get(data.get("risk_matrix", ""))
    matrix, created, changed = sync_row(
        TradeOffMatrix,
        among=TradeOffMatrix.objects.filter(project=default_project()),
        lookup={"name": data["name"]},
        values={
            "description": data.get("description", ""),
            "risk_matrix": risk_matrix,
            "normalisation": data.get("normalisation", "min_max"),
        },
    )
    writes += created or changed
    wanted = {architectures[key].pk for key in data["architectures"]}
    if set(matrix.architectures.values_list("pk", flat=True)) != wanted:
        matrix.architectures.set(wanted)
        writes += 1
    for order, item in enumerate(data["criteria"], start=1):
        criterion, created, changed = sync_row(
            TradeOffCriterion,
            {"matrix": matrix, "name": item["name"]},
            {
                "kind": item.get("kind", CriterionKind.MANUAL),
                "metric": item.get("metric", ""),
                "test": item.get("test", ""),
                "unit": item.get("unit", ""),
                "direction": item["direction"],
                "weight": item["weight"],
                "order": order,
            },
        )
        writes += created or changed
        for key, value in item.get("scores", {}).items():
            _, created, changed = sync_row(
                TradeOffScore,
                {"criterion": criterion, "architecture": architectures[key]},
                {"value": value},
            )
            writes += created or changed
    return writes


# ---------------------------------------------------------------------------------------------
# Studies and runs executed in this process (tradestudy.jobs submits them to workers)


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


def current_run(
    architecture: Architecture, test: str, strategy: str, regen: bool | None
) -> Run | None:
    """A succeeded run of exactly this spec and simcore version, if there is one."""
    spec = architecture.to_spec()
    version = simcore_version()
    runs = Run.objects.filter(
        architecture=architecture,
        test=test,
        strategy=strategy,
        regen=regen,
        status=RunStatus.SUCCEEDED,
        simcore_version=version,
    ).order_by("-finished_at")
    return next((run for run in runs if run.spec == spec), None)


def run_study_inline(study: Study, *, force: bool = False) -> tuple[int, int, int]:
    """Run every combination of a study in this process; return (ran, failed, reused).

    Without ``force`` a combination that already has a current succeeded run is not re-run.
    """
    ran = failed = reused = 0
    for architecture, test, strategy, regen in study_combinations(study):
        if not force and current_run(architecture, test, strategy, regen) is not None:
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

"""Viewsets of the tradestudy API (declarative; the work is in tradestudy.services/jobs)."""

from __future__ import annotations

import copy
import uuid

from django.db import transaction
from drf_spectacular.types import OpenApiTypes
from drf_spectacular.utils import OpenApiParameter, OpenApiResponse, extend_schema
from rest_framework import mixins, parsers, status, viewsets
from rest_framework.decorators import action
from rest_framework.exceptions import NotFound, ValidationError
from rest_framework.renderers import JSONRenderer
from rest_framework.response import Response

from evstudy.api.filters import Filter
from evstudy.api.idempotency import HEADER as IDEMPOTENCY_HEADER
from evstudy.api.idempotency import submit_once
from evstudy.api.renderers import CSVRenderer
from evstudy.api.serializers import asked_project, target_project_id
from evstudy.projects import access
from simcore.errors import CycleError, SimcoreInputError, SpecError
from simcore.fastsim_import import parse_fastsim_yaml
from simcore.strategies import STRATEGIES
from tradestudy.architectures.services import architecture_from_spec
from tradestudy.choices import RUN_TEST_CHOICES, CycleSource, RunStatus
from tradestudy.jobs import runs as run_jobs
from tradestudy.library.cycles import cycle_values
from tradestudy.models import (
    Architecture,
    Battery,
    DriveCycle,
    DriveUnit,
    RiskCase,
    RiskMatrix,
    RiskRating,
    Run,
    RunSeries,
    Study,
    TradeOffCriterion,
    TradeOffMatrix,
    TradeOffScore,
    VehicleBody,
)
from tradestudy.risk.services import risk_summary, trade_off_summary
from tradestudy.studies import services as study_services

from . import serializers as s

UUID_PATTERN = "[0-9a-fA-F-]{32,36}"
STATUS_FILTER = Filter("status", choices=tuple(RunStatus.values))
IDEMPOTENCY_PARAMETER = OpenApiParameter(
    IDEMPOTENCY_HEADER,
    OpenApiTypes.STR,
    OpenApiParameter.HEADER,
    description="a repeated submission with the same key returns the first job",
)
SPEC_DOCUMENT = {
    "type": "object",
    "description": "a vehicle-spec/1 document (see docs/vehicle-spec.md)",
    "additionalProperties": True,
    "properties": {"schema": {"type": "string", "enum": ["vehicle-spec/1"]}},
}
PROJECT_PARAMETER = OpenApiParameter(
    "project",
    OpenApiTypes.INT,
    description="the project it goes to (default: your only project with the editor role)",
)
CSV_RESPONSE = OpenApiResponse(OpenApiTypes.STR, description="text/csv with ?format=csv")


def spec_error_body(exc: SpecError) -> dict[str, list[str]]:
    """A simcore spec error under its dotted field path, e.g. ``body.mass_kg``."""
    return {exc.field or "non_field_errors": [exc.message]}


# ---------------------------------------------------------------------------------------------
# Library


class DriveUnitViewSet(viewsets.ModelViewSet):
    queryset = DriveUnit.objects.all()
    serializer_class = s.DriveUnitSerializer
    query_filters = {"name": Filter("name"), "maker": Filter("maker")}


class VehicleBodyViewSet(viewsets.ModelViewSet):
    queryset = VehicleBody.objects.all()
    serializer_class = s.VehicleBodySerializer
    query_filters = {"name": Filter("name")}


class BatteryViewSet(viewsets.ModelViewSet):
    queryset = Battery.objects.all()
    serializer_class = s.BatterySerializer
    query_filters = {"name": Filter("name")}


class DriveCycleViewSet(viewsets.ModelViewSet):
    """Drive cycles; the list leaves the series out, a cycle's page has them."""

    queryset = DriveCycle.objects.all()
    query_filters = {"name": Filter("name"), "source": Filter("source", choices=CycleSource.values)}

    def get_serializer_class(self):
        if self.action == "list":
            return s.DriveCycleSummarySerializer
        if self.action == "upload":
            return s.DriveCycleUploadSerializer
        return s.DriveCycleSerializer

    def perform_create(self, serializer):
        serializer.save(source=CycleSource.UPLOAD)

    @extend_schema(
        request={"multipart/form-data": s.DriveCycleUploadSerializer},
        responses={201: s.DriveCycleSerializer},
    )
    @action(detail=False, methods=["post"], parser_classes=[parsers.MultiPartParser])
    def upload(self, request):
        """Upload a drive-cycle CSV; a rejected file names the line at fault."""
        upload = s.DriveCycleUploadSerializer(
            data=request.data, context=self.get_serializer_context()
        )
        upload.is_valid(raise_exception=True)
        from simcore.cycles import parse_cycle_csv

        raw = upload.validated_data["file"].read()
        try:
            text = raw.decode("utf-8-sig")
        except UnicodeDecodeError:
            raise ValidationError({"file": ["must be UTF-8 text"]}) from None
        try:
            cycle = parse_cycle_csv(text, name=upload.validated_data["name"])
        except CycleError as exc:
            raise ValidationError({"file": [str(exc)]}) from None
        data = {
            "name": upload.validated_data["name"],
            "description": upload.validated_data["description"],
            **cycle_values(cycle),
        }
        if upload.validated_data["project"] is not None:
            data["project"] = upload.validated_data["project"].pk
        serializer = s.DriveCycleSerializer(data=data, context=self.get_serializer_context())
        serializer.is_valid(raise_exception=True)
        serializer.save(source=CycleSource.UPLOAD)
        location = s.api_path("drivecycle-detail", serializer.instance.pk)
        return Response(
            serializer.data, status=status.HTTP_201_CREATED, headers={"Location": location}
        )


# ---------------------------------------------------------------------------------------------
# Architectures


class ArchitectureViewSet(
    mixins.ListModelMixin,
    mixins.RetrieveModelMixin,
    mixins.DestroyModelMixin,
    viewsets.GenericViewSet,
):
    """Architectures are created and replaced as vehicle-spec/1 documents."""

    queryset = Architecture.objects.select_related(
        "body", "battery", "front_drive_unit", "rear_drive_unit"
    )
    serializer_class = s.ArchitectureSerializer
    query_filters = {"name": Filter("name")}

    def _from_document(self, document, architecture=None, project=None) -> Architecture:
        if architecture is None:
            project = target_project_id(self.request, project or asked_project(self.request))
        if not isinstance(document, dict):
            raise ValidationError({"non_field_errors": ["must be a vehicle-spec/1 JSON object"]})
        name = document.get("name")
        in_project = project if architecture is None else architecture.project_id
        clash = Architecture.objects.filter(project_id=in_project, name=name)
        if architecture is not None:
            clash = clash.exclude(pk=architecture.pk)
        if isinstance(name, str) and clash.exists():
            raise ValidationError(
                {"name": ["an architecture with this name exists in the project"]}
            )
        try:
            return architecture_from_spec(
                copy.deepcopy(document), architecture=architecture, project=project
            )
        except SpecError as exc:
            raise ValidationError(spec_error_body(exc)) from None

    @extend_schema(
        request={"application/json": SPEC_DOCUMENT},
        parameters=[PROJECT_PARAMETER],
        responses={201: s.ArchitectureSerializer},
    )
    def create(self, request):
        """Create an architecture from a vehicle-spec/1 document."""
        architecture = self._from_document(request.data)
        location = s.api_path("architecture-detail", architecture.pk)
        return Response(
            self.get_serializer(architecture).data,
            status=status.HTTP_201_CREATED,
            headers={"Location": location},
        )

    @extend_schema(
        request={
            "application/json": s.FastsimImportSerializer,
            "multipart/form-data": s.FastsimUploadSerializer,
        },
        responses={201: s.ArchitectureSerializer},
    )
    @action(
        detail=False,
        methods=["post"],
        url_path="import-fastsim",
        parser_classes=[parsers.JSONParser, parsers.MultiPartParser],
    )
    def import_fastsim(self, request):
        """Create an architecture from a FASTSim 3 vehicle file (YAML text, or a multipart
        file); the mapping is docs/fastsim-import.md. 201 with the new architecture's URL."""
        serializer = s.FastsimUploadSerializer(
            data=request.data, context=self.get_serializer_context()
        )
        serializer.is_valid(raise_exception=True)
        data = serializer.validated_data
        upload = data.get("file")
        if (upload is None) == (data.get("yaml") is None):
            raise ValidationError({"yaml": ["give the YAML as yaml (text) or file, one of them"]})
        field = "file" if upload is not None else "yaml"
        if upload is not None:
            try:
                text = upload.read().decode("utf-8-sig")
            except UnicodeDecodeError:
                raise ValidationError({"file": ["must be UTF-8 text"]}) from None
        else:
            text = data["yaml"]
        try:
            document = parse_fastsim_yaml(text, source=getattr(upload, "name", "") or "")
        except SimcoreInputError as exc:
            raise ValidationError({field: [str(exc)]}) from None
        if data.get("name"):
            document["name"] = data["name"]
        with transaction.atomic():
            architecture = self._from_document(document, project=data.get("project"))
        location = s.api_path("architecture-detail", architecture.pk)
        return Response(
            self.get_serializer(architecture).data,
            status=status.HTTP_201_CREATED,
            headers={"Location": location},
        )

    @extend_schema(methods=["GET"], responses={200: OpenApiResponse(SPEC_DOCUMENT, "the document")})
    @extend_schema(
        methods=["PUT"], request={"application/json": SPEC_DOCUMENT}, responses={200: SPEC_DOCUMENT}
    )
    @action(detail=True, methods=["get", "put"])
    def spec(self, request, pk=None):
        """The architecture's vehicle-spec/1 document; PUT replaces it."""
        architecture = self.get_object()
        if request.method == "PUT":
            architecture = self._from_document(request.data, architecture=architecture)
        return Response(architecture.to_spec())


# ---------------------------------------------------------------------------------------------
# Runs


def _series_value(name: str, value: float) -> float:
    # float32 values printed to the 7 digits they hold, not float64's noise digits
    return value if name == "time_s" else float(f"{value:.7g}")


class RunViewSet(
    mixins.ListModelMixin,
    mixins.RetrieveModelMixin,
    mixins.DestroyModelMixin,
    viewsets.GenericViewSet,
):
    """Simulation runs: POST answers 202 with the run's URL; poll it for status and progress."""

    queryset = Run.objects.select_related("architecture", "study")
    serializer_class = s.RunSerializer
    lookup_value_regex = UUID_PATTERN
    delete_own = True  # jobs and evidence: deleted by their creator or an owner
    query_filters = {
        "status": STATUS_FILTER,
        "test": Filter("test", choices=tuple(value for value, _ in RUN_TEST_CHOICES)),
        "cycle": Filter("cycle_id", int),
        "strategy": Filter("strategy", choices=("", *STRATEGIES)),
        "architecture": Filter("architecture_id", int),
        "study": Filter("study__uuid", uuid.UUID, description="the study's id"),
        "sweep": Filter("sweep__uuid", uuid.UUID, description="the sweep's id"),
    }

    def get_queryset(self):
        queryset = super().get_queryset()
        if self.action in ("list", "retrieve"):
            # What RunSerializer shows and no more: of the architecture and the study only the
            # name and the id, and not the frozen spec (served by .../spec/). Building and
            # reading the full rows of all three was a third of a read's time under load.
            queryset = queryset.only(
                *(
                    f.name
                    for f in Run._meta.concrete_fields
                    if f.name not in ("spec", "cycle_trace")
                ),
                "architecture__name",
                "study__uuid",
            )
        return queryset

    def get_serializer_class(self):
        return s.RunCreateSerializer if self.action == "create" else s.RunSerializer

    def _accepted(self, run: Run) -> Response:
        location = s.api_path("run-detail", run.pk)
        return Response(
            s.RunSerializer(run).data,
            status=status.HTTP_202_ACCEPTED,
            headers={"Location": location},
        )

    @extend_schema(
        request=s.RunCreateSerializer,
        parameters=[IDEMPOTENCY_PARAMETER],
        responses={202: s.RunSerializer},
    )
    def create(self, request):
        """Queue a run; 202 with ``Location: /api/v1/runs/<uuid>/``."""

        def submit() -> Run:
            serializer = s.RunCreateSerializer(
                data=request.data, context=self.get_serializer_context()
            )
            serializer.is_valid(raise_exception=True)
            data = serializer.validated_data
            access.require_object(request.user, data["architecture"], what="running it")
            errors = access.check_same_project(
                access.project_id_of(data["architecture"]), {"cycle": data["cycle"]}
            )
            if errors:
                raise ValidationError(errors)
            return run_jobs.submit_run(
                data["architecture"],
                data["test"],
                data["strategy"],
                data["regen"],
                user=request.user,
                cycle=data["cycle"],
            )

        return submit_once(request, "runs", submit, self._accepted)

    @extend_schema(
        parameters=[
            OpenApiParameter("part", OpenApiTypes.STR, description="one test of an all/range run"),
            OpenApiParameter("names", OpenApiTypes.STR, description="comma-separated series names"),
        ],
        responses={200: s.RunSeriesSerializer, (200, "text/csv"): CSV_RESPONSE},
    )
    @action(detail=True, renderer_classes=[JSONRenderer, CSVRenderer])
    def series(self, request, pk=None):
        """The run's time series, every sample: JSON, or CSV (one part) with ?format=csv."""
        run = self.get_object()
        stored = list(RunSeries.objects.filter(run=run).order_by("part"))
        part = request.query_params.get("part")
        if part:
            stored = [item for item in stored if item.part == part]
            if not stored:
                raise ValidationError({"part": [f"the run has no series for {part!r}"]})
        names = [n.strip() for n in request.query_params.get("names", "").split(",") if n.strip()]
        parts = []
        for item in stored:
            arrays = item.arrays()
            unknown = [n for n in names if n not in arrays]
            if unknown:
                raise ValidationError({"names": [f"no series named {', '.join(unknown)}"]})
            chosen = names or list(arrays)
            if names and "time_s" not in chosen:
                chosen = ["time_s", *chosen]
            parts.append((item, {n: arrays[n] for n in chosen}))
        if request.accepted_renderer.format == "csv":
            if len(parts) != 1:
                choices = ", ".join(p.part for p, _ in parts) or "none"
                raise ValidationError({"part": [f"CSV holds one part; choose one of {choices}"]})
            item, arrays = parts[0]
            columns = list(arrays)
            rows = []
            for k in range(item.samples):
                # per-step series have one value fewer: the last row leaves them empty
                rows.append(
                    [
                        _series_value(n, arrays[n][k].item()) if k < len(arrays[n]) else ""
                        for n in columns
                    ]
                )
            filename = f"run-{run.pk}-{item.part}.csv"
            return Response(
                {"columns": columns, "rows": rows},
                headers={"Content-Disposition": f'attachment; filename="{filename}"'},
            )
        return Response(
            {
                "run": str(run.pk),
                "parts": [
                    {
                        "part": item.part,
                        "samples": item.samples,
                        "series": {
                            n: [_series_value(n, v) for v in values.tolist()]
                            for n, values in arrays.items()
                        },
                    }
                    for item, arrays in parts
                ],
            }
        )

    @extend_schema(
        responses={
            200: OpenApiResponse(OpenApiTypes.OBJECT, "the figures"),
            (200, "text/csv"): CSV_RESPONSE,
        }
    )
    @action(detail=True, renderer_classes=[JSONRenderer, CSVRenderer])
    def results(self, request, pk=None):
        """The run's figures (the command line's JSON); CSV: one ``key,value`` row each."""
        run = self.get_object()
        if run.status != RunStatus.SUCCEEDED:
            raise NotFound(f"the run has no results (it is {run.status})")
        if request.accepted_renderer.format == "csv":
            rows = [[key, value] for key, value in flatten(run.results).items()]
            return Response({"columns": ["key", "value"], "rows": rows})
        return Response(run.results)

    @extend_schema(responses={200: OpenApiResponse(SPEC_DOCUMENT, "the document simulated")})
    @action(detail=True)
    def spec(self, request, pk=None):
        """The vehicle-spec/1 document the run simulated (frozen when it was queued)."""
        return Response(self.get_object().spec)


def flatten(results: dict, prefix: str = "") -> dict:
    """``{"udds": {"mpge": 1}}`` -> ``{"udds.mpge": 1}`` (all and range results are nested)."""
    flat = {}
    for key, value in results.items():
        if isinstance(value, dict):
            flat.update(flatten(value, f"{prefix}{key}."))
        else:
            flat[f"{prefix}{key}"] = value
    return flat


# ---------------------------------------------------------------------------------------------
# Studies


class StudyViewSet(
    mixins.ListModelMixin,
    mixins.RetrieveModelMixin,
    mixins.DestroyModelMixin,
    viewsets.GenericViewSet,
):
    """Studies: POST answers 202 with the study's URL; it lists its runs and its progress."""

    queryset = Study.objects.prefetch_related("architectures")
    lookup_field = "uuid"
    lookup_url_kwarg = "pk"
    lookup_value_regex = UUID_PATTERN
    delete_own = True  # jobs and evidence: deleted by their creator or an owner
    query_filters = {"status": STATUS_FILTER, "name": Filter("name")}

    def get_serializer_class(self):
        if self.action == "create":
            return s.StudyCreateSerializer
        return s.StudyDetailSerializer if self.action == "retrieve" else s.StudySerializer

    def _accepted(self, study: Study) -> Response:
        study = Study.objects.get(pk=study.pk)
        location = s.api_path("study-detail", study.uuid)
        return Response(
            s.StudyDetailSerializer(study).data,
            status=status.HTTP_202_ACCEPTED,
            headers={"Location": location},
        )

    @extend_schema(
        request=s.StudyCreateSerializer,
        parameters=[IDEMPOTENCY_PARAMETER],
        responses={202: s.StudyDetailSerializer},
    )
    def create(self, request):
        """Queue one run per combination; 202 with ``Location: /api/v1/studies/<uuid>/``."""

        def submit() -> Study:
            serializer = s.StudyCreateSerializer(
                data=request.data, context=self.get_serializer_context()
            )
            serializer.is_valid(raise_exception=True)
            data = serializer.validated_data
            project = target_project_id(request, data["project"], related=data["architectures"])
            errors = access.check_same_project(project, {"architectures": data["architectures"]})
            if errors:
                raise ValidationError(errors)
            name = data.get("name") or f"API study {uuid.uuid4().hex[:8]}"
            if Study.objects.filter(project_id=project, name=name).exists():
                raise ValidationError({"name": ["a study with this name exists in the project"]})
            study = Study(
                project_id=project,
                name=name,
                description=data["description"],
                tests=list(dict.fromkeys(data["tests"])),
                strategies=list(dict.fromkeys(data["strategies"])),
                regen_options=list(dict.fromkeys(data["regen"])),
                created_by=request.user,
            )
            study.full_clean()
            study.save()
            study.architectures.set(data["architectures"])
            study_services.submit_study(study, user=request.user)
            return study

        return submit_once(request, "studies", submit, self._accepted)

    @extend_schema(
        responses={
            200: OpenApiResponse(OpenApiTypes.OBJECT, "runs with figures"),
            (200, "text/csv"): CSV_RESPONSE,
        }
    )
    @action(detail=True, renderer_classes=[JSONRenderer, CSVRenderer])
    def results(self, request, pk=None):
        """Every run of the study with its figures; CSV: one row per run."""
        study = self.get_object()
        runs = study.runs.select_related("architecture").order_by(
            "architecture__name", "test", "strategy", "regen"
        )
        rows = [
            {
                "run": str(run.pk),
                "architecture": run.architecture.name,
                "test": run.test,
                "strategy": run.strategy or run.architecture.strategy,
                "regen": run.architecture.regen if run.regen is None else run.regen,
                "status": run.status,
                "error": run.error,
                **flatten(run.results or {}),
            }
            for run in runs
        ]
        if request.accepted_renderer.format == "csv":
            columns = list(dict.fromkeys(key for row in rows for key in row))
            return Response(
                {"columns": columns, "rows": [[row.get(c, "") for c in columns] for row in rows]}
            )
        return Response({"study": str(study.uuid), "runs": rows})


# ---------------------------------------------------------------------------------------------
# Risk and trade-off


class RiskMatrixViewSet(viewsets.ModelViewSet):
    queryset = RiskMatrix.objects.prefetch_related("architectures")
    serializer_class = s.RiskMatrixSerializer
    query_filters = {"name": Filter("name")}

    @extend_schema(responses={200: s.RiskSummarySerializer})
    @action(detail=True)
    def summary(self, request, pk=None):
        """RPN = S x O x D per rating, totals per architecture, ranking, preferred."""
        summary = risk_summary(self.get_object())
        names = {a.pk: a.name for a in summary.architectures}
        ratings = RiskRating.objects.filter(risk_case__matrix=summary.matrix)
        return Response(
            {
                "matrix": summary.matrix.pk,
                "rpn": [
                    {
                        "risk_case": r.risk_case_id,
                        "architecture": r.architecture_id,
                        "severity": r.severity,
                        "occurrence": r.occurrence,
                        "detection": r.detection,
                        "rpn": r.rpn,
                    }
                    for r in ratings
                ],
                "totals": {str(a.pk): total for a, total in summary.totals.items()},
                "ranking": [
                    {
                        "architecture": r.architecture.pk,
                        "architecture_name": names[r.architecture.pk],
                        "total": r.total,
                        "rank": r.rank,
                    }
                    for r in summary.ranking
                ],
                "preferred": summary.preferred.pk if summary.preferred else None,
                "missing": [{"risk_case": c.pk, "architecture": a.pk} for c, a in summary.missing],
            }
        )


class RiskCaseViewSet(viewsets.ModelViewSet):
    queryset = RiskCase.objects.all()
    serializer_class = s.RiskCaseSerializer
    query_filters = {"matrix": Filter("matrix_id", int)}


class RiskRatingViewSet(viewsets.ModelViewSet):
    queryset = RiskRating.objects.all()
    serializer_class = s.RiskRatingSerializer
    query_filters = {
        "risk_case": Filter("risk_case_id", int),
        "architecture": Filter("architecture_id", int),
        "matrix": Filter("risk_case__matrix_id", int),
    }


class TradeOffMatrixViewSet(viewsets.ModelViewSet):
    queryset = TradeOffMatrix.objects.prefetch_related("architectures")
    serializer_class = s.TradeOffMatrixSerializer
    query_filters = {"name": Filter("name")}

    @extend_schema(responses={200: s.TradeOffSummarySerializer})
    @action(detail=True)
    def summary(self, request, pk=None):
        """Raw and normalised scores, weighted totals and ranking (null while one is missing)."""
        summary = trade_off_summary(self.get_object())
        names = {a.pk: a.name for a in summary.architectures}
        result = summary.result
        return Response(
            {
                "matrix": summary.matrix.pk,
                "raw": {
                    criterion: {str(a.pk): value for a, value in row.items()}
                    for criterion, row in summary.raw.items()
                },
                "normalised": {
                    criterion: {str(a.pk): value for a, value in row.items()}
                    for criterion, row in result.normalised.items()
                }
                if result
                else None,
                "totals": {str(a.pk): t for a, t in result.totals.items()} if result else None,
                "ranking": [
                    {
                        "architecture": r.architecture.pk,
                        "architecture_name": names[r.architecture.pk],
                        "total": r.total,
                        "rank": r.rank,
                    }
                    for r in (result.ranking if result else [])
                ],
                "best": result.best.pk if result and result.best else None,
                "missing": [{"criterion": c.pk, "architecture": a.pk} for c, a in summary.missing],
            }
        )


class TradeOffCriterionViewSet(viewsets.ModelViewSet):
    queryset = TradeOffCriterion.objects.all()
    serializer_class = s.TradeOffCriterionSerializer
    query_filters = {"matrix": Filter("matrix_id", int)}


class TradeOffScoreViewSet(viewsets.ModelViewSet):
    queryset = TradeOffScore.objects.all()
    serializer_class = s.TradeOffScoreSerializer
    query_filters = {
        "criterion": Filter("criterion_id", int),
        "architecture": Filter("architecture_id", int),
    }


ROUTES = [
    ("drive-units", DriveUnitViewSet, "driveunit"),
    ("bodies", VehicleBodyViewSet, "vehiclebody"),
    ("batteries", BatteryViewSet, "battery"),
    ("cycles", DriveCycleViewSet, "drivecycle"),
    ("architectures", ArchitectureViewSet, "architecture"),
    ("runs", RunViewSet, "run"),
    ("studies", StudyViewSet, "study"),
    ("risk-matrices", RiskMatrixViewSet, "riskmatrix"),
    ("risk-cases", RiskCaseViewSet, "riskcase"),
    ("risk-ratings", RiskRatingViewSet, "riskrating"),
    ("trade-off-matrices", TradeOffMatrixViewSet, "tradeoffmatrix"),
    ("trade-off-criteria", TradeOffCriterionViewSet, "tradeoffcriterion"),
    ("trade-off-scores", TradeOffScoreViewSet, "tradeoffscore"),
]

"""API of model validation, calibration and parameter sweeps (serializers and viewsets).

Logged drives are uploaded once (``/drive-logs/``) and referred to by id; a validation may also
carry the CSV itself. Validations, calibrations and sweeps are jobs: POST answers 202 with the
job's URL in ``Location`` and takes an Idempotency-Key, as runs and studies do. The work is in
tradestudy.analysis and tradestudy.sweeps.
"""

from __future__ import annotations

import uuid

from django.db import transaction
from drf_spectacular.types import OpenApiTypes
from drf_spectacular.utils import (
    OpenApiParameter,
    OpenApiResponse,
    extend_schema,
    extend_schema_field,
)
from rest_framework import mixins, parsers, serializers, status, viewsets
from rest_framework.decorators import action
from rest_framework.exceptions import NotFound, ValidationError
from rest_framework.renderers import JSONRenderer
from rest_framework.response import Response

from evstudy.api.filters import Filter
from evstudy.api.idempotency import submit_once
from evstudy.api.renderers import CSVRenderer
from evstudy.api.serializers import (
    ScopedModelSerializer,
    ScopedPrimaryKeyRelatedField,
    project_choice_field,
    target_project_id,
)
from evstudy.projects import access
from simcore.logdata import LogDataError, parse_log_csv
from tradestudy.calibration import services as calibration_services
from tradestudy.choices import TEST_CHOICES, RunStatus
from tradestudy.models import CalibrationJob, DriveLog, Sweep, ValidationRun
from tradestudy.sweeps import services as sweep_services
from tradestudy.validation import services as validation_services

from .serializers import (
    ARCHITECTURES_WITH_PARTS,
    LINKS_SCHEMA,
    StrategyField,
    api_path,
    runs_by_status,
    spec_strategy_field,
)
from .views import CSV_RESPONSE, IDEMPOTENCY_PARAMETER, STATUS_FILTER, UUID_PATTERN

MAX_LOG_BYTES = 20 * 1024 * 1024


def read_upload(upload, field: str = "file") -> str:
    """The text of an uploaded file (UTF-8, a BOM allowed); 400 naming ``field`` otherwise."""
    if upload.size > MAX_LOG_BYTES:
        raise ValidationError({field: [f"larger than {MAX_LOG_BYTES // 2**20} MiB"]})
    try:
        return upload.read().decode("utf-8-sig")
    except UnicodeDecodeError:
        raise ValidationError({field: ["must be UTF-8 text"]}) from None


def parse_log(text: str, name: str, field: str):
    if "\x00" in text:
        raise ValidationError({field: ["must not contain NUL characters"]})
    try:
        return parse_log_csv(text, name=name)
    except LogDataError as exc:
        raise ValidationError({field: [str(exc)]}) from None


# ---------------------------------------------------------------------------------------------
# Logged drives


class DriveLogSerializer(ScopedModelSerializer):
    links = serializers.SerializerMethodField()

    class Meta:
        model = DriveLog
        fields = [
            "id",
            "name",
            "project",
            "description",
            "architecture",
            "file_name",
            "samples",
            "duration_s",
            "signals",
            "uploaded_by",
            "created_at",
            "links",
        ]
        read_only_fields = fields

    @extend_schema_field(LINKS_SCHEMA)
    def get_links(self, obj) -> dict:
        data = api_path("drivelog-data", obj.pk)
        return {
            "self": api_path("drivelog-detail", obj.pk),
            "data": data,
            "data_csv": f"{data}?format=csv",
        }


class DriveLogCreateSerializer(serializers.Serializer):
    name = serializers.CharField(max_length=200)
    project = project_choice_field()
    description = serializers.CharField(required=False, allow_blank=True, default="")
    architecture = ScopedPrimaryKeyRelatedField(
        queryset=ARCHITECTURES_WITH_PARTS, required=False, allow_null=True, default=None
    )
    csv = serializers.CharField(
        trim_whitespace=False,
        help_text="logged-drive CSV: time_s, speed_mps|speed_kph|speed_mph, and any of "
        "motor_torque_front_nm, motor_torque_rear_nm, motor_torque_nm, battery_current_a, "
        "battery_voltage_v, soc; optional grade",
    )


class DriveLogUploadSerializer(serializers.Serializer):
    name = serializers.CharField(max_length=200)
    project = project_choice_field()
    description = serializers.CharField(required=False, allow_blank=True, default="")
    architecture = ScopedPrimaryKeyRelatedField(
        queryset=ARCHITECTURES_WITH_PARTS, required=False, allow_null=True, default=None
    )
    file = serializers.FileField(help_text="logged-drive CSV (see the JSON form's csv)")


class DriveLogViewSet(
    mixins.ListModelMixin,
    mixins.RetrieveModelMixin,
    mixins.DestroyModelMixin,
    viewsets.GenericViewSet,
):
    """Logged drives for validation and calibration; the list leaves the samples out."""

    queryset = DriveLog.objects.defer("data")
    serializer_class = DriveLogSerializer
    delete_own = True  # evidence: deleted by its uploader or an owner
    query_filters = {"architecture": Filter("architecture_id", int), "name": Filter("name")}

    def get_serializer_class(self):
        if self.action == "create":
            return DriveLogCreateSerializer
        return DriveLogUploadSerializer if self.action == "upload" else DriveLogSerializer

    def _created(self, data: dict, text: str, file_name: str = "") -> Response:
        architecture = data["architecture"]
        related = [architecture] if architecture is not None else []
        project = target_project_id(self.request, data["project"], related=related)
        errors = access.check_same_project(project, {"architecture": architecture})
        if errors:
            raise ValidationError(errors)
        log = parse_log(text, data["name"], "file" if file_name else "csv")
        row = validation_services.store_drive_log(
            log,
            project=project,
            architecture=architecture,
            description=data["description"],
            file_name=file_name,
            user=self.request.user,
        )
        return Response(
            DriveLogSerializer(row).data,
            status=status.HTTP_201_CREATED,
            headers={"Location": api_path("drivelog-detail", row.pk)},
        )

    @extend_schema(request=DriveLogCreateSerializer, responses={201: DriveLogSerializer})
    def create(self, request):
        """Store a logged drive given as CSV text; a rejected file names the line."""
        serializer = DriveLogCreateSerializer(
            data=request.data, context=self.get_serializer_context()
        )
        serializer.is_valid(raise_exception=True)
        return self._created(serializer.validated_data, serializer.validated_data["csv"])

    @extend_schema(
        request={"multipart/form-data": DriveLogUploadSerializer},
        responses={201: DriveLogSerializer},
    )
    @action(detail=False, methods=["post"], parser_classes=[parsers.MultiPartParser])
    def upload(self, request):
        """Upload a logged-drive CSV file; a rejected file names the line."""
        serializer = DriveLogUploadSerializer(
            data=request.data, context=self.get_serializer_context()
        )
        serializer.is_valid(raise_exception=True)
        upload = serializer.validated_data["file"]
        return self._created(
            serializer.validated_data, read_upload(upload), upload.name or "log.csv"
        )

    @extend_schema(
        responses={
            200: OpenApiResponse(OpenApiTypes.OBJECT, "name -> samples"),
            (200, "text/csv"): CSV_RESPONSE,
        }
    )
    @action(detail=True, renderer_classes=[JSONRenderer, CSVRenderer])
    def data(self, request, pk=None):
        """Every sample of the log (time_s, speed_mps, grade, the signals); CSV with ?format=csv."""
        log = self.get_object().logged_drive()
        arrays = {
            "time_s": log.time_s,
            "speed_mps": log.speed_mps,
            "grade": log.grade,
            **log.signals,
        }
        if request.accepted_renderer.format == "csv":
            columns = list(arrays)
            rows = [
                [validation_services.shown_value(c, float(arrays[c][k])) for c in columns]
                for k in range(log.time_s.size)
            ]
            return Response({"columns": columns, "rows": rows})
        return Response(
            {
                name: [validation_services.shown_value(name, float(v)) for v in values]
                for name, values in arrays.items()
            }
        )


# ---------------------------------------------------------------------------------------------
# Validation


class ValidationCreateSerializer(serializers.Serializer):
    architecture = ScopedPrimaryKeyRelatedField(queryset=ARCHITECTURES_WITH_PARTS)
    log = ScopedPrimaryKeyRelatedField(
        queryset=DriveLog.objects.all(),
        required=False,
        allow_null=True,
        default=None,
        help_text="a stored logged drive; or give csv (or, multipart, file)",
    )
    csv = serializers.CharField(
        required=False, trim_whitespace=False, help_text="logged-drive CSV text (stored as a log)"
    )
    name = serializers.CharField(
        max_length=200, required=False, help_text="name of the log made from csv or file"
    )
    strategy = StrategyField(required=False, allow_blank=True, default="")
    regen = serializers.BooleanField(required=False, allow_null=True, default=None)
    resample_s = serializers.FloatField(
        required=False,
        allow_null=True,
        default=None,
        min_value=1e-6,
        help_text="run on a uniform step of this many s (blank: the log's own time base)",
    )


class ValidationUploadSerializer(ValidationCreateSerializer):
    file = serializers.FileField(required=False, help_text="logged-drive CSV file")


class ValidationSerializer(ScopedModelSerializer):
    architecture_name = serializers.CharField(source="architecture.name", read_only=True)
    log_name = serializers.CharField(source="log.name", read_only=True)
    nccp_min = serializers.SerializerMethodField()
    correlation_coefficient_min = serializers.SerializerMethodField()
    signals = serializers.SerializerMethodField()
    links = serializers.SerializerMethodField()

    class Meta:
        model = ValidationRun
        fields = [
            "id",
            "architecture",
            "architecture_name",
            "log",
            "log_name",
            "strategy",
            "regen",
            "resample_s",
            "status",
            "progress",
            "error",
            "nccp_min",
            "correlation_coefficient_min",
            "signals",
            "results",
            "created_at",
            "started_at",
            "finished_at",
            "wall_time_s",
            "simcore_version",
            "attempts",
            "links",
        ]
        read_only_fields = fields

    def get_nccp_min(self, obj) -> float | None:
        return obj.figures.get("nccp_min")

    def get_correlation_coefficient_min(self, obj) -> float | None:
        return obj.figures.get("correlation_coefficient_min")

    @extend_schema_field(
        {
            "type": "object",
            "description": "signal -> unit, nccp, correlation_coefficient, mean_error, "
            "rms_error, max_abs_error",
            "additionalProperties": {"type": "object", "additionalProperties": True},
        }
    )
    def get_signals(self, obj) -> dict:
        return obj.figures.get("signals") or {}

    @extend_schema_field(LINKS_SCHEMA)
    def get_links(self, obj) -> dict:
        overlays = api_path("validation-overlays", obj.pk)
        return {
            "self": api_path("validation-detail", obj.pk),
            "overlays": overlays,
            "overlays_csv": f"{overlays}?format=csv",
            "log": api_path("drivelog-detail", obj.log_id),
            "architecture": api_path("architecture-detail", obj.architecture_id),
        }


class OverlaySignalSerializer(serializers.Serializer):
    unit = serializers.CharField()
    logged = serializers.ListField(child=serializers.FloatField())
    simulated = serializers.ListField(child=serializers.FloatField())


class OverlaysSerializer(serializers.Serializer):
    validation = serializers.UUIDField()
    samples = serializers.IntegerField()
    time_s = serializers.ListField(child=serializers.FloatField())
    signals = serializers.DictField(child=OverlaySignalSerializer())


class JobViewSet(
    mixins.ListModelMixin,
    mixins.RetrieveModelMixin,
    mixins.DestroyModelMixin,
    viewsets.GenericViewSet,
):
    lookup_value_regex = UUID_PATTERN
    delete_own = True  # jobs and evidence: deleted by their creator or an owner
    endpoint = ""
    detail_name = ""

    def _accepted(self, job) -> Response:
        job = type(job).objects.get(pk=job.pk)
        return Response(
            self.serializer_class(job).data,
            status=status.HTTP_202_ACCEPTED,
            headers={"Location": api_path(self.detail_name, job.pk)},
        )


class ValidationViewSet(JobViewSet):
    """Model validation on a logged drive: POST answers 202 with the job's URL."""

    queryset = ValidationRun.objects.select_related("architecture", "log").defer("overlays")
    serializer_class = ValidationSerializer
    query_filters = {
        "status": STATUS_FILTER,
        "architecture": Filter("architecture_id", int),
        "log": Filter("log_id", int),
    }
    endpoint, detail_name = "validations", "validation-detail"
    parser_classes = [parsers.JSONParser, parsers.MultiPartParser]

    def get_serializer_class(self):
        return ValidationUploadSerializer if self.action == "create" else ValidationSerializer

    @extend_schema(
        request={
            "application/json": ValidationCreateSerializer,
            "multipart/form-data": ValidationUploadSerializer,
        },
        parameters=[IDEMPOTENCY_PARAMETER],
        responses={202: ValidationSerializer},
    )
    def create(self, request):
        """Queue a validation of an architecture on a logged drive (a stored log's id, or the
        CSV as text or as a file); 202 with ``Location: /api/v1/validations/<uuid>/``."""

        def submit() -> ValidationRun:
            serializer = ValidationUploadSerializer(
                data=request.data, context=self.get_serializer_context()
            )
            serializer.is_valid(raise_exception=True)
            data = serializer.validated_data
            given = [key for key in ("log", "csv", "file") if data.get(key) is not None]
            if len(given) != 1:
                raise ValidationError({"log": ["give one of log (an id), csv or file"]})
            access.require_object(request.user, data["architecture"], what="validating it")
            log = data["log"]
            project = access.project_id_of(data["architecture"])
            errors = access.check_same_project(project, {"log": log})
            if errors:
                raise ValidationError(errors)
            if log is None:
                upload = data.get("file")
                text = read_upload(upload) if upload is not None else data["csv"]
                field = "file" if upload is not None else "csv"
                name = data.get("name") or (upload.name if upload is not None else "") or "log"
                log = validation_services.store_drive_log(
                    parse_log(text, name, field),
                    architecture=data["architecture"],
                    file_name=upload.name if upload is not None else "",
                    user=request.user,
                )
            return validation_services.submit_validation(
                data["architecture"],
                log,
                data["strategy"],
                data["regen"],
                data["resample_s"],
                user=request.user,
            )

        return submit_once(request, self.endpoint, submit, self._accepted)

    @extend_schema(responses={200: OverlaysSerializer, (200, "text/csv"): CSV_RESPONSE})
    @action(detail=True, renderer_classes=[JSONRenderer, CSVRenderer])
    def overlays(self, request, pk=None):
        """Logged and simulated signals at the log's samples; CSV with ?format=csv."""
        job = ValidationRun.objects.get(pk=self.get_object().pk)
        if job.status != RunStatus.SUCCEEDED:
            raise NotFound(f"the validation has no overlays (it is {job.status})")
        if request.accepted_renderer.format == "csv":
            columns, rows = validation_services.overlay_table(job)
            return Response(
                {"columns": columns, "rows": rows},
                headers={"Content-Disposition": f'attachment; filename="validation-{job.pk}.csv"'},
            )
        arrays = job.overlay_arrays()
        signals = job.figures.get("signals") or {}
        return Response(
            {
                "validation": str(job.pk),
                "samples": len(arrays["time_s"]),
                "time_s": arrays["time_s"].tolist(),
                "signals": {
                    name: {
                        "unit": (signals.get(name) or {}).get("unit", ""),
                        "logged": [
                            validation_services.shown_value(name, float(v))
                            for v in arrays[f"{name}.logged"]
                        ],
                        "simulated": [
                            validation_services.shown_value(name, float(v))
                            for v in arrays[f"{name}.simulated"]
                        ],
                    }
                    for name in signals
                },
            }
        )


# ---------------------------------------------------------------------------------------------
# Calibration

TARGETS_SCHEMA = {
    "type": "array",
    "minItems": 1,
    "items": {
        "type": "object",
        "description": 'a stored log: {"log": 3, "signals": ["battery_current_a"], "sigma": '
        '{"battery_current_a": 2.0}}; or a measured result: {"test": "udds", "metric": '
        '"energy_kwh_per_100mi", "value": 23.1, "sigma": 0.2}',
        "additionalProperties": True,
    },
}
BOUNDS_SCHEMA = {
    "type": "object",
    "nullable": True,
    "description": 'path -> [lower, upper], e.g. {"body.drag_coefficient": [0.2, 0.4]}',
    "additionalProperties": {
        "type": "array",
        "items": {"type": "number"},
        "minItems": 2,
        "maxItems": 2,
    },
}


@extend_schema_field(TARGETS_SCHEMA)
class TargetsField(serializers.JSONField):
    pass


@extend_schema_field(BOUNDS_SCHEMA)
class BoundsField(serializers.JSONField):
    pass


class CalibrationCreateSerializer(serializers.Serializer):
    architecture = ScopedPrimaryKeyRelatedField(queryset=ARCHITECTURES_WITH_PARTS)
    parameters = serializers.ListField(
        child=serializers.CharField(max_length=200),
        allow_empty=False,
        help_text="whitelisted dotted paths, e.g. body.drag_coefficient, "
        "drive_units[rear].loss_model.kc",
    )
    targets = TargetsField()
    bounds = BoundsField(required=False, allow_null=True, default=None)
    strategy = StrategyField(required=False, allow_blank=True, default="")
    regen = serializers.BooleanField(required=False, allow_null=True, default=None)
    max_nfev = serializers.IntegerField(
        required=False, default=60, min_value=1, max_value=calibration_services.MAX_NFEV_LIMIT
    )
    name = serializers.CharField(
        max_length=200,
        required=False,
        default="",
        allow_blank=True,
        help_text="name of the calibrated architecture; blank: '<name> (calibrated <date>)'",
    )


class CalibrationSerializer(ScopedModelSerializer):
    architecture_name = serializers.CharField(source="architecture.name", read_only=True)
    fitted = serializers.SerializerMethodField()
    sigma = serializers.SerializerMethodField()
    links = serializers.SerializerMethodField()

    class Meta:
        model = CalibrationJob
        fields = [
            "id",
            "architecture",
            "architecture_name",
            "parameters",
            "targets",
            "bounds",
            "strategy",
            "regen",
            "max_nfev",
            "name",
            "status",
            "progress",
            "error",
            "fitted",
            "sigma",
            "results",
            "calibrated_architecture",
            "created_at",
            "started_at",
            "finished_at",
            "wall_time_s",
            "simcore_version",
            "attempts",
            "links",
        ]
        read_only_fields = fields

    @extend_schema_field({"type": "object", "additionalProperties": {"type": "number"}})
    def get_fitted(self, obj) -> dict:
        return (obj.results or {}).get("fitted") or {}

    @extend_schema_field(
        {"type": "object", "additionalProperties": {"type": "number", "nullable": True}}
    )
    def get_sigma(self, obj) -> dict:
        return (obj.results or {}).get("sigma") or {}

    @extend_schema_field(LINKS_SCHEMA)
    def get_links(self, obj) -> dict:
        results = api_path("calibration-results", obj.pk)
        links = {
            "self": api_path("calibration-detail", obj.pk),
            "results": results,
            "results_csv": f"{results}?format=csv",
            "architecture": api_path("architecture-detail", obj.architecture_id),
        }
        if obj.calibrated_architecture_id:
            links["calibrated_architecture"] = api_path(
                "architecture-detail", obj.calibrated_architecture_id
            )
            links["calibrated_spec"] = api_path("architecture-spec", obj.calibrated_architecture_id)
        return links


class CalibrationViewSet(JobViewSet):
    """Calibration of spec parameters: POST answers 202; on success the fit is a new
    architecture (``calibrated_architecture``), the original untouched."""

    queryset = CalibrationJob.objects.select_related("architecture")
    serializer_class = CalibrationSerializer
    query_filters = {"status": STATUS_FILTER, "architecture": Filter("architecture_id", int)}
    endpoint, detail_name = "calibrations", "calibration-detail"

    def get_serializer_class(self):
        return CalibrationCreateSerializer if self.action == "create" else CalibrationSerializer

    @extend_schema(
        request=CalibrationCreateSerializer,
        parameters=[IDEMPOTENCY_PARAMETER],
        responses={202: CalibrationSerializer},
    )
    def create(self, request):
        """Queue a calibration; 202 with ``Location: /api/v1/calibrations/<uuid>/``. A path
        that is not whitelisted, a bad bound or target answers 400 naming the field."""

        def submit() -> CalibrationJob:
            serializer = CalibrationCreateSerializer(
                data=request.data, context=self.get_serializer_context()
            )
            serializer.is_valid(raise_exception=True)
            data = serializer.validated_data
            access.require_object(request.user, data["architecture"], what="calibrating it")
            return calibration_services.submit_calibration(
                data["architecture"],
                data["parameters"],
                data["targets"],
                data["bounds"],
                data["strategy"],
                data["regen"],
                max_nfev=data["max_nfev"],
                name=data["name"],
                user=request.user,
            )

        return submit_once(request, self.endpoint, submit, self._accepted)

    @extend_schema(
        responses={
            200: OpenApiResponse(OpenApiTypes.OBJECT, "the fit (simcore CalibrationResult)"),
            (200, "text/csv"): CSV_RESPONSE,
        }
    )
    @action(detail=True, renderer_classes=[JSONRenderer, CSVRenderer])
    def results(self, request, pk=None):
        """The fit: fitted values, 1-sigma uncertainty, correlation, cost and each target before
        and after; CSV: one row per parameter."""
        job = self.get_object()
        if job.status != RunStatus.SUCCEEDED:
            raise NotFound(f"the calibration has no results (it is {job.status})")
        results = job.results
        if request.accepted_renderer.format == "csv":
            columns = ["parameter", "initial", "fitted", "sigma", "at_bound"]
            rows = [
                [
                    p,
                    results["initial"][p],
                    results["fitted"][p],
                    results["sigma"][p],
                    results["at_bound"][p],
                ]
                for p in results["parameters"]
            ]
            return Response({"columns": columns, "rows": rows})
        return Response(results)


# ---------------------------------------------------------------------------------------------
# Sweeps

PARAMETERS_SCHEMA = {
    "type": "array",
    "minItems": 1,
    "maxItems": 2,
    "items": {
        "type": "object",
        "required": ["path"],
        "properties": {
            "path": {"type": "string", "example": "body.mass_kg"},
            "values": {"type": "array", "items": {"type": "number"}},
            "start": {"type": "number"},
            "stop": {"type": "number"},
            "num": {"type": "integer", "minimum": 1},
        },
    },
}
OBJECTIVES_SCHEMA = {
    "type": "array",
    "nullable": True,
    "items": {"type": "array", "items": {"type": "string"}, "minItems": 2, "maxItems": 2},
    "example": [["range_adjusted_mi", "max"], ["ivm60_s", "min"]],
}


@extend_schema_field(PARAMETERS_SCHEMA)
class SweepParametersField(serializers.JSONField):
    pass


@extend_schema_field(OBJECTIVES_SCHEMA)
class ObjectivesField(serializers.JSONField):
    pass


class SweepCreateSerializer(serializers.Serializer):
    name = serializers.CharField(max_length=200, required=False)
    description = serializers.CharField(required=False, allow_blank=True, default="")
    architecture = ScopedPrimaryKeyRelatedField(queryset=ARCHITECTURES_WITH_PARTS)
    parameters = SweepParametersField(
        help_text='one or two: {"path": "body.mass_kg", "start": 2300, "stop": 3300, "num": 11} '
        'or {"path": "drive_units[rear].gear_ratio", "values": [9, 10, 11]}'
    )
    tests = serializers.ListField(
        child=serializers.ChoiceField(choices=TEST_CHOICES), allow_empty=False
    )
    strategy = StrategyField(required=False, allow_blank=True, default="")
    regen = serializers.BooleanField(required=False, allow_null=True, default=None)
    objectives = ObjectivesField(required=False, allow_null=True, default=None)

    def validate_name(self, value):
        if Sweep.objects.filter(name=value).exists():
            raise serializers.ValidationError("a sweep with this name already exists")
        return value


class SweepSerializer(ScopedModelSerializer):
    id = serializers.UUIDField(source="uuid", read_only=True)
    strategy = spec_strategy_field()
    architecture_name = serializers.CharField(source="architecture.name", read_only=True)
    runs_by_status = serializers.SerializerMethodField()
    wall_time_s = serializers.FloatField(read_only=True, allow_null=True)
    links = serializers.SerializerMethodField()

    class Meta:
        model = Sweep
        fields = [
            "id",
            "name",
            "description",
            "architecture",
            "architecture_name",
            "parameters",
            "tests",
            "strategy",
            "regen",
            "objectives",
            "status",
            "progress",
            "points",
            "runs_by_status",
            "simcore_version",
            "created_at",
            "submitted_at",
            "started_at",
            "finished_at",
            "wall_time_s",
            "links",
        ]
        read_only_fields = fields

    @extend_schema_field({"type": "object", "additionalProperties": {"type": "integer"}})
    def get_runs_by_status(self, obj) -> dict:
        return runs_by_status(obj.runs)

    @extend_schema_field(LINKS_SCHEMA)
    def get_links(self, obj) -> dict:
        results = api_path("sweep-results", obj.uuid)
        return {
            "self": api_path("sweep-detail", obj.uuid),
            "runs": f"{api_path('run-list')}?sweep={obj.uuid}",
            "results": results,
            "results_csv": f"{results}?format=csv",
            "submit": api_path("sweep-submit", obj.uuid),
            "architecture": api_path("architecture-detail", obj.architecture_id),
        }


class SweepPointSerializer(serializers.Serializer):
    index = serializers.IntegerField()
    values = serializers.DictField(child=serializers.FloatField())
    status = serializers.CharField()
    error = serializers.CharField()
    pareto = serializers.BooleanField()
    runs = serializers.ListField(child=serializers.UUIDField())
    results = serializers.DictField(help_text="test -> figures")


class SweepResultsSerializer(serializers.Serializer):
    sweep = serializers.UUIDField()
    parameters = serializers.ListField(child=serializers.DictField())
    objectives = serializers.ListField(
        child=serializers.ListField(child=serializers.CharField()), allow_null=True
    )
    front = serializers.ListField(child=serializers.IntegerField(), help_text="point indices")
    points = SweepPointSerializer(many=True)


OBJECTIVES_PARAMETER = OpenApiParameter(
    "objectives",
    OpenApiTypes.STR,
    description="the front's figures instead of the sweep's, e.g. "
    "ivm60_s:min,range_adjusted_mi:max (a figure may name its test: udds.mpge:max)",
)


class SweepViewSet(
    mixins.ListModelMixin,
    mixins.RetrieveModelMixin,
    mixins.DestroyModelMixin,
    viewsets.GenericViewSet,
):
    """Parameter sweeps: POST defines and queues one; 202 with its URL, progress is the share
    of points finished."""

    queryset = Sweep.objects.select_related("architecture")
    serializer_class = SweepSerializer
    lookup_field = "uuid"
    lookup_url_kwarg = "pk"
    lookup_value_regex = UUID_PATTERN
    delete_own = True  # jobs and evidence: deleted by their creator or an owner
    query_filters = {
        "status": STATUS_FILTER,
        "name": Filter("name"),
        "architecture": Filter("architecture_id", int),
    }

    def get_serializer_class(self):
        return SweepCreateSerializer if self.action == "create" else SweepSerializer

    def _accepted(self, sweep: Sweep) -> Response:
        sweep = Sweep.objects.get(pk=sweep.pk)
        return Response(
            SweepSerializer(sweep).data,
            status=status.HTTP_202_ACCEPTED,
            headers={"Location": api_path("sweep-detail", sweep.uuid)},
        )

    @extend_schema(
        request=SweepCreateSerializer,
        parameters=[IDEMPOTENCY_PARAMETER],
        responses={202: SweepSerializer},
    )
    def create(self, request):
        """Define a sweep and queue a run per point and test; 202 with
        ``Location: /api/v1/sweeps/<uuid>/``."""

        def submit() -> Sweep:
            serializer = SweepCreateSerializer(
                data=request.data, context=self.get_serializer_context()
            )
            serializer.is_valid(raise_exception=True)
            data = serializer.validated_data
            access.require_object(request.user, data["architecture"], what="sweeping it")
            sweep = sweep_services.define_sweep(
                data["architecture"],
                data["parameters"],
                data["tests"],
                name=data.get("name") or f"API sweep {uuid.uuid4().hex[:8]}",
                strategy=data["strategy"],
                regen=data["regen"],
                objectives=data["objectives"],
                description=data["description"],
                user=request.user,
            )
            sweep_services.submit_sweep(sweep, user=request.user)
            return sweep

        return submit_once(request, "sweeps", submit, self._accepted)

    @extend_schema(request=None, responses={202: SweepSerializer})
    @action(detail=True, methods=["post"])
    def submit(self, request, pk=None):
        """Queue the runs of a sweep defined but never submitted (a shipped example)."""
        sweep = self.get_object()
        with transaction.atomic():
            locked = Sweep.objects.select_for_update().get(pk=sweep.pk)
            if locked.submitted_at is not None or locked.runs.exists():
                raise ValidationError({"detail": "this sweep was submitted already"})
            sweep_services.submit_sweep(locked, user=request.user)
        return self._accepted(sweep)

    @extend_schema(
        parameters=[OBJECTIVES_PARAMETER],
        responses={200: SweepResultsSerializer, (200, "text/csv"): CSV_RESPONSE},
    )
    @action(detail=True, renderer_classes=[JSONRenderer, CSVRenderer])
    def results(self, request, pk=None):
        """One row per point: the swept values, status, every figure, and whether it is on the
        Pareto front of the objectives; CSV with ?format=csv."""
        sweep = self.get_object()
        raw = request.query_params.get("objectives")
        objectives = sweep_services.parse_objectives_param(raw) if raw else sweep.objectives
        table = sweep_services.sweep_table(sweep, objectives)
        if request.accepted_renderer.format == "csv":
            return Response(
                {"columns": table["columns"], "rows": table["rows"]},
                headers={"Content-Disposition": f'attachment; filename="sweep-{sweep.uuid}.csv"'},
            )
        front = set(table["front"])
        return Response(
            {
                "sweep": str(sweep.uuid),
                "parameters": sweep.parameters,
                "objectives": objectives,
                "front": table["front"],
                "points": [{**p, "pareto": p["index"] in front} for p in table["points"]],
            }
        )


ROUTES = [
    ("drive-logs", DriveLogViewSet, "drivelog"),
    ("validations", ValidationViewSet, "validation"),
    ("calibrations", CalibrationViewSet, "calibration"),
    ("sweeps", SweepViewSet, "sweep"),
]

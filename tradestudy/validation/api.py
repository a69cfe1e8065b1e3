"""The validation API: logged drives, validations and their overlays."""

from __future__ import annotations

from drf_spectacular.types import OpenApiTypes
from drf_spectacular.utils import (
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
from evstudy.uploads import api_text
from tradestudy.api.common import (
    ARCHITECTURES_WITH_PARTS,
    CSV_RESPONSE,
    IDEMPOTENCY_PARAMETER,
    LINKS_SCHEMA,
    STATUS_FILTER,
    JobViewSet,
    StrategyField,
    api_path,
    parse_log,
)
from tradestudy.choices import RunStatus
from tradestudy.models import DriveLog, ValidationRun
from tradestudy.validation import services as validation_services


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
        return self._created(serializer.validated_data, api_text(upload), upload.name or "log.csv")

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
        min_value=validation_services.MIN_RESAMPLE_S,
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
                text = api_text(upload) if upload is not None else data["csv"]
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


ROUTES = [
    ("drive-logs", DriveLogViewSet, "drivelog"),
    ("validations", ValidationViewSet, "validation"),
]

"""The calibration API: queue a fit of spec parameters, read the fit."""

from __future__ import annotations

from drf_spectacular.types import OpenApiTypes
from drf_spectacular.utils import (
    OpenApiResponse,
    extend_schema,
    extend_schema_field,
)
from rest_framework import serializers
from rest_framework.decorators import action
from rest_framework.exceptions import NotFound
from rest_framework.renderers import JSONRenderer
from rest_framework.response import Response

from evstudy.api.filters import Filter
from evstudy.api.idempotency import submit_once
from evstudy.api.renderers import CSVRenderer
from evstudy.api.serializers import (
    ScopedModelSerializer,
    ScopedPrimaryKeyRelatedField,
)
from evstudy.projects import access
from tradestudy.api.common import (
    ARCHITECTURES_WITH_PARTS,
    CSV_RESPONSE,
    IDEMPOTENCY_PARAMETER,
    LINKS_SCHEMA,
    STATUS_FILTER,
    JobViewSet,
    StrategyField,
    api_path,
)
from tradestudy.calibration import services as calibration_services
from tradestudy.choices import RunStatus
from tradestudy.models import CalibrationJob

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


ROUTES = [
    ("calibrations", CalibrationViewSet, "calibration"),
]

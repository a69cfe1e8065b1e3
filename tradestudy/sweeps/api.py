"""The sweeps API: define and queue a sweep, read its table and Pareto front."""

from __future__ import annotations

import uuid

from django.core.exceptions import ValidationError as DjangoValidationError
from drf_spectacular.types import OpenApiTypes
from drf_spectacular.utils import (
    OpenApiParameter,
    extend_schema,
    extend_schema_field,
)
from rest_framework import mixins, serializers, status, viewsets
from rest_framework.decorators import action
from rest_framework.exceptions import ValidationError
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
    UUID_PATTERN,
    StrategyField,
    api_path,
    runs_by_status,
    spec_strategy_field,
)
from tradestudy.choices import TEST_CHOICES
from tradestudy.models import Sweep
from tradestudy.sweeps import services as sweep_services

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
        try:
            sweep_services.submit_defined(sweep, user=request.user)
        except DjangoValidationError as exc:
            raise ValidationError({"detail": exc.messages[0]}) from None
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
    ("sweeps", SweepViewSet, "sweep"),
]

"""The runs API: queue a run, read its figures and its time series."""

from __future__ import annotations

import uuid

from drf_spectacular.types import OpenApiTypes
from drf_spectacular.utils import (
    OpenApiParameter,
    OpenApiResponse,
    extend_schema,
    extend_schema_field,
)
from rest_framework import mixins, serializers, status, viewsets
from rest_framework.decorators import action
from rest_framework.exceptions import NotFound, ValidationError
from rest_framework.renderers import JSONRenderer
from rest_framework.response import Response

from evstudy.api.filters import Filter
from evstudy.api.idempotency import submit_once
from evstudy.api.renderers import CSVRenderer
from evstudy.api.serializers import (
    BuiltOnceFieldsMixin,
    ScopedModelSerializer,
    ScopedPrimaryKeyRelatedField,
)
from evstudy.projects import access
from simcore.strategies import STRATEGIES
from tradestudy.api.common import (
    ARCHITECTURES_WITH_PARTS,
    CSV_RESPONSE,
    IDEMPOTENCY_PARAMETER,
    LINKS_SCHEMA,
    SPEC_DOCUMENT,
    STATUS_FILTER,
    UUID_PATTERN,
    StrategyField,
    api_path,
    spec_strategy_field,
    strategy_error,
)
from tradestudy.choices import (
    CYCLE_TEST,
    RUN_TEST_CHOICES,
    RunStatus,
)
from tradestudy.jobs import runs as run_jobs
from tradestudy.models import (
    DriveCycle,
    Run,
    RunSeries,
)


def run_links(run: Run) -> dict[str, str]:
    # The actions' URLs are the run's URL and their url_path (a test holds them to reverse()):
    # a read of a run under load is cheaper without five more reverse() calls.
    own = api_path("run-detail", run.pk)
    return {
        "self": own,
        "results": f"{own}results/",
        "results_csv": f"{own}results/?format=csv",
        "series": f"{own}series/",
        "series_csv": f"{own}series/?format=csv",
        "spec": f"{own}spec/",
        "architecture": api_path("architecture-detail", run.architecture_id),
    }


class RunCreateSerializer(serializers.Serializer):
    architecture = ScopedPrimaryKeyRelatedField(queryset=ARCHITECTURES_WITH_PARTS)
    test = serializers.ChoiceField(
        choices=RUN_TEST_CHOICES, help_text="a shipped test, or cycle (then give cycle)"
    )
    cycle = ScopedPrimaryKeyRelatedField(
        queryset=DriveCycle.objects.all(),
        required=False,
        allow_null=True,
        default=None,
        help_text="the library cycle (built-in or uploaded) a test 'cycle' run simulates",
    )
    strategy = StrategyField(required=False, allow_blank=True, default="")
    regen = serializers.BooleanField(required=False, allow_null=True, default=None)

    def validate(self, attrs):
        if (attrs["test"] == CYCLE_TEST) != (attrs["cycle"] is not None):
            raise serializers.ValidationError(
                {"cycle": ["give a cycle with test 'cycle', and only then"]}
            )
        if attrs["strategy"]:
            problem = strategy_error(attrs["strategy"], attrs["test"])
            if problem:
                raise serializers.ValidationError({"strategy": [problem]})
        return attrs


class RunSerializer(BuiltOnceFieldsMixin, ScopedModelSerializer):
    # Declared with allow_null (a run outside a study has none) and a strategy that may be blank.
    study = serializers.SlugRelatedField(slug_field="uuid", read_only=True, allow_null=True)
    strategy = spec_strategy_field()
    architecture_name = serializers.CharField(source="architecture.name", read_only=True)
    links = serializers.SerializerMethodField()

    class Meta:
        model = Run
        fields = [
            "id",
            "study",
            "architecture",
            "architecture_name",
            "test",
            "cycle",
            "strategy",
            "regen",
            "status",
            "progress",
            "error",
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

    @extend_schema_field(LINKS_SCHEMA)
    def get_links(self, obj) -> dict:
        return run_links(obj)


class RunSummarySerializer(RunSerializer):
    class Meta(RunSerializer.Meta):
        fields = [
            "id",
            "architecture",
            "architecture_name",
            "test",
            "strategy",
            "regen",
            "status",
            "progress",
            "error",
            "links",
        ]
        read_only_fields = fields


class SeriesPartSerializer(serializers.Serializer):
    part = serializers.CharField()
    samples = serializers.IntegerField()
    series = serializers.DictField(
        child=serializers.ListField(child=serializers.FloatField()),
        help_text="name -> values; per-step series have samples - 1 values",
    )


class RunSeriesSerializer(serializers.Serializer):
    run = serializers.UUIDField()
    parts = SeriesPartSerializer(many=True)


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
    serializer_class = RunSerializer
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
        return RunCreateSerializer if self.action == "create" else RunSerializer

    def _accepted(self, run: Run) -> Response:
        location = api_path("run-detail", run.pk)
        return Response(
            RunSerializer(run).data,
            status=status.HTTP_202_ACCEPTED,
            headers={"Location": location},
        )

    @extend_schema(
        request=RunCreateSerializer,
        parameters=[IDEMPOTENCY_PARAMETER],
        responses={202: RunSerializer},
    )
    def create(self, request):
        """Queue a run; 202 with ``Location: /api/v1/runs/<uuid>/``."""

        def submit() -> Run:
            serializer = RunCreateSerializer(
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
        responses={200: RunSeriesSerializer, (200, "text/csv"): CSV_RESPONSE},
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


ROUTES = [
    ("runs", RunViewSet, "run"),
]

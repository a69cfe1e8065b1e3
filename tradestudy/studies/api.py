"""The studies API: a study's runs queued in one request, its progress and figures."""

from __future__ import annotations

import uuid

from django.core.exceptions import NON_FIELD_ERRORS
from drf_spectacular.types import OpenApiTypes
from drf_spectacular.utils import (
    OpenApiResponse,
    extend_schema,
    extend_schema_field,
)
from rest_framework import mixins, serializers, status, viewsets
from rest_framework.decorators import action
from rest_framework.exceptions import ValidationError
from rest_framework.renderers import JSONRenderer
from rest_framework.response import Response
from rest_framework.settings import api_settings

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
)
from tradestudy.choices import (
    TEST_CHOICES,
)
from tradestudy.jobs.api import RunSummarySerializer, flatten
from tradestudy.models import (
    Study,
)
from tradestudy.studies import headlines
from tradestudy.studies import services as study_services


class StudyCreateSerializer(serializers.Serializer):
    name = serializers.CharField(max_length=200, required=False)
    project = project_choice_field()
    description = serializers.CharField(required=False, allow_blank=True, default="")
    architectures = ScopedPrimaryKeyRelatedField(
        queryset=ARCHITECTURES_WITH_PARTS, many=True, allow_empty=False
    )
    tests = serializers.ListField(
        child=serializers.ChoiceField(choices=TEST_CHOICES), allow_empty=False
    )
    strategies = serializers.ListField(
        child=StrategyField(), required=False, default=list, help_text="empty: each spec's own"
    )
    regen = serializers.ListField(
        child=serializers.BooleanField(),
        required=False,
        default=list,
        help_text="e.g. [true, false]; empty: each spec's own",
    )

    def validate(self, attrs):
        problems = study_services.study_problems(
            attrs["architectures"], attrs["tests"], attrs["strategies"], attrs["regen"]
        )
        if problems:
            # a form's non-field errors are the API's non_field_errors
            problems[api_settings.NON_FIELD_ERRORS_KEY] = problems.pop(NON_FIELD_ERRORS, None)
            raise serializers.ValidationError({k: v for k, v in problems.items() if v})
        return attrs


class StudySerializer(ScopedModelSerializer):
    id = serializers.UUIDField(source="uuid", read_only=True)
    regen = serializers.JSONField(source="regen_options", read_only=True)
    runs_by_status = serializers.SerializerMethodField()
    wall_time_s = serializers.FloatField(read_only=True, allow_null=True)
    links = serializers.SerializerMethodField()

    class Meta:
        model = Study
        fields = [
            "id",
            "name",
            "project",
            "description",
            "architectures",
            "tests",
            "strategies",
            "regen",
            "status",
            "progress",
            "runs_by_status",
            "simcore_version",
            "created_at",
            "started_at",
            "finished_at",
            "wall_time_s",
            "links",
        ]
        read_only_fields = fields

    @extend_schema_field(
        {"type": "object", "additionalProperties": {"type": "integer"}, "example": {"queued": 2}}
    )
    def get_runs_by_status(self, obj) -> dict:
        return runs_by_status(obj.runs)

    @extend_schema_field(LINKS_SCHEMA)
    def get_links(self, obj) -> dict:
        results = api_path("study-results", obj.uuid)
        return {
            "self": api_path("study-detail", obj.uuid),
            "runs": f"{api_path('run-list')}?study={obj.uuid}",
            "results": results,
            "results_csv": f"{results}?format=csv",
        }


class StudyRunSerializer(RunSummarySerializer):
    """A run of the study as the study lists it: its summary, wall time and headline figures."""

    headline_figures = serializers.SerializerMethodField()

    class Meta(RunSummarySerializer.Meta):
        fields = [*RunSummarySerializer.Meta.fields, "wall_time_s", "headline_figures"]
        read_only_fields = fields

    @extend_schema_field(
        {
            "type": "object",
            "additionalProperties": {"type": "number", "nullable": True},
            "example": {"udds.energy_kwh_per_100mi": 19.8, "udds.mpge": 153.4},
            "description": "the headline figures of the run's test, by test.figure",
        }
    )
    def get_headline_figures(self, obj) -> dict:
        return headlines.values(obj, headlines.run_columns(obj))


class StudyDetailSerializer(StudySerializer):
    runs = serializers.SerializerMethodField()

    class Meta(StudySerializer.Meta):
        fields = [*StudySerializer.Meta.fields, "runs"]
        read_only_fields = fields

    @extend_schema_field(StudyRunSerializer(many=True))
    def get_runs(self, obj) -> list:
        runs = (
            obj.runs.select_related("architecture")
            .defer("spec", "cycle_trace")
            .order_by("architecture__name", "test", "strategy", "regen")
        )
        return StudyRunSerializer(runs, many=True).data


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
            return StudyCreateSerializer
        return StudyDetailSerializer if self.action == "retrieve" else StudySerializer

    def _accepted(self, study: Study) -> Response:
        study = Study.objects.get(pk=study.pk)
        location = api_path("study-detail", study.uuid)
        return Response(
            StudyDetailSerializer(study).data,
            status=status.HTTP_202_ACCEPTED,
            headers={"Location": location},
        )

    @extend_schema(
        request=StudyCreateSerializer,
        parameters=[IDEMPOTENCY_PARAMETER],
        responses={202: StudyDetailSerializer},
    )
    def create(self, request):
        """Queue one run per combination; 202 with ``Location: /api/v1/studies/<uuid>/``."""

        def submit() -> Study:
            serializer = StudyCreateSerializer(
                data=request.data, context=self.get_serializer_context()
            )
            serializer.is_valid(raise_exception=True)
            data = serializer.validated_data
            project = target_project_id(request, data["project"], related=data["architectures"])
            errors = access.check_same_project(project, {"architectures": data["architectures"]})
            if errors:
                raise ValidationError(errors)
            return study_services.create_study(
                project_id=project,
                name=data.get("name") or f"API study {uuid.uuid4().hex[:8]}",
                architectures=data["architectures"],
                tests=data["tests"],
                strategies=data["strategies"],
                regen_options=data["regen"],
                description=data["description"],
                user=request.user,
            )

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


ROUTES = [
    ("studies", StudyViewSet, "study"),
]

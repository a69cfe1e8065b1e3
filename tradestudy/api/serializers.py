"""Serializers of the tradestudy API."""

from __future__ import annotations

from django.urls import reverse
from drf_spectacular.utils import extend_schema_field
from rest_framework import serializers

from evstudy.api.serializers import (
    BuiltOnceFieldsMixin,
    ModelCleanSerializer,
    ScopedModelSerializer,
    ScopedPrimaryKeyRelatedField,
    project_choice_field,
    project_field,
)
from simcore.procedures import refusal
from simcore.strategies import STRATEGIES
from tradestudy.choices import (
    CYCLE_TEST,
    RUN_TEST_CHOICES,
    STRATEGY_CHOICES,
    TEST_CHOICES,
    RunStatus,
)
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

# A study's runs are created in one request; this bounds what one request may ask for.
MAX_RUNS_PER_STUDY = 1000


def api_path(name: str, *args) -> str:
    return reverse(f"api:{name}", args=args)


def strategy_error(strategy: str, test: str) -> str | None:
    """Why a strategy cannot run a test (the non-causal optimum on a performance test)."""
    return refusal(strategy, test)


def spec_strategy_field() -> serializers.ChoiceField:
    """A read-only strategy that may be blank (the spec's own). Declared, because a read-only
    field built from the model loses allow_blank and its schema would refuse ""."""
    return serializers.ChoiceField(
        choices=STRATEGY_CHOICES,
        allow_blank=True,
        read_only=True,
        help_text="blank: the spec's own",
    )


class StrategyField(serializers.ChoiceField):
    """A strategy name in any case, stored as simcore spells it (upper case)."""

    def __init__(self, **kwargs):
        kwargs.setdefault(
            "error_messages",
            {"invalid_choice": f'"{{input}}" is not a strategy (one of {", ".join(STRATEGIES)})'},
        )
        super().__init__(choices=STRATEGY_CHOICES, **kwargs)

    def to_internal_value(self, data):
        if isinstance(data, str):
            data = data.upper()
        return super().to_internal_value(data)


# ---------------------------------------------------------------------------------------------
# Library


class DriveUnitSerializer(ModelCleanSerializer):
    class Meta:
        model = DriveUnit
        fields = "__all__"


class VehicleBodySerializer(ModelCleanSerializer):
    class Meta:
        model = VehicleBody
        fields = "__all__"


class BatterySerializer(ModelCleanSerializer):
    class Meta:
        model = Battery
        fields = "__all__"


class DriveCycleSummarySerializer(ScopedModelSerializer):
    samples = serializers.SerializerMethodField()
    duration_s = serializers.FloatField(read_only=True)
    distance_m = serializers.FloatField(read_only=True)

    class Meta:
        model = DriveCycle
        fields = [
            "id",
            "name",
            "project",
            "description",
            "source",
            "samples",
            "duration_s",
            "distance_m",
            "created_at",
        ]

    def get_samples(self, obj) -> int:
        return len(obj.time_s or [])


class DriveCycleSerializer(ModelCleanSerializer, DriveCycleSummarySerializer):
    time_s = serializers.ListField(child=serializers.FloatField(), allow_empty=False)
    speed_mps = serializers.ListField(child=serializers.FloatField(), allow_empty=False)
    grade = serializers.ListField(child=serializers.FloatField(), required=False, allow_null=True)

    class Meta(DriveCycleSummarySerializer.Meta):
        fields = [*DriveCycleSummarySerializer.Meta.fields, "time_s", "speed_mps", "grade"]
        read_only_fields = ["source"]


class DriveCycleUploadSerializer(serializers.Serializer):
    name = serializers.CharField(max_length=100)
    project = project_choice_field()
    description = serializers.CharField(required=False, allow_blank=True, default="")
    file = serializers.FileField(help_text="CSV: time_s and speed_mps|speed_kph|speed_mph")


# ---------------------------------------------------------------------------------------------
# Architectures


class ArchitectureSerializer(ScopedModelSerializer):
    layout = serializers.CharField(read_only=True)
    strategy = serializers.CharField(read_only=True)
    regen = serializers.BooleanField(read_only=True)
    links = serializers.SerializerMethodField()

    class Meta:
        model = Architecture
        fields = [
            "id",
            "name",
            "project",
            "layout",
            "strategy",
            "regen",
            "body",
            "battery",
            "front_drive_unit",
            "rear_drive_unit",
            "controller",
            "environment",
            "notes",
            "derived_from",
            "created_at",
            "updated_at",
            "links",
        ]
        read_only_fields = fields

    @extend_schema_field(
        {
            "type": "object",
            "properties": {
                "self": {"type": "string"},
                "spec": {"type": "string"},
                "derived_from": {"type": "string"},
            },
            "required": ["self", "spec"],
        }
    )
    def get_links(self, obj) -> dict:
        links = {
            "self": api_path("architecture-detail", obj.pk),
            "spec": api_path("architecture-spec", obj.pk),
        }
        if obj.derived_from_id:
            # a calibrated version: the architecture it was fitted from
            links["derived_from"] = api_path("architecture-detail", obj.derived_from_id)
        return links


class FastsimImportSerializer(serializers.Serializer):
    project = project_choice_field()
    yaml = serializers.CharField(
        trim_whitespace=False, help_text="a FASTSim 3 vehicle file (YAML), e.g. FASTSim's Bolt EV"
    )
    name = serializers.CharField(
        max_length=200, required=False, help_text="the architecture's name; default FASTSim's"
    )


class FastsimUploadSerializer(FastsimImportSerializer):
    yaml = serializers.CharField(required=False, trim_whitespace=False)
    file = serializers.FileField(required=False, help_text="the FASTSim 3 vehicle YAML file")


# ---------------------------------------------------------------------------------------------
# Runs


def runs_by_status(runs) -> dict[str, int]:
    """How many of ``runs`` (a queryset) are in each status, every status present."""
    counts = {status: 0 for status in RunStatus.values}
    for status in runs.values_list("status", flat=True):
        counts[status] += 1
    return counts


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


LINKS_SCHEMA = {"type": "object", "additionalProperties": {"type": "string"}}


# The run freezes the architecture's spec: fetch its library rows with it.
ARCHITECTURES_WITH_PARTS = Architecture.objects.select_related(
    "body", "battery", "front_drive_unit", "rear_drive_unit"
)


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


# ---------------------------------------------------------------------------------------------
# Studies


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
        count = (
            len(set(attrs["architectures"]))
            * len(attrs["tests"])
            * max(1, len(attrs["strategies"]))
            * max(1, len(attrs["regen"]))
        )
        if count > MAX_RUNS_PER_STUDY:
            raise serializers.ValidationError(
                {"non_field_errors": [f"{count} runs; at most {MAX_RUNS_PER_STUDY} per study"]}
            )
        for strategy in attrs["strategies"]:
            for test in attrs["tests"]:
                problem = strategy_error(strategy, test)
                if problem:
                    raise serializers.ValidationError({"strategies": [problem]})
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


class StudyDetailSerializer(StudySerializer):
    runs = serializers.SerializerMethodField()

    class Meta(StudySerializer.Meta):
        fields = [*StudySerializer.Meta.fields, "runs"]
        read_only_fields = fields

    @extend_schema_field(RunSummarySerializer(many=True))
    def get_runs(self, obj) -> list:
        runs = obj.runs.select_related("architecture").order_by(
            "architecture__name", "test", "strategy", "regen"
        )
        return RunSummarySerializer(runs, many=True).data


# ---------------------------------------------------------------------------------------------
# Risk and trade-off


class RiskMatrixSerializer(ModelCleanSerializer):
    project = project_field()

    class Meta:
        model = RiskMatrix
        fields = "__all__"
        validators = []  # see project_field()


class RiskCaseSerializer(ModelCleanSerializer):
    class Meta:
        model = RiskCase
        fields = "__all__"


class RiskRatingSerializer(ModelCleanSerializer):
    rpn = serializers.IntegerField(read_only=True)

    class Meta:
        model = RiskRating
        fields = "__all__"


class TradeOffMatrixSerializer(ModelCleanSerializer):
    project = project_field()

    class Meta:
        model = TradeOffMatrix
        fields = "__all__"
        validators = []  # see project_field()


class TradeOffCriterionSerializer(ModelCleanSerializer):
    class Meta:
        model = TradeOffCriterion
        fields = "__all__"


class TradeOffScoreSerializer(ModelCleanSerializer):
    class Meta:
        model = TradeOffScore
        fields = "__all__"


class RankedSerializer(serializers.Serializer):
    architecture = serializers.IntegerField()
    architecture_name = serializers.CharField()
    total = serializers.FloatField()
    rank = serializers.IntegerField()


class RiskSummarySerializer(serializers.Serializer):
    matrix = serializers.IntegerField()
    rpn = serializers.ListField(
        child=serializers.DictField(),
        help_text="one item per rating: risk_case, architecture, severity, occurrence, "
        "detection, rpn",
    )
    totals = serializers.DictField(child=serializers.IntegerField(), help_text="by architecture id")
    ranking = RankedSerializer(many=True)
    preferred = serializers.IntegerField(allow_null=True)
    missing = serializers.ListField(child=serializers.DictField())


class TradeOffSummarySerializer(serializers.Serializer):
    matrix = serializers.IntegerField()
    raw = serializers.DictField(child=serializers.DictField(), help_text="criterion -> scores")
    normalised = serializers.DictField(child=serializers.DictField(), allow_null=True)
    totals = serializers.DictField(child=serializers.FloatField(), allow_null=True)
    ranking = RankedSerializer(many=True)
    best = serializers.IntegerField(allow_null=True)
    missing = serializers.ListField(child=serializers.DictField())

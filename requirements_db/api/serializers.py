"""Serializers of the requirements_db API."""

from __future__ import annotations

from django.urls import reverse
from drf_spectacular.utils import extend_schema_field
from rest_framework import serializers

from evstudy.api.serializers import (
    ModelCleanSerializer,
    ScopedModelSerializer,
    ScopedPrimaryKeyRelatedField,
    project_choice_field,
    project_field,
)
from requirements_db.models import (
    ChangeRecord,
    Requirement,
    TestCase,
    TestLeg,
    TestLog,
    Verification,
)
from requirements_db.models.requirements import METRIC_CHOICES
from requirements_db.status import requirement_status, staleness
from requirements_db.test_logs import TestLogError, _log_value
from tradestudy.models import Run, ValidationRun


def metric_field():
    """A measurable item's metric: one of simcore's figure keys (an enum in the schema), or
    blank."""
    return serializers.ChoiceField(
        choices=METRIC_CHOICES, allow_blank=True, required=False, help_text="a simcore result key"
    )


class RequirementSerializer(ModelCleanSerializer):
    status = serializers.SerializerMethodField(help_text="verified, failed, not_verified, stale")
    test_cases = ScopedPrimaryKeyRelatedField(many=True, read_only=True)
    project = project_field()
    links = serializers.SerializerMethodField()
    metric = metric_field()

    class Meta:
        model = Requirement
        fields = "__all__"
        validators = []  # see project_field()

    @extend_schema_field(
        serializers.ChoiceField(choices=["verified", "failed", "not_verified", "stale"])
    )
    def get_status(self, obj) -> str:
        """The status for the design of record of the requirement's project (for the newest
        evidence of any architecture when it has none)."""
        statuses = self.context.get("statuses")
        if statuses is not None and obj.pk in statuses:
            return statuses[obj.pk]
        return requirement_status(obj, architecture=obj.project.design_of_record_id).status

    @extend_schema_field({"type": "object", "additionalProperties": {"type": "string"}})
    def get_links(self, obj) -> dict:
        return {
            "self": reverse("api:requirement-detail", args=[obj.pk]),
            "evidence": reverse("api:requirement-evidence", args=[obj.pk]),
            "history": reverse("api:requirement-history", args=[obj.pk]),
        }


class TestLegSerializer(ModelCleanSerializer):
    project = project_field()

    class Meta:
        model = TestLeg
        fields = "__all__"
        validators = []  # see project_field()


class TestCaseSerializer(ModelCleanSerializer):
    requirements = ScopedPrimaryKeyRelatedField(
        many=True, queryset=Requirement.objects.all(), required=False
    )

    class Meta:
        model = TestCase
        fields = "__all__"


class ChangeRecordSerializer(ScopedModelSerializer):
    class Meta:
        model = ChangeRecord
        fields = ["id", "action", "changes", "changed_by_name", "changed_at"]
        read_only_fields = fields


class TestLogSerializer(ScopedModelSerializer):
    class Meta:
        model = TestLog
        fields = "__all__"
        read_only_fields = ["uploaded_by", "created_at", "file_name"]

    def validate_values(self, value):
        if not isinstance(value, dict) or not value:
            raise serializers.ValidationError("must be an object of metric: value")
        try:
            return dict(_log_value(metric, number, 0) for metric, number in value.items())
        except TestLogError as exc:
            raise serializers.ValidationError(str(exc)) from None


class TestLogUploadSerializer(serializers.Serializer):
    name = serializers.CharField(max_length=200)
    project = project_choice_field()
    description = serializers.CharField(required=False, allow_blank=True, default="")
    architecture = serializers.IntegerField(required=False, allow_null=True, default=None)
    file = serializers.FileField(help_text="CSV with columns metric,value or a JSON object")


class VerificationSerializer(ScopedModelSerializer):
    run = ScopedPrimaryKeyRelatedField(queryset=Run.objects.all(), required=False, allow_null=True)
    test_log = ScopedPrimaryKeyRelatedField(
        queryset=TestLog.objects.all(), required=False, allow_null=True
    )
    validation = ScopedPrimaryKeyRelatedField(
        queryset=ValidationRun.objects.all(), required=False, allow_null=True
    )
    # Blank for scenario evidence; declared because a read-only model field loses allow_blank
    # and its schema would refuse "".
    metric = serializers.ChoiceField(choices=METRIC_CHOICES, allow_blank=True, read_only=True)
    comparator = serializers.ChoiceField(
        choices=Verification._meta.get_field("comparator").choices,
        allow_blank=True,
        read_only=True,
    )
    architecture = serializers.PrimaryKeyRelatedField(
        read_only=True,
        allow_null=True,
        help_text="the architecture judged (its source's); null for a scenario verdict or a test "
        "log of no architecture, which count for every architecture",
    )
    architecture_name = serializers.CharField(
        source="architecture.name", read_only=True, allow_null=True
    )
    stale = serializers.SerializerMethodField()
    stale_reasons = serializers.SerializerMethodField()

    class Meta:
        model = Verification
        fields = [
            "id",
            "test_case",
            "run",
            "test_log",
            "validation",
            "architecture",
            "architecture_name",
            "scenario",
            "note",
            "metric",
            "comparator",
            "threshold",
            "unit",
            "measured_value",
            "verdict",
            "scenario_sha256",
            "simcore_version",
            "results",
            "stale",
            "stale_reasons",
            "judged_at",
            "created_by",
        ]
        read_only_fields = [
            "scenario",
            "scenario_sha256",
            "simcore_version",
            "results",
            "metric",
            "comparator",
            "threshold",
            "unit",
            "measured_value",
            "verdict",
            "judged_at",
            "created_by",
        ]

    def _reasons(self, obj) -> list[str]:
        cache = self.context.setdefault("stale_cache", {})
        if obj.pk not in cache:
            cache[obj.pk] = staleness(obj)
        return cache[obj.pk]

    def get_stale(self, obj) -> bool:
        return bool(self._reasons(obj))

    def get_stale_reasons(self, obj) -> list[str]:
        return self._reasons(obj)

    def validate(self, attrs):
        if sum(bool(attrs.get(k)) for k in ("run", "test_log", "validation")) != 1:
            raise serializers.ValidationError(
                {"non_field_errors": ["give one of a run, a test_log or a validation"]}
            )
        return super().validate(attrs)


class RequirementImportSerializer(serializers.Serializer):
    file = serializers.FileField(help_text="a CSV or ReqIF file as the export writes it")
    project = project_choice_field()
    file_format = serializers.ChoiceField(
        choices=["csv", "reqif"],
        required=False,
        help_text="default: reqif for a .reqif file or XML, else csv",
    )


class RequirementImportResultSerializer(serializers.Serializer):
    created = serializers.IntegerField()
    changed = serializers.IntegerField()


class EvidenceCaseSerializer(serializers.Serializer):
    test_case = serializers.IntegerField()
    identifier = serializers.CharField()
    criterion = serializers.CharField()
    status = serializers.CharField()
    verification = VerificationSerializer(allow_null=True)
    architecture = serializers.CharField(allow_null=True)


class EvidenceSerializer(serializers.Serializer):
    requirement = serializers.IntegerField()
    identifier = serializers.CharField()
    status = serializers.CharField()
    design_of_record = serializers.IntegerField(
        allow_null=True, help_text="the architecture the status is for; null: any architecture"
    )
    design_of_record_name = serializers.CharField(allow_null=True)
    cases = EvidenceCaseSerializer(many=True)
    children = serializers.ListField(child=serializers.DictField())

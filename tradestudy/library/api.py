"""The library API: drive units, bodies, batteries and drive cycles."""

from __future__ import annotations

from drf_spectacular.utils import (
    extend_schema,
)
from rest_framework import parsers, serializers, status, viewsets
from rest_framework.decorators import action
from rest_framework.exceptions import ValidationError
from rest_framework.response import Response

from evstudy.api.filters import Filter
from evstudy.api.serializers import (
    ModelCleanSerializer,
    ScopedModelSerializer,
    project_choice_field,
)
from evstudy.uploads import api_text
from simcore.cycles import parse_cycle_csv
from simcore.errors import CycleError
from tradestudy.api.common import api_path
from tradestudy.choices import (
    CycleSource,
)
from tradestudy.library.cycles import cycle_values
from tradestudy.models import (
    Battery,
    DriveCycle,
    DriveUnit,
    VehicleBody,
)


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


class DriveUnitViewSet(viewsets.ModelViewSet):
    queryset = DriveUnit.objects.all()
    serializer_class = DriveUnitSerializer
    query_filters = {"name": Filter("name"), "maker": Filter("maker")}


class VehicleBodyViewSet(viewsets.ModelViewSet):
    queryset = VehicleBody.objects.all()
    serializer_class = VehicleBodySerializer
    query_filters = {"name": Filter("name")}


class BatteryViewSet(viewsets.ModelViewSet):
    queryset = Battery.objects.all()
    serializer_class = BatterySerializer
    query_filters = {"name": Filter("name")}


class DriveCycleViewSet(viewsets.ModelViewSet):
    """Drive cycles; the list leaves the series out, a cycle's page has them."""

    queryset = DriveCycle.objects.all()
    query_filters = {"name": Filter("name"), "source": Filter("source", choices=CycleSource.values)}

    def get_serializer_class(self):
        if self.action == "list":
            return DriveCycleSummarySerializer
        if self.action == "upload":
            return DriveCycleUploadSerializer
        return DriveCycleSerializer

    def perform_create(self, serializer):
        serializer.save(source=CycleSource.UPLOAD)

    @extend_schema(
        request={"multipart/form-data": DriveCycleUploadSerializer},
        responses={201: DriveCycleSerializer},
    )
    @action(detail=False, methods=["post"], parser_classes=[parsers.MultiPartParser])
    def upload(self, request):
        """Upload a drive-cycle CSV; a rejected file names the line at fault."""
        upload = DriveCycleUploadSerializer(
            data=request.data, context=self.get_serializer_context()
        )
        upload.is_valid(raise_exception=True)
        text = api_text(upload.validated_data["file"])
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
        serializer = DriveCycleSerializer(data=data, context=self.get_serializer_context())
        serializer.is_valid(raise_exception=True)
        serializer.save(source=CycleSource.UPLOAD)
        location = api_path("drivecycle-detail", serializer.instance.pk)
        return Response(
            serializer.data, status=status.HTTP_201_CREATED, headers={"Location": location}
        )


ROUTES = [
    ("drive-units", DriveUnitViewSet, "driveunit"),
    ("bodies", VehicleBodyViewSet, "vehiclebody"),
    ("batteries", BatteryViewSet, "battery"),
    ("cycles", DriveCycleViewSet, "drivecycle"),
]

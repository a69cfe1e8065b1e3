"""The architectures API: an architecture as library rows and as its vehicle-spec/1
document, and the FASTSim import."""

from __future__ import annotations

import copy

from django.db import transaction
from drf_spectacular.utils import (
    OpenApiParameter,
    OpenApiResponse,
    extend_schema,
    extend_schema_field,
)
from rest_framework import mixins, parsers, serializers, status, viewsets
from rest_framework.decorators import action
from rest_framework.exceptions import ValidationError
from rest_framework.response import Response

from evstudy.api.filters import Filter, parse_boolean
from evstudy.api.serializers import (
    ScopedModelSerializer,
    asked_project,
    project_choice_field,
    target_project_id,
)
from evstudy.uploads import api_text
from simcore.errors import SimcoreInputError, SpecError
from simcore.fastsim_import import parse_fastsim_yaml
from simcore.split import STRATEGIES
from tradestudy.api.common import PROJECT_PARAMETER, SPEC_DOCUMENT, api_path, spec_error_body
from tradestudy.architectures.services import architecture_from_spec
from tradestudy.figures import figures_for
from tradestudy.models import (
    Architecture,
)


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
                "figures": {"type": "string"},
                "derived_from": {"type": "string"},
            },
            "required": ["self", "spec", "figures"],
        }
    )
    def get_links(self, obj) -> dict:
        links = {
            "self": api_path("architecture-detail", obj.pk),
            "spec": api_path("architecture-spec", obj.pk),
            "figures": api_path("architecture-figures", obj.pk),
        }
        if obj.derived_from_id:
            # a calibrated version: the architecture it was fitted from
            links["derived_from"] = api_path("architecture-detail", obj.derived_from_id)
        return links


class FigureRunSerializer(serializers.Serializer):
    id = serializers.UUIDField()
    url = serializers.CharField()
    test = serializers.CharField()
    strategy = serializers.CharField(help_text="blank: the spec's own")
    regen = serializers.BooleanField(allow_null=True, help_text="null: the spec's own")
    finished_at = serializers.DateTimeField()


class FigureSerializer(serializers.Serializer):
    test = serializers.CharField(help_text="the test the figure belongs to")
    key = serializers.CharField(help_text="the result key, e.g. ivm60_s")
    label = serializers.CharField()
    unit = serializers.CharField()
    decimals = serializers.IntegerField()
    better = serializers.CharField(help_text="lower, higher or blank")
    headline = serializers.BooleanField()
    value = serializers.FloatField(allow_null=True, help_text="null: never run")
    text = serializers.CharField(help_text="the value with its decimals and unit")
    current = serializers.BooleanField(
        help_text="true: from a run of the architecture's current spec and simcore"
    )
    stale_reasons = serializers.ListField(
        child=serializers.CharField(), help_text="why the run no longer stands (empty: current)"
    )
    run = FigureRunSerializer(allow_null=True)


class FiguresSerializer(serializers.Serializer):
    architecture = serializers.IntegerField()
    strategy = serializers.CharField(help_text="the strategy the figures are for")
    regen = serializers.BooleanField()
    figures = FigureSerializer(many=True)


def figure_data(item) -> dict:
    """A figure of tradestudy.figures as the API gives it."""
    run = item.standing.run if item.value is not None else None
    return {
        "test": item.test,
        "key": item.figure.key,
        "label": item.figure.label,
        "unit": item.figure.unit,
        "decimals": item.figure.decimals,
        "better": item.figure.better,
        "headline": item.figure.headline,
        "value": item.value,
        "text": item.text,
        "current": item.current,
        "stale_reasons": list(item.standing.stale_reasons) if run is not None else [],
        "run": None
        if run is None
        else {
            "id": run.pk,
            "url": api_path("run-detail", run.pk),
            "test": run.test,
            "strategy": run.strategy,
            "regen": run.regen,
            "finished_at": run.finished_at,
        },
    }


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
    serializer_class = ArchitectureSerializer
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
        responses={201: ArchitectureSerializer},
    )
    def create(self, request):
        """Create an architecture from a vehicle-spec/1 document."""
        architecture = self._from_document(request.data)
        location = api_path("architecture-detail", architecture.pk)
        return Response(
            self.get_serializer(architecture).data,
            status=status.HTTP_201_CREATED,
            headers={"Location": location},
        )

    @extend_schema(
        request={
            "application/json": FastsimImportSerializer,
            "multipart/form-data": FastsimUploadSerializer,
        },
        responses={201: ArchitectureSerializer},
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
        serializer = FastsimUploadSerializer(
            data=request.data, context=self.get_serializer_context()
        )
        serializer.is_valid(raise_exception=True)
        data = serializer.validated_data
        upload = data.get("file")
        if (upload is None) == (data.get("yaml") is None):
            raise ValidationError({"yaml": ["give the YAML as yaml (text) or file, one of them"]})
        field = "file" if upload is not None else "yaml"
        text = api_text(upload) if upload is not None else data["yaml"]
        try:
            document = parse_fastsim_yaml(text, source=getattr(upload, "name", "") or "")
        except SimcoreInputError as exc:
            raise ValidationError({field: [str(exc)]}) from None
        if data.get("name"):
            document["name"] = data["name"]
        with transaction.atomic():
            architecture = self._from_document(document, project=data.get("project"))
        location = api_path("architecture-detail", architecture.pk)
        return Response(
            self.get_serializer(architecture).data,
            status=status.HTTP_201_CREATED,
            headers={"Location": location},
        )

    @extend_schema(
        parameters=[
            OpenApiParameter(
                "strategy", str, description="a strategy code; default: the spec's own"
            ),
            OpenApiParameter("regen", bool, description="default: the spec's own"),
            OpenApiParameter("headline", bool, description="only the headline figures"),
        ],
        responses={200: FiguresSerializer},
    )
    @action(detail=True, methods=["get"])
    def figures(self, request, pk=None):
        """The architecture's own figures: for every figure of every shipped test, the value
        from the newest succeeded run of its current spec (never a sweep point), with its unit
        and run; a figure of an older spec only when no current one exists, with
        ``current: false`` and the reasons."""
        architecture = self.get_object()
        strategy = request.query_params.get("strategy") or None
        if strategy is not None:
            strategy = strategy.upper()
            if strategy not in STRATEGIES:
                known = ", ".join(STRATEGIES.names())
                raise ValidationError({"strategy": [f"unknown strategy {strategy!r} ({known})"]})
        regen = _boolean(request.query_params, "regen")
        headline = bool(_boolean(request.query_params, "headline"))
        entry = figures_for(architecture)
        items = entry.figures(strategy, regen, headline=headline)
        return Response(
            {
                "architecture": architecture.pk,
                "strategy": strategy or entry.strategy,
                "regen": entry.regen if regen is None else regen,
                "figures": [figure_data(item) for item in items],
            }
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


def _boolean(params, name: str) -> bool | None:
    text = params.get(name)
    if not text:
        return None
    try:
        return parse_boolean(text)
    except ValueError as exc:
        raise ValidationError({name: [f"{exc} (got {text!r})"]}) from None


ROUTES = [
    ("architectures", ArchitectureViewSet, "architecture"),
]

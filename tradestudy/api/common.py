"""What the feature APIs share: schema pieces, filters, fields, links and the upload reader."""

from __future__ import annotations

from django.urls import reverse
from drf_spectacular.types import OpenApiTypes
from drf_spectacular.utils import (
    OpenApiParameter,
    OpenApiResponse,
)
from rest_framework import mixins, serializers, status, viewsets
from rest_framework.exceptions import ValidationError
from rest_framework.response import Response

from evstudy.api.filters import Filter
from evstudy.api.idempotency import HEADER as IDEMPOTENCY_HEADER
from simcore.errors import SpecError
from simcore.logdata import LogDataError, parse_log_csv
from simcore.procedures import refusal
from simcore.strategies import STRATEGIES
from tradestudy.choices import (
    STRATEGY_CHOICES,
    RunStatus,
)
from tradestudy.models import (
    Architecture,
)

UUID_PATTERN = "[0-9a-fA-F-]{32,36}"


STATUS_FILTER = Filter("status", choices=tuple(RunStatus.values))


IDEMPOTENCY_PARAMETER = OpenApiParameter(
    IDEMPOTENCY_HEADER,
    OpenApiTypes.STR,
    OpenApiParameter.HEADER,
    description="a repeated submission with the same key returns the first job",
)


SPEC_DOCUMENT = {
    "type": "object",
    "description": "a vehicle-spec/1 document (see docs/vehicle-spec.md)",
    "additionalProperties": True,
    "properties": {"schema": {"type": "string", "enum": ["vehicle-spec/1"]}},
}


PROJECT_PARAMETER = OpenApiParameter(
    "project",
    OpenApiTypes.INT,
    description="the project it goes to (default: your only project with the editor role)",
)


CSV_RESPONSE = OpenApiResponse(OpenApiTypes.STR, description="text/csv with ?format=csv")


def spec_error_body(exc: SpecError) -> dict[str, list[str]]:
    """A simcore spec error under its dotted field path, e.g. ``body.mass_kg``."""
    return {exc.field or "non_field_errors": [exc.message]}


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


def runs_by_status(runs) -> dict[str, int]:
    """How many of ``runs`` (a queryset) are in each status, every status present."""
    counts = {value: 0 for value in RunStatus.values}
    for value in runs.values_list("status", flat=True):
        counts[value] += 1
    return counts


LINKS_SCHEMA = {"type": "object", "additionalProperties": {"type": "string"}}


# The run freezes the architecture's spec: fetch its library rows with it.
ARCHITECTURES_WITH_PARTS = Architecture.objects.select_related(
    "body", "battery", "front_drive_unit", "rear_drive_unit"
)


def parse_log(text: str, name: str, field: str):
    if "\x00" in text:
        raise ValidationError({field: ["must not contain NUL characters"]})
    try:
        return parse_log_csv(text, name=name)
    except LogDataError as exc:
        raise ValidationError({field: [str(exc)]}) from None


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

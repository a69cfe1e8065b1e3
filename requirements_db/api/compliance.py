"""GET /api/v1/compliance/?architectures=1,2,3: the compliance matrix as JSON
(requirements_db.compliance).

The architectures are named by id, comma-separated or repeated; one the user cannot see is
refused like a missing one, with a 400 naming ``architectures`` (as a reference to an unseen
object is everywhere in the API). The test cases are those of the architectures' projects that
the user sees."""

from __future__ import annotations

from drf_spectacular.types import OpenApiTypes
from drf_spectacular.utils import OpenApiParameter, extend_schema, extend_schema_serializer
from rest_framework import serializers, viewsets
from rest_framework.exceptions import ValidationError
from rest_framework.request import Request
from rest_framework.response import Response

from evstudy.api.filters import Filter
from evstudy.projects import access
from requirements_db.compliance import STATUSES, Cell, Compliance, Row, compliance
from requirements_db.models import TestCase
from tradestudy.api.common import ARCHITECTURES_WITH_PARTS, api_path
from tradestudy.models import Architecture


class ComplianceRunSerializer(serializers.Serializer):
    id = serializers.UUIDField()
    url = serializers.CharField()
    finished_at = serializers.DateTimeField(allow_null=True)


class ComplianceCellSerializer(serializers.Serializer):
    architecture = serializers.IntegerField()
    value = serializers.FloatField(allow_null=True, help_text="null: not run")
    text = serializers.CharField(help_text="the value with the figure's decimals and the unit")
    status = serializers.ChoiceField(
        choices=STATUSES,
        help_text="passed or failed on a current figure; stale: a figure of an older spec "
        "(never a pass); not_run: no figure",
    )
    verdict = serializers.ChoiceField(
        choices=["passed", "failed"],
        allow_null=True,
        help_text="the criterion on the value, provisional when stale; null: not run",
    )
    margin = serializers.FloatField(
        allow_null=True,
        help_text="positive: meets the criterion with room (threshold - value for <= and <, "
        "value - threshold for >= and >, minus the distance for ==)",
    )
    margin_pct = serializers.FloatField(
        allow_null=True, help_text="the margin in % of the threshold (null for a zero threshold)"
    )
    current = serializers.BooleanField(
        help_text="true: from a run of the architecture's current spec and simcore"
    )
    stale_reasons = serializers.ListField(child=serializers.CharField())
    run = ComplianceRunSerializer(allow_null=True)


class ComplianceTestCaseSerializer(serializers.Serializer):
    id = serializers.IntegerField()
    identifier = serializers.CharField()
    title = serializers.CharField()
    requirements = serializers.ListField(
        child=serializers.CharField(), help_text="identifiers of the requirements it verifies"
    )
    test = serializers.CharField()
    metric = serializers.CharField()
    comparator = serializers.CharField()
    threshold = serializers.FloatField()
    unit = serializers.CharField(help_text="the test case's unit, else the figure's")
    criterion = serializers.CharField(help_text="e.g. IVM to 60 mph <= 6.5 s")
    cells = ComplianceCellSerializer(many=True, help_text="one per architecture, in their order")


class ComplianceArchitectureSerializer(serializers.Serializer):
    id = serializers.IntegerField()
    name = serializers.CharField()
    project = serializers.IntegerField()
    url = serializers.CharField()
    summary = serializers.DictField(
        child=serializers.IntegerField(),
        help_text="test cases passed, failed, stale and not_run",
    )


# one matrix, though it is the list route of /compliance/
@extend_schema_serializer(many=False)
class ComplianceSerializer(serializers.Serializer):
    architectures = ComplianceArchitectureSerializer(many=True)
    test_cases = ComplianceTestCaseSerializer(many=True)
    left_out = serializers.DictField(
        child=serializers.IntegerField(),
        help_text="test cases not in the matrix: scenario (judged by a PSC logic scenario), "
        "validation (a model validation figure), no_criterion",
    )


ARCHITECTURES_PARAMETER = OpenApiParameter(
    "architectures",
    OpenApiTypes.STR,
    required=True,
    description="architecture ids, comma-separated (1,2,3) or repeated",
)


def chosen_architectures(request: Request) -> list[Architecture]:
    """The architectures of ``?architectures=``, in the order given, each once; a 400 naming
    ``architectures`` when the list is missing or malformed or names one the user cannot see."""
    pieces = [
        piece.strip()
        for raw in request.query_params.getlist("architectures")
        for piece in raw.split(",")
        if piece.strip()
    ]
    if not pieces:
        raise ValidationError({"architectures": ["required: architecture ids, e.g. 1,2,3"]})
    ids: list[int] = []
    for piece in pieces:
        try:
            pk = Filter("pk", int).parse(piece)
        except ValueError as exc:
            raise ValidationError({"architectures": [f"{piece!r} {exc}"]}) from None
        if pk not in ids:
            ids.append(pk)
    found = access.visible(ARCHITECTURES_WITH_PARTS.filter(pk__in=ids), request.user).in_bulk()
    missing = [pk for pk in ids if pk not in found]
    if missing:
        raise ValidationError(
            {"architectures": [f'Invalid pk "{pk}" - object does not exist.' for pk in missing]}
        )
    return [found[pk] for pk in ids]


def cell_data(cell: Cell) -> dict:
    run = cell.run
    return {
        "architecture": cell.architecture.pk,
        "value": cell.value,
        "text": cell.text,
        "status": cell.status,
        "verdict": cell.verdict,
        "margin": cell.margin,
        "margin_pct": cell.margin_pct,
        "current": cell.current,
        "stale_reasons": list(cell.stale_reasons),
        "run": None
        if run is None
        else {
            "id": run.pk,
            "url": api_path("run-detail", run.pk),
            "finished_at": run.finished_at,
        },
    }


def row_data(row: Row) -> dict:
    case = row.test_case
    return {
        "id": case.pk,
        "identifier": case.identifier,
        "title": case.title,
        "requirements": [r.identifier for r in row.requirements],
        "test": case.test,
        "metric": case.metric,
        "comparator": case.comparator,
        "threshold": case.threshold,
        "unit": row.unit,
        "criterion": row.criterion,
        "cells": [cell_data(cell) for cell in row.cells],
    }


def compliance_data(matrix: Compliance) -> dict:
    return {
        "architectures": [
            {
                "id": summary.architecture.pk,
                "name": summary.architecture.name,
                "project": summary.architecture.project_id,
                "url": api_path("architecture-detail", summary.architecture.pk),
                "summary": summary.as_dict(),
            }
            for summary in matrix.summaries
        ],
        "test_cases": [row_data(row) for row in matrix.rows],
        "left_out": matrix.left_out.as_dict(),
    }


class ComplianceViewSet(viewsets.ViewSet):
    """The compliance matrix: requirements' test cases x candidate architectures."""

    queryset = ARCHITECTURES_WITH_PARTS  # the rows ?architectures= names

    @extend_schema(parameters=[ARCHITECTURES_PARAMETER], responses={200: ComplianceSerializer})
    def list(self, request: Request) -> Response:
        """Each test case with a criterion on a simulated figure (of the architectures'
        projects) judged on each architecture's own figure: the newest succeeded run of its
        current spec with its own strategy and regen (never a sweep point), else a stale one
        (status ``stale``, its verdict provisional), else ``not_run``; the margin to the
        threshold, positive when the criterion is met with room."""
        architectures = chosen_architectures(request)
        test_cases = access.visible(TestCase.objects.all(), request.user).filter(
            leg__project__in={a.project_id for a in architectures}
        )
        return Response(compliance_data(compliance(test_cases, architectures)))


ROUTES = [("compliance", ComplianceViewSet, "compliance")]

"""Viewsets of the requirements_db API; changes made through it are attributed to the
token's user in the change history."""

from __future__ import annotations

import json

from django.db import transaction
from django.utils import timezone
from drf_spectacular.types import OpenApiTypes
from drf_spectacular.utils import OpenApiParameter, OpenApiResponse, extend_schema
from rest_framework import mixins, parsers, status, viewsets
from rest_framework.decorators import action
from rest_framework.exceptions import ValidationError
from rest_framework.renderers import BaseRenderer, JSONRenderer
from rest_framework.response import Response

from evstudy.api.filters import Filter
from evstudy.api.renderers import CSVRenderer
from evstudy.api.serializers import asked_project, target_project_id
from evstudy.projects import access
from evstudy.uploads import api_text
from requirements_db import interchange
from requirements_db.choices import (
    Category,
    TestLegKind,
    Verdict,
    VerificationMethod,
    VerificationStatus,
    VModelLevel,
)
from requirements_db.history import acting_as, history_of
from requirements_db.models import Requirement, TestCase, TestLeg, TestLog, Verification
from requirements_db.status import design_of_record_statuses, requirement_status
from requirements_db.test_logs import TestLogError, parse_test_log
from requirements_db.verification import (
    verify_with_run,
    verify_with_scenario,
    verify_with_test_log,
    verify_with_validation,
)
from tradestudy.models import Architecture

from . import serializers as s
from .compliance import ROUTES as COMPLIANCE_ROUTES


class ReqIFRenderer(BaseRenderer):
    """``?format=reqif``: the view gives the XML text; an error body is written as JSON."""

    media_type = "application/xml"
    format = "reqif"
    charset = "utf-8"

    def render(self, data, accepted_media_type=None, renderer_context=None) -> bytes:
        if isinstance(data, str):
            return data.encode(self.charset)
        return json.dumps(data).encode(self.charset)


class HistoryAttributionMixin:
    """Saves inside acting_as(request.user): the history middleware runs before DRF has
    authenticated a token, so it cannot attribute API changes itself."""

    def perform_create(self, serializer):
        with acting_as(self.request.user):
            serializer.save()

    def perform_update(self, serializer):
        with acting_as(self.request.user), transaction.atomic():
            serializer.save()

    def perform_destroy(self, instance):
        with acting_as(self.request.user):
            instance.delete()

    @extend_schema(responses={200: s.ChangeRecordSerializer(many=True)})
    @action(detail=True, pagination_class=None)
    def history(self, request, pk=None):
        """The change history of this row, newest first."""
        return Response(s.ChangeRecordSerializer(history_of(self.get_object()), many=True).data)


class RequirementViewSet(HistoryAttributionMixin, viewsets.ModelViewSet):
    """Requirements; ``status`` is the status for the design of record of the requirement's
    project (for the newest evidence of any architecture when the project has none)."""

    queryset = Requirement.objects.select_related("project__design_of_record").prefetch_related(
        "test_cases"
    )
    serializer_class = s.RequirementSerializer
    query_filters = {
        "category": Filter("category", choices=tuple(Category.values)),
        "verification_method": Filter(
            "verification_method", choices=tuple(VerificationMethod.values)
        ),
        "vmodel_level": Filter("vmodel_level", choices=tuple(VModelLevel.values)),
        "parent": Filter("parent_id", int),
        "identifier": Filter("identifier"),
    }

    @extend_schema(
        parameters=[
            OpenApiParameter(
                "status",
                OpenApiTypes.STR,
                enum=VerificationStatus.values,
                description="only requirements with this verification status",
            )
        ]
    )
    def list(self, request, *args, **kwargs):
        return super().list(request, *args, **kwargs)

    def filter_queryset(self, queryset):
        queryset = super().filter_queryset(queryset)
        wanted = self.request.query_params.get("status") if self.action == "list" else None
        if wanted:
            if wanted not in VerificationStatus.values:
                raise ValidationError(
                    {"status": [f"must be one of {', '.join(VerificationStatus.values)}"]}
                )
            statuses = self._status_of(queryset)
            self._statuses = statuses
            queryset = queryset.filter(pk__in=[pk for pk, st in statuses.items() if st == wanted])
        return queryset

    def get_serializer_context(self):
        context = super().get_serializer_context()
        context["statuses"] = getattr(self, "_statuses", None)
        return context

    def _status_of(self, queryset) -> dict[int, str]:
        """The status of each requirement of ``queryset`` for its project's design of record,
        rolled up over every requirement of those projects the user sees: a filter on the
        list does not hide a parent's children from its roll-up."""
        projects = queryset.values("project")
        seen = access.visible(Requirement.objects.filter(project__in=projects), self.request.user)
        wanted = set(queryset.values_list("pk", flat=True))
        return {
            pk: entry.status
            for pk, entry in design_of_record_statuses(seen).items()
            if pk in wanted
        }

    def _project_read(self) -> int:
        """The ``?project=`` to read (one of the user's projects), or the only one they see."""
        asked = asked_project(self.request)
        if asked is not None:
            return asked.pk
        ids = list(access.projects_for(self.request.user).values_list("pk", flat=True)[:2])
        if len(ids) != 1:
            raise ValidationError({"project": ["required: name one of your projects"]})
        return ids[0]

    @extend_schema(
        responses={
            200: OpenApiResponse(
                {"type": "object", "additionalProperties": {"type": "integer"}},
                "requirements per status",
            )
        }
    )
    @action(detail=False, url_path="status-counts", pagination_class=None)
    def status_counts(self, request):
        """How many requirements are verified, failed, not verified and stale (each for the
        design of record of its project)."""
        counts = {status: 0 for status in VerificationStatus.values}
        for status_ in self._status_of(self.filter_queryset(self.get_queryset())).values():
            counts[status_] += 1
        return Response(counts)

    @extend_schema(
        parameters=[
            OpenApiParameter(
                "format",
                OpenApiTypes.STR,
                enum=["json", "csv", "reqif"],
                description="json (the requirement-set dict), csv or reqif (ReqIF 1.2 XML)",
            ),
            OpenApiParameter(
                "project",
                OpenApiTypes.INT,
                description="the project whose set it is (default: your only project)",
            ),
        ],
        responses={
            200: OpenApiResponse(OpenApiTypes.OBJECT, "requirements, test_legs, test_cases"),
            (200, "text/csv"): OpenApiResponse(OpenApiTypes.STR, "one row per item"),
            (200, "application/xml"): OpenApiResponse(OpenApiTypes.STR, "ReqIF 1.2"),
        },
    )
    @action(
        detail=False,
        pagination_class=None,
        filter_backends=[],
        renderer_classes=[JSONRenderer, CSVRenderer, ReqIFRenderer],
    )
    def export(self, request):
        """Every requirement, test leg and test case (with their links) as JSON, CSV or ReqIF;
        what POST .../import/ reads back."""
        data = interchange.export_set(self._project_read())
        renderer = request.accepted_renderer.format
        stamp = timezone.localdate().isoformat()
        if renderer == "csv":
            return Response(
                {"columns": list(interchange.CSV_COLUMNS), "rows": interchange.csv_rows(data)},
                headers={"Content-Disposition": f'attachment; filename="requirements-{stamp}.csv"'},
            )
        if renderer == "reqif":
            return Response(
                interchange.to_reqif(data),
                headers={
                    "Content-Disposition": f'attachment; filename="requirements-{stamp}.reqif"'
                },
            )
        return Response(data)

    @extend_schema(
        request={"multipart/form-data": s.RequirementImportSerializer},
        responses={200: s.RequirementImportResultSerializer},
    )
    @action(
        detail=False,
        methods=["post"],
        url_path="import",
        parser_classes=[parsers.MultiPartParser],
        pagination_class=None,
        filter_backends=[],
    )
    def import_file(self, request):
        """Create or update requirements, test legs and test cases from a CSV or ReqIF file,
        keyed by identifier; all or nothing: a bad file names the line or element, and nothing
        is written."""
        upload = s.RequirementImportSerializer(
            data=request.data, context=self.get_serializer_context()
        )
        upload.is_valid(raise_exception=True)
        data = upload.validated_data
        text = api_text(data["file"])
        file_format = data.get("file_format") or interchange.guess_format(
            data["file"].name or "", text
        )
        try:
            project = target_project_id(request, data["project"])
            counts = interchange.import_text(text, file_format, user=request.user, project=project)
        except interchange.RequirementSetError as exc:
            raise ValidationError({"file": [str(exc)]}) from None
        return Response(counts)

    @extend_schema(responses={200: s.EvidenceSerializer})
    @action(detail=True)
    def evidence(self, request, pk=None):
        """The evidence chain: requirement -> test cases -> newest result -> architecture, for
        the design of record of the requirement's project."""
        requirement = self.get_object()
        design = requirement.project.design_of_record
        status_ = requirement_status(requirement, architecture=design)
        return Response(evidence_body(status_, self, design))


def evidence_body(status_: object, view, design: Architecture | None = None) -> dict:
    """The evidence chain of a requirement status computed for ``design`` (None: for the
    newest evidence of any architecture)."""
    context = view.get_serializer_context()
    cases = []
    for case in status_.cases:
        verification = case.verification
        # a scenario verdict names no architecture, a test log may name none
        architecture = None
        if verification is not None and verification.architecture is not None:
            architecture = verification.architecture.name
        cases.append(
            {
                "test_case": case.test_case.pk,
                "identifier": case.test_case.identifier,
                "criterion": case.test_case.criterion_text,
                "status": case.status,
                "verification": s.VerificationSerializer(verification, context=context).data
                if verification
                else None,
                "architecture": architecture,
            }
        )
    return {
        "requirement": status_.requirement.pk,
        "identifier": status_.requirement.identifier,
        "status": status_.status,
        "design_of_record": design.pk if design is not None else None,
        "design_of_record_name": design.name if design is not None else None,
        "cases": cases,
        "children": [evidence_body(child, view, design) for child in status_.children],
    }


class TestLegViewSet(viewsets.ModelViewSet):
    queryset = TestLeg.objects.all()
    serializer_class = s.TestLegSerializer
    query_filters = {"kind": Filter("kind", choices=tuple(TestLegKind.values))}


class TestCaseViewSet(HistoryAttributionMixin, viewsets.ModelViewSet):
    queryset = TestCase.objects.prefetch_related("requirements")
    serializer_class = s.TestCaseSerializer
    query_filters = {
        "leg": Filter("leg_id", int),
        "test": Filter("test"),
        "requirement": Filter("requirements__id", int),
    }

    @extend_schema(request=None, responses={201: s.VerificationSerializer})
    @action(detail=True, methods=["post"], url_path="run-scenario")
    def run_scenario(self, request, pk=None):
        """Run the PSC logic scenario this test case names; 201 with the new evidence."""
        # A refused scenario (none named, file gone, invalid) is a model ValidationError,
        # which the API's exception handler answers as 400 naming the field.
        verification = verify_with_scenario(self.get_object(), user=request.user)
        return Response(
            s.VerificationSerializer(verification, context=self.get_serializer_context()).data,
            status=status.HTTP_201_CREATED,
            headers={"Location": f"/api/v1/verifications/{verification.pk}/"},
        )


class TestLogViewSet(
    mixins.CreateModelMixin,
    mixins.ListModelMixin,
    mixins.RetrieveModelMixin,
    mixins.DestroyModelMixin,
    viewsets.GenericViewSet,
):
    queryset = TestLog.objects.all()
    serializer_class = s.TestLogSerializer
    delete_own = True  # evidence: deleted by its uploader or an owner
    query_filters = {"architecture": Filter("architecture_id", int)}

    def perform_create(self, serializer):
        serializer.save(uploaded_by=self.request.user)

    @extend_schema(
        request={"multipart/form-data": s.TestLogUploadSerializer},
        responses={201: s.TestLogSerializer},
    )
    @action(detail=False, methods=["post"], parser_classes=[parsers.MultiPartParser])
    def upload(self, request):
        """Upload a test log file (CSV metric,value or JSON); errors name the line."""
        upload = s.TestLogUploadSerializer(data=request.data, context=self.get_serializer_context())
        upload.is_valid(raise_exception=True)
        data = upload.validated_data
        architecture = None
        if data["architecture"] is not None:
            visible = access.visible(Architecture.objects.all(), request.user)
            architecture = visible.filter(pk=data["architecture"]).first()
            if architecture is None:
                raise ValidationError({"architecture": [f"no architecture {data['architecture']}"]})
        related = [architecture] if architecture is not None else []
        project = target_project_id(request, data["project"], related=related)
        errors = access.check_same_project(project, {"architecture": architecture})
        if errors:
            raise ValidationError(errors)
        text = api_text(data["file"])
        try:
            values = parse_test_log(text, data["file"].name or "")
        except TestLogError as exc:
            raise ValidationError({"file": [str(exc)]}) from None
        log = TestLog.objects.create(
            project_id=project,
            name=data["name"],
            description=data["description"],
            values=values,
            file_name=(data["file"].name or "")[:255],
            architecture=architecture,
            uploaded_by=request.user,
        )
        return Response(
            s.TestLogSerializer(log).data,
            status=status.HTTP_201_CREATED,
            headers={"Location": f"/api/v1/test-logs/{log.pk}/"},
        )


class VerificationViewSet(
    mixins.CreateModelMixin,
    mixins.ListModelMixin,
    mixins.RetrieveModelMixin,
    mixins.DestroyModelMixin,
    viewsets.GenericViewSet,
):
    """Evidence: POST a test case with a run, a test log or a model validation; the verdict is
    computed."""

    queryset = Verification.objects.select_related(
        "test_case", "architecture", "run__architecture", "test_log", "validation__architecture"
    )
    serializer_class = s.VerificationSerializer
    delete_own = True  # jobs and evidence: deleted by their creator or an owner
    query_filters = {
        "test_case": Filter("test_case_id", int),
        "requirement": Filter("test_case__requirements__id", int),
        "verdict": Filter("verdict", choices=tuple(Verdict.values)),
        "architecture": Filter(
            "architecture_id", int, description="only the evidence judged on this architecture"
        ),
    }

    def perform_create(self, serializer):
        data = serializer.validated_data
        if data.get("run") is not None:
            serializer.instance = verify_with_run(
                data["test_case"], data["run"], user=self.request.user, note=data.get("note", "")
            )
        elif data.get("validation") is not None:
            serializer.instance = verify_with_validation(
                data["test_case"],
                data["validation"],
                user=self.request.user,
                note=data.get("note", ""),
            )
        else:
            serializer.instance = verify_with_test_log(
                data["test_case"],
                data["test_log"],
                user=self.request.user,
                note=data.get("note", ""),
            )


ROUTES = [
    ("requirements", RequirementViewSet, "requirement"),
    ("test-legs", TestLegViewSet, "testleg"),
    ("test-cases", TestCaseViewSet, "testcase"),
    ("test-logs", TestLogViewSet, "testlog"),
    ("verifications", VerificationViewSet, "verification"),
    *COMPLIANCE_ROUTES,
]

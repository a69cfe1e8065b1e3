"""The risk (RPN) and trade-off matrices API, with their summaries."""

from __future__ import annotations

from drf_spectacular.utils import (
    extend_schema,
)
from rest_framework import serializers, viewsets
from rest_framework.decorators import action
from rest_framework.response import Response

from evstudy.api.filters import Filter
from evstudy.api.serializers import (
    ModelCleanSerializer,
    project_field,
)
from tradestudy.models import (
    RiskCase,
    RiskMatrix,
    RiskRating,
    TradeOffCriterion,
    TradeOffMatrix,
    TradeOffScore,
)
from tradestudy.risk.services import risk_summary, trade_off_summary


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


class RiskMatrixViewSet(viewsets.ModelViewSet):
    queryset = RiskMatrix.objects.prefetch_related("architectures")
    serializer_class = RiskMatrixSerializer
    query_filters = {"name": Filter("name")}

    @extend_schema(responses={200: RiskSummarySerializer})
    @action(detail=True)
    def summary(self, request, pk=None):
        """RPN = S x O x D per rating, totals per architecture, ranking, preferred."""
        summary = risk_summary(self.get_object())
        names = {a.pk: a.name for a in summary.architectures}
        ratings = RiskRating.objects.filter(risk_case__matrix=summary.matrix)
        return Response(
            {
                "matrix": summary.matrix.pk,
                "rpn": [
                    {
                        "risk_case": r.risk_case_id,
                        "architecture": r.architecture_id,
                        "severity": r.severity,
                        "occurrence": r.occurrence,
                        "detection": r.detection,
                        "rpn": r.rpn,
                    }
                    for r in ratings
                ],
                "totals": {str(a.pk): total for a, total in summary.totals.items()},
                "ranking": [
                    {
                        "architecture": r.architecture.pk,
                        "architecture_name": names[r.architecture.pk],
                        "total": r.total,
                        "rank": r.rank,
                    }
                    for r in summary.ranking
                ],
                "preferred": summary.preferred.pk if summary.preferred else None,
                "missing": [{"risk_case": c.pk, "architecture": a.pk} for c, a in summary.missing],
            }
        )


class RiskCaseViewSet(viewsets.ModelViewSet):
    queryset = RiskCase.objects.all()
    serializer_class = RiskCaseSerializer
    query_filters = {"matrix": Filter("matrix_id", int)}


class RiskRatingViewSet(viewsets.ModelViewSet):
    queryset = RiskRating.objects.all()
    serializer_class = RiskRatingSerializer
    query_filters = {
        "risk_case": Filter("risk_case_id", int),
        "architecture": Filter("architecture_id", int),
        "matrix": Filter("risk_case__matrix_id", int),
    }


class TradeOffMatrixViewSet(viewsets.ModelViewSet):
    queryset = TradeOffMatrix.objects.prefetch_related("architectures")
    serializer_class = TradeOffMatrixSerializer
    query_filters = {"name": Filter("name")}

    @extend_schema(responses={200: TradeOffSummarySerializer})
    @action(detail=True)
    def summary(self, request, pk=None):
        """Raw and normalised scores, weighted totals and ranking (null while one is missing)."""
        summary = trade_off_summary(self.get_object())
        names = {a.pk: a.name for a in summary.architectures}
        result = summary.result
        return Response(
            {
                "matrix": summary.matrix.pk,
                "raw": {
                    criterion: {str(a.pk): value for a, value in row.items()}
                    for criterion, row in summary.raw.items()
                },
                "normalised": {
                    criterion: {str(a.pk): value for a, value in row.items()}
                    for criterion, row in result.normalised.items()
                }
                if result
                else None,
                "totals": {str(a.pk): t for a, t in result.totals.items()} if result else None,
                "ranking": [
                    {
                        "architecture": r.architecture.pk,
                        "architecture_name": names[r.architecture.pk],
                        "total": r.total,
                        "rank": r.rank,
                    }
                    for r in (result.ranking if result else [])
                ],
                "best": result.best.pk if result and result.best else None,
                "missing": [{"criterion": c.pk, "architecture": a.pk} for c, a in summary.missing],
            }
        )


class TradeOffCriterionViewSet(viewsets.ModelViewSet):
    queryset = TradeOffCriterion.objects.all()
    serializer_class = TradeOffCriterionSerializer
    query_filters = {"matrix": Filter("matrix_id", int)}


class TradeOffScoreViewSet(viewsets.ModelViewSet):
    queryset = TradeOffScore.objects.all()
    serializer_class = TradeOffScoreSerializer
    query_filters = {
        "criterion": Filter("criterion_id", int),
        "architecture": Filter("architecture_id", int),
    }


ROUTES = [
    ("risk-matrices", RiskMatrixViewSet, "riskmatrix"),
    ("risk-cases", RiskCaseViewSet, "riskcase"),
    ("risk-ratings", RiskRatingViewSet, "riskrating"),
    ("trade-off-matrices", TradeOffMatrixViewSet, "tradeoffmatrix"),
    ("trade-off-criteria", TradeOffCriterionViewSet, "tradeoffcriterion"),
    ("trade-off-scores", TradeOffScoreViewSet, "tradeoffscore"),
]

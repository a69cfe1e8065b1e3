"""Risk assessment (RPN matrix) and the weighted trade-off matrix for choosing an architecture."""

from __future__ import annotations

from django.core.exceptions import ValidationError
from django.core.validators import MaxValueValidator, MinValueValidator
from django.db import models

from evstudy.projects.models import project_field, unique_in_project
from tradestudy.architectures.models import Architecture
from tradestudy.choices import CriterionKind, Direction, Normalisation, RiskCategory

RATING_VALIDATORS = [MinValueValidator(1), MaxValueValidator(10)]


class RiskMatrix(models.Model):
    """One risk assessment: the candidate architectures and the risk cases they are rated on."""

    name = models.CharField(max_length=200, help_text="unique in the project")
    description = models.TextField(blank=True)
    architectures = models.ManyToManyField(Architecture, related_name="risk_matrices")
    created_at = models.DateTimeField(auto_now_add=True)

    project = project_field()

    project_path = "project"

    class Meta:
        ordering = ["name"]
        verbose_name_plural = "risk matrices"
        constraints = [
            models.UniqueConstraint(fields=["project", "name"], name="risk_matrix_name_per_project")
        ]

    def __str__(self) -> str:
        return self.name

    def clean(self) -> None:
        super().clean()
        unique_in_project(self, "name")


class RiskCase(models.Model):
    """A failure mode or programme risk every candidate is rated on."""

    matrix = models.ForeignKey(RiskMatrix, on_delete=models.CASCADE, related_name="risk_cases")
    name = models.CharField(max_length=200)
    category = models.CharField(max_length=20, choices=RiskCategory, default=RiskCategory.OTHER)
    description = models.TextField(blank=True)
    order = models.PositiveIntegerField(default=0)

    project_path = "matrix__project"

    class Meta:
        ordering = ["matrix", "order", "name"]
        constraints = [
            models.UniqueConstraint(fields=["matrix", "name"], name="risk_case_unique_per_matrix")
        ]

    def __str__(self) -> str:
        return self.name


class RiskRating(models.Model):
    """Severity, occurrence and detection (1-10 each) of one risk case for one architecture."""

    risk_case = models.ForeignKey(RiskCase, on_delete=models.CASCADE, related_name="ratings")
    architecture = models.ForeignKey(
        Architecture, on_delete=models.CASCADE, related_name="risk_ratings"
    )
    severity = models.PositiveSmallIntegerField(validators=RATING_VALIDATORS)
    occurrence = models.PositiveSmallIntegerField(validators=RATING_VALIDATORS)
    detection = models.PositiveSmallIntegerField(validators=RATING_VALIDATORS)
    rationale = models.TextField(blank=True)

    project_path = "risk_case__matrix__project"

    class Meta:
        ordering = ["risk_case", "architecture"]
        constraints = [
            models.UniqueConstraint(
                fields=["risk_case", "architecture"], name="risk_rating_unique_per_architecture"
            ),
            models.CheckConstraint(
                condition=models.Q(severity__gte=1, severity__lte=10)
                & models.Q(occurrence__gte=1, occurrence__lte=10)
                & models.Q(detection__gte=1, detection__lte=10),
                name="risk_rating_1_10",
            ),
        ]

    def __str__(self) -> str:
        return f"{self.risk_case} / {self.architecture}: RPN {self.rpn or '-'}"

    @property
    def rpn(self) -> int | None:
        """Risk priority number S x O x D (None until all three are rated)."""
        if None in (self.severity, self.occurrence, self.detection):
            return None
        return self.severity * self.occurrence * self.detection


class TradeOffMatrix(models.Model):
    """Weighted criteria, each normalised over the candidates, summed to one total each."""

    name = models.CharField(max_length=200, help_text="unique in the project")
    description = models.TextField(blank=True)
    architectures = models.ManyToManyField(Architecture, related_name="trade_off_matrices")
    risk_matrix = models.ForeignKey(
        RiskMatrix,
        on_delete=models.SET_NULL,
        null=True,
        blank=True,
        help_text="source of the total RPN for criteria of kind 'risk'",
    )
    normalisation = models.CharField(
        max_length=20, choices=Normalisation, default=Normalisation.MIN_MAX
    )
    created_at = models.DateTimeField(auto_now_add=True)

    project = project_field()

    project_path = "project"

    class Meta:
        ordering = ["name"]
        verbose_name_plural = "trade-off matrices"
        constraints = [
            models.UniqueConstraint(
                fields=["project", "name"], name="trade_off_matrix_name_per_project"
            )
        ]

    def __str__(self) -> str:
        return self.name

    def clean(self) -> None:
        super().clean()
        unique_in_project(self, "name")


class TradeOffCriterion(models.Model):
    """One column of the trade-off matrix."""

    matrix = models.ForeignKey(TradeOffMatrix, on_delete=models.CASCADE, related_name="criteria")
    name = models.CharField(max_length=100)
    kind = models.CharField(max_length=20, choices=CriterionKind, default=CriterionKind.MANUAL)
    metric = models.CharField(
        max_length=50, blank=True, help_text="simulated: a simcore result key, e.g. ivm60_s"
    )
    test = models.CharField(
        max_length=20, blank=True, help_text="simulated: the test whose run gives the metric"
    )
    unit = models.CharField(max_length=30, blank=True)
    direction = models.CharField(max_length=10, choices=Direction)
    weight = models.FloatField(validators=[MinValueValidator(0)])
    order = models.PositiveIntegerField(default=0)

    project_path = "matrix__project"

    class Meta:
        ordering = ["matrix", "order", "name"]
        verbose_name_plural = "trade-off criteria"
        constraints = [
            models.UniqueConstraint(fields=["matrix", "name"], name="criterion_unique_per_matrix"),
            models.CheckConstraint(condition=models.Q(weight__gte=0), name="criterion_weight_ge_0"),
        ]

    def __str__(self) -> str:
        return f"{self.name} (x{self.weight:g})"

    def clean(self) -> None:
        super().clean()
        if self.kind == CriterionKind.SIMULATED and not self.metric:
            raise ValidationError({"metric": "a simulated criterion needs a simcore result key"})


class TradeOffScore(models.Model):
    """The raw figure of one architecture on one criterion (before normalisation)."""

    criterion = models.ForeignKey(
        TradeOffCriterion, on_delete=models.CASCADE, related_name="scores"
    )
    architecture = models.ForeignKey(
        Architecture, on_delete=models.CASCADE, related_name="trade_off_scores"
    )
    value = models.FloatField()
    note = models.TextField(blank=True)

    project_path = "criterion__matrix__project"

    class Meta:
        ordering = ["criterion", "architecture"]
        constraints = [
            models.UniqueConstraint(
                fields=["criterion", "architecture"], name="score_unique_per_architecture"
            )
        ]

    def __str__(self) -> str:
        return f"{self.criterion.name} / {self.architecture}: {self.value:g}"

"""Admin for the component library, architectures, studies, runs, risk and trade-off matrices."""

import json

from django.contrib import admin
from django.utils.html import format_html

from tradestudy.models import (
    Architecture,
    Battery,
    CalibrationJob,
    DriveCycle,
    DriveLog,
    DriveUnit,
    IdempotencyKey,
    RiskCase,
    RiskMatrix,
    RiskRating,
    Run,
    RunSeries,
    Study,
    Sweep,
    TradeOffCriterion,
    TradeOffMatrix,
    TradeOffScore,
    ValidationRun,
    VehicleBody,
)
from tradestudy.risk.services import risk_summary, trade_off_summary
from tradestudy.spec_fields import spec_help


class SpecHelpMixin:
    """Help texts of spec columns from simcore's schema (doc, bounds, default)."""

    def formfield_for_dbfield(self, db_field, request, **kwargs):
        formfield = super().formfield_for_dbfield(db_field, request, **kwargs)
        if formfield is not None and db_field.name in self.model.spec_keys():
            formfield.help_text = spec_help(self.model.spec_section, db_field.name)
        return formfield


@admin.register(DriveUnit)
class DriveUnitAdmin(SpecHelpMixin, admin.ModelAdmin):
    list_display = ("__str__", "maker", "gear_ratio", "peak_power_kw", "peak_torque_nm")
    search_fields = ("name", "maker")


@admin.register(VehicleBody)
class VehicleBodyAdmin(SpecHelpMixin, admin.ModelAdmin):
    list_display = ("name", "mass_kg", "wheelbase_m", "drag_coefficient", "frontal_area_m2")
    search_fields = ("name",)


@admin.register(Battery)
class BatteryAdmin(SpecHelpMixin, admin.ModelAdmin):
    list_display = ("name", "capacity_kwh", "nominal_voltage_v", "initial_soc")
    search_fields = ("name",)


@admin.register(DriveCycle)
class DriveCycleAdmin(admin.ModelAdmin):
    list_display = ("name", "source", "samples", "duration", "distance")
    list_filter = ("source",)
    search_fields = ("name",)

    @admin.display(description="samples")
    def samples(self, obj):
        return len(obj.time_s or [])

    @admin.display(description="duration, s")
    def duration(self, obj):
        return f"{obj.duration_s:g}"

    @admin.display(description="distance, km")
    def distance(self, obj):
        return f"{obj.distance_m / 1000:.2f}"


@admin.register(Architecture)
class ArchitectureAdmin(admin.ModelAdmin):
    list_display = ("name", "layout", "body", "front_drive_unit", "rear_drive_unit", "strategy")
    search_fields = ("name",)
    readonly_fields = ("created_at", "updated_at", "spec_document")
    list_select_related = ("body", "front_drive_unit", "rear_drive_unit")

    @admin.display(description="vehicle-spec/1 document")
    def spec_document(self, obj):
        if obj is None or obj.pk is None:
            return "-"
        return format_html("<pre>{}</pre>", json.dumps(obj.to_spec(), indent=2))


class RunInline(admin.TabularInline):
    model = Run
    extra = 0
    fields = ("architecture", "test", "strategy", "regen", "status", "progress", "finished_at")
    readonly_fields = fields
    show_change_link = True

    def has_add_permission(self, request, obj=None):
        return False


@admin.register(Study)
class StudyAdmin(admin.ModelAdmin):
    list_display = ("name", "status", "progress", "created_at", "created_by")
    list_filter = ("status",)
    filter_horizontal = ("architectures",)
    readonly_fields = ("uuid", "status", "progress", "started_at", "finished_at")
    inlines = [RunInline]


class RunSeriesInline(admin.TabularInline):
    model = RunSeries
    extra = 0
    fields = ("part", "samples", "names")
    readonly_fields = fields

    def has_add_permission(self, request, obj=None):
        return False


@admin.register(Run)
class RunAdmin(admin.ModelAdmin):
    list_display = ("id", "architecture", "test", "strategy", "regen", "status", "progress")
    list_filter = ("status", "test", "strategy")
    readonly_fields = (
        "id",
        "created_at",
        "attempts",
        "claim_token",
        "claimed_at",
        "worker",
        "wall_time_s",
    )
    list_select_related = ("architecture",)
    inlines = [RunSeriesInline]


@admin.register(RunSeries)
class RunSeriesAdmin(admin.ModelAdmin):
    list_display = ("run", "part", "samples")
    fields = ("run", "part", "samples", "names")
    readonly_fields = fields

    def has_add_permission(self, request):
        return False


@admin.register(IdempotencyKey)
class IdempotencyKeyAdmin(admin.ModelAdmin):
    list_display = ("key", "user", "endpoint", "run", "study", "created_at")
    search_fields = ("key", "user__username")
    readonly_fields = (
        "user",
        "key",
        "endpoint",
        "fingerprint",
        "run",
        "study",
        "sweep",
        "validation",
        "calibration",
        "created_at",
    )

    def has_add_permission(self, request):
        return False


class RiskCaseInline(admin.TabularInline):
    model = RiskCase
    extra = 0


@admin.register(RiskMatrix)
class RiskMatrixAdmin(admin.ModelAdmin):
    list_display = ("name", "preferred_architecture")
    filter_horizontal = ("architectures",)
    inlines = [RiskCaseInline]
    readonly_fields = ("totals",)

    @admin.display(description="preferred (lowest total RPN)")
    def preferred_architecture(self, obj):
        return risk_summary(obj).preferred or "-"

    @admin.display(description="total RPN and rank")
    def totals(self, obj):
        if obj is None or obj.pk is None:
            return "-"
        summary = risk_summary(obj)
        lines = [f"{r.rank}. {r.architecture}: {r.total}" for r in summary.ranking]
        lines += [f"not rated: {case} / {arch}" for case, arch in summary.missing]
        return format_html("<pre>{}</pre>", "\n".join(lines) or "-")


class RiskRatingInline(admin.TabularInline):
    model = RiskRating
    extra = 0
    fields = ("architecture", "severity", "occurrence", "detection", "rpn", "rationale")
    readonly_fields = ("rpn",)


@admin.register(RiskCase)
class RiskCaseAdmin(admin.ModelAdmin):
    list_display = ("name", "matrix", "category", "order")
    list_filter = ("matrix", "category")
    inlines = [RiskRatingInline]


@admin.register(RiskRating)
class RiskRatingAdmin(admin.ModelAdmin):
    list_display = ("risk_case", "architecture", "severity", "occurrence", "detection", "rpn")
    list_filter = ("risk_case__matrix", "architecture")


class TradeOffCriterionInline(admin.TabularInline):
    model = TradeOffCriterion
    extra = 0


@admin.register(TradeOffMatrix)
class TradeOffMatrixAdmin(admin.ModelAdmin):
    list_display = ("name", "normalisation", "risk_matrix")
    filter_horizontal = ("architectures",)
    inlines = [TradeOffCriterionInline]
    readonly_fields = ("weighted_totals",)

    @admin.display(description="weighted totals (best 1)")
    def weighted_totals(self, obj):
        if obj is None or obj.pk is None:
            return "-"
        summary = trade_off_summary(obj)
        if summary.result is None:
            lines = [f"no score yet: {c.name} / {a}" for c, a in summary.missing]
        else:
            lines = [f"{r.rank}. {r.architecture}: {r.total:.3f}" for r in summary.result.ranking]
        return format_html("<pre>{}</pre>", "\n".join(lines) or "-")


class TradeOffScoreInline(admin.TabularInline):
    model = TradeOffScore
    extra = 0


@admin.register(TradeOffCriterion)
class TradeOffCriterionAdmin(admin.ModelAdmin):
    list_display = ("name", "matrix", "kind", "metric", "direction", "weight")
    list_filter = ("matrix", "kind")
    inlines = [TradeOffScoreInline]


@admin.register(TradeOffScore)
class TradeOffScoreAdmin(admin.ModelAdmin):
    list_display = ("criterion", "architecture", "value")
    list_filter = ("criterion__matrix",)


JOB_FIELDS = (
    "id",
    "status",
    "progress",
    "error",
    "created_at",
    "started_at",
    "finished_at",
    "wall_time_s",
    "attempts",
    "claim_token",
    "claimed_at",
    "worker",
    "simcore_version",
)


@admin.register(DriveLog)
class DriveLogAdmin(admin.ModelAdmin):
    list_display = ("name", "architecture", "samples", "duration_s", "created_at")
    search_fields = ("name",)
    exclude = ("data",)
    readonly_fields = ("samples", "duration_s", "signals", "names", "file_name", "created_at")


@admin.register(ValidationRun)
class ValidationRunAdmin(admin.ModelAdmin):
    list_display = ("id", "architecture", "log", "status", "progress", "created_at")
    list_filter = ("status",)
    exclude = ("overlays",)
    readonly_fields = (*JOB_FIELDS, "results", "overlay_names")
    list_select_related = ("architecture", "log")


@admin.register(CalibrationJob)
class CalibrationJobAdmin(admin.ModelAdmin):
    list_display = ("id", "architecture", "status", "calibrated_architecture", "created_at")
    list_filter = ("status",)
    readonly_fields = (*JOB_FIELDS, "results", "calibrated_architecture")
    list_select_related = ("architecture", "calibrated_architecture")


@admin.register(Sweep)
class SweepAdmin(admin.ModelAdmin):
    list_display = ("name", "architecture", "status", "progress", "points", "created_at")
    list_filter = ("status",)
    readonly_fields = (
        "uuid",
        "status",
        "progress",
        "points",
        "submitted_at",
        "started_at",
        "finished_at",
        "simcore_version",
    )

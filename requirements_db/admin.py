"""Admin for requirements, test legs, test cases, evidence and the change history."""

from django.contrib import admin
from django.utils.html import format_html_join

from requirements_db.history import history_of
from requirements_db.models import (
    ChangeRecord,
    Requirement,
    TestCase,
    TestLeg,
    TestLog,
    Verification,
)
from requirements_db.status import requirement_status, staleness


class HistoryMixin:
    """Shows a row's change history (newest first) on its change page."""

    @admin.display(description="change history")
    def change_history(self, obj):
        if obj is None or obj.pk is None:
            return "-"
        rows = [
            (
                r.changed_at.strftime("%Y-%m-%d %H:%M"),
                r.changed_by_name or "-",
                r.action,
                r.summary(),
            )
            for r in history_of(obj)[:50]
        ]
        return format_html_join("", "<p><b>{}</b> {} {}<br><pre>{}</pre></p>", rows) or "-"


class TestCaseInline(admin.TabularInline):
    model = TestCase.requirements.through
    extra = 0
    verbose_name = "test case"
    verbose_name_plural = "verified by test cases"


@admin.register(Requirement)
class RequirementAdmin(HistoryMixin, admin.ModelAdmin):
    list_display = (
        "identifier",
        "title",
        "category",
        "verification_method",
        "vmodel_level",
        "criterion_text",
        "parent",
        "status",
    )
    list_filter = ("category", "verification_method", "vmodel_level")
    search_fields = ("identifier", "title", "text")
    autocomplete_fields = ("parent",)
    readonly_fields = ("created_at", "updated_at", "change_history")
    inlines = [TestCaseInline]

    @admin.display(description="verification status")
    def status(self, obj):
        return requirement_status(obj).status

    fieldsets = (
        (None, {"fields": ("identifier", "title", "text", "category", "parent")}),
        ("Verification", {"fields": ("verification_method", "vmodel_level")}),
        ("Measurable criterion", {"fields": ("metric", "comparator", "threshold", "unit")}),
        ("History", {"fields": ("created_at", "updated_at", "change_history")}),
    )


@admin.register(TestLeg)
class TestLegAdmin(admin.ModelAdmin):
    list_display = ("identifier", "name", "kind", "order")
    list_filter = ("kind",)
    search_fields = ("identifier", "name")


@admin.register(TestCase)
class TestCaseAdmin(HistoryMixin, admin.ModelAdmin):
    list_display = ("identifier", "title", "leg", "test", "criterion_text")
    list_filter = ("leg", "test")
    search_fields = ("identifier", "title", "description")
    filter_horizontal = ("requirements",)
    readonly_fields = ("created_at", "updated_at", "change_history")
    fieldsets = (
        (None, {"fields": ("identifier", "title", "leg", "description", "requirements")}),
        (
            "Procedure",
            {"fields": ("required_signals", "procedure", "post_processing", "passing_criteria")},
        ),
        ("Verdict", {"fields": ("test", "scenario", "metric", "comparator", "threshold", "unit")}),
        ("History", {"fields": ("created_at", "updated_at", "change_history")}),
    )


@admin.register(ChangeRecord)
class ChangeRecordAdmin(admin.ModelAdmin):
    list_display = ("changed_at", "object_repr", "action", "changed_by_name")
    list_filter = ("action", "content_type")
    search_fields = ("object_repr", "changed_by_name")
    readonly_fields = [f.name for f in ChangeRecord._meta.fields]

    # The history is a record of what happened; it is not edited by hand.
    def has_add_permission(self, request):
        return False

    def has_change_permission(self, request, obj=None):
        return False

    def has_delete_permission(self, request, obj=None):
        return False


@admin.register(TestLog)
class TestLogAdmin(admin.ModelAdmin):
    list_display = ("name", "architecture", "file_name", "created_at", "uploaded_by")
    search_fields = ("name", "file_name")
    readonly_fields = ("created_at",)


@admin.register(Verification)
class VerificationAdmin(admin.ModelAdmin):
    list_display = (
        "test_case",
        "source",
        "architecture",
        "measured_value",
        "criterion_text",
        "verdict",
        "judged_at",
    )
    list_filter = ("verdict", "architecture")
    search_fields = ("test_case__identifier",)
    readonly_fields = [f.name for f in Verification._meta.fields] + ["stale_reasons"]

    # A verdict is computed from the evidence (requirements_db.verification.verify_with_*), so it
    # is made through the API or the pages, never typed in.
    def has_add_permission(self, request):
        return False

    def has_change_permission(self, request, obj=None):
        return False

    @admin.display(description="stale because")
    def stale_reasons(self, obj):
        if obj is None or obj.pk is None:
            return "-"
        return "; ".join(staleness(obj)) or "current"

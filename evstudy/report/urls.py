"""The comparison's exports and report, beside the comparison page (/architectures/compare/)."""

from django.urls import path

from evstudy.report import views

app_name = "report"

urlpatterns = [
    path("architectures/compare/export/", views.compare_export, name="compare-export"),
    path("architectures/compare/report/", views.compare_report, name="compare-report"),
]

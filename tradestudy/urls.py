"""URLs of the trade-study pages (namespace ``tradestudy``)."""

from django.urls import path

from . import analysis_views, cycle_views, views

app_name = "tradestudy"

urlpatterns = [
    path("architectures/compare/", views.compare, name="compare"),
    path("architectures/compare/run-missing/", views.run_missing, name="run-missing"),
    path("architectures/new/", views.architecture_new, name="architecture-new"),
    path("studies/", views.study_list, name="study-list"),
    path("studies/new/", views.study_new, name="study-new"),
    path("studies/<uuid:uuid>/", views.study_detail, name="study-detail"),
    path("runs/<uuid:pk>/", views.run_detail, name="run-detail"),
    path("risk/", views.risk_list, name="risk-list"),
    path("risk/<int:pk>/", views.risk_detail, name="risk-detail"),
    path("trade-off/<int:pk>/", views.trade_off_detail, name="trade-off-detail"),
    path(
        "architectures/import-fastsim/",
        analysis_views.architecture_import_fastsim,
        name="architecture-import-fastsim",
    ),
    path("cycles/", cycle_views.cycle_list, name="cycle-list"),
    path("cycles/<int:pk>/", cycle_views.cycle_detail, name="cycle-detail"),
    path("cycles/<int:pk>/run/", cycle_views.cycle_run, name="cycle-run"),
    path("validations/", analysis_views.validation_list, name="validation-list"),
    path("validations/new/", analysis_views.validation_new, name="validation-new"),
    path("validations/<uuid:pk>/", analysis_views.validation_detail, name="validation-detail"),
    path(
        "validations/<uuid:pk>/attach/",
        analysis_views.validation_attach,
        name="validation-attach",
    ),
    path("sweeps/", analysis_views.sweep_list, name="sweep-list"),
    path("sweeps/new/", analysis_views.sweep_new, name="sweep-new"),
    path("sweeps/<uuid:uuid>/", analysis_views.sweep_detail, name="sweep-detail"),
    path("sweeps/<uuid:uuid>/submit/", analysis_views.sweep_submit, name="sweep-submit"),
    path("calibrations/", analysis_views.calibration_list, name="calibration-list"),
    path("calibrations/new/", analysis_views.calibration_new, name="calibration-new"),
    path("calibrations/<uuid:pk>/", analysis_views.calibration_detail, name="calibration-detail"),
]

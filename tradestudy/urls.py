"""URLs of the trade-study pages (namespace ``tradestudy``)."""

from django.urls import path

from tradestudy.architectures import edit as architecture_edit
from tradestudy.architectures import views as architecture_views
from tradestudy.calibration import views as calibration_views
from tradestudy.jobs import views as run_views
from tradestudy.library import part_views
from tradestudy.library import views as library_views
from tradestudy.risk import views as risk_views
from tradestudy.studies import views as study_views
from tradestudy.sweeps import views as sweep_views
from tradestudy.validation import views as validation_views

app_name = "tradestudy"

urlpatterns = [
    path("architectures/", architecture_views.architecture_list, name="architecture-list"),
    path(
        "architectures/<int:pk>/",
        architecture_views.architecture_detail,
        name="architecture-detail",
    ),
    path("architectures/compare/", architecture_views.compare, name="compare"),
    path("architectures/compare/run-missing/", architecture_views.run_missing, name="run-missing"),
    path("architectures/new/", architecture_views.architecture_new, name="architecture-new"),
    path("studies/", study_views.study_list, name="study-list"),
    path("studies/new/", study_views.study_new, name="study-new"),
    path("studies/<uuid:uuid>/", study_views.study_detail, name="study-detail"),
    path("runs/<uuid:pk>/", run_views.run_detail, name="run-detail"),
    path("risk/", risk_views.risk_list, name="risk-list"),
    path("risk/<int:pk>/", risk_views.risk_detail, name="risk-detail"),
    path("trade-off/<int:pk>/", risk_views.trade_off_detail, name="trade-off-detail"),
    path(
        "architectures/import-fastsim/",
        architecture_views.architecture_import_fastsim,
        name="architecture-import-fastsim",
    ),
    path("cycles/", library_views.cycle_list, name="cycle-list"),
    path("cycles/<int:pk>/", library_views.cycle_detail, name="cycle-detail"),
    path("cycles/<int:pk>/run/", library_views.cycle_run, name="cycle-run"),
    path("validations/", validation_views.validation_list, name="validation-list"),
    path("validations/new/", validation_views.validation_new, name="validation-new"),
    path("validations/<uuid:pk>/", validation_views.validation_detail, name="validation-detail"),
    path("sweeps/", sweep_views.sweep_list, name="sweep-list"),
    path("sweeps/new/", sweep_views.sweep_new, name="sweep-new"),
    path("sweeps/<uuid:uuid>/", sweep_views.sweep_detail, name="sweep-detail"),
    path("sweeps/<uuid:uuid>/submit/", sweep_views.sweep_submit, name="sweep-submit"),
    path("calibrations/", calibration_views.calibration_list, name="calibration-list"),
    path("calibrations/new/", calibration_views.calibration_new, name="calibration-new"),
    path(
        "calibrations/<uuid:pk>/", calibration_views.calibration_detail, name="calibration-detail"
    ),
    # library parts
    path(
        "library/drive-units/", part_views.part_list, {"kind": "drive-unit"}, name="drive-unit-list"
    ),
    path(
        "library/drive-units/new/",
        part_views.part_new,
        {"kind": "drive-unit"},
        name="drive-unit-new",
    ),
    path(
        "library/drive-units/<int:pk>/",
        part_views.part_detail,
        {"kind": "drive-unit"},
        name="drive-unit-detail",
    ),
    path(
        "library/drive-units/<int:pk>/edit/",
        part_views.part_edit,
        {"kind": "drive-unit"},
        name="drive-unit-edit",
    ),
    path("library/bodies/", part_views.part_list, {"kind": "body"}, name="body-list"),
    path("library/bodies/new/", part_views.part_new, {"kind": "body"}, name="body-new"),
    path("library/bodies/<int:pk>/", part_views.part_detail, {"kind": "body"}, name="body-detail"),
    path("library/bodies/<int:pk>/edit/", part_views.part_edit, {"kind": "body"}, name="body-edit"),
    path("library/batteries/", part_views.part_list, {"kind": "battery"}, name="battery-list"),
    path("library/batteries/new/", part_views.part_new, {"kind": "battery"}, name="battery-new"),
    path(
        "library/batteries/<int:pk>/",
        part_views.part_detail,
        {"kind": "battery"},
        name="battery-detail",
    ),
    path(
        "library/batteries/<int:pk>/edit/",
        part_views.part_edit,
        {"kind": "battery"},
        name="battery-edit",
    ),
    # architecture edit and spec document
    path(
        "architectures/<int:pk>/edit/",
        architecture_edit.architecture_edit,
        name="architecture-edit",
    ),
    path(
        "architectures/<int:pk>/spec.json",
        architecture_edit.architecture_spec_download,
        name="architecture-spec-download",
    ),
    path(
        "architectures/<int:pk>/spec/",
        architecture_edit.architecture_spec_upload,
        name="architecture-spec-upload",
    ),
]

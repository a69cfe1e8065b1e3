"""URLs of the requirements pages (namespace ``requirements_db``)."""

from django.urls import path

from . import compliance_views, validation_evidence, views

app_name = "requirements_db"

urlpatterns = [
    path("requirements/", views.dashboard, name="dashboard"),
    path("requirements/matrix/", views.matrix, name="matrix"),
    path("requirements/compliance/", compliance_views.compliance_matrix, name="compliance"),
    path("requirements/import/", views.import_requirements, name="import"),
    path("requirements/scenarios/run/", views.run_all_scenarios, name="run-all-scenarios"),
    path(
        "requirements/projects/<int:pk>/design-of-record/",
        views.choose_design_of_record,
        name="design-of-record",
    ),
    path("requirements/<int:pk>/", views.requirement_detail, name="requirement-detail"),
    path(
        "requirements/<int:requirement_pk>/test-cases/<int:pk>/attach-run/",
        views.attach_run,
        name="attach-run",
    ),
    path("test-cases/<int:pk>/run-scenario/", views.run_scenario, name="run-scenario"),
    path(
        "validations/<uuid:pk>/attach/",
        validation_evidence.validation_attach,
        name="validation-attach",
    ),
]

"""URLs of the trade-study pages (namespace ``tradestudy``)."""

from django.urls import path

from . import views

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
]

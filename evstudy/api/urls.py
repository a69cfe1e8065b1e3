"""/api/v1/: every app's viewsets on one router, and the OpenAPI schema."""

from django.urls import path
from drf_spectacular.views import SpectacularAPIView
from rest_framework.routers import DefaultRouter

from evstudy.projects.api import ROUTES as PROJECT_ROUTES
from requirements_db.api.views import ROUTES as REQUIREMENT_ROUTES
from tradestudy.api.routes import ROUTES as TRADESTUDY_ROUTES

app_name = "api"

router = DefaultRouter()
for prefix, viewset, basename in (
    *PROJECT_ROUTES,
    *TRADESTUDY_ROUTES,
    *REQUIREMENT_ROUTES,
):
    router.register(prefix, viewset, basename=basename)

urlpatterns = [
    path("schema/", SpectacularAPIView.as_view(api_version="1"), name="schema"),
    *router.urls,
]

"""/api/v1/: every app's viewsets on one router, the OpenAPI schema, and its Swagger UI and Redoc
pages (evstudy.api.docs)."""

from django.urls import path
from drf_spectacular.views import SpectacularAPIView
from rest_framework.routers import DefaultRouter

from evstudy.api.docs import RedocView, SwaggerView
from evstudy.projects.api import ROUTES as PROJECT_ROUTES
from requirements_db.api.views import ROUTES as REQUIREMENT_ROUTES
from tradestudy.api.routes import ROUTES as TRADESTUDY_ROUTES

app_name = "api"

# Besides the viewsets, the API root lists these URL names of the namespace.
DOCUMENTATION = {"schema": "schema", "docs": "docs", "redoc": "redoc"}


class Router(DefaultRouter):
    def get_api_root_view(self, api_urls=None):
        list_name = self.routes[0].name
        api_root_dict = {
            prefix: list_name.format(basename=basename) for prefix, _, basename in self.registry
        }
        return self.APIRootView.as_view(api_root_dict={**api_root_dict, **DOCUMENTATION})


router = Router()
for prefix, viewset, basename in (
    *PROJECT_ROUTES,
    *TRADESTUDY_ROUTES,
    *REQUIREMENT_ROUTES,
):
    router.register(prefix, viewset, basename=basename)

urlpatterns = [
    path("schema/", SpectacularAPIView.as_view(api_version="1"), name="schema"),
    path("docs/", SwaggerView.as_view(), name="docs"),
    path("redoc/", RedocView.as_view(), name="redoc"),
    *router.urls,
]

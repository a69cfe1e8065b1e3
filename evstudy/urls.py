"""URL configuration: the pages (home, login, projects, trade study, requirements), the admin
and the REST API (/api/v1/)."""

from django.contrib import admin
from django.urls import include, path

urlpatterns = [
    path("", include("evstudy.web.urls")),
    path("", include("evstudy.projects.urls", namespace="projects")),
    path("", include("evstudy.report.urls", namespace="report")),
    path("", include("tradestudy.urls", namespace="tradestudy")),
    path("", include("requirements_db.urls", namespace="requirements_db")),
    path("admin/", admin.site.urls),
    path("api/v1/", include("evstudy.api.urls", namespace="api")),
]

handler404 = "evstudy.api.exceptions.not_found"

"""URL configuration: the admin and the REST API (/api/v1/); the apps add their pages here."""

from django.contrib import admin
from django.urls import include, path
from django.views.generic import RedirectView

urlpatterns = [
    # Until the comparison pages exist, the admin is the way in.
    path("", RedirectView.as_view(url="/admin/", permanent=False)),
    path("admin/", admin.site.urls),
    path("api/v1/", include("evstudy.api.urls", namespace="api")),
]

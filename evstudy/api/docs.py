"""The API's Swagger UI (/api/v1/docs/) and Redoc (/api/v1/redoc/) pages: drf-spectacular's views
with their scripts from drf-spectacular-sidecar (SPECTACULAR_SETTINGS), under a
Content-Security-Policy that lets them load nothing from another host: Redoc shows its maker's
logo from a CDN otherwise, and a deployment may be offline."""

from drf_spectacular.views import SpectacularRedocView, SpectacularSwaggerView

# Their own inline scripts and styles, data: images and Redoc's blob: search worker; all else
# from this host.
SAME_HOST_ONLY = "default-src 'self' 'unsafe-inline' data: blob:; frame-ancestors 'none'"


class SameHostOnly:
    def finalize_response(self, request, response, *args, **kwargs):
        response = super().finalize_response(request, response, *args, **kwargs)
        response["Content-Security-Policy"] = SAME_HOST_ONLY
        return response


class SwaggerView(SameHostOnly, SpectacularSwaggerView):
    url_name = "api:schema"


class RedocView(SameHostOnly, SpectacularRedocView):
    url_name = "api:schema"
    # drf-spectacular's page without its web fonts from another host
    template_name = "web/redoc.html"

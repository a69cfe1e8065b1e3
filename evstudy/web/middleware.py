"""Server-Timing: how long the server took for each page, visible in the browser's network
panel and read by scripts/page_times.py; and the pages gzipped for a browser that accepts it."""

from __future__ import annotations

import time
from collections.abc import Callable

from django.http import HttpRequest, HttpResponse
from django.middleware.gzip import GZipMiddleware


class ServerTimingMiddleware:
    def __init__(self, get_response: Callable[[HttpRequest], HttpResponse]):
        self.get_response = get_response

    def __call__(self, request: HttpRequest) -> HttpResponse:
        start = time.perf_counter()
        response = self.get_response(request)
        elapsed_ms = (time.perf_counter() - start) * 1000.0
        response["Server-Timing"] = f"app;dur={elapsed_ms:.1f}"
        return response


class PageGZipMiddleware(GZipMiddleware):
    """Django's gzip, with its padding against BREACH, for the HTML pages (a chart page carries
    its chart specs: a tenth of the size gzipped). The API's JSON, CSV and other bodies go as
    they are."""

    def process_response(self, request: HttpRequest, response: HttpResponse) -> HttpResponse:
        if not response.get("Content-Type", "").startswith("text/html"):
            return response
        return super().process_response(request, response)

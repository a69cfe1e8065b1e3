"""Serve plotly.js from the installed plotly package, so no page ever needs a CDN.

The file is published at ``static/vendor/plotly-<version>/plotly.min.js``: the version in the
path lets it be cached for a year (evstudy.web.headers), and a new plotly release
gets a new URL. collectstatic copies it like any other static file.
"""

from __future__ import annotations

import importlib.util
import re
from functools import cache
from pathlib import Path

from django.contrib.staticfiles.finders import BaseFinder
from django.core.files.storage import FileSystemStorage

FILE_NAME = "plotly.min.js"


@cache
def plotly_package_data() -> Path:
    # find_spec locates the package without importing it (plotly's import is not free).
    spec = importlib.util.find_spec("plotly")
    if spec is None or spec.origin is None:
        raise RuntimeError("the plotly package is not installed (pyproject dependency)")
    return Path(spec.origin).parent / "package_data"


@cache
def plotlyjs_version() -> str:
    """The bundled plotly.js version, from the file's licence header."""
    with open(plotly_package_data() / FILE_NAME, encoding="utf-8") as handle:
        head = handle.read(200)
    match = re.search(r"plotly\.js v(\d+\.\d+\.\d+)", head)
    return match.group(1) if match else "unknown"


def plotly_prefix() -> str:
    return f"vendor/plotly-{plotlyjs_version()}"


def plotly_static_path() -> str:
    """The static path templates load: ``{% static plotly_js %}``."""
    return f"{plotly_prefix()}/{FILE_NAME}"


class PlotlyJsFinder(BaseFinder):
    """A static files finder with exactly one file: the bundled plotly.min.js."""

    def __init__(self, *args, **kwargs):
        super().__init__(*args, **kwargs)
        self.storage = FileSystemStorage(location=str(plotly_package_data()))
        self.storage.prefix = plotly_prefix()

    def check(self, **kwargs):
        return []

    def find(self, path, find_all=False, **kwargs):
        find_all = find_all or kwargs.get("all", False)
        if path != plotly_static_path():
            return [] if find_all else None
        found = self.storage.path(FILE_NAME)
        return [found] if find_all else found

    def list(self, ignore_patterns):
        yield FILE_NAME, self.storage

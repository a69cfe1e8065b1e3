"""Serve plotly.js from the installed plotly package, so no page ever needs a CDN.

The file is published at ``static/vendor/plotly-<version>/plotly.min.js``: the version in the
path lets it be cached for a year (evstudy.web.headers), and a new plotly release
gets a new URL. collectstatic copies it like any other static file, and its storage
(CompressedManifestStaticFilesStorage) writes the gzip and brotli variants beside it.

With DEBUG, WhiteNoise serves static files from the finders, and it answers with a compressed
variant only when one lies beside the file: so the finder serves a copy of plotly.min.js in a
cache directory, made once per plotly.js version with its .gz (and .br) variants, and the 4.9 MB
file goes over the wire as about 1.2 MB.
"""

from __future__ import annotations

import gzip
import importlib.util
import logging
import os
import re
import tempfile
from functools import cache
from pathlib import Path

from django.contrib.staticfiles.finders import BaseFinder
from django.core.files.storage import FileSystemStorage

try:  # optional, as for WhiteNoise: without it, the gzip variant alone
    import brotli
except ImportError:  # pragma: no cover
    brotli = None

logger = logging.getLogger(__name__)

FILE_NAME = "plotly.min.js"
CACHE_DIR = Path(tempfile.gettempdir()) / "evstudy-static"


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


def compressed_copy() -> Path | None:
    """plotly.min.js beside its compressed variants in CACHE_DIR, made on the first call for a
    plotly.js version (under a second); None where that directory cannot be written."""
    source = plotly_package_data() / FILE_NAME
    target = CACHE_DIR / plotly_prefix() / FILE_NAME
    try:
        if target.is_file() and target.stat().st_size == source.stat().st_size:
            return target
        target.parent.mkdir(parents=True, exist_ok=True)
        data = source.read_bytes()
        variants = {".gz": gzip.compress(data, compresslevel=9, mtime=0)}
        if brotli is not None:
            variants[".br"] = brotli.compress(data, quality=9)
        for suffix, body in variants.items():
            _write(target.with_name(FILE_NAME + suffix), body)
        _write(target, data)  # last: a complete copy says its variants are there
    except OSError as error:
        logger.warning("plotly.js is served uncompressed: %s", error)
        return None
    return target


def _write(path: Path, body: bytes) -> None:
    """Write ``path`` whole or not at all (another process may be serving it)."""
    partial = path.with_name(f"{path.name}.{os.getpid()}.part")
    partial.write_bytes(body)
    os.replace(partial, path)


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
        found = str(compressed_copy() or self.storage.path(FILE_NAME))
        return [found] if find_all else found

    def list(self, ignore_patterns):
        yield FILE_NAME, self.storage

"""WhiteNoise's header hook: the versioned vendor files (plotly.js) never change under their URL,
so browsers may keep them for a year. No Django import: settings imports this module."""

CACHE_FOREVER = "public, max-age=31536000, immutable"


def immutable_vendor_headers(headers, path: str, url: str) -> None:
    if "/vendor/" in url:
        headers["Cache-Control"] = CACHE_FOREVER

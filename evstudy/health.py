"""``/healthz``: is this process able to serve, i.e. can it reach the database and the broker?

For load balancers and container health checks, so it needs no login and answers before the
host check and the HTTPS redirect (a probe calls the container by its own address over plain
HTTP): HealthCheckMiddleware sits first in MIDDLEWARE and answers the one path itself.
200 ``{"database": "ok", "broker": "ok"}``, or 503 with the failure in place of ``ok``.
Without REDIS_URL the jobs run in-process and the broker reads ``in-process``.
"""

from __future__ import annotations

from django.conf import settings
from django.db import connection
from django.http import HttpRequest, JsonResponse

PATHS = ("/healthz", "/healthz/")
# A probe must answer quickly; a broker that takes longer than this is unhealthy anyway.
BROKER_TIMEOUT_S = 2.0
OK = "ok"


def _failure(exc: Exception) -> str:
    return f"failed: {exc.__class__.__name__}: {exc}"


def check_database() -> str:
    try:
        with connection.cursor() as cursor:
            cursor.execute("SELECT 1")
            cursor.fetchone()
    except Exception as exc:  # any failure is the answer, not an error of the probe
        return _failure(exc)
    return OK


def check_broker() -> str:
    if not settings.REDIS_URL:
        return "in-process"
    import redis

    client = redis.Redis.from_url(
        settings.REDIS_URL,
        socket_connect_timeout=BROKER_TIMEOUT_S,
        socket_timeout=BROKER_TIMEOUT_S,
    )
    try:
        client.ping()
    except Exception as exc:
        return _failure(exc)
    finally:
        client.close()
    return OK


def healthz(request: HttpRequest) -> JsonResponse:
    checks = {"database": check_database(), "broker": check_broker()}
    healthy = all(value in (OK, "in-process") for value in checks.values())
    response = JsonResponse(checks, status=200 if healthy else 503)
    response["Cache-Control"] = "no-store"
    return response


class HealthCheckMiddleware:
    """Answers GET/HEAD /healthz before any other middleware runs."""

    def __init__(self, get_response):
        self.get_response = get_response

    def __call__(self, request: HttpRequest):
        if request.path in PATHS and request.method in ("GET", "HEAD"):
            return healthz(request)
        return self.get_response(request)

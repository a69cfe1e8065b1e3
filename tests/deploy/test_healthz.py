"""``/healthz`` checks the database and the broker, needs no login, and is answered before the
host check and the HTTPS redirect (probes call the container by address, over HTTP)."""

import os
import socket

import pytest


def closed_port() -> int:
    with socket.socket() as probe:
        probe.bind(("127.0.0.1", 0))
        return probe.getsockname()[1]


@pytest.fixture
def in_process(settings):
    settings.REDIS_URL = None


pytestmark = pytest.mark.django_db


def test_it_answers_ok_without_a_login(client, in_process):
    response = client.get("/healthz")
    assert response.status_code == 200
    assert response.json() == {"database": "ok", "broker": "in-process"}
    assert response["Cache-Control"] == "no-store"


def test_it_pings_redis_when_it_is_the_broker(client, settings):
    url = os.environ.get("REDIS_URL")
    if not url:
        pytest.skip("REDIS_URL is not set: the broker check needs Redis")
    settings.REDIS_URL = url
    response = client.get("/healthz/")
    assert response.status_code == 200
    assert response.json() == {"database": "ok", "broker": "ok"}


def test_it_answers_503_naming_the_broker_when_redis_does_not_answer(client, settings):
    settings.REDIS_URL = f"redis://127.0.0.1:{closed_port()}/0"
    response = client.get("/healthz")
    assert response.status_code == 503
    body = response.json()
    assert body["database"] == "ok"
    assert body["broker"].startswith("failed: ConnectionError")


def test_it_answers_503_naming_the_database_when_it_fails(client, in_process, monkeypatch):
    from django.db import connection

    def broken_cursor(*args, **kwargs):
        raise connection.Database.OperationalError("connection refused")

    monkeypatch.setattr(connection, "cursor", broken_cursor)
    response = client.get("/healthz")
    assert response.status_code == 503
    assert response.json() == {
        "database": "failed: OperationalError: connection refused",
        "broker": "in-process",
    }


def test_it_is_answered_for_any_host_and_without_https(client, in_process, settings):
    settings.ALLOWED_HOSTS = ["evstudy.example.com"]
    settings.SECURE_SSL_REDIRECT = True
    response = client.get("/healthz", HTTP_HOST="10.0.0.7:8000")
    assert response.status_code == 200
    # everything else still goes through both
    assert client.get("/api/v1/schema/", HTTP_HOST="10.0.0.7:8000").status_code == 400
    redirected = client.get("/api/v1/schema/", HTTP_HOST="evstudy.example.com")
    assert redirected.status_code == 301
    assert redirected["Location"].startswith("https://evstudy.example.com/")

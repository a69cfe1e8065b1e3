"""Logs are JSON lines with the request id; each request is logged once with its status."""

import json
import logging
import subprocess
import sys
from pathlib import Path

import pytest

from evstudy.log import JSONFormatter, RequestIdFilter, request_id_var
from tests.deploy.production import production_environ

ROOT = Path(__file__).resolve().parents[2]


def formatted(record: logging.LogRecord) -> dict:
    RequestIdFilter().filter(record)
    return json.loads(JSONFormatter().format(record))


def test_it_writes_one_json_object_with_the_extra_fields():
    record = logging.makeLogRecord(
        {"name": "tradestudy.jobs", "levelname": "WARNING", "msg": "run %s lost", "args": ("r1",)}
    )
    record.run = "r1"
    token = request_id_var.set("abc123")
    try:
        entry = formatted(record)
    finally:
        request_id_var.reset(token)
    assert entry["level"] == "WARNING"
    assert entry["logger"] == "tradestudy.jobs"
    assert entry["message"] == "run r1 lost"
    assert entry["request_id"] == "abc123"
    assert entry["run"] == "r1"
    assert entry["time"].endswith("+00:00")


def test_it_keeps_the_exception_in_the_line():
    try:
        raise ValueError("bad spec")
    except ValueError:
        record = logging.getLogger("x").makeRecord(
            "x", logging.ERROR, __file__, 1, "failed", (), sys.exc_info()
        )
    entry = formatted(record)
    assert "ValueError: bad spec" in entry["exception"]
    assert "\n" not in JSONFormatter().format(record)


@pytest.mark.django_db
def test_it_logs_each_request_with_its_id(client, caplog, settings):
    settings.REDIS_URL = None
    with caplog.at_level(logging.INFO, logger="evstudy.request"):
        response = client.get("/api/v1/runs/", HTTP_X_REQUEST_ID="proxy-id-7")
    assert response["X-Request-ID"] == "proxy-id-7"
    (record,) = [r for r in caplog.records if r.name == "evstudy.request"]
    assert (record.method, record.path, record.status) == ("GET", "/api/v1/runs/", 401)
    assert record.duration_ms >= 0


@pytest.mark.django_db
def test_it_makes_an_id_when_the_given_one_is_not_usable(client):
    response = client.get("/api/v1/runs/", HTTP_X_REQUEST_ID="forged\nline")
    assert len(response["X-Request-ID"]) == 32


def test_it_logs_json_lines_on_stdout_in_production():
    code = "import logging; logging.getLogger('evstudy.test').warning('hello %s', 'world')"
    done = subprocess.run(
        [sys.executable, "manage.py", "shell", "-c", code],
        cwd=ROOT,
        env=production_environ(),
        capture_output=True,
        text=True,
        timeout=60,
    )
    assert done.returncode == 0, done.stderr
    (line,) = [line for line in done.stdout.splitlines() if "evstudy.test" in line]
    entry = json.loads(line)
    assert (entry["level"], entry["message"]) == ("WARNING", "hello world")


def test_it_refuses_an_unknown_log_level(monkeypatch):
    from django.core.exceptions import ImproperlyConfigured

    from evstudy.env import env_choice

    monkeypatch.setenv("LOG_LEVEL", "loud")
    with pytest.raises(ImproperlyConfigured, match="LOG_LEVEL must be one of DEBUG, INFO"):
        env_choice("LOG_LEVEL", "INFO", ("DEBUG", "INFO", "WARNING"))
    monkeypatch.setenv("LOG_LEVEL", "warning")
    assert env_choice("LOG_LEVEL", "INFO", ("DEBUG", "INFO", "WARNING")) == "WARNING"

"""Settings come from environment variables; a bad value is refused naming the variable."""

import os
import subprocess
import sys
from pathlib import Path

import pytest
from django.core.exceptions import ImproperlyConfigured

from evstudy.env import (
    env_bool,
    env_database,
    env_list,
    env_redis_url,
    env_secret_key,
)

ROOT = Path(__file__).resolve().parents[2]


def refused(function, *args, **kwargs):
    with pytest.raises(ImproperlyConfigured) as caught:
        function(*args, **kwargs)
    return str(caught.value)


@pytest.mark.parametrize(
    ("value", "expected"), [("true", True), ("1", True), ("FALSE", False), ("0", False)]
)
def test_it_reads_debug(monkeypatch, value, expected):
    monkeypatch.setenv("DEBUG", value)
    assert env_bool("DEBUG", False) is expected


def test_it_refuses_a_debug_that_is_not_a_boolean(monkeypatch):
    monkeypatch.setenv("DEBUG", "maybe")
    assert refused(env_bool, "DEBUG", True) == (
        "DEBUG must be true or false (or 1 or 0), got 'maybe'"
    )


def test_it_defaults_to_sqlite_in_the_project_folder(monkeypatch):
    monkeypatch.delenv("DATABASE_URL", raising=False)
    config = env_database("DATABASE_URL", f"sqlite:///{ROOT / 'db.sqlite3'}")
    assert config["ENGINE"] == "django.db.backends.sqlite3"
    assert config["NAME"] == str(ROOT / "db.sqlite3")


def test_it_reads_a_postgres_url(monkeypatch):
    monkeypatch.setenv("DATABASE_URL", "postgres://team:pw@db.example:5433/evstudy")
    config = env_database("DATABASE_URL", "sqlite:///unused")
    assert (config["ENGINE"], config["HOST"], config["PORT"], config["NAME"]) == (
        "django.db.backends.postgresql",
        "db.example",
        5433,
        "evstudy",
    )
    assert config["USER"] == "team"


def test_postgresql_prepares_repeated_statements_unless_told_not_to(monkeypatch):
    monkeypatch.setenv("DATABASE_URL", "postgres://team:pw@db.example:5433/evstudy")
    options = env_database("DATABASE_URL", "sqlite:///unused")["OPTIONS"]
    assert (options["server_side_binding"], options["prepare_threshold"]) == (True, 5)
    plain = env_database("DATABASE_URL", "sqlite:///unused", prepared_statements=False)
    assert "server_side_binding" not in plain.get("OPTIONS", {})
    monkeypatch.delenv("DATABASE_URL")
    sqlite = env_database("DATABASE_URL", "sqlite:////tmp/x.sqlite3")
    assert "server_side_binding" not in sqlite.get("OPTIONS", {})


@pytest.mark.django_db
def test_the_test_database_connection_prepares_statements():
    from django.db import connection

    if connection.vendor != "postgresql":
        pytest.skip("prepared statements are PostgreSQL's")
    connection.ensure_connection()
    assert connection.connection.prepare_threshold == 5


@pytest.mark.parametrize("url", ["foo://x/y", "not a url at all"])
def test_it_refuses_a_database_url_it_cannot_use(monkeypatch, url):
    monkeypatch.setenv("DATABASE_URL", url)
    message = refused(env_database, "DATABASE_URL", "sqlite:///unused")
    assert message.startswith("DATABASE_URL is not a usable database URL")
    assert repr(url) in message


def test_it_reads_redis_url_or_none(monkeypatch):
    monkeypatch.delenv("REDIS_URL", raising=False)
    assert env_redis_url("REDIS_URL") is None
    monkeypatch.setenv("REDIS_URL", "redis://127.0.0.1:6379/0")
    assert env_redis_url("REDIS_URL") == "redis://127.0.0.1:6379/0"


def test_it_refuses_a_redis_url_of_another_scheme(monkeypatch):
    monkeypatch.setenv("REDIS_URL", "http://127.0.0.1:6379")
    assert refused(env_redis_url, "REDIS_URL") == (
        "REDIS_URL must be a redis://, rediss:// or unix:// URL, got 'http://127.0.0.1:6379'"
    )


def test_it_needs_a_secret_key_unless_debugging(monkeypatch):
    monkeypatch.delenv("SECRET_KEY", raising=False)
    assert env_secret_key("SECRET_KEY", debug=True, dev_default="dev") == "dev"
    assert refused(env_secret_key, "SECRET_KEY", debug=False, dev_default="dev") == (
        "SECRET_KEY must be set when DEBUG is false"
    )
    monkeypatch.setenv("SECRET_KEY", "s3cret")
    assert env_secret_key("SECRET_KEY", debug=False, dev_default="dev") == "s3cret"


def test_it_reads_allowed_hosts_as_a_comma_list(monkeypatch):
    monkeypatch.setenv("ALLOWED_HOSTS", "evstudy.example, localhost")
    assert env_list("ALLOWED_HOSTS", []) == ["evstudy.example", "localhost"]
    monkeypatch.setenv("ALLOWED_HOSTS", "a,,b")
    assert refused(env_list, "ALLOWED_HOSTS", []) == (
        "ALLOWED_HOSTS must be a comma-separated list, got 'a,,b'"
    )


@pytest.mark.parametrize(
    ("variables", "message"),
    [
        ({"DEBUG": "maybe"}, "DEBUG must be true or false"),
        ({"DEBUG": "false", "SECRET_KEY": ""}, "SECRET_KEY must be set when DEBUG is false"),
        ({"DATABASE_URL": "foo://x"}, "DATABASE_URL is not a usable database URL"),
        ({"REDIS_URL": "amqp://x"}, "REDIS_URL must be a redis://"),
    ],
)
def test_it_stops_the_project_at_start_up_on_a_bad_value(variables, message):
    env = {k: v for k, v in os.environ.items() if k not in ("DEBUG", "SECRET_KEY")}
    env.update(variables)
    done = subprocess.run(
        [sys.executable, "manage.py", "check"],
        cwd=ROOT,
        env=env,
        capture_output=True,
        text=True,
        timeout=60,
    )
    assert done.returncode != 0
    assert message in done.stderr

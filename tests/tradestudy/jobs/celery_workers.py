"""Real Celery workers for the integration tests: subprocesses on a test Redis database and
pytest-django's PostgreSQL test database, started, waited for, killed and stopped."""

from __future__ import annotations

import os
import signal
import subprocess
import sys
import time
from pathlib import Path
from urllib.parse import quote, urlsplit, urlunsplit

import pytest
from django.conf import settings
from django.db import connection

from evstudy import celery_app

ROOT = Path(__file__).resolve().parents[3]
# A Redis database of its own, flushed at the start, so tests never see other messages.
TEST_REDIS_DB = int(os.environ.get("EVSTUDY_TEST_REDIS_DB", "15"))


def test_redis_url() -> str:
    """REDIS_URL with the test database number; skips the test when REDIS_URL is unset."""
    url = os.environ.get("REDIS_URL")
    if not url:
        pytest.skip("REDIS_URL is not set: the Celery worker tests need Redis")
    parts = urlsplit(url)
    return urlunsplit(parts._replace(path=f"/{TEST_REDIS_DB}"))


def test_database_url() -> str:
    """The URL of the test database pytest-django created (test_<name>)."""
    db = connection.settings_dict
    if connection.vendor != "postgresql":
        pytest.skip("the Celery worker tests need PostgreSQL (a worker cannot share SQLite)")
    auth = quote(db["USER"] or "")
    if db.get("PASSWORD"):
        auth += ":" + quote(db["PASSWORD"])
    return f"postgres://{auth}@{db['HOST'] or '127.0.0.1'}:{db['PORT'] or 5432}/{db['NAME']}"


def use_test_broker(redis_url: str) -> None:
    """Point this process's dispatch at the test Redis database and empty it."""
    import redis

    redis.Redis.from_url(redis_url).flushdb()
    settings.REDIS_URL = redis_url
    celery_app.conf.broker_url = redis_url
    celery_app.conf.result_backend = redis_url
    celery_app._pool = None  # forget any connection made to another broker


class Worker:
    """One ``celery -A evstudy worker -Q simulations`` subprocess."""

    def __init__(self, name: str, log_dir: Path, concurrency: int = 2, **env: str):
        self.name = name
        self.log_path = log_dir / f"{name}.log"
        self.env = {
            **os.environ,
            "DATABASE_URL": test_database_url(),
            "REDIS_URL": str(settings.REDIS_URL),
            "DJANGO_SETTINGS_MODULE": "evstudy.settings",
            **{key: str(value) for key, value in env.items()},
        }
        self.concurrency = concurrency
        self.process: subprocess.Popen | None = None

    def start(self, timeout_s: float = 30.0) -> Worker:
        command = [
            str(Path(sys.executable).with_name("celery")),
            "-A",
            "evstudy",
            "worker",
            "-Q",
            "simulations",
            "-c",
            str(self.concurrency),
            "--pool",
            "prefork",
            "-n",
            f"{self.name}@%h",
            "--without-gossip",
            "--without-mingle",
            "-l",
            "info",
        ]
        log = self.log_path.open("wb")
        # Its own session, so the whole worker (main process and pool) can be killed at once.
        self.process = subprocess.Popen(
            command,
            cwd=ROOT,
            env=self.env,
            stdout=log,
            stderr=subprocess.STDOUT,
            start_new_session=True,
        )
        deadline = time.monotonic() + timeout_s
        while time.monotonic() < deadline:
            if self.process.poll() is not None:
                raise RuntimeError(f"worker {self.name} exited:\n{self.log()}")
            if " ready." in self.log():
                return self
            time.sleep(0.1)
        raise RuntimeError(f"worker {self.name} did not start:\n{self.log()}")

    def log(self) -> str:
        return self.log_path.read_text(errors="replace") if self.log_path.exists() else ""

    def kill(self) -> None:
        """SIGKILL the main process and its pool children, as a crash or OOM kill would."""
        if self.process is not None and self.process.poll() is None:
            os.killpg(self.process.pid, signal.SIGKILL)
            self.process.wait(timeout=10)

    def stop(self) -> None:
        if self.process is None or self.process.poll() is not None:
            return
        os.killpg(self.process.pid, signal.SIGTERM)
        try:
            self.process.wait(timeout=15)
        except subprocess.TimeoutExpired:
            self.kill()


def wait_until(predicate, timeout_s: float, poll_s: float = 0.05, what: str = "condition"):
    deadline = time.monotonic() + timeout_s
    while time.monotonic() < deadline:
        value = predicate()
        if value:
            return value
        time.sleep(poll_s)
    raise AssertionError(f"timed out after {timeout_s:g} s waiting for {what}")

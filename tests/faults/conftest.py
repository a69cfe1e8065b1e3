"""Fixtures of the fault tests: real workers (tests/jobs), a Redis server of the test's own
that can be stopped and started again, and a study whose runs take a few seconds each."""

from __future__ import annotations

import shutil
import socket
import subprocess
import time

import pytest
from django.conf import settings

from tests.tradestudy.jobs.celery_workers import (
    Worker,
    test_database_url,
    use_test_broker,
    wait_until,
)
from tests.tradestudy.jobs.conftest import architecture  # noqa: F401  (a fixture of these tests too)
from tradestudy.models import Run, RunSeries, Study

# Short limits so a lost message or a stale claim comes back within seconds.
FAST_RECOVERY = {
    "SIMULATION_TIME_LIMIT_S": "8",
    "CELERY_VISIBILITY_TIMEOUT_S": "10",
}


def free_port() -> int:
    with socket.socket() as probe:
        probe.bind(("127.0.0.1", 0))
        return probe.getsockname()[1]


class RedisServer:
    """``redis-server`` on a port of its own, without persistence: a restart loses every
    message, as a broker that crashed would."""

    def __init__(self, port: int, log_dir):
        self.port = port
        self.log_path = log_dir / f"redis-{port}.log"
        self.process: subprocess.Popen | None = None

    @property
    def url(self) -> str:
        return f"redis://127.0.0.1:{self.port}/0"

    def start(self) -> RedisServer:
        command = [
            "redis-server",
            "--port",
            str(self.port),
            "--bind",
            "127.0.0.1",
            "--save",
            "",
            "--appendonly",
            "no",
            "--logfile",
            str(self.log_path),
        ]
        self.process = subprocess.Popen(command, stdout=subprocess.DEVNULL)
        wait_until(self.answers, 10, what=f"redis-server on port {self.port}")
        return self

    def answers(self) -> bool:
        import redis

        try:
            return bool(redis.Redis(port=self.port, socket_connect_timeout=0.2).ping())
        except redis.ConnectionError:
            return False

    def stop(self) -> None:
        if self.process is not None and self.process.poll() is None:
            self.process.terminate()
            self.process.wait(timeout=10)


def forget_broker_connections(celery_app) -> None:
    """Drop the producer pool and the result backend, which hold connections to the broker
    of the previous test (each fault test has a Redis on a port of its own)."""
    celery_app.amqp._producer_pool = None
    vars(celery_app._local).pop("backend", None)


@pytest.fixture
def redis_server(transactional_db, tmp_path):
    """A dedicated Redis as this process's and the workers' broker (skips without REDIS_URL
    or PostgreSQL, like the other worker tests)."""
    import os

    from evstudy import celery_app

    if not os.environ.get("REDIS_URL"):
        pytest.skip("REDIS_URL is not set: the fault tests need Redis")
    if shutil.which("redis-server") is None:
        pytest.skip("redis-server is not installed")
    test_database_url()
    server = RedisServer(free_port(), tmp_path).start()
    saved = settings.REDIS_URL, celery_app.conf.broker_url, celery_app.conf.result_backend
    use_test_broker(server.url)
    forget_broker_connections(celery_app)
    yield server
    settings.REDIS_URL, celery_app.conf.broker_url, celery_app.conf.result_backend = saved
    celery_app._pool = None
    forget_broker_connections(celery_app)
    server.stop()


@pytest.fixture
def workers(redis_server, tmp_path):
    """Start real workers on the dedicated Redis: ``workers("w1", concurrency=2, **env)``."""
    started = []

    def start(name, concurrency=2, **env):
        worker = Worker(name, tmp_path, concurrency=concurrency, **{**FAST_RECOVERY, **env})
        started.append(worker.start())
        return worker

    yield start
    for worker in started:
        worker.stop()


def make_study(vehicle, tests, strategies=("FR", "TA")) -> Study:
    study = Study.objects.create(
        name=f"fault study {time.monotonic_ns()}", tests=list(tests), strategies=list(strategies)
    )
    study.architectures.set([vehicle])
    return study


def assert_every_run_done_once(runs, logs: str = "") -> None:
    """No run lost or stuck (all finished), none duplicated (one series row per part)."""
    from simcore.procedures import parts_of

    for run in Run.objects.filter(id__in=[r.id for r in runs]):
        assert run.status == "succeeded", (run.status, run.error, logs)
        stored = list(RunSeries.objects.filter(run=run).values_list("part", flat=True))
        assert sorted(stored) == sorted(parts_of(run.test)), (run.test, stored)

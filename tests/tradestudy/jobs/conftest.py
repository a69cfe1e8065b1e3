"""Shared fixtures of the job tests: an architecture and runs in known claim states."""

import copy
import json
from pathlib import Path

import pytest
from django.conf import settings

from tradestudy.architectures.services import architecture_from_spec

FIXTURES = Path(__file__).resolve().parents[3] / "fixtures" / "vehicles"
# A pid no process has (pid_max is at most 2**22 on Linux).
DEAD_PID = 2**22 + 1


def vehicle_document(name: str = "arch1_efad_idm190_awd") -> dict:
    return copy.deepcopy(json.loads((FIXTURES / f"{name}.json").read_text()))


@pytest.fixture
def architecture(db):
    document = vehicle_document()
    document["controller"] = {"strategy": "FR", "regen": True}
    return architecture_from_spec(document)


@pytest.fixture
def celery_broker(transactional_db):
    """Dispatch through the test Redis database (skips without REDIS_URL or PostgreSQL)."""
    from evstudy import celery_app
    from tests.tradestudy.jobs.celery_workers import (
        test_database_url,
        test_redis_url,
        use_test_broker,
    )

    url = test_redis_url()
    test_database_url()
    saved = settings.REDIS_URL, celery_app.conf.broker_url, celery_app.conf.result_backend
    use_test_broker(url)
    yield url
    settings.REDIS_URL, celery_app.conf.broker_url, celery_app.conf.result_backend = saved
    celery_app._pool = None


@pytest.fixture
def start_worker(celery_broker, tmp_path):
    """Start a real worker: ``start_worker("w1", concurrency=1, SETTING="value")``."""
    from tests.tradestudy.jobs.celery_workers import Worker

    started = []

    def start(name, concurrency=2, **env):
        worker = Worker(name, tmp_path, concurrency=concurrency, **env).start()
        started.append(worker)
        return worker

    yield start
    for worker in started:
        worker.stop()

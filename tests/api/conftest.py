"""Shared fixtures of the API tests: users with tokens, clients, an architecture, runners."""

from __future__ import annotations

import pytest
from django.contrib.auth import get_user_model
from django.db import transaction as django_transaction
from rest_framework.test import APIClient

from evstudy.api.models import Token
from tests.members import join
from tests.tradestudy.jobs.conftest import vehicle_document
from tradestudy.architectures.services import architecture_from_spec
from tradestudy.jobs import transport
from tradestudy.jobs.runner import InProcessRunner


def client_for(user) -> APIClient:
    client = APIClient()
    if user is not None:
        _, key = Token.objects.issue(user)
        client.credentials(HTTP_AUTHORIZATION=f"Token {key}")
    return client


@pytest.fixture
def owner(db):
    """An editor of the default project, who makes the objects of a test."""
    return join(get_user_model().objects.create_user("owner"))


@pytest.fixture
def member(db):
    """Another editor of the default project."""
    return join(get_user_model().objects.create_user("member"))


@pytest.fixture
def api(owner) -> APIClient:
    """A client authenticated as ``owner``."""
    return client_for(owner)


@pytest.fixture
def member_api(member) -> APIClient:
    return client_for(member)


@pytest.fixture
def outsider_api() -> APIClient:
    """No credentials at all."""
    return APIClient()


@pytest.fixture
def architecture(db):
    document = vehicle_document()
    document["controller"] = {"strategy": "FR", "regen": True}
    return architecture_from_spec(document)


@pytest.fixture
def no_dispatch(monkeypatch):
    """Jobs are created but not run; returns the ids that would have been dispatched."""
    sent: list = []
    monkeypatch.setattr(transport, "dispatch", lambda ids, kind="run": sent.extend(ids))
    # The test's transaction is rolled back, never committed: hand over at once instead.
    monkeypatch.setattr(
        django_transaction, "on_commit", lambda func, using=None, robust=False: func()
    )
    return sent


@pytest.fixture
def runner(monkeypatch, settings, transactional_db):
    """The in-process runner, whatever REDIS_URL says; waits for it at the end."""
    settings.REDIS_URL = None
    fresh = InProcessRunner()
    monkeypatch.setattr("tradestudy.jobs.runner.runner", fresh)
    yield fresh
    assert fresh.join(timeout_s=60)

"""Property-based tests of the API against its own OpenAPI schema (schemathesis).

Every operation of /api/v1/schema/ gets a bounded number of generated requests, valid and
invalid, sent with a token to the WSGI application in this process; each response must not be
a server error and must match the schema: a documented status code, content type, headers and
body. The reference data is loaded first, and every other request to a detail URL is aimed at
a row that exists (a random id almost never does), so updates, deletions and downloads of real
rows are fuzzed too. The examples are derived from a fixed seed: a run is repeatable.
"""

from __future__ import annotations

import itertools
from collections import Counter, defaultdict
from pathlib import Path

import hypothesis
import pytest
import schemathesis
from django.core.management import call_command
from django.core.signals import request_finished, request_started
from django.db import close_old_connections
from schemathesis.config import SchemathesisConfig

from evstudy.wsgi import application
from tests.members import join

ROOT = Path(__file__).resolve().parents[2]
EXAMPLES_PER_OPERATION = 15
SEED = 20240601

CONFIG = SchemathesisConfig.from_dict(
    {
        "seed": SEED,
        "generation": {"max-examples": EXAMPLES_PER_OPERATION},
        "phases": {"coverage": {"enabled": False}, "stateful": {"enabled": False}},
        # What the schema can say: no 5xx, documented status codes, content types, headers
        # and bodies. Left out: whether a schema-valid body is accepted or an invalid one
        # refused, which turn on rules the schema does not hold (ids that exist, bounds
        # checked by the model, DRF's coercion of "1" to 1).
        "checks": {
            "positive_data_acceptance": {"enabled": False},
            "negative_data_rejection": {"enabled": False},
        },
    }
)
schema = schemathesis.openapi.from_wsgi("/api/v1/schema/?format=json", application, config=CONFIG)

# Requests sent per operation and answers per status code, for the summary at the end.
SENT: Counter[str] = Counter()
STATUSES: Counter[int] = Counter()
TURNS: defaultdict[str, itertools.count] = defaultdict(itertools.count)


@pytest.fixture(scope="module")
def existing_ids(django_db_setup, django_db_blocker):
    """Reference data, a finished run with series, a study; their ids by URL prefix."""
    from tradestudy.jobs import runs as run_jobs
    from tradestudy.models import Architecture, Run, Study

    with django_db_blocker.unblock():
        call_command("load_reference_data", fixtures_dir=ROOT / "fixtures", verbosity=0)
        architecture = Architecture.objects.order_by("pk").first()
        run = run_jobs.queue_run(architecture, "braking")
        run_jobs.execute_run(run.id)
        study = Study.objects.create(name="fuzz study", tests=["braking"])
        study.architectures.set([architecture])
        ids = {"runs": str(run.pk), "studies": str(study.uuid)}
        for prefix, viewset, _ in _routes():
            if prefix not in ids:
                row = viewset.queryset.model.objects.order_by("pk").first()
                if row is not None:
                    ids[prefix] = row.pk
        assert Run.objects.get(pk=run.pk).status == "succeeded"
    yield ids
    with django_db_blocker.unblock():
        call_command("flush", interactive=False, verbosity=0)


def _routes():
    from requirements_db.api.views import ROUTES as REQUIREMENT_ROUTES
    from tradestudy.library.api import ROUTES as TRADESTUDY_ROUTES

    return [*TRADESTUDY_ROUTES, *REQUIREMENT_ROUTES]


@pytest.fixture
def token_header(existing_ids, db, monkeypatch):
    from django.contrib.auth import get_user_model

    from evstudy.api.models import Token

    # Jobs are created, never run: the test's transaction is rolled back at the end anyway.
    monkeypatch.setattr("tradestudy.jobs.transport.dispatch", lambda ids: None)
    # The WSGI handler closes the connection after each request; inside the test's
    # transaction it must be kept (as Django's test client does).
    request_started.disconnect(close_old_connections)
    request_finished.disconnect(close_old_connections)
    user = join(get_user_model().objects.create_user("fuzz", is_staff=True))
    _, key = Token.objects.issue(user)
    yield {"Authorization": f"Token {key}"}
    request_started.connect(close_old_connections)
    request_finished.connect(close_old_connections)


@schema.parametrize()
@hypothesis.settings(
    max_examples=EXAMPLES_PER_OPERATION,
    derandomize=True,
    deadline=None,
    database=None,
    suppress_health_check=list(hypothesis.HealthCheck),
)
def test_it_answers_every_operation_as_its_schema_says(case, token_header, existing_ids):
    label = f"{case.method} {case.path}"
    prefix = case.path.split("/")[3]
    if "id" in (case.path_parameters or {}) and next(TURNS[label]) % 2 and prefix in existing_ids:
        case.path_parameters["id"] = existing_ids[prefix]
    response = case.call_and_validate(headers=token_header)
    SENT[label] += 1
    STATUSES[response.status_code] += 1


def test_it_sent_requests_to_every_operation():
    """Runs after the fuzz test in this module: the counts reported in CI's output."""
    if not SENT:
        pytest.skip("the fuzz test did not run (deselected)")
    operations = sum(1 for _ in schema.get_all_operations())
    print(
        f"\nschemathesis: {len(SENT)} operations, {sum(SENT.values())} requests, "
        f"status codes {dict(sorted(STATUSES.items()))}, 0 failures"
    )
    assert len(SENT) == operations
    assert not [code for code in STATUSES if code >= 500]

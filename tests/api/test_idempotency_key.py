"""An Idempotency-Key makes a repeated submission return the first job."""

import threading

import pytest
from django.db import connection

from tests.api.conftest import client_for
from tradestudy.models import IdempotencyKey, Run, Study

pytestmark = pytest.mark.django_db


def post(api, url, body, key):
    return api.post(url, body, format="json", HTTP_IDEMPOTENCY_KEY=key)


def test_it_returns_the_first_run_for_the_same_key(api, architecture, no_dispatch):
    body = {"architecture": architecture.pk, "test": "udds"}
    first = post(api, "/api/v1/runs/", body, "abc")
    again = post(api, "/api/v1/runs/", body, "abc")
    assert (first.status_code, again.status_code) == (202, 202)
    assert first["Location"] == again["Location"]
    assert again["Idempotent-Replayed"] == "true"
    assert Run.objects.count() == 1 and len(no_dispatch) == 1


def test_it_returns_the_first_study_for_the_same_key(api, architecture, no_dispatch):
    body = {"architectures": [architecture.pk], "tests": ["udds", "hwfet"]}
    first = post(api, "/api/v1/studies/", body, "s-1")
    again = post(api, "/api/v1/studies/", body, "s-1")
    assert first["Location"] == again["Location"]
    assert (Study.objects.count(), Run.objects.count()) == (1, 2)


def test_it_refuses_the_key_with_a_different_request(api, architecture, no_dispatch):
    post(api, "/api/v1/runs/", {"architecture": architecture.pk, "test": "udds"}, "abc")
    response = post(api, "/api/v1/runs/", {"architecture": architecture.pk, "test": "us06"}, "abc")
    assert response.status_code == 422
    assert list(response.json()) == ["Idempotency-Key"]
    assert Run.objects.count() == 1


def test_it_keeps_keys_apart_per_user(api, member_api, architecture, no_dispatch):
    body = {"architecture": architecture.pk, "test": "udds"}
    mine = post(api, "/api/v1/runs/", body, "abc")
    theirs = post(member_api, "/api/v1/runs/", body, "abc")
    assert mine["Location"] != theirs["Location"]
    assert Run.objects.count() == 2


def test_it_does_not_use_up_the_key_on_a_refused_request(api, architecture, no_dispatch):
    bad = post(api, "/api/v1/runs/", {"architecture": architecture.pk, "test": "moon"}, "abc")
    assert bad.status_code == 400 and IdempotencyKey.objects.count() == 0
    good = post(api, "/api/v1/runs/", {"architecture": architecture.pk, "test": "udds"}, "abc")
    assert good.status_code == 202


@pytest.mark.django_db(transaction=True)
def test_it_creates_one_job_for_concurrent_duplicates(owner, architecture, no_dispatch):
    if connection.vendor == "sqlite":
        pytest.skip("SQLite serialises writers; the race needs a server database")
    body = {"architecture": architecture.pk, "test": "udds"}
    clients = [client_for(owner) for _ in range(6)]
    start = threading.Barrier(len(clients))
    answers = []

    def submit(client):
        start.wait()
        try:
            answers.append(post(client, "/api/v1/runs/", body, "race"))
        finally:
            connection.close()

    threads = [threading.Thread(target=submit, args=(c,)) for c in clients]
    for thread in threads:
        thread.start()
    for thread in threads:
        thread.join()
    assert {a.status_code for a in answers} == {202}
    assert len({a["Location"] for a in answers}) == 1
    assert Run.objects.count() == 1 and IdempotencyKey.objects.count() == 1

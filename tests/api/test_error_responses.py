"""Every answer of the API is described by its schema, errors included (found by the fuzz
tests in tests/fuzz/): documented error codes, JSON 404s for URLs that match no route, a 400
rather than a server error for a NUL character in a filter, and the blank and null values
runs and evidence really have."""

import pytest

pytestmark = pytest.mark.django_db


@pytest.fixture
def schema(client):
    return client.get("/api/v1/schema/?format=json").json()


def test_it_documents_the_errors_each_operation_can_answer(schema):
    runs = schema["paths"]["/api/v1/runs/"]
    assert {"200", "400", "401", "404"} <= set(runs["get"]["responses"])
    assert {"202", "400", "401", "415", "422"} <= set(runs["post"]["responses"])
    delete = schema["paths"]["/api/v1/runs/{id}/"]["delete"]["responses"]
    assert {"401", "403", "404", "409"} <= set(delete)
    csv = schema["paths"]["/api/v1/runs/{id}/series/"]["get"]["responses"]["404"]["content"]
    assert csv["text/csv"]["schema"] == {"type": "string"}
    assert "401" not in schema["paths"]["/api/v1/schema/"]["get"]["responses"]


def test_it_describes_a_run_outside_a_study_with_the_specs_strategy(schema):
    run = schema["components"]["schemas"]["Run"]["properties"]
    assert run["study"]["nullable"] is True
    assert any(option.get("$ref", "").endswith("BlankEnum") for option in run["strategy"]["oneOf"])


def test_it_answers_json_for_an_api_url_that_matches_no_route(api):
    response = api.get("/api/v1/runs/not-a-uuid/")
    assert response.status_code == 404
    assert response["Content-Type"] == "application/json"
    assert response.json() == {"detail": "Not found."}


def test_it_refuses_a_nul_character_in_a_filter_naming_it(api):
    response = api.get("/api/v1/bodies/", {"name": "a\x00b"})
    assert response.status_code == 400
    assert response.json() == {"name": ["must not contain NUL characters"]}

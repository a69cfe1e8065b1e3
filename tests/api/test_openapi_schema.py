"""The OpenAPI 3 schema is served at /api/v1/schema/ and validates without a warning."""

from io import StringIO

import pytest
import yaml
from django.core.management import call_command

pytestmark = pytest.mark.django_db


def test_it_serves_the_schema_without_authentication(client):
    response = client.get("/api/v1/schema/", HTTP_ACCEPT="application/vnd.oai.openapi+json")
    assert response.status_code == 200
    schema = response.json()
    assert schema["openapi"].startswith("3.")
    for path in (
        "/api/v1/architectures/",
        "/api/v1/architectures/{id}/spec/",
        "/api/v1/runs/",
        "/api/v1/runs/{id}/series/",
        "/api/v1/studies/",
        "/api/v1/verifications/",
        "/api/v1/risk-matrices/{id}/summary/",
    ):
        assert path in schema["paths"], path
    assert schema["components"]["securitySchemes"]["tokenAuth"]["name"] == "Authorization"


def test_it_validates_with_drf_spectacular_failing_on_any_warning(tmp_path):
    target = tmp_path / "schema.yaml"
    call_command(
        "spectacular", "--validate", "--fail-on-warn", "--file", str(target), stderr=StringIO()
    )
    schema = yaml.safe_load(target.read_text())
    assert schema["info"]["title"] == "evstudy API"

"""Architectures go in and come out as vehicle-spec/1 documents."""

import pytest

from tests.tradestudy.jobs.conftest import vehicle_document
from tradestudy.models import Architecture, Battery, DriveUnit, VehicleBody

pytestmark = pytest.mark.django_db


def counts():
    return [m.objects.count() for m in (Architecture, VehicleBody, Battery, DriveUnit)]


def test_it_creates_an_architecture_from_a_document(api):
    document = vehicle_document("arch3_dual_idm190_awd")
    response = api.post("/api/v1/architectures/", document, format="json")
    assert response.status_code == 201, response.content
    architecture = Architecture.objects.get()
    assert response["Location"] == f"/api/v1/architectures/{architecture.pk}/"
    assert response.json()["layout"] == "AWD"
    assert api.get(f"/api/v1/architectures/{architecture.pk}/spec/").json() == document


@pytest.mark.parametrize(
    ("change", "field", "message"),
    [
        (lambda d: d["body"].update(mass_kg=-5), "body.mass_kg", "must be > 0 (got -5)"),
        (lambda d: d["body"].update(wings=2), "body.wings", "unknown key"),
        (
            lambda d: d["drive_units"][0].update(peak_power_kw=0),
            "drive_units[0].peak_power_kw",
            "must be > 0 (got 0)",
        ),
        (lambda d: d["controller"].update(strategy="XX"), "controller.strategy", None),
    ],
)
def test_it_names_the_dotted_field_of_a_bad_document_and_writes_nothing(
    api, change, field, message
):
    document = vehicle_document()
    change(document)
    before = counts()
    response = api.post("/api/v1/architectures/", document, format="json")
    assert response.status_code == 400
    assert list(response.json()) == [field]
    if message:
        assert response.json()[field] == [message]
    assert counts() == before


def test_it_refuses_a_second_architecture_with_the_same_name(api, architecture):
    document = architecture.to_spec()
    document["body"]["mass_kg"] = 3000
    before = counts()
    response = api.post("/api/v1/architectures/", document, format="json")
    assert response.status_code == 400
    assert list(response.json()) == ["name"]
    assert counts() == before


def test_it_refuses_a_body_that_is_not_a_document(api):
    response = api.post("/api/v1/architectures/", [1, 2], format="json")
    assert response.status_code == 400
    assert list(response.json()) == ["non_field_errors"]


def test_it_replaces_the_document_with_put(api, architecture):
    document = architecture.to_spec()
    document["body"]["mass_kg"] = 2900
    response = api.put(f"/api/v1/architectures/{architecture.pk}/spec/", document, format="json")
    assert response.status_code == 200
    architecture.refresh_from_db()
    assert architecture.to_spec() == document


def test_it_refuses_to_delete_an_architecture_with_runs(api, architecture, no_dispatch):
    api.post("/api/v1/runs/", {"architecture": architecture.pk, "test": "udds"}, format="json")
    response = api.delete(f"/api/v1/architectures/{architecture.pk}/")
    assert response.status_code == 409
    assert "runs" in response.json()["detail"]

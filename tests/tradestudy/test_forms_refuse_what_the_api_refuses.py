"""Each form refuses what the API refuses, by the one check both use: the page answers 400
with the error on its field, the API 400 naming the field, and nothing is stored."""

from __future__ import annotations

import pytest
from django.contrib.auth import get_user_model
from django.core.files.uploadedfile import SimpleUploadedFile

from tests.api.conftest import client_for, no_dispatch  # noqa: F401  (a fixture)
from tests.logged_drives import log_csv
from tests.members import join
from tests.tradestudy.jobs.conftest import vehicle_document
from tradestudy.architectures.services import architecture_from_spec
from tradestudy.models import Architecture, CalibrationJob, Run, Study, Sweep, ValidationRun
from tradestudy.studies import services as study_services

pytestmark = pytest.mark.django_db

MASS = {"path": "body.mass_kg", "values": [2000, 2200]}


@pytest.fixture
def user(db):
    return join(get_user_model().objects.create_user("editor"))


@pytest.fixture
def member(client, user):
    client.force_login(user)
    return client


@pytest.fixture
def api(user):
    return client_for(user)


@pytest.fixture
def go_architecture(db):
    """An architecture whose spec's own strategy is the non-causal optimum."""
    document = vehicle_document()
    document["name"] = "Whole-cycle optimum"
    document["controller"] = {"strategy": "GO", "regen": True}
    return architecture_from_spec(document)


def nothing_stored() -> bool:
    return not (Study.objects.exists() or Sweep.objects.exists() or Run.objects.exists())


def test_a_study_of_an_architecture_whose_own_strategy_is_go_on_a_launch_is_refused(
    member,
    api,
    go_architecture,
    monkeypatch,
    no_dispatch,  # noqa: F811
):
    body = {"architectures": [go_architecture.pk], "tests": ["ivm60"]}
    response = member.post("/studies/new/", {"name": "GO launch", **body})
    assert response.status_code == 400
    assert "Whole-cycle optimum" in response.context["form"].errors["architectures"][0]
    response = api.post("/api/v1/studies/", body, format="json")
    assert response.status_code == 400
    assert "Whole-cycle optimum" in response.json()["architectures"][0]
    assert nothing_stored() and no_dispatch == []
    # on an energy cycle it runs; chosen strategies replace its own
    monkeypatch.setattr(study_services, "MAX_RUNS_PER_STUDY", 2)
    body = {"architectures": [go_architecture.pk], "tests": ["udds", "hwfet", "ivm60"]}
    response = member.post("/studies/new/", {"name": "Too many", **body, "strategies": ["FR"]})
    assert response.status_code == 400
    assert response.context["form"].non_field_errors() == ["3 runs; at most 2 per study"]
    assert nothing_stored()


def test_a_sweep_refuses_go_on_a_launch_and_an_objective_its_tests_do_not_report(
    member,
    api,
    go_architecture,
    no_dispatch,  # noqa: F811
):
    form = {
        "name": "Refused sweep",
        "architecture": go_architecture.pk,
        "parameter_1": "body.mass_kg",
        "values_1": "2000, 2200",
        "tests": ["ivm60"],
        "objective_1": "ivm60_s",
        "sense_1": "min",
        "objective_2": "mpge",
        "sense_2": "max",
    }
    response = member.post("/sweeps/new/", form)
    assert response.status_code == 400
    found = response.context["form"].errors
    assert "Whole-cycle optimum" in found["strategy"][0], found
    assert "'mpge'" in found["objective_2"][0] and "objective_1" not in found
    body = {
        "architecture": go_architecture.pk,
        "parameters": [MASS],
        "tests": ["ivm60"],
        "objectives": [["ivm60_s", "min"], ["udds.mpge", "max"]],
    }
    response = api.post("/api/v1/sweeps/", {**body, "strategy": "FR"}, format="json")
    assert response.status_code == 400
    assert "'udds.mpge'" in response.json()["objectives"][0]
    response = api.post("/api/v1/sweeps/", {**body, "objectives": None}, format="json")
    assert response.status_code == 400 and "strategy" in response.json()
    assert nothing_stored() and no_dispatch == []


def test_a_calibration_refuses_a_metric_its_test_does_not_report(member, api, go_architecture):
    form = {
        "architecture": go_architecture.pk,
        "parameters": ["battery.auxiliary_load_w"],
        "max_nfev": "20",
        "measured-TOTAL_FORMS": "3",
        "measured-INITIAL_FORMS": "0",
        "measured-0-test": "udds",
        "measured-0-metric": "ivm60_s",
        "measured-0-value": "4.1",
    }
    response = member.post("/calibrations/new/", form)
    assert response.status_code == 400
    assert "does not report 'ivm60_s'" in response.context["formset"].errors[0]["metric"][0]
    body = {
        "architecture": go_architecture.pk,
        "parameters": ["battery.auxiliary_load_w"],
        "targets": [{"test": "udds", "metric": "ivm60_s", "value": 4.1}],
    }
    response = api.post("/api/v1/calibrations/", body, format="json")
    assert response.status_code == 400
    assert "does not report 'ivm60_s'" in response.json()["targets"][0]
    assert not CalibrationJob.objects.exists()


def test_a_validation_refuses_a_resample_step_below_the_apis_bound(member, go_architecture):
    upload = SimpleUploadedFile(
        "drive.csv", log_csv(go_architecture.to_spec()).encode(), content_type="text/csv"
    )
    response = member.post(
        "/validations/new/",
        {"architecture": go_architecture.pk, "file": upload, "resample_s": "1e-9"},
    )
    assert response.status_code == 400
    assert "at least 1e-06" in response.context["form"].errors["resample_s"][0]
    assert not ValidationRun.objects.exists()


def test_an_invalid_new_architecture_answers_400(member):
    before = Architecture.objects.count()
    response = member.post("/architectures/new/", {"name": ""})
    assert response.status_code == 400
    assert "name" in response.context["form"].errors
    assert Architecture.objects.count() == before

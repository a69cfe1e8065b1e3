"""The validation, sweep, calibration, FASTSim import and requirements import pages through
Django's test client: a login first, every error next to its field (nothing saved), and a
calibration from the form to its results page with the link to the calibrated version."""

from __future__ import annotations

from pathlib import Path

import pytest
from django.contrib.auth import get_user_model
from django.core.files.uploadedfile import SimpleUploadedFile

from requirements_db.reference_data import load_reference_data
from tests.logged_drives import log_csv
from tests.members import join
from tradestudy.jobs import claims
from tradestudy.models import Architecture, CalibrationJob, DriveLog, Study, Sweep, ValidationRun

pytestmark = pytest.mark.django_db

FIXTURES = Path(__file__).resolve().parents[2] / "fixtures"
PAGES = [
    "/validations/",
    "/validations/new/",
    "/sweeps/",
    "/sweeps/new/",
    "/calibrations/",
    "/calibrations/new/",
]


@pytest.fixture
def member(client):
    load_reference_data(FIXTURES)
    client.force_login(join(get_user_model().objects.create_user("member")))
    return client


@pytest.fixture
def arch2():
    return Architecture.objects.get(name__startswith="Architecture 2")


def csv_file(text: str, name: str = "drive.csv") -> SimpleUploadedFile:
    return SimpleUploadedFile(name, text.encode(), content_type="text/csv")


def errors(response, form="form") -> dict:
    return response.context[form].errors


def test_it_sends_an_anonymous_visitor_to_the_login_page(client):
    for url in [*PAGES, "/architectures/import-fastsim/", "/requirements/import/"]:
        response = client.get(url) if not url.endswith("import/") else client.post(url)
        assert response.status_code == 302, url
        assert response["Location"].startswith("/accounts/login/?next="), url


def test_it_serves_the_new_pages_and_the_shipped_sweep(member):
    for url in PAGES:
        assert member.get(url).status_code == 200, url
    sweep = Sweep.objects.get(name__startswith="Stock LYRIQ RWD")
    assert sweep.name in member.get("/sweeps/").content.decode()
    html = member.get(f"/sweeps/{sweep.uuid}/").content.decode()
    assert 'id="sweep-submit"' in html


def test_a_bad_log_is_named_by_line_next_to_the_file_field(member, arch2):
    text = log_csv(arch2.to_spec(), ("battery_current_a",))
    lines = text.split("\n")
    lines[3] = "x,1.0,0.0,1.0"
    response = member.post(
        "/validations/new/",
        {"architecture": arch2.pk, "file": csv_file("\n".join(lines)), "resample_s": "-1"},
    )
    assert response.status_code == 400
    assert "line 4" in errors(response)["file"][0]
    assert errors(response)["resample_s"] == ["must be a number of at least 1e-06 s"]
    assert 'data-field="file"' in response.content.decode()
    assert not DriveLog.objects.exists() and not ValidationRun.objects.exists()


def test_a_log_that_does_not_fit_the_vehicle_is_refused_on_the_file(member, arch2):
    text = log_csv(arch2.to_spec(), ("battery_current_a",)).replace(
        "battery_current_a", "motor_torque_front_nm"
    )
    response = member.post("/validations/new/", {"architecture": arch2.pk, "file": csv_file(text)})
    assert response.status_code == 400
    assert "no such drive unit" in errors(response)["file"][0]
    assert not DriveLog.objects.exists()


def test_the_sweep_form_names_each_field_at_fault(member, arch2):
    response = member.post(
        "/sweeps/new/",
        {
            "name": Sweep.objects.get().name,
            "architecture": arch2.pk,
            "parameter_1": "drive_units[front].gear_ratio",
            "values_1": "9, 10",
            "parameter_2": "body.mass_kg",
            "start_2": "2000",
            "tests": ["nope"],
            "objective_1": "ivm60_s",
            "sense_1": "min",
            "sense_2": "max",
        },
    )
    assert response.status_code == 400
    found = errors(response)
    assert "already exists" in found["name"][0]
    assert "front" in found["parameter_1"][0]
    assert set(found) >= {"stop_2", "num_2", "tests", "objective_2"}
    assert Sweep.objects.count() == 1


def test_the_sweep_form_defines_and_queues_a_sweep(member, arch2, no_dispatch):
    response = member.post(
        "/sweeps/new/",
        {
            "name": "Client sweep",
            "architecture": arch2.pk,
            "parameter_1": "body.mass_kg",
            "start_1": "2300",
            "stop_1": "2500",
            "num_1": "3",
            "tests": ["ivm60", "udds"],
            "objective_1": "ivm60_s",
            "sense_1": "min",
            "objective_2": "energy_kwh_per_100mi",
            "sense_2": "min",
        },
    )
    sweep = Sweep.objects.get(name="Client sweep")
    assert response.status_code == 302 and response["Location"] == f"/sweeps/{sweep.uuid}/"
    assert sweep.points == 3 and sweep.runs.count() == 6  # a run per point and test
    assert sweep.objectives == [["ivm60_s", "min"], ["energy_kwh_per_100mi", "min"]]


def test_the_calibration_form_names_the_fields_and_the_target_at_fault(member, arch2):
    response = member.post(
        "/calibrations/new/",
        {
            "architecture": arch2.pk,
            "parameters": ["battery.auxiliary_load_w"],
            "bounds": "battery.auxiliary_load_w 10",
            "max_nfev": "20",
            "measured-TOTAL_FORMS": "3",
            "measured-INITIAL_FORMS": "0",
            "measured-0-test": "udds",
            "measured-0-metric": "energy_kwh_per_100mi",
        },
    )
    assert response.status_code == 400
    assert "line 1" in errors(response)["bounds"][0]
    assert errors(response, "formset")[0]["value"] == ["give the test, metric and value"]

    response = member.post(
        "/calibrations/new/",
        {
            "architecture": arch2.pk,
            "parameters": ["battery.auxiliary_load_w"],
            "bounds": "battery.auxiliary_load_w 1 2",
            "max_nfev": "20",
            "measured-TOTAL_FORMS": "3",
            "measured-INITIAL_FORMS": "0",
            "measured-1-test": "udds",
            "measured-1-metric": "energy_kwh_per_100mi",
            "measured-1-value": "24",
        },
    )
    assert response.status_code == 400
    assert "outside" in errors(response)["bounds"][0]

    response = member.post(
        "/calibrations/new/",
        {
            "architecture": arch2.pk,
            "parameters": ["battery.auxiliary_load_w"],
            "max_nfev": "20",
            "measured-TOTAL_FORMS": "3",
            "measured-INITIAL_FORMS": "0",
        },
    )
    assert response.status_code == 400
    assert "logged drive or at least one measured result" in errors(response)["log"][0]
    assert not CalibrationJob.objects.exists()


def test_a_calibration_from_the_form_shows_its_fit_and_the_new_version(member, arch2):
    response = member.post(
        "/calibrations/new/",
        {
            "architecture": arch2.pk,
            "parameters": ["battery.auxiliary_load_w"],
            "bounds": "battery.auxiliary_load_w 0 3000",
            "max_nfev": "15",
            "name": "Architecture 2 (fitted by the page test)",
            "measured-TOTAL_FORMS": "3",
            "measured-INITIAL_FORMS": "0",
            "measured-0-test": "udds",
            "measured-0-metric": "energy_kwh_per_100mi",
            "measured-0-value": "24",
            "measured-0-sigma": "0.1",
        },
    )
    job = CalibrationJob.objects.get()
    assert response.status_code == 302 and response["Location"] == f"/calibrations/{job.pk}/"
    claims.process(job.pk, "calibration")
    job.refresh_from_db()
    assert job.status == "succeeded", job.error
    html = member.get(f"/calibrations/{job.pk}/").content.decode()
    assert 'id="fitted-table"' in html and "Battery auxiliary load (W)" in html
    assert 'id="correlation-table"' in html and 'id="target-table"' in html
    version = job.calibrated_architecture
    assert version.name == "Architecture 2 (fitted by the page test)"
    assert f"architectures={arch2.pk}&amp;architectures={version.pk}" in html
    assert version.name in member.get("/calibrations/").content.decode()


def test_the_fastsim_form_imports_a_vehicle_or_names_the_fault(member):
    yaml_text = (FIXTURES / "fastsim" / "2020_chevrolet_bolt_ev.yaml").read_text()
    response = member.post(
        "/architectures/import-fastsim/",
        {"file": SimpleUploadedFile("bad.yaml", b"name: [unclosed")},
    )
    assert response.status_code == 400
    assert errors(response, "fastsim_form")["file"]
    assert 'data-field="file"' in response.content.decode()
    before = Architecture.objects.count()
    response = member.post(
        "/architectures/import-fastsim/",
        {"file": SimpleUploadedFile("bolt.yaml", yaml_text.encode()), "name": "Imported Bolt"},
    )
    assert response.status_code == 302, response.context and errors(response, "fastsim_form")
    assert Architecture.objects.count() == before + 1
    assert Architecture.objects.filter(name="Imported Bolt").exists()
    response = member.post(
        "/architectures/import-fastsim/",
        {"file": SimpleUploadedFile("bolt.yaml", yaml_text.encode()), "name": "Imported Bolt"},
    )
    assert "already exists" in errors(response, "fastsim_form")["name"][0]


def test_the_requirements_dashboard_exports_and_imports(member):
    html = member.get("/requirements/").content.decode()
    assert "/api/v1/requirements/export/?format=csv" in html
    assert "/api/v1/requirements/export/?format=reqif" in html
    exported = member.get("/api/v1/requirements/export/?format=csv").content
    response = member.post(
        "/requirements/import/", {"file": SimpleUploadedFile("set.csv", exported)}
    )
    assert response.status_code == 302
    response = member.post(
        "/requirements/import/",
        {"file": SimpleUploadedFile("set.csv", exported.replace(b"requirement,", b"nonsense,", 1))},
    )
    assert response.status_code == 400
    assert errors(response, "import_form")["file"]


def test_the_sweep_form_refuses_a_mass_below_zero_at_the_parameter(member, arch2):
    before = Sweep.objects.count()
    response = member.post(
        "/sweeps/new/",
        {
            "name": "Negative mass",
            "architecture": arch2.pk,
            "parameter_1": "body.mass_kg",
            "start_1": "-500",
            "stop_1": "2500",
            "num_1": "4",
            "tests": ["ivm60"],
            "sense_1": "min",
            "sense_2": "max",
        },
    )
    assert response.status_code == 400
    found = errors(response)
    assert "body.mass_kg = -500" in found["parameter_1"][0], found
    assert Sweep.objects.count() == before


def test_the_study_form_refuses_go_on_a_performance_test(member, arch2):
    before = Study.objects.count()
    response = member.post(
        "/studies/new/",
        {
            "name": "GO launch",
            "architectures": [arch2.pk],
            "tests": ["ivm60"],
            "strategies": ["GO"],
        },
    )
    assert response.status_code == 400
    assert "applies to energy cycles only" in errors(response)["strategies"][0]
    assert Study.objects.count() == before

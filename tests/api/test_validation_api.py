"""POST /api/v1/validations/ (a logged drive as an id, CSV text or a file) answers 202; the
job runs the architecture on the logged trace and shows NCCP and r per signal with overlays."""

import csv
import io

import pytest
from django.core.files.uploadedfile import SimpleUploadedFile

from tests.logged_drives import log_csv, scaled_noise_free
from tradestudy.models import DriveLog, ValidationRun

pytestmark = pytest.mark.django_db

SIGNALS = (
    "battery_current_a",
    "battery_voltage_v",
    "soc",
    "motor_torque_front_nm",
    "motor_torque_rear_nm",
)


@pytest.fixture
def logged(architecture):
    return log_csv(architecture.to_spec(), SIGNALS, noise={"battery_current_a": 2.0})


def test_it_validates_a_csv_given_as_text_and_shows_nccp_per_signal(
    api, architecture, logged, runner
):
    response = api.post(
        "/api/v1/validations/",
        {"architecture": architecture.pk, "csv": logged, "name": "bench drive"},
        format="json",
    )
    assert response.status_code == 202, response.content
    job = ValidationRun.objects.get()
    assert response["Location"] == f"/api/v1/validations/{job.pk}/"
    assert response.json()["status"] == "queued"
    assert runner.join(timeout_s=60)

    body = api.get(response["Location"]).json()
    assert (body["status"], body["progress"]) == ("succeeded", 100), body["error"]
    assert set(body["signals"]) == set(SIGNALS)
    # the model made the log: a near-perfect fit, only the current carries noise
    assert body["nccp_min"] > 0.99
    assert body["signals"]["battery_voltage_v"]["nccp"] > 0.999
    assert body["signals"]["battery_current_a"]["correlation_coefficient"] > 0.99
    assert body["log_name"] == "bench drive"
    assert set(DriveLog.objects.get().signals) == set(SIGNALS)

    overlays = api.get(body["links"]["overlays"]).json()
    assert overlays["samples"] == len(overlays["time_s"]) == DriveLog.objects.get().samples
    current = overlays["signals"]["battery_current_a"]
    assert current["unit"] == "A" and len(current["logged"]) == len(current["simulated"])

    text = api.get(body["links"]["overlays_csv"]).content.decode()
    rows = list(csv.reader(io.StringIO(text)))
    assert rows[0][0] == "time_s"
    assert {"battery_current_a.logged", "battery_current_a.simulated"} <= set(rows[0])
    assert len(rows) == overlays["samples"] + 1


def test_it_takes_a_stored_log_and_a_multipart_file(api, architecture, logged, runner):
    upload = api.post(
        "/api/v1/drive-logs/upload/",
        {"name": "drive 1", "file": SimpleUploadedFile("drive1.csv", logged.encode())},
        format="multipart",
    )
    assert upload.status_code == 201, upload.content
    log_id = upload.json()["id"]
    assert upload["Location"] == f"/api/v1/drive-logs/{log_id}/"
    by_id = api.post(
        "/api/v1/validations/",
        {"architecture": architecture.pk, "log": log_id, "strategy": "ta", "regen": False},
        format="json",
    )
    assert by_id.status_code == 202, by_id.content
    # SQLite's in-memory test database refuses (not waits for) a write during the runner's
    assert runner.join(timeout_s=60)
    as_file = api.post(
        "/api/v1/validations/",
        {
            "architecture": architecture.pk,
            "file": SimpleUploadedFile("drive2.csv", logged.encode()),
        },
        format="multipart",
    )
    assert as_file.status_code == 202, as_file.content
    assert runner.join(timeout_s=60)
    first = api.get(by_id["Location"]).json()
    assert (first["status"], first["strategy"], first["regen"]) == ("succeeded", "TA", False)
    assert first["results"]["strategy"] == "TA"
    assert api.get(as_file["Location"]).json()["status"] == "succeeded"
    assert DriveLog.objects.count() == 2


def test_a_model_that_is_off_scores_a_lower_nccp(api, architecture, runner):
    clean = log_csv(architecture.to_spec(), ("battery_current_a",))
    off = scaled_noise_free(clean, "battery_current_a", 1.3)
    location = api.post(
        "/api/v1/validations/", {"architecture": architecture.pk, "csv": off}, format="json"
    )["Location"]
    assert runner.join(timeout_s=60)
    body = api.get(location).json()
    assert body["status"] == "succeeded"
    assert body["nccp_min"] < 0.99


@pytest.mark.parametrize(
    ("body", "field", "words"),
    [
        ({"csv": "time_s,speed_mps,soc\n0,0,0.5\n0,1,0.5\n"}, "csv", "line 3"),
        ({"csv": "time_s,speed_mps,torque\n0,0,1\n1,1,1\n"}, "csv", "unknown column"),
        ({"csv": "time_s,speed_mps,motor_torque_nm\n0,0,1\n1,1,1\n"}, "log", "one drive unit"),
        ({"csv": "time_s,speed_mps\n0,0\n1,1\n"}, "log", "no signal"),
        ({}, "log", "give one of"),
        ({"csv": "x", "log": None, "strategy": "XX"}, "strategy", "not a strategy"),
        ({"csv": "time_s,speed_mps,soc\n0,0,0.5\n1,1,0.5\n", "resample_s": 0}, "resample_s", ""),
    ],
)
def test_it_names_the_bad_field_and_writes_nothing(
    api, architecture, no_dispatch, body, field, words
):
    response = api.post(
        "/api/v1/validations/", {"architecture": architecture.pk, **body}, format="json"
    )
    assert response.status_code == 400, response.content
    assert words in " ".join(response.json()[field])
    assert ValidationRun.objects.count() == 0 and DriveLog.objects.count() == 0
    assert no_dispatch == []


def test_it_refuses_an_unknown_architecture(api, no_dispatch):
    response = api.post("/api/v1/validations/", {"architecture": 999999, "csv": "x"}, format="json")
    assert response.status_code == 400 and "architecture" in response.json()


def test_it_replays_a_repeated_submission_with_the_same_key(api, architecture, logged, no_dispatch):
    body = {"architecture": architecture.pk, "csv": logged}
    first = api.post("/api/v1/validations/", body, format="json", HTTP_IDEMPOTENCY_KEY="v-1")
    again = api.post("/api/v1/validations/", body, format="json", HTTP_IDEMPOTENCY_KEY="v-1")
    assert (first.status_code, again.status_code) == (202, 202)
    assert first["Location"] == again["Location"] and again["Idempotent-Replayed"] == "true"
    assert ValidationRun.objects.count() == 1 and len(no_dispatch) == 1


def test_it_refuses_an_outsider(outsider_api, architecture):
    assert outsider_api.get("/api/v1/validations/").status_code == 401
    assert outsider_api.get("/api/v1/drive-logs/").status_code == 401


def test_a_log_has_its_samples_as_json_and_csv(api, architecture, logged):
    created = api.post(
        "/api/v1/drive-logs/", {"name": "d", "csv": logged, "architecture": architecture.pk}
    )
    assert created.status_code == 201, created.content
    links = created.json()["links"]
    data = api.get(links["data"]).json()
    assert set(data) == {
        "time_s",
        "speed_mps",
        "grade",
        "battery_current_a",
        "battery_voltage_v",
        "soc",
        "motor_torque_front_nm",
        "motor_torque_rear_nm",
    }
    rows = list(csv.reader(io.StringIO(api.get(links["data_csv"]).content.decode())))
    assert len(rows) == len(data["time_s"]) + 1
    assert float(rows[1][rows[0].index("soc")]) == pytest.approx(data["soc"][0])

"""POST /api/v1/calibrations/ fits whitelisted parameters to logged drives or measured results;
the fit is saved as a new architecture derived from the original, which stays as it was."""

import pytest
from django.utils import timezone

from simcore.parameters import get_value, with_values
from tests.logged_drives import log_csv
from tradestudy.calibration import services as calibration_services
from tradestudy.jobs import claims
from tradestudy.models import Architecture, CalibrationJob, Run

pytestmark = pytest.mark.django_db

AUX = "battery.auxiliary_load_w"
TRUE_AUX_W = 1150.0
CURRENT_SIGMA_A = 1.0


@pytest.fixture
def drive_log(api, architecture):
    """A drive logged on the architecture with its auxiliary load at TRUE_AUX_W, noisy current."""
    truth = with_values(architecture.to_spec(), {AUX: TRUE_AUX_W})
    text = log_csv(
        truth, ("battery_current_a",), noise={"battery_current_a": CURRENT_SIGMA_A}, seed=7
    )
    response = api.post("/api/v1/drive-logs/", {"name": "aux drive", "csv": text}, format="json")
    assert response.status_code == 201, response.content
    return response.json()["id"]


def test_it_recovers_the_auxiliary_load_and_saves_a_new_version(
    api, architecture, drive_log, runner
):
    original = architecture.to_spec()
    body = {
        "architecture": architecture.pk,
        "parameters": [AUX],
        "targets": [{"log": drive_log, "sigma": {"battery_current_a": CURRENT_SIGMA_A}}],
        "bounds": {AUX: [0, 5000]},
    }
    response = api.post("/api/v1/calibrations/", body, format="json")
    assert response.status_code == 202, response.content
    job = CalibrationJob.objects.get()
    assert response["Location"] == f"/api/v1/calibrations/{job.pk}/"
    assert runner.join(timeout_s=120)

    shown = api.get(response["Location"]).json()
    assert shown["status"] == "succeeded", shown["error"]
    fitted, sigma = shown["fitted"][AUX], shown["sigma"][AUX]
    assert abs(fitted - TRUE_AUX_W) < 3 * sigma, (fitted, sigma)
    results = shown["results"]
    assert results["cost_after"] < results["cost_before"]
    assert results["correlation"] == [[pytest.approx(1.0)]]

    version = Architecture.objects.get(pk=shown["calibrated_architecture"])
    assert version.name == f"{architecture.name} (calibrated {timezone.localdate().isoformat()})"
    assert version.derived_from == architecture
    assert get_value(version.to_spec(), AUX) == pytest.approx(fitted)
    assert version.to_spec()["notes"]["calibrations"][-1]["parameters"][AUX]["fitted"] == fitted
    architecture.refresh_from_db()
    assert architecture.to_spec() == original  # never overwritten
    assert shown["links"]["calibrated_spec"] == f"/api/v1/architectures/{version.pk}/spec/"
    listed = api.get(shown["links"]["calibrated_architecture"]).json()
    assert listed["derived_from"] == architecture.pk
    assert listed["links"]["derived_from"] == f"/api/v1/architectures/{architecture.pk}/"

    rows = api.get(shown["links"]["results_csv"]).content.decode().strip().split("\n")
    assert rows[0] == "parameter,initial,fitted,sigma,at_bound" and rows[1].startswith(AUX)


def test_it_fits_a_measured_cycle_result(api, architecture, runner, monkeypatch):
    from tradestudy.models import CalibrationJob

    reported: list[int] = []  # what the job's row was told, on the way (the real call is kept)
    real = claims.report_progress

    def recording(claim, percent, model=Run):
        if model is CalibrationJob:
            reported.append(percent)
        real(claim, percent, model)

    monkeypatch.setattr(calibration_services, "report_progress", recording)
    truth = with_values(architecture.to_spec(), {"body.drag_coefficient": 0.30})
    from simcore import run_test
    from simcore.spec import parse_spec

    measured = run_test(parse_spec(truth), "hwfet")["energy_kwh_per_100mi"]
    response = api.post(
        "/api/v1/calibrations/",
        {
            "architecture": architecture.pk,
            "parameters": ["body.drag_coefficient"],
            "targets": [{"test": "hwfet", "metric": "energy_kwh_per_100mi", "value": measured}],
            "name": "drag fitted",
        },
        format="json",
    )
    assert response.status_code == 202, response.content
    assert runner.join(timeout_s=120)
    shown = api.get(response["Location"]).json()
    assert shown["status"] == "succeeded", shown["error"]
    assert shown["fitted"]["body.drag_coefficient"] == pytest.approx(0.30, rel=1e-3)
    target = shown["results"]["targets"][0]
    assert target["simulated_after"] == pytest.approx(measured, rel=1e-4)
    assert Architecture.objects.get(name="drag fitted").derived_from == architecture
    # the fit showed its progress while it ran, then finished at 100
    assert reported and reported == sorted(set(reported)) and reported[-1] <= 99
    assert shown["progress"] == 100


@pytest.mark.parametrize(
    ("change", "field", "words"),
    [
        ({"parameters": ["body.colour"]}, "parameters", "not a parameter that can be set"),
        ({"parameters": ["drive_units[middle].loss_model.kc"]}, "parameters", "by axle"),
        ({"parameters": []}, "parameters", ""),
        ({"parameters": [AUX, AUX]}, "parameters", "twice"),
        ({"bounds": {AUX: [10, 5]}}, "bounds", "below upper"),
        ({"bounds": {AUX: [2000, 3000]}}, "bounds", "outside"),
        ({"bounds": {"body.drag_coefficient": [0.1, 0.5]}}, "bounds", "not a fitted"),
        ({"bounds": {AUX: [1]}}, "bounds", "two numbers"),
        ({"targets": []}, "targets", "at least one"),
        ({"targets": [{"log": 999999}]}, "targets", "no drive log"),
        ({"targets": [{"test": "udds", "metric": "mpge"}]}, "targets", "value"),
        ({"targets": [{"test": "moon", "metric": "mpge", "value": 1}]}, "targets", "unknown test"),
        ({"targets": [{"log": 1, "extra": 1}]}, "targets", "unknown key"),
        ({"max_nfev": 0}, "max_nfev", ""),
        ({"strategy": "XX"}, "strategy", "not a strategy"),
    ],
)
def test_it_names_the_bad_field_and_writes_nothing(
    api, architecture, no_dispatch, change, field, words
):
    body = {
        "architecture": architecture.pk,
        "parameters": [AUX],
        "targets": [{"test": "udds", "metric": "energy_kwh_per_100mi", "value": 20.0}],
        **change,
    }
    before = Architecture.objects.count()
    response = api.post("/api/v1/calibrations/", body, format="json")
    assert response.status_code == 400, response.content
    assert words in str(response.json()[field])
    assert CalibrationJob.objects.count() == 0 and Architecture.objects.count() == before
    assert no_dispatch == []


def test_a_failed_fit_fails_the_job_and_saves_no_architecture(api, architecture, no_dispatch):
    text = log_csv(architecture.to_spec(), ("battery_current_a",))
    log_id = api.post("/api/v1/drive-logs/", {"name": "gone", "csv": text}).json()["id"]
    response = api.post(
        "/api/v1/calibrations/",
        {"architecture": architecture.pk, "parameters": [AUX], "targets": [{"log": log_id}]},
        format="json",
    )
    assert response.status_code == 202 and no_dispatch
    assert api.delete(f"/api/v1/drive-logs/{log_id}/").status_code == 204
    before = Architecture.objects.count()
    claims.process(no_dispatch[0], "calibration")
    shown = api.get(response["Location"]).json()
    assert (shown["status"], shown["results"]) == ("failed", None)
    assert f"drive log {log_id} is gone" in shown["error"]
    assert Architecture.objects.count() == before
    assert api.get(shown["links"]["results"]).status_code == 404

"""The trade-study pages speak to a reader: with the reference data, the reference study run, the
shipped sweep run, a calibration and a validation, no page's text shows a raw figure key
(``energy_kwh_per_100mi``), a raw status value (``succeeded``, ``not_verified``) or a Python
dict (``{'``). One setup, every page in one test."""

from __future__ import annotations

import html
import re

import pytest

from requirements_db.choices import VerificationStatus
from simcore.logdata import parse_log_csv
from simcore.procedures import metric_keys
from tests.logged_drives import log_csv, short_cycle
from tradestudy.calibration import services as calibration_services
from tradestudy.choices import RunStatus
from tradestudy.jobs import claims
from tradestudy.models import (
    Architecture,
    Battery,
    CalibrationJob,
    DriveCycle,
    DriveUnit,
    RiskMatrix,
    Study,
    Sweep,
    TradeOffMatrix,
    ValidationRun,
    VehicleBody,
)
from tradestudy.studies.services import run_study_inline
from tradestudy.sweeps.services import run_sweep_inline
from tradestudy.validation import services as validation_services

pytestmark = pytest.mark.django_db

RAW_STATUSES = sorted(
    {*RunStatus.values, *(v for v in VerificationStatus.values if "_" in v)}, key=len
)
RAW = re.compile(
    r"(?<![\w.-])(" + "|".join(map(re.escape, [*metric_keys(), *RAW_STATUSES])) + r")(?![\w-])"
)
SIGNALS = ("motor_torque_rear_nm", "battery_current_a", "soc")


def page_text(body: str) -> str:
    """What a reader sees of a page's main part: no tags, no scripts or styles."""
    main = re.search(r"(?s)<main[^>]*>(.*)</main>", body)
    body = main.group(1) if main else body
    body = re.sub(r"(?s)<(script|style)\b.*?</\1>", " ", body)
    return html.unescape(re.sub(r"<[^>]+>", " ", body))


@pytest.fixture
def no_dispatch_jobs(monkeypatch):
    """Jobs are queued, not dispatched: the test executes them itself."""
    from django.db import transaction

    from tradestudy.jobs import transport

    monkeypatch.setattr(transport, "dispatch", lambda ids, kind="run": None)
    monkeypatch.setattr(transaction, "on_commit", lambda func, using=None, robust=False: None)


def execute(job, model) -> None:
    claim = claims.claim_run(job.pk, model).claim
    execute_job = {
        ValidationRun: validation_services.execute_validation,
        CalibrationJob: calibration_services.execute_calibration,
    }[model]
    assert execute_job(claim)
    job.refresh_from_db()
    assert job.status == RunStatus.SUCCEEDED, job.error


def test_it_shows_no_raw_key_status_or_dict_on_any_page(
    client, engineer, reference_data, no_dispatch_jobs
):
    arch = {a.name.split(" - ")[0]: a for a in Architecture.objects.all()}
    # the reference study's candidates on the tests the trade-off matrix reads (a few seconds)
    study = Study.objects.get(name="Reference study")
    study.tests = ["ivm60", "udds", "range"]
    study.save()
    study.architectures.set([arch[f"Architecture {n}"] for n in (1, 2, 3)])
    run_study_inline(study)
    sweep = Sweep.objects.get()
    sweep.parameters = [{"path": "body.mass_kg", "values": [2300.0, 2800.0, 3300.0]}]
    sweep.points = 3
    sweep.save()
    run_sweep_inline(sweep)
    second = arch["Architecture 2"]
    log = validation_services.store_drive_log(
        parse_log_csv(log_csv(second.to_spec(), SIGNALS, cycle=short_cycle(seconds=60)), "drive")
    )
    validation = validation_services.submit_validation(second, log)
    execute(validation, ValidationRun)
    calibration = calibration_services.submit_calibration(
        second,
        ["battery.auxiliary_load_w"],
        [{"test": "udds", "metric": "energy_kwh_per_100mi", "value": 24, "sigma": 0.1}],
        {"battery.auxiliary_load_w": [0, 3000]},
        max_nfev=4,
    )
    execute(calibration, CalibrationJob)

    compared = "&".join(f"architectures={arch[f'Architecture {n}'].pk}" for n in (1, 2, 3))
    udds = DriveCycle.objects.get(name="udds")
    compare, trade_off = (
        f"/architectures/compare/?{compared}",
        f"/trade-off/{TradeOffMatrix.objects.get().pk}/",
    )
    urls = [
        compare,
        "/architectures/",
        f"/architectures/{arch['Architecture 1'].pk}/",
        "/architectures/new/",
        f"/architectures/{arch['Architecture 1'].pk}/edit/",
        "/studies/new/",
        "/sweeps/",
        f"/sweeps/{sweep.uuid}/",
        "/sweeps/new/",
        "/risk/",
        f"/risk/{RiskMatrix.objects.get().pk}/",
        trade_off,
        "/calibrations/",
        f"/calibrations/{calibration.pk}/",
        "/cycles/",
        f"/cycles/{udds.pk}/",
        "/validations/",
        f"/validations/{validation.pk}/",
        "/validations/new/",
        "/library/drive-units/",
        f"/library/drive-units/{DriveUnit.objects.filter(name__contains='iDM').first().pk}/",
        "/library/bodies/",
        f"/library/bodies/{VehicleBody.objects.first().pk}/",
        "/library/batteries/",
        f"/library/batteries/{Battery.objects.first().pk}/",
    ]
    client.force_login(engineer)
    found, pages = {}, {}
    for url in urls:
        response = client.get(url)
        assert response.status_code == 200, url
        pages[url] = response.content.decode()
        text = page_text(pages[url])
        raw = sorted(set(RAW.findall(text)))
        if "{'" in text:
            raw.append("{'")
        if raw:
            found[url] = raw
    assert found == {}
    # the strategies' codes carry their descriptions, and the comparison has their legend
    assert 'id="strategy-legend"' in pages[compare] and '<abbr class="strategy"' in pages[compare]
    assert "<th>IVM to 60 mph (s)</th>" in pages[f"/sweeps/{sweep.uuid}/"]
    assert ">18,000<" in pages[trade_off]  # money grouped, no cents
    # the UDDS cycle counts the runs of the shipped UDDS test
    assert re.search(r"\d+ runs", page_text(pages[f"/cycles/{udds.pk}/"]))

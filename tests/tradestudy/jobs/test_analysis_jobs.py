"""Validation and calibration jobs go through the runs' claim protocol: one winner per
queued job, a taken-over attempt writes nothing, a lost one is recovered, and both run on a
real Celery worker like runs do."""

import socket
import uuid

import pytest
from django.db import transaction as django_transaction
from django.utils import timezone

from simcore.logdata import parse_log_csv
from simcore.parameters import with_values
from tests.logged_drives import log_csv
from tests.tradestudy.jobs.celery_workers import wait_until
from tests.tradestudy.jobs.conftest import DEAD_PID
from tradestudy.calibration import services as calibration_services
from tradestudy.jobs import claims, transport
from tradestudy.models import Architecture, CalibrationJob, ValidationRun
from tradestudy.validation import services as validation_services

pytestmark = pytest.mark.django_db

AUX = "battery.auxiliary_load_w"


@pytest.fixture
def held(monkeypatch):
    """Jobs are queued and the ids kept, not dispatched."""
    sent = []
    monkeypatch.setattr(
        transport, "dispatch", lambda ids, kind="run": sent.extend((kind, i) for i in ids)
    )
    monkeypatch.setattr(
        django_transaction, "on_commit", lambda func, using=None, robust=False: func()
    )
    return sent


def a_validation(architecture) -> ValidationRun:
    log = validation_services.store_drive_log(
        parse_log_csv(log_csv(architecture.to_spec()), "drive")
    )
    return validation_services.submit_validation(architecture, log)


def a_calibration(architecture) -> CalibrationJob:
    truth = with_values(architecture.to_spec(), {AUX: 900.0})
    text = log_csv(truth, ("battery_current_a",), noise={"battery_current_a": 0.5}, seed=3)
    log = validation_services.store_drive_log(parse_log_csv(text, "aux"))
    return calibration_services.submit_calibration(architecture, [AUX], [{"log": log.pk}])


def test_one_delivery_claims_a_queued_validation(architecture, held):
    job = a_validation(architecture)
    assert held == [("validation", job.pk)]
    first = claims.claim_run(job.pk, ValidationRun)
    assert first.claim is not None and claims.claim_run(job.pk, ValidationRun).claim is None
    assert validation_services.execute_validation(first.claim)
    job.refresh_from_db()
    assert (job.status, job.progress, job.attempts) == ("succeeded", 100, 1)
    assert job.worker == claims.worker_id() and job.wall_time_s >= 0
    assert set(job.overlay_arrays()) == {
        "time_s",
        *(f"{s}.{kind}" for s in job.log.signals for kind in ("logged", "simulated")),
    }


def test_a_calibration_whose_claim_was_taken_over_saves_nothing(architecture, held):
    job = a_calibration(architecture)
    stale = claims.claim_run(job.pk, CalibrationJob).claim
    # a second delivery takes the claim over (the first worker's process is gone)
    CalibrationJob.objects.filter(pk=job.pk).update(worker=f"{socket.gethostname()}:{DEAD_PID}")
    fresh = claims.claim_run(job.pk, CalibrationJob).claim
    assert fresh is not None and fresh.attempt == 2
    before = Architecture.objects.count()
    assert calibration_services.execute_calibration(stale) is False
    assert Architecture.objects.count() == before
    assert calibration_services.execute_calibration(fresh) is True
    job.refresh_from_db()
    assert job.status == "succeeded" and Architecture.objects.count() == before + 1
    assert job.calibrated_architecture.derived_from == architecture


def test_recovery_requeues_a_lost_validation_and_fails_one_out_of_attempts(
    architecture, held, settings
):
    lost, spent = a_validation(architecture), a_validation(architecture)
    held.clear()
    gone = f"{socket.gethostname()}:{DEAD_PID}"
    now = timezone.now()
    ValidationRun.objects.filter(pk=lost.pk).update(
        status="running", claim_token=uuid.uuid4(), claimed_at=now, worker=gone, attempts=1
    )
    ValidationRun.objects.filter(pk=spent.pk).update(
        status="running",
        claim_token=uuid.uuid4(),
        claimed_at=now,
        worker=gone,
        attempts=settings.SIMULATION_MAX_ATTEMPTS,
    )
    found = transport.recover_runs()
    assert found["requeued"] == [lost.pk] and found["failed"] == [spent.pk]
    assert held == [("validation", lost.pk)]
    spent.refresh_from_db()
    assert spent.status == "failed" and "lost" in spent.error


@pytest.mark.django_db(transaction=True)
def test_both_run_on_a_real_worker(architecture, start_worker):
    worker = start_worker("analysis", concurrency=1)
    validation = a_validation(architecture)
    calibration = a_calibration(architecture)

    def done():
        return (
            ValidationRun.objects.filter(pk=validation.pk, status__in=claims.FINISHED).exists()
            and CalibrationJob.objects.filter(
                pk=calibration.pk, status__in=claims.FINISHED
            ).exists()
        )

    wait_until(done, 60, poll_s=0.1, what="the jobs")
    validation.refresh_from_db()
    calibration.refresh_from_db()
    assert validation.status == "succeeded", (validation.error, worker.log())
    assert calibration.status == "succeeded", (calibration.error, worker.log())
    assert validation.worker != claims.worker_id() != calibration.worker
    assert abs(calibration.results["fitted"][AUX] - 900.0) < 3 * calibration.results["sigma"][AUX]

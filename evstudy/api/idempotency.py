"""Idempotency-Key handling for job submissions (POST /runs/, /studies/, /sweeps/,
/validations/, /calibrations/).

The same key from the same user returns the job the first request created (202, same
Location, header ``Idempotent-Replayed: true``); the same key with a different body is refused
(422). The key row is inserted in the transaction that creates the job, so a request whose
validation fails does not use the key up, and of two concurrent requests with one key the
second waits on the unique index and then replays the first.
"""

from __future__ import annotations

import hashlib
import json
from collections.abc import Callable
from typing import Any

from django.db import IntegrityError, transaction
from rest_framework import exceptions, status
from rest_framework.response import Response

from tradestudy.models import IdempotencyKey

HEADER = "Idempotency-Key"
MAX_LENGTH = 255
# endpoint -> the IdempotencyKey field holding the job it created
JOB_FIELDS = {
    "runs": "run",
    "studies": "study",
    "sweeps": "sweep",
    "validations": "validation",
    "calibrations": "calibration",
}


class KeyReused(exceptions.APIException):
    status_code = status.HTTP_422_UNPROCESSABLE_ENTITY
    default_detail = {HEADER: ["was used with a different request"]}
    default_code = "idempotency_key_reused"


def fingerprint(data: Any) -> str:
    return hashlib.sha256(json.dumps(data, sort_keys=True, default=str).encode()).hexdigest()


def _replay(record: IdempotencyKey, endpoint: str, digest: str):
    if record.endpoint != endpoint or record.fingerprint != digest:
        raise KeyReused()
    return getattr(record, JOB_FIELDS[endpoint])


def submit_once(
    request, endpoint: str, submit: Callable[[], Any], respond: Callable[[Any], Response]
) -> Response:
    """Run ``submit()`` (which validates and creates the job) at most once per key.

    ``respond(job)`` builds the 202 response; a replay gets the same response for the first
    job, marked with ``Idempotent-Replayed: true``.
    """
    key = request.headers.get(HEADER)
    if key is None:
        with transaction.atomic():
            return respond(submit())
    key = key.strip()
    if not key or len(key) > MAX_LENGTH:
        raise exceptions.ValidationError({HEADER: [f"must be 1-{MAX_LENGTH} characters"]})
    digest = fingerprint(request.data)
    with transaction.atomic():
        existing = IdempotencyKey.objects.filter(user=request.user, key=key).first()
        if existing is None:
            try:
                with transaction.atomic():
                    record = IdempotencyKey.objects.create(
                        user=request.user, key=key, endpoint=endpoint, fingerprint=digest
                    )
            except IntegrityError:
                # A concurrent request with this key committed first.
                existing = IdempotencyKey.objects.get(user=request.user, key=key)
        if existing is not None:
            response = respond(_replay(existing, endpoint, digest))
            response["Idempotent-Replayed"] = "true"
            return response
        job = submit()
        setattr(record, JOB_FIELDS[endpoint], job)
        record.save(update_fields=[JOB_FIELDS[endpoint]])
        return respond(job)

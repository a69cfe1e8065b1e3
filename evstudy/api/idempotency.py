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


def job_field(job: Any):
    """The IdempotencyKey foreign key that holds a job of this model (one per submittable
    model: the model's own foreign keys are the list, kept nowhere else)."""
    for field in IdempotencyKey._meta.get_fields():
        if field.many_to_one and field.name != "user" and isinstance(job, field.related_model):
            return field
    raise TypeError(f"an Idempotency-Key cannot hold a {type(job).__name__}")


class KeyReused(exceptions.APIException):
    status_code = status.HTTP_422_UNPROCESSABLE_ENTITY
    default_detail = {HEADER: ["was used with a different request"]}
    default_code = "idempotency_key_reused"


def fingerprint(data: Any) -> str:
    return hashlib.sha256(json.dumps(data, sort_keys=True, default=str).encode()).hexdigest()


def _replay(record: IdempotencyKey, endpoint: str, digest: str):
    if record.endpoint != endpoint or record.fingerprint != digest:
        raise KeyReused()
    jobs = (
        getattr(record, f.name)
        for f in IdempotencyKey._meta.get_fields()
        if f.many_to_one and f.name != "user" and getattr(record, f.attname) is not None
    )
    return next(jobs)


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
        field = job_field(job)
        setattr(record, field.name, job)
        record.save(update_fields=[field.name])
        return respond(job)

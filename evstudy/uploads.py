"""The one reader of uploaded files: every upload (drive cycles, logged drives, test logs,
requirement sets, FASTSim vehicles) is text, read with the same limits and the same messages.

:func:`read_text` returns the text or raises :class:`UploadError`; the API turns that into a 400
naming the field, a form into the field's error.
"""

from __future__ import annotations

from django.conf import settings
from django.core.exceptions import ValidationError
from rest_framework import exceptions

DEFAULT_MAX_UPLOAD_BYTES = 20 * 1024 * 1024


class UploadError(ValueError):
    """An upload that is not acceptable text; the message says why."""


def max_upload_bytes() -> int:
    return int(getattr(settings, "EVSTUDY_MAX_UPLOAD_BYTES", DEFAULT_MAX_UPLOAD_BYTES))


def read_text(upload) -> str:
    """The text of an uploaded file: at most :func:`max_upload_bytes`, UTF-8 (a BOM allowed),
    no NUL character."""
    limit = max_upload_bytes()
    size = getattr(upload, "size", None)
    if size is not None and size > limit:
        raise UploadError(f"larger than {limit // 2**20} MiB")
    raw = upload.read(limit + 1)
    if len(raw) > limit:
        raise UploadError(f"larger than {limit // 2**20} MiB")
    try:
        text = raw.decode("utf-8-sig")
    except UnicodeDecodeError:
        raise UploadError("must be UTF-8 text") from None
    if "\x00" in text:
        raise UploadError("must not contain NUL characters")
    return text


def api_text(upload, field: str = "file") -> str:
    """:func:`read_text` for the API: a 400 naming ``field`` when the upload is refused."""
    try:
        return read_text(upload)
    except UploadError as exc:
        raise exceptions.ValidationError({field: [str(exc)]}) from None


def form_text(upload) -> str:
    """:func:`read_text` for a form's clean_<field>: the field's error when refused."""
    try:
        return read_text(upload)
    except UploadError as exc:
        raise ValidationError(str(exc)) from None

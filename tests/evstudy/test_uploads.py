"""The one upload reader: its limit, its encoding and its refusal of NUL, the same for the API
(a 400 naming the field) and the forms (the field's error)."""

from __future__ import annotations

import pytest
from django.core.exceptions import ValidationError as FormError
from django.core.files.uploadedfile import SimpleUploadedFile
from rest_framework.exceptions import ValidationError as ApiError

from evstudy import uploads


def upload(data: bytes, name: str = "file.csv") -> SimpleUploadedFile:
    return SimpleUploadedFile(name, data)


def test_it_reads_utf8_with_or_without_a_bom():
    assert uploads.read_text(upload(b"time_s,speed_mps\n0,0\n")) == "time_s,speed_mps\n0,0\n"
    assert uploads.read_text(upload(b"\xef\xbb\xbfa,b\n")) == "a,b\n"


@pytest.mark.parametrize(
    "data, reason",
    [
        (b"\xff\xfe\x00a", "must be UTF-8 text"),
        (b"time_s\x00,speed_mps\n", "must not contain NUL characters"),
    ],
)
def test_it_names_what_is_wrong_with_the_bytes(data, reason):
    with pytest.raises(uploads.UploadError, match=reason):
        uploads.read_text(upload(data))
    with pytest.raises(ApiError) as api:
        uploads.api_text(upload(data), "csv")
    assert api.value.detail == {"csv": [reason]}
    with pytest.raises(FormError) as form:
        uploads.form_text(upload(data))
    assert form.value.messages == [reason]


def test_it_refuses_a_file_above_the_limit_without_reading_it_all(settings):
    settings.EVSTUDY_MAX_UPLOAD_BYTES = 1024
    assert uploads.read_text(upload(b"x" * 1024)) == "x" * 1024
    with pytest.raises(uploads.UploadError, match="larger than"):
        uploads.read_text(upload(b"x" * 1025))

    class Stream:  # an upload whose size is not known: read at most the limit and one byte
        size = None
        asked: list[int] = []

        def read(self, n=-1):
            self.asked.append(n)
            return b"y" * (n if n >= 0 else 10**6)

    with pytest.raises(uploads.UploadError, match="larger than"):
        uploads.read_text(Stream())
    assert Stream.asked == [1025]

"""Drive-cycle CSV upload: a good file becomes a cycle, a bad one names the line."""

import pytest
from django.core.files.uploadedfile import SimpleUploadedFile

from tradestudy.models import DriveCycle

pytestmark = pytest.mark.django_db


def upload(api, text, name="ramp"):
    file = SimpleUploadedFile("cycle.csv", text.encode(), content_type="text/csv")
    return api.post("/api/v1/cycles/upload/", {"name": name, "file": file}, format="multipart")


def test_it_creates_a_cycle_from_a_csv(api):
    response = upload(api, "time_s,speed_kph\n0,0\n1,36\n2,72\n")
    assert response.status_code == 201, response.content
    cycle = DriveCycle.objects.get()
    assert response["Location"] == f"/api/v1/cycles/{cycle.pk}/"
    assert cycle.speed_mps == pytest.approx([0, 10, 20])
    assert (cycle.source, response.json()["samples"]) == ("upload", 3)


@pytest.mark.parametrize(
    ("text", "line"),
    [
        ("time_s,speed_mps\n0,0\n1,2\n1,3\n", "line 4"),
        ("time_s,speed_mps\n0,0\n1,-2\n", "line 3"),
        ("time_s,speed_mps\n0,0\n1,abc\n", "line 3"),
        ("when,speed_mps\n0,0\n", "line 1"),
    ],
)
def test_it_names_the_line_of_a_malformed_csv_and_writes_nothing(api, text, line):
    response = upload(api, text)
    assert response.status_code == 400
    assert list(response.json()) == ["file"]
    assert line in response.json()["file"][0], response.json()
    assert DriveCycle.objects.count() == 0


def test_it_names_a_missing_file(api):
    response = api.post("/api/v1/cycles/upload/", {"name": "x"}, format="multipart")
    assert response.status_code == 400 and list(response.json()) == ["file"]

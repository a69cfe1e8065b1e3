"""POST /api/v1/architectures/import-fastsim/ turns a FASTSim 3 vehicle file into an
architecture (201 + Location); ``manage.py import_fastsim`` does the same from a file."""

from pathlib import Path

import pytest
from django.core.files.uploadedfile import SimpleUploadedFile
from django.core.management import CommandError, call_command

from simcore.fastsim_import import parse_fastsim_yaml
from tradestudy.models import Architecture

pytestmark = pytest.mark.django_db

BOLT = Path(__file__).resolve().parents[2] / "fixtures" / "fastsim" / "2020_chevrolet_bolt_ev.yaml"
URL = "/api/v1/architectures/import-fastsim/"


def test_it_imports_yaml_text_as_an_architecture(api):
    response = api.post(URL, {"yaml": BOLT.read_text()}, format="json")
    assert response.status_code == 201, response.content
    architecture = Architecture.objects.get()
    assert response["Location"] == f"/api/v1/architectures/{architecture.pk}/"
    assert architecture.to_spec() == parse_fastsim_yaml(BOLT.read_text())
    assert api.get(f"{response['Location']}spec/").json()["name"] == "2020 Chevrolet Bolt EV"


def test_it_imports_an_uploaded_file_under_another_name(api):
    upload = SimpleUploadedFile("bolt.yaml", BOLT.read_bytes())
    response = api.post(URL, {"file": upload, "name": "Bolt (FASTSim)"}, format="multipart")
    assert response.status_code == 201, response.content
    assert response.json()["name"] == "Bolt (FASTSim)"


@pytest.mark.parametrize(
    ("body", "field"),
    [
        ({"yaml": "just: [a, list"}, "yaml"),
        ({"yaml": "- 1\n- 2\n"}, "yaml"),
        ({"yaml": "name: x\n"}, "yaml"),
        ({}, "yaml"),
    ],
)
def test_it_names_the_bad_input_and_writes_nothing(api, body, field):
    response = api.post(URL, body, format="json")
    assert response.status_code == 400, response.content
    assert field in response.json()
    assert not Architecture.objects.exists()


def test_it_refuses_a_name_in_use(api):
    assert api.post(URL, {"yaml": BOLT.read_text()}, format="json").status_code == 201
    again = api.post(URL, {"yaml": BOLT.read_text()}, format="json")
    assert again.status_code == 400 and "name" in again.json()
    assert Architecture.objects.count() == 1


def test_the_command_imports_a_file(capsys):
    call_command("import_fastsim", str(BOLT), "--name", "Bolt EV")
    assert Architecture.objects.get().name == "Bolt EV"
    assert "Bolt EV" in capsys.readouterr().out
    with pytest.raises(CommandError, match="exists already"):
        call_command("import_fastsim", str(BOLT), "--name", "Bolt EV")
    with pytest.raises(CommandError, match="no such file|missing|cannot"):
        call_command("import_fastsim", "/nonexistent.yaml")

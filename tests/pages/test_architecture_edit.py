"""The architecture edit page through Django's test client (and once in a real browser): the
form saves the spec's controller and environment keys, blank means the key is left out, a bad
value is named at its field with nothing saved; the spec document downloads as ``to_spec()``
and an uploaded one replaces it; viewers cannot change it, outsiders do not find it."""

from __future__ import annotations

import copy
import json
from pathlib import Path

import pytest
from django.contrib.messages import get_messages
from django.core.files.uploadedfile import SimpleUploadedFile

from evstudy.projects.models import Project, Role, default_project
from requirements_db.reference_data import load_reference_data
from simcore.spec import parse_spec
from tests.members import join
from tradestudy.architectures.services import architecture_from_spec
from tradestudy.models import Architecture, VehicleBody

from .conftest import ARTIFACTS
from .team import user

FIXTURES = Path(__file__).resolve().parents[2] / "fixtures"


@pytest.fixture
def people(db):
    """An editor and a viewer of the default project (the reference data's), and an outsider
    who is the editor of another project."""
    load_reference_data(FIXTURES)
    other = Project.objects.create(name="Other team")
    return {
        "editor": user("editor", Role.EDITOR, default_project()),
        "viewer": user("viewer", Role.VIEWER, default_project()),
        "outsider": user("outsider", Role.EDITOR, other),
    }


@pytest.fixture
def arch():
    return Architecture.objects.get(name__startswith="Architecture 2")


def as_user(client, person):
    client.force_login(person)
    return client


def edit_url(architecture: Architecture) -> str:
    return f"/architectures/{architecture.pk}/edit/"


def form_data(client, architecture: Architecture, **changes: str) -> dict[str, str]:
    """What the edit form posts as it is shown, with ``changes`` typed in."""
    form = client.get(edit_url(architecture)).context["form"]
    data = {}
    for name in form.fields:
        value = form[name].value()
        data[name] = "" if value is None else str(value)
    data.update(changes)
    return data


def upload(client, architecture: Architecture, text: str, name: str = "spec.json"):
    file = SimpleUploadedFile(name, text.encode(), content_type="application/json")
    return client.post(f"/architectures/{architecture.pk}/spec/", {"file": file})


def flashed(response) -> list[str]:
    return [str(m) for m in get_messages(response.wsgi_request)]


def test_it_saves_an_edit_and_the_document_changes(client, people, arch):
    as_user(client, people["editor"])
    before = arch.to_spec()
    response = client.post(
        edit_url(arch),
        form_data(
            client,
            arch,
            controller__pedal_exponent="1.5",
            controller__strategy="PO",
            environment__ambient_temperature_k="268.15",
        ),
    )
    assert response.status_code == 302
    assert response["Location"] == f"/architectures/{arch.pk}/"
    arch.refresh_from_db()
    after = arch.to_spec()
    assert after["controller"] == {**before["controller"], "pedal_exponent": 1.5, "strategy": "PO"}
    assert after["environment"]["ambient_temperature_k"] == 268.15
    assert after["environment"]["notes"] == before["environment"]["notes"]  # kept
    assert {k: v for k, v in after.items() if k not in ("controller", "environment")} == {
        k: v for k, v in before.items() if k not in ("controller", "environment")
    }
    (message,) = flashed(response)
    assert "controller.pedal_exponent unset -> 1.5" in message
    assert "stale" in message and "re-run" in message


def test_it_leaves_a_blank_field_out_of_the_document(client, people, arch):
    as_user(client, people["editor"])
    assert arch.to_spec()["environment"]["grade"] == 0
    data = form_data(client, arch, environment__grade="", environment__wind_speed_mps="")
    assert client.post(edit_url(arch), data).status_code == 302
    arch.refresh_from_db()
    environment = arch.to_spec()["environment"]
    assert "grade" not in environment and "wind_speed_mps" not in environment
    assert environment["ambient_temperature_k"] == 298
    assert parse_spec(arch.to_spec()).environment["grade"] == 0.0  # simcore's default


def test_it_writes_only_the_keys_given_into_a_spec_without_a_controller(client, people, arch):
    document = {k: v for k, v in arch.to_spec().items() if k not in ("controller", "environment")}
    bare = architecture_from_spec({**document, "name": "Bare RWD"}, project=default_project())
    as_user(client, people["editor"])
    form = client.get(edit_url(bare)).context["form"]
    assert form["controller__strategy"].value() is None  # blank: the default, FR
    assert client.post(edit_url(bare), form_data(client, bare, controller__po_lambda="0.05"))
    bare.refresh_from_db()
    assert bare.controller == {"po_lambda": 0.05}
    assert bare.environment is None and "environment" not in bare.to_spec()


def test_it_says_so_when_nothing_changed_and_keeps_the_row(client, people, arch):
    as_user(client, people["editor"])
    before, updated = json.dumps(arch.to_spec()), arch.updated_at
    response = client.post(edit_url(arch), form_data(client, arch))
    assert response.status_code == 302
    assert "nothing changed" in flashed(response)[0]
    arch.refresh_from_db()
    assert json.dumps(arch.to_spec()) == before  # 298 stays 298, not 298.0
    assert arch.updated_at == updated


def test_it_reports_a_bad_value_at_its_field_and_saves_nothing(client, people, arch):
    as_user(client, people["editor"])
    before = arch.to_spec()
    data = form_data(client, arch, controller__pedal_exponent="-2", name="Renamed meanwhile")
    response = client.post(edit_url(arch), data)
    assert response.status_code == 400
    errors = response.context["form"].errors
    assert list(errors) == ["controller__pedal_exponent"]
    assert "must be > 0 (got -2)" in errors["controller__pedal_exponent"][0]
    html = response.content.decode()
    assert 'data-field="controller__pedal_exponent"' in html
    assert "Edit Architecture 2" in html  # the stored name, not the one typed
    assert Architecture.objects.get(pk=arch.pk).to_spec() == before


def test_it_reports_a_nested_object_at_its_json_field(client, people, arch):
    as_user(client, people["editor"])
    before = arch.to_spec()
    derate = '{"full_below_soc": 0.95, "zero_at_soc": 0.9}'
    response = client.post(
        edit_url(arch), form_data(client, arch, controller__regen_soc_derate=derate)
    )
    assert response.status_code == 400
    (error,) = response.context["form"].errors["controller__regen_soc_derate"]
    assert error == "zero_at_soc: must exceed full_below_soc"
    broken = '{"full_below_soc": 0.8,\n "zero_at_soc": }'
    response = client.post(
        edit_url(arch), form_data(client, arch, controller__regen_soc_derate=broken)
    )
    assert response.status_code == 400
    assert "line 2" in response.context["form"].errors["controller__regen_soc_derate"][0]
    assert Architecture.objects.get(pk=arch.pk).to_spec() == before
    good = '{"full_below_soc": 0.8, "zero_at_soc": 0.9}'
    assert client.post(edit_url(arch), form_data(client, arch, controller__regen_soc_derate=good))
    assert Architecture.objects.get(pk=arch.pk).to_spec()["controller"]["regen_soc_derate"] == {
        "full_below_soc": 0.8,
        "zero_at_soc": 0.9,
    }


def test_it_reports_the_name_and_the_drive_units_at_their_fields(client, people, arch):
    as_user(client, people["editor"])
    before = arch.to_spec()
    taken = Architecture.objects.get(name__startswith="Architecture 3").name
    response = client.post(edit_url(arch), form_data(client, arch, name=taken))
    assert response.status_code == 400
    assert "already exists" in response.context["form"].errors["name"][0]
    data = form_data(client, arch, front_drive_unit="", rear_drive_unit="")
    errors = client.post(edit_url(arch), data).context["form"].errors
    assert set(errors) == {"front_drive_unit", "rear_drive_unit"}
    assert Architecture.objects.get(pk=arch.pk).to_spec() == before


def test_it_offers_the_parts_of_the_architectures_project_and_the_shared_library(
    client, people, arch
):
    """An editor of two projects: the other project's body is not offered, and refused."""
    editor = people["editor"]
    other = Project.objects.get(name="Other team")
    join(editor, Role.EDITOR, other)
    document = arch.to_spec()
    document["name"] = "Other team RWD"
    document["body"]["mass_kg"] += 1.0
    foreign_body = architecture_from_spec(document, project=other).body
    as_user(client, editor)
    form = client.get(edit_url(arch)).context["form"]
    offered = {value for value, _ in form.fields["body"].widget.choices if value != ""}
    assert arch.body_id in {int(str(v)) for v in offered}
    assert foreign_body.pk not in {int(str(v)) for v in offered}
    response = client.post(edit_url(arch), form_data(client, arch, body=str(foreign_body.pk)))
    assert response.status_code == 400
    assert "Other team" in response.context["form"].errors["body"][0]
    assert Architecture.objects.get(pk=arch.pk).body_id == arch.body_id


def test_it_shows_a_viewer_the_spec_and_refuses_their_changes(client, people, arch):
    as_user(client, people["viewer"])
    before = arch.to_spec()
    response = client.get(edit_url(arch))
    assert response.status_code == 200
    html = response.content.decode()
    assert "viewers cannot change this project" in html.lower()
    assert 'id="architecture-edit-form"' not in html and "form" not in response.context
    assert client.post(edit_url(arch), {"name": "Viewer's"}).status_code == 403
    document = copy.deepcopy(before)
    document["body"]["mass_kg"] = 3000
    assert upload(client, arch, json.dumps(document)).status_code == 403
    assert Architecture.objects.get(pk=arch.pk).to_spec() == before


def test_it_gives_an_outsider_404_everywhere(client, people, arch):
    as_user(client, people["outsider"])
    before = arch.to_spec()
    assert client.get(edit_url(arch)).status_code == 404
    assert client.post(edit_url(arch), {"name": "Outsider's"}).status_code == 404
    assert client.get(f"/architectures/{arch.pk}/spec.json").status_code == 404
    assert upload(client, arch, json.dumps(before)).status_code == 404
    assert Architecture.objects.get(pk=arch.pk).to_spec() == before


def test_it_sends_an_anonymous_visitor_to_the_login_page(client, people, arch):
    for response in (
        client.get(edit_url(arch)),
        client.get(f"/architectures/{arch.pk}/spec.json"),
        client.post(f"/architectures/{arch.pk}/spec/"),
    ):
        assert response.status_code == 302
        assert response["Location"].startswith("/accounts/login/?next=")


def test_it_downloads_exactly_the_spec_document(client, people, arch):
    as_user(client, people["viewer"])
    response = client.get(f"/architectures/{arch.pk}/spec.json")
    assert response.status_code == 200
    assert response["Content-Type"].startswith("application/json")
    assert response["Content-Disposition"] == (
        'attachment; filename="architecture-2-aam-single-motor-rwd.json"'
    )
    assert json.loads(response.content) == arch.to_spec()
    assert json.dumps(json.loads(response.content)) == json.dumps(arch.to_spec())


def test_it_replaces_the_spec_with_an_uploaded_document(client, people, arch):
    as_user(client, people["editor"])
    document = arch.to_spec()
    document["name"] = "Architecture 2 - heavier"
    document["body"]["mass_kg"] = 2900
    document["controller"] = {"strategy": "PO", "regen": False}
    response = upload(client, arch, json.dumps(document, indent=2))
    assert response.status_code == 302
    assert response["Location"] == f"/architectures/{arch.pk}/"
    assert "body.mass_kg" in flashed(response)[0]
    assert Architecture.objects.get(pk=arch.pk).to_spec() == document


def test_it_names_the_spec_field_of_a_bad_uploaded_document_and_saves_nothing(client, people, arch):
    as_user(client, people["editor"])
    before, bodies = arch.to_spec(), VehicleBody.objects.count()
    document = copy.deepcopy(before)
    document["body"]["mass_kg"] = -500
    response = upload(client, arch, json.dumps(document))
    assert response.status_code == 400
    (error,) = response.context["upload_form"].errors["file"]
    assert error == "body.mass_kg: must be > 0 (got -500)"
    assert 'data-field="file"' in response.content.decode()
    assert Architecture.objects.get(pk=arch.pk).to_spec() == before
    assert VehicleBody.objects.count() == bodies
    document = copy.deepcopy(before)
    document["name"] = Architecture.objects.get(name__startswith="Architecture 3").name
    response = upload(client, arch, json.dumps(document))
    assert response.status_code == 400
    assert response.context["upload_form"].errors["file"][0].startswith("name: ")
    assert Architecture.objects.get(pk=arch.pk).to_spec() == before


def test_it_names_the_line_of_a_json_syntax_error_in_an_upload(client, people, arch):
    as_user(client, people["editor"])
    before = arch.to_spec()
    text = '{\n  "schema": "vehicle-spec/1",\n  "name": "Broken",,\n  "body": {}\n}\n'
    response = upload(client, arch, text)
    assert response.status_code == 400
    (error,) = response.context["upload_form"].errors["file"]
    assert error.startswith("bad JSON at line 3 column")
    assert Architecture.objects.get(pk=arch.pk).to_spec() == before


def test_it_opens_the_form_of_a_reference_architecture_and_refuses_a_bad_value(page):
    """In a real browser: a negative pedal exponent is named at its field, nothing is saved;
    screenshots at desktop and phone widths."""
    arch = Architecture.objects.get(name__startswith="Architecture 1")
    before = arch.to_spec()
    page.goto(f"{page.base}/architectures/{arch.pk}/edit/")
    assert page.input_value("#id_environment__ambient_temperature_k") == "298"
    label = page.inner_text("label[for=id_environment__ambient_temperature_k]")
    assert label == "Ambient temperature (K)"
    assert page.get_attribute("#id_controller__pedal_exponent", "placeholder") == "1"
    page.fill("#id_controller__pedal_exponent", "-0.5")
    page.click("#architecture-edit-form button[type=submit]")
    page.wait_for_selector("#field-controller__pedal_exponent .error")
    assert "must be > 0 (got -0.5)" in page.inner_text("#field-controller__pedal_exponent .error")
    assert page.locator("#architecture-edit-form .error").count() == 1
    assert "Pedal exponent: must be > 0" in page.inner_text("#error-summary")
    assert page.input_value("#id_controller__pedal_exponent") == "-0.5"  # kept as typed
    assert Architecture.objects.get(pk=arch.pk).to_spec() == before
    ARTIFACTS.mkdir(exist_ok=True)
    for width in (1440, 390):
        page.set_viewport_size({"width": width, "height": 900})
        page.screenshot(path=str(ARTIFACTS / f"architecture-edit-{width}.png"), full_page=True)
        overflow = page.evaluate("document.documentElement.scrollWidth - window.innerWidth")
        assert overflow <= 0, (width, overflow)

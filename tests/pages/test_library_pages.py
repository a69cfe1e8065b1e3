"""The library pages of drive units, bodies and batteries: the parts a user sees, a part's values
with their units and the architectures that use it, a drive unit's envelope and efficiency map
(with a run's operating points), editing and adding parts (a bad value named at its field and
nothing saved), and the roles: an outsider gets a 404, a viewer reads but cannot change, the
shared library is changed by administrators only. Through the test client and in a browser."""

from __future__ import annotations

import json
import re

import pytest
from django.contrib.auth import get_user_model
from django.db.models import Q

from evstudy.projects.models import Project, Role, default_project
from tests.tradestudy.jobs.conftest import vehicle_document
from tradestudy.architectures.services import architecture_from_spec
from tradestudy.jobs.runs import execute_run, queue_run
from tradestudy.library.forms import part_form
from tradestudy.models import Architecture, Battery, DriveUnit, VehicleBody

from .conftest import ARTIFACTS, PASSWORD, assert_charts_drawn
from .team import user

# the AAM unit of architecture 2 at 230 kW instead of 225: a unit of P's own library
P_UNIT_POWER_KW = 230.0


def own_architecture(project: Project, name: str = "Team P RWD") -> Architecture:
    """Architecture 2 with a drive unit of the project's own (its body and battery are the
    shared library's)."""
    document = vehicle_document("arch2_aam_rwd")
    document["name"] = name
    document["drive_units"][0]["peak_power_kw"] = P_UNIT_POWER_KW
    return architecture_from_spec(document, project=project)


@pytest.fixture
def library(reference_data):
    """P (the default project) with an owner, an editor and a viewer, and a drive unit of its
    own in one architecture; Q with an editor (the outsider) and a drive unit of its own."""
    p = default_project()
    q = Project.objects.create(name="Other team")
    arch = own_architecture(p)
    unit = arch.rear_drive_unit
    assert unit.project == p
    q_unit = DriveUnit.objects.create(name="Q's secret unit", peak_power_kw=99.0, project=q)
    return {
        "p": p,
        "q": q,
        "arch": arch,
        "unit": unit,
        "q_unit": q_unit,
        "owner": user("owner", Role.OWNER, p),
        "editor": user("editor", Role.EDITOR, p),
        "viewer": user("viewer", Role.VIEWER, p),
        "outsider": user("outsider", Role.EDITOR, q),
    }


def chart_specs(response) -> dict[str, dict]:
    match = re.search(
        r'<script id="chart-specs" type="application/json">(.*?)</script>',
        response.content.decode(),
        re.S,
    )
    assert match, "no chart specs on the page"
    return {chart["id"]: chart for chart in json.loads(match.group(1))}


def form_data(part, **changes) -> dict:
    """What the edit form posts for ``part`` unchanged, with ``changes``."""
    form = part_form(type(part))(instance=part, user=None)
    data = {name: form[name].value() for name in form.fields}
    data = {name: "" if value is None else value for name, value in data.items()}
    return {**data, **changes}


def test_it_lists_the_shared_parts_and_the_users_own_but_no_other_projects(client, library):
    client.force_login(library["editor"])
    html = client.get("/library/drive-units/").content.decode()
    assert "AAM single motor e-drive" in html  # the shared library (reference data)
    row = re.search(rf'<tr data-part="{library["unit"].pk}">(.*?)</tr>', html, re.S).group(1)
    assert library["p"].name in row and ">230<" in row and ">1<" in row  # one architecture
    assert "secret unit" not in html
    assert "Peak power (kW)" in html and 'id="new-part"' in html
    for url, marker in (("/library/bodies/", "Mass (kg)"), ("/library/batteries/", "Capacity")):
        response = client.get(url)
        assert response.status_code == 200 and marker in response.content.decode()
    assert (
        VehicleBody.objects.get(pk=library["arch"].body_id).name
        in client.get("/library/bodies/").content.decode()
    )
    # the nav bar leads here
    assert 'href="/library/drive-units/">Library</a>' in client.get("/cycles/").content.decode()


def test_it_shows_a_drive_units_values_architectures_and_two_charts(client, library):
    client.force_login(library["viewer"])
    unit = library["unit"]
    response = client.get(f"/library/drive-units/{unit.pk}/")
    assert response.status_code == 200
    html = response.content.decode()
    peak = re.search(r'<tr data-key="peak_power_kw">(.*?)</tr>', html, re.S).group(1)
    assert "Peak power" in peak and ">230<" in peak and "<td>kW</td>" in peak
    assert "must be &gt; 0" in peak  # the schema's bound
    idle = re.search(r'<tr data-key="idle">(.*?)</tr>', html, re.S).group(1)
    assert ">off<" in idle  # a spec key kept in extra has its own row
    assert re.search(r'<tr data-key="rated_voltage_v">.*?not set', html, re.S)
    assert library["arch"].name in re.search(
        r'<table class="architectures">(.*?)</table>', html, re.S
    ).group(1)
    specs = chart_specs(response)
    assert set(specs) == {"chart-envelope", "chart-efficiency"}
    motoring, regen = specs["chart-envelope"]["traces"]
    assert max(motoring["y"]) == pytest.approx(225.0)  # the unit's peak torque
    assert min(regen["y"]) == pytest.approx(-225.0)
    contour = specs["chart-efficiency"]["traces"][0]
    assert contour["type"] == "contour"
    values = [v for row in contour["z"] for v in row if v is not None]
    assert 90 < max(values) <= 100 and min(values) >= 0
    assert "no such" not in html and 'id="run-overlay"' not in html


def test_it_saves_an_edit_and_tells_how_many_architectures_use_the_part(client, library):
    client.force_login(library["editor"])
    unit = library["unit"]
    page = client.get(f"/library/drive-units/{unit.pk}/edit/")
    assert page.status_code == 200
    html = page.content.decode()
    assert "Used by 1 architecture" in html and "stale" in html
    assert "Peak power (kW)" in html and "Loss model" in html
    response = client.post(
        f"/library/drive-units/{unit.pk}/edit/",
        form_data(
            unit, peak_power_kw="240", idle="disconnect", disconnect='{"engage_delay_s": 0.2}'
        ),
    )
    assert response.status_code == 302, response.context["form"].errors
    assert response["Location"] == f"/library/drive-units/{unit.pk}/"
    unit.refresh_from_db()
    assert unit.peak_power_kw == 240.0
    assert unit.extra == {"idle": "disconnect", "disconnect": {"engage_delay_s": 0.2}}
    assert unit.loss_model == vehicle_document("arch2_aam_rwd")["drive_units"][0]["loss_model"]
    spec_unit = Architecture.objects.get(pk=library["arch"].pk).to_spec()["drive_units"][0]
    assert spec_unit["peak_power_kw"] == 240.0 and spec_unit["idle"] == "disconnect"
    message = client.get(response["Location"]).content.decode()
    assert "1 architecture use it: their figures are stale" in message


@pytest.mark.parametrize(
    ("field", "value", "expected"),
    [
        ("peak_power_kw", "-5", "peak_power_kw must be > 0 (got -5)"),
        ("gearbox_efficiency", "1.2", "gearbox_efficiency must be > 0 and <= 1 (got 1.2)"),
        ("loss_model", '{"kind": "coefficients", "kc": 0.1}', "ki: is required"),
        ("loss_model", '{"kind": "coefficients", "kc": 0.1,}', "not valid JSON (line 1, column"),
        ("thermal", '{"derate_start_k": 400, "derate_end_k": 390}', "derate_end_k: must exceed"),
        ("disconnect", '{"engage_delay_s": 5}', "engage_delay_s: must be <= 2 (got 5)"),
        ("idle", "sleep", "Select a valid choice"),
        (
            "regen_loss_model",
            '{"kind": "efficiency_map", "speed_rpm": [0, 9000], "torque_nm": [0, 200],\n'
            ' "efficiency": [[0.9, 1.2], [0.9, 0.9]]}',
            "efficiency[0][1]: must be in (0, 1] (got 1.2)",
        ),
    ],
)
def test_it_names_a_bad_value_at_its_field_and_saves_nothing(
    client, library, field, value, expected
):
    client.force_login(library["editor"])
    unit = library["unit"]
    before = DriveUnit.objects.filter(pk=unit.pk).values().get()
    response = client.post(
        f"/library/drive-units/{unit.pk}/edit/", form_data(unit, **{field: value})
    )
    assert response.status_code == 400
    errors = response.context["form"].errors
    assert list(errors) == [field], errors
    assert expected in " ".join(errors[field])
    html = response.content.decode()
    block = re.search(rf'<div class="field has-error" id="field-{field}">(.*?)</div>', html, re.S)
    assert block and 'class="error"' in block.group(1)
    assert DriveUnit.objects.filter(pk=unit.pk).values().get() == before
    # the page still names the part as it is saved
    assert f"{unit.name}</a></h1>" in html


def test_it_keeps_a_key_given_as_null_until_its_field_gets_a_value(client, library):
    unit = library["unit"]
    unit.extra = {**unit.extra, "rated_voltage_v": None}  # as a document with a null key gives
    unit.save()
    client.force_login(library["editor"])
    page = client.get(f"/library/drive-units/{unit.pk}/edit/").content.decode()
    assert 'id="id_extra"' in page and "rated_voltage_v" in page
    response = client.post(f"/library/drive-units/{unit.pk}/edit/", form_data(unit))
    assert response.status_code == 302
    unit.refresh_from_db()
    assert unit.extra == {"idle": "off", "rated_voltage_v": None}  # unchanged: it round-trips
    response = client.post(
        f"/library/drive-units/{unit.pk}/edit/", form_data(unit, rated_voltage_v="400")
    )
    assert response.status_code == 302
    unit.refresh_from_db()
    assert (unit.rated_voltage_v, unit.extra) == (400.0, {"idle": "off"})
    assert unit.to_spec_fragment()["rated_voltage_v"] == 400.0
    # the form of a part without such keys has no such field
    other = library["q_unit"]
    client.force_login(library["outsider"])
    assert (
        'id="id_extra"' not in client.get(f"/library/drive-units/{other.pk}/edit/").content.decode()
    )


def test_it_adds_a_body_and_a_battery_to_the_editors_project(client, library):
    client.force_login(library["editor"])
    assert client.get("/library/bodies/new/").status_code == 200
    refused = client.post(
        "/library/bodies/new/", {"name": "Test mule", "mass_kg": "2100", "drag_coefficient": "0.3"}
    )
    assert refused.status_code == 400
    assert "is required unless body.road_load is given" in " ".join(
        refused.context["form"].errors["frontal_area_m2"]
    )
    assert not VehicleBody.objects.filter(name="Test mule").exists()
    response = client.post(
        "/library/bodies/new/",
        {
            "name": "Test mule",
            "mass_kg": "2100",
            "drag_coefficient": "0.3",
            "frontal_area_m2": "2.5",
            "rolling_resistance_coefficient": "0.009",
            "notes": "measured on the test mule",
        },
    )
    body = VehicleBody.objects.get(name="Test mule")
    assert response["Location"] == f"/library/bodies/{body.pk}/"
    assert body.project == library["p"] and body.notes == "measured on the test mule"
    assert body.to_spec_fragment() == {
        "mass_kg": 2100.0,
        "drag_coefficient": 0.3,
        "frontal_area_m2": 2.5,
        "rolling_resistance_coefficient": 0.009,
        "notes": "measured on the test mule",
    }
    response = client.post(
        "/library/batteries/new/",
        {"name": "Small pack", "capacity_kwh": "60", "soc_min": "0.6", "soc_max": "0.4"},
    )
    assert response.status_code == 400
    assert "must be less than battery.soc_max" in " ".join(
        response.context["form"].errors["soc_min"]
    )
    response = client.post("/library/batteries/new/", {"name": "Small pack", "capacity_kwh": "60"})
    battery = Battery.objects.get(name="Small pack")
    assert response.status_code == 302 and battery.project == library["p"]
    assert battery.to_spec_fragment() == {"capacity_kwh": 60.0}


def test_it_gives_an_outsider_a_404_on_anothers_part(client, library):
    client.force_login(library["outsider"])
    unit = library["unit"]
    for url in (f"/library/drive-units/{unit.pk}/", f"/library/drive-units/{unit.pk}/edit/"):
        assert client.get(url).status_code == 404, url
    response = client.post(f"/library/drive-units/{unit.pk}/edit/", {"peak_power_kw": "1"})
    assert response.status_code == 404
    assert DriveUnit.objects.get(pk=unit.pk).peak_power_kw == P_UNIT_POWER_KW
    html = client.get("/library/drive-units/").content.decode()
    assert f'data-part="{unit.pk}"' not in html and "Q&#x27;s secret unit" in html
    # the shared library's architectures are not theirs to list either
    shared = DriveUnit.objects.get(name="AAM single motor e-drive", project=None)
    detail = client.get(f"/library/drive-units/{shared.pk}/").content.decode()
    assert library["arch"].name not in detail and "Architecture 2" not in detail
    # nor how many there are: other projects' architectures are theirs to know about
    assert 'id="hidden-architectures"' not in detail


def test_it_lets_a_viewer_read_but_not_edit(client, library):
    client.force_login(library["viewer"])
    unit = library["unit"]
    html = client.get(f"/library/drive-units/{unit.pk}/").content.decode()
    assert 'id="edit-part"' not in html and "Viewers cannot change this project" in html
    edit = client.get(f"/library/drive-units/{unit.pk}/edit/")
    assert edit.status_code == 200 and 'id="part-form"' not in edit.content.decode()
    response = client.post(
        f"/library/drive-units/{unit.pk}/edit/", form_data(unit, peak_power_kw="1")
    )
    assert response.status_code == 403
    assert client.post("/library/batteries/new/", {"name": "x"}).status_code == 403
    assert DriveUnit.objects.get(pk=unit.pk).peak_power_kw == P_UNIT_POWER_KW
    assert not Battery.objects.filter(name="x").exists()


def test_it_leaves_the_shared_library_to_administrators(client, library):
    shared = DriveUnit.objects.get(name="AAM single motor e-drive", project=None)
    client.force_login(library["owner"])
    html = client.get(f"/library/drive-units/{shared.pk}/").content.decode()
    assert "The shared library is read-only" in html and 'id="edit-part"' not in html
    response = client.post(
        f"/library/drive-units/{shared.pk}/edit/", form_data(shared, peak_power_kw="1")
    )
    assert response.status_code == 403
    assert DriveUnit.objects.get(pk=shared.pk).peak_power_kw == 225.0
    admin = get_user_model().objects.create_superuser("admin", password=PASSWORD)
    client.force_login(admin)
    page = client.get(f"/library/drive-units/{shared.pk}/edit/").content.decode()
    users = Architecture.objects.filter(Q(front_drive_unit=shared) | Q(rear_drive_unit=shared))
    assert users.exists()
    assert f"Used by {users.distinct().count()} architecture" in page
    response = client.post(
        f"/library/drive-units/{shared.pk}/edit/", form_data(shared, max_speed_rpm="24000")
    )
    assert response.status_code == 302
    assert DriveUnit.objects.get(pk=shared.pk).max_speed_rpm == 24000.0


def test_it_overlays_a_runs_operating_points_on_the_efficiency_map(client, library):
    arch, unit = library["arch"], library["unit"]
    run = execute_run(queue_run(arch, "udds", user=library["owner"]).id)
    assert run.status == "succeeded", run.error
    client.force_login(library["viewer"])
    run_page = client.get(f"/runs/{run.pk}/").content.decode()
    link = f"/library/drive-units/{unit.pk}/?run={run.pk}"
    assert link in run_page and "operating points on the rear unit's efficiency map" in run_page
    response = client.get(link)
    assert response.status_code == 200
    html = response.content.decode()
    assert 'id="run-overlay"' in html and "rear axle" in html
    points = chart_specs(response)["chart-efficiency"]["traces"][-1]
    assert points["mode"] == "markers" and len(points["x"]) == len(points["y"]) > 100
    # UDDS tops out near 56 mph: about 56 mph / wheel radius x gear ratio 18
    assert 9000 < max(points["x"]) < 12000
    assert min(points["y"]) < 0 < max(points["y"])  # it drives and it regenerates
    assert max(points["y"]) <= 225.0 + 1e-3
    # a run that does not use the unit: a note, no points
    other = Architecture.objects.get(name__startswith="Architecture 1")
    foreign = queue_run(other, "udds")
    html = client.get(f"/library/drive-units/{unit.pk}/?run={foreign.pk}").content.decode()
    assert "This run does not use this drive unit" in html
    # a run the user cannot see, or no run at all: 404
    client.force_login(library["outsider"])
    assert (
        client.get(f"/library/drive-units/{library['q_unit'].pk}/?run={run.pk}").status_code == 404
    )
    assert client.get(f"/library/drive-units/{library['q_unit'].pk}/?run=nope").status_code == 404


@pytest.mark.django_db(transaction=True)
def test_it_draws_a_drive_unit_and_refuses_a_bad_value_in_a_browser(page):
    arch = own_architecture(default_project(), "Browser RWD")
    unit = arch.rear_drive_unit
    run = execute_run(queue_run(arch, "udds").id)
    assert run.status == "succeeded", run.error
    page.goto(f"{page.base}/runs/{run.pk}/")
    page.click("a:has-text('operating points on the rear unit')")
    page.wait_for_url(re.compile(rf"/library/drive-units/{unit.pk}/\?run={run.pk}"))
    counts = assert_charts_drawn(page, {"chart-envelope", "chart-efficiency"})
    assert counts["chart-efficiency"] >= 3  # the envelope's two lines and the points
    assert page.locator("#chart-efficiency .contourlayer path").count() > 0
    assert "rear axle" in page.inner_text("#run-overlay")
    ARTIFACTS.mkdir(exist_ok=True)
    for width in (1440, 390):
        page.set_viewport_size({"width": width, "height": 1000})
        page.wait_for_timeout(400)  # the charts follow the window's size
        page.screenshot(path=str(ARTIFACTS / f"library-drive-unit-{width}.png"), full_page=True)

    page.click("#edit-part")
    page.wait_for_url(f"**/library/drive-units/{unit.pk}/edit/")
    assert "Used by 1 architecture" in page.inner_text("#used-by")
    page.fill("#id_peak_power_kw", "-5")
    page.click("#part-form button[type=submit]")
    page.wait_for_selector("#field-peak_power_kw .error")
    assert "peak_power_kw must be > 0 (got -5)" in page.inner_text("#field-peak_power_kw .error")
    assert page.locator(".field.has-error").count() == 1
    page.screenshot(path=str(ARTIFACTS / "library-drive-unit-edit-390.png"), full_page=True)
    assert DriveUnit.objects.get(pk=unit.pk).peak_power_kw == P_UNIT_POWER_KW

"""POST /api/v1/sweeps/ queues one run per point and test (202); the sweep's progress is the
share of points finished, its results table comes as JSON and CSV with the Pareto front."""

import csv
import io

import pytest

from tradestudy.models import Run, Sweep

pytestmark = pytest.mark.django_db

MASS = {"path": "mass", "start": 2000, "stop": 2600, "num": 3}
GEAR = {"path": "drive_units[rear].gear_ratio", "values": [8.0, 10.0]}


def test_it_runs_a_two_parameter_sweep_and_tabulates_it_with_the_front(api, architecture, runner):
    body = {
        "architecture": architecture.pk,
        "name": "mass x gear",
        "parameters": [MASS, GEAR],
        "tests": ["ivm60", "udds"],
        "objectives": [["udds.energy_kwh_per_100mi", "min"], ["ivm60_s", "min"]],
    }
    response = api.post("/api/v1/sweeps/", body, format="json")
    assert response.status_code == 202, response.content
    sweep = Sweep.objects.get()
    assert response["Location"] == f"/api/v1/sweeps/{sweep.uuid}/"
    assert response.json()["points"] == 6
    assert Run.objects.filter(sweep=sweep).count() == 12
    assert runner.join(timeout_s=120)

    shown = api.get(response["Location"]).json()
    assert (shown["status"], shown["progress"]) == ("succeeded", 100)
    assert shown["parameters"][0] == {"path": "body.mass_kg", "values": [2000.0, 2300.0, 2600.0]}
    assert shown["runs_by_status"]["succeeded"] == 12 and shown["wall_time_s"] > 0
    runs = api.get(shown["links"]["runs"]).json()
    assert runs["count"] == 12

    results = api.get(shown["links"]["results"]).json()
    points = results["points"]
    assert [p["index"] for p in points] == list(range(6))
    assert points[1]["values"] == {"body.mass_kg": 2000.0, "drive_units[rear].gear_ratio": 10.0}
    # each point's run simulated the point's document
    run = Run.objects.get(sweep=sweep, point_index=5, test="ivm60")
    assert run.spec["body"]["mass_kg"] == 2600.0
    assert run.spec["drive_units"][1]["gear_ratio"] == 10.0
    ivm60 = {p["index"]: p["results"]["ivm60"]["ivm60_s"] for p in points}
    assert ivm60[4] > ivm60[0]  # heavier is slower at the same gear
    # the lightest points dominate the heavier ones at the same gear ratio
    assert results["front"] and set(results["front"]) <= {0, 1}
    assert all(p["pareto"] == (p["index"] in results["front"]) for p in points)

    table = list(csv.reader(io.StringIO(api.get(shown["links"]["results_csv"]).content.decode())))
    header = table[0]
    assert header[:5] == [
        "point",
        "body.mass_kg",
        "drive_units[rear].gear_ratio",
        "status",
        "pareto",
    ]
    assert "ivm60.ivm60_s" in header and "udds.energy_kwh_per_100mi" in header
    assert len(table) == 7

    other = api.get(shown["links"]["results"], {"objectives": "ivm60_s:max"}).json()
    assert other["objectives"] == [["ivm60_s", "max"]]
    assert other["front"] == [max(ivm60, key=ivm60.get)]


def test_a_point_out_of_bounds_is_refused_naming_it_and_nothing_is_queued(api, architecture):
    response = api.post(
        "/api/v1/sweeps/",
        {
            "architecture": architecture.pk,
            "parameters": [{"path": "body.mass_kg", "values": [-5, 2200]}],
            "tests": ["udds"],
        },
        format="json",
    )
    assert response.status_code == 400, response.content
    (message,) = response.json()["parameters"]
    assert message == "the point body.mass_kg = -5: body.mass_kg: must be > 0 (got -5)"
    assert not Sweep.objects.exists() and not Run.objects.exists()


@pytest.mark.parametrize(
    ("change", "field", "words"),
    [
        ({"parameters": [{"path": "body.colour", "values": [1]}]}, "parameters", "not a parameter"),
        ({"parameters": [MASS, GEAR, MASS]}, "parameters", "one or two"),
        ({"parameters": [MASS, MASS]}, "parameters", "twice"),
        ({"parameters": [{"path": "mass", "start": 1, "stop": 2}]}, "parameters", "num"),
        (
            {"parameters": [{"path": "mass", "start": 1, "stop": 2, "num": 99999}]},
            "parameters",
            "limit",
        ),
        ({"parameters": [{"path": "mass", "values": [1], "step": 3}]}, "parameters", "unknown key"),
        ({"parameters": "mass"}, "parameters", "one or two"),
        ({"tests": ["moon"]}, "tests", ""),
        ({"objectives": [["ivm60_s", "lowest"]]}, "objectives", "min"),
        ({"strategy": "XX"}, "strategy", "not a strategy"),
    ],
)
def test_it_names_the_bad_field_and_writes_nothing(
    api, architecture, no_dispatch, change, field, words
):
    body = {"architecture": architecture.pk, "parameters": [MASS], "tests": ["udds"], **change}
    response = api.post("/api/v1/sweeps/", body, format="json")
    assert response.status_code == 400, response.content
    assert words in str(response.json()[field])
    assert Sweep.objects.count() == 0 and Run.objects.count() == 0 and no_dispatch == []


def test_a_defined_sweep_is_submitted_once(api, architecture, no_dispatch):
    from tradestudy.sweeps.services import define_sweep

    sweep = define_sweep(architecture, [MASS], ["ivm60"], name="defined")
    url = f"/api/v1/sweeps/{sweep.uuid}/submit/"
    response = api.post(url)
    assert response.status_code == 202, response.content
    assert len(no_dispatch) == 3 and response.json()["status"] == "queued"
    assert api.post(url).status_code == 400
    assert Run.objects.filter(sweep=sweep).count() == 3


def test_it_refuses_an_outsider(outsider_api):
    assert outsider_api.get("/api/v1/sweeps/").status_code == 401

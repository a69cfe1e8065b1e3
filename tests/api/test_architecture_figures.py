"""GET /api/v1/architectures/<id>/figures/: the architecture's own figures, each with its value,
unit and run, stale ones flagged."""

from datetime import timedelta

import pytest
from django.utils import timezone

from simcore import procedures
from tests.tradestudy.architectures.test_own_figures import a_run
from tradestudy.models import Sweep

pytestmark = pytest.mark.django_db


def figures(api, architecture, query=""):
    response = api.get(f"/api/v1/architectures/{architecture.pk}/figures/{query}")
    assert response.status_code == 200, response.content
    return response.json()


def test_it_gives_every_figure_with_its_unit_and_run(api, architecture):
    run = a_run(architecture, "ivm60", {"ivm60_s": 5.876})
    body = figures(api, architecture)
    assert (body["architecture"], body["strategy"]) == (architecture.pk, architecture.strategy)
    assert [(f["test"], f["key"]) for f in body["figures"]] == [
        (proc.name, fig.key) for proc, fig in procedures.all_figures()
    ]
    ivm60 = body["figures"][0]
    assert ivm60 == {
        "test": "ivm60",
        "key": "ivm60_s",
        "label": "IVM to 60 mph",
        "unit": "s",
        "decimals": 2,
        "better": "lower",
        "headline": True,
        "value": 5.876,
        "text": "5.88 s",
        "current": True,
        "stale_reasons": [],
        "run": {
            "id": str(run.pk),
            "url": f"/api/v1/runs/{run.pk}/",
            "test": "ivm60",
            "strategy": "",
            "regen": None,
            "finished_at": ivm60["run"]["finished_at"],
        },
    }
    not_run = next(f for f in body["figures"] if f["test"] == "braking")
    assert (not_run["value"], not_run["run"], not_run["current"]) == (None, None, False)
    links = api.get(f"/api/v1/architectures/{architecture.pk}/").json()["links"]
    assert links["figures"] == f"/api/v1/architectures/{architecture.pk}/figures/"


def test_a_sweep_point_is_never_the_architectures_figure(api, architecture):
    a_run(architecture, "ivm60", {"ivm60_s": 5.9}, finished_at=timezone.now() - timedelta(1))
    sweep = Sweep.objects.create(name="m", architecture=architecture, parameters=[], tests=[])
    a_run(architecture, "ivm60", {"ivm60_s": 7.2}, sweep=sweep, point_index=3)
    assert figures(api, architecture, "?headline=true")["figures"][0]["value"] == 5.9


def test_a_figure_of_an_older_spec_comes_flagged(api, architecture):
    a_run(architecture, "ivm60", {"ivm60_s": 5.9})
    architecture.body.mass_kg += 100
    architecture.body.save()
    (ivm60,) = [f for f in figures(api, architecture)["figures"] if f["key"] == "ivm60_s"]
    assert (ivm60["value"], ivm60["current"]) == (5.9, False)
    assert "body.mass_kg" in ivm60["stale_reasons"][0]


def test_it_gives_another_strategys_figures_when_asked(api, architecture):
    a_run(architecture, "udds", {"energy_kwh_per_100mi": 30.0}, strategy="TA", regen=False)
    body = figures(api, architecture, "?strategy=ta&regen=false&headline=true")
    assert (body["strategy"], body["regen"]) == ("TA", False)
    udds = next(f for f in body["figures"] if f["key"] == "energy_kwh_per_100mi")
    assert udds["value"] == 30.0
    assert all(f["headline"] for f in body["figures"])


@pytest.mark.parametrize(
    ("query", "field"),
    [("?strategy=XX", "strategy"), ("?regen=maybe", "regen"), ("?headline=2", "headline")],
)
def test_it_refuses_a_bad_parameter_naming_it(api, architecture, query, field):
    response = api.get(f"/api/v1/architectures/{architecture.pk}/figures/{query}")
    assert response.status_code == 400
    assert list(response.json()) == [field]


def test_an_outsider_gets_404(client, architecture, django_user_model):
    from tests.api.conftest import client_for

    stranger = django_user_model.objects.create_user("stranger")
    response = client_for(stranger).get(f"/api/v1/architectures/{architecture.pk}/figures/")
    assert response.status_code == 404

"""The comparison's "run the missing runs" button submits, as one study, exactly the runs the
comparison lacks, and a second press after they ran submits nothing."""

import pytest
from django.contrib.auth import get_user_model

from tests.members import join
from tradestudy.architectures.services import architecture_from_spec
from tradestudy.comparison import ALL_TESTS, STRATEGY_CYCLES, TABLE_STRATEGIES
from tradestudy.models import Architecture, Study

pytestmark = pytest.mark.django_db


@pytest.fixture
def two(db):
    from tests.tradestudy.jobs.conftest import vehicle_document

    first = architecture_from_spec(vehicle_document("arch1_efad_idm190_awd"))
    second = architecture_from_spec(vehicle_document("arch2_aam_rwd"))
    return [first, second]


def test_it_submits_the_missing_runs_as_one_study(client, two, no_dispatch):
    client.force_login(join(get_user_model().objects.create_user("member")))
    response = client.post(
        "/architectures/compare/run-missing/", {"architectures": [a.pk for a in two]}
    )
    study = Study.objects.get()
    assert response.status_code == 302 and response["Location"] == f"/studies/{study.uuid}/"
    per_architecture = len(ALL_TESTS) + len(STRATEGY_CYCLES) * len(TABLE_STRATEGIES) * 2
    assert study.runs.count() == len(no_dispatch) == 2 * per_architecture
    assert set(study.architectures.all()) == set(two)
    assert study.created_by.username == "member"


def test_it_submits_nothing_when_nothing_is_missing(client, two, monkeypatch):
    from tradestudy.architectures import views

    monkeypatch.setattr(views, "missing_combinations", lambda table: [])
    client.force_login(join(get_user_model().objects.create_user("member")))
    response = client.post(
        "/architectures/compare/run-missing/", {"architectures": [a.pk for a in two]}
    )
    assert response.status_code == 302 and "/architectures/compare/?" in response["Location"]
    assert not Study.objects.exists()
    assert Architecture.objects.count() == 2

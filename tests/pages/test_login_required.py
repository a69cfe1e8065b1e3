"""Every page asks for a login; the pages answer for a signed-in user; forms name the field
at fault; plotly.js comes from the app itself with long cache headers, compressed, never from a
CDN."""

import gzip
import re

import brotli
import pytest
from django.contrib.auth import get_user_model

from requirements_db.reference_data import load_reference_data
from tests.members import join
from tradestudy.models import Architecture, Run, Study

pytestmark = pytest.mark.django_db


@pytest.fixture
def loaded(settings):
    from pathlib import Path

    load_reference_data(Path(settings.BASE_DIR) / "fixtures")
    arch = Architecture.objects.order_by("name").first()
    study = Study.objects.order_by("name").first()
    from tradestudy.jobs.runs import execute_run, queue_run

    run = execute_run(queue_run(arch, "udds").id)
    return arch, study, run


def page_urls(loaded) -> list[str]:
    from requirements_db.models import Requirement
    from tradestudy.models import RiskMatrix, TradeOffMatrix

    arch, study, run = loaded
    two = "&".join(f"architectures={a.pk}" for a in Architecture.objects.all()[:2])
    return [
        "/",
        f"/architectures/compare/?{two}",
        "/architectures/new/",
        "/studies/",
        "/studies/new/",
        f"/studies/{study.uuid}/",
        f"/runs/{run.pk}/",
        "/risk/",
        f"/risk/{RiskMatrix.objects.get().pk}/",
        f"/trade-off/{TradeOffMatrix.objects.get().pk}/",
        "/requirements/",
        "/requirements/matrix/",
        f"/requirements/{Requirement.objects.get(identifier='PSC-PM-001').pk}/",
    ]


def test_it_sends_an_anonymous_visitor_to_the_login_page(client, loaded):
    for url in page_urls(loaded):
        response = client.get(url)
        assert response.status_code == 302, url
        assert response["Location"].startswith("/accounts/login/?next="), url


def test_it_refuses_the_actions_to_an_anonymous_visitor(client, loaded):
    from requirements_db.models import TestCase

    case = TestCase.objects.get(identifier="TC-SAFE-001")
    for url in (
        "/architectures/compare/run-missing/",
        f"/test-cases/{case.pk}/run-scenario/",
        "/requirements/scenarios/run/",
    ):
        response = client.post(url)
        assert response.status_code == 302 and "/accounts/login/" in response["Location"], url
    assert not case.verifications.exists()


def test_it_serves_every_page_to_a_member(client, loaded):
    client.force_login(join(get_user_model().objects.create_user("member")))
    for url in page_urls(loaded):
        response = client.get(url)
        assert response.status_code == 200, url
        assert "Server-Timing" in response
        html = response.content.decode()
        # No script or stylesheet from another host: a deployment may have no internet.
        assert not re.search(r'<(script|link)[^>]+(src|href)="(https?:)?//', html), url


def test_it_serves_plotly_from_the_app_with_long_cache_headers(client, loaded):
    from evstudy.web.finders import plotly_static_path

    client.force_login(join(get_user_model().objects.create_user("member")))
    arch, _, run = loaded
    html = client.get(f"/runs/{run.pk}/").content.decode()
    assert f'src="/static/{plotly_static_path()}"' in html
    response = client.get(f"/static/{plotly_static_path()}")
    assert response.status_code == 200
    assert "max-age=31536000" in response["Cache-Control"]
    body = b"".join(response.streaming_content)
    assert body.startswith(b"/**\n* plotly.js v")
    # compressed for a browser that accepts it (4.9 MB as about 1.2 MB), cached as long
    for accepted, encoding, decompress in (
        ("gzip", "gzip", gzip.decompress),
        ("gzip, deflate, br", "br", brotli.decompress),
    ):
        response = client.get(f"/static/{plotly_static_path()}", HTTP_ACCEPT_ENCODING=accepted)
        assert response["Content-Encoding"] == encoding
        assert "max-age=31536000" in response["Cache-Control"]
        assert "Accept-Encoding" in response["Vary"]
        compressed = b"".join(response.streaming_content)
        assert len(compressed) < len(body) / 3
        assert decompress(compressed) == body


def test_it_names_the_field_of_a_bad_architecture(client, loaded):
    client.force_login(join(get_user_model().objects.create_user("member")))
    arch, _, _ = loaded
    before = Architecture.objects.count()
    response = client.post(
        "/architectures/new/",
        {"name": arch.name, "body": arch.body_id, "strategy": "XX"},
    )
    assert response.status_code == 400  # the form again, with its errors
    errors = response.context["form"].errors
    assert set(errors) >= {"name", "battery", "front_drive_unit", "rear_drive_unit", "strategy"}
    assert Architecture.objects.count() == before


def test_it_names_the_field_of_a_bad_attached_run(client, loaded):
    from requirements_db.models import Requirement, TestCase

    client.force_login(join(get_user_model().objects.create_user("member")))
    requirement = Requirement.objects.get(identifier="PSC-PERF-001")
    case = TestCase.objects.get(identifier="TC-PERF-001")
    udds_run = loaded[2]  # a UDDS run has no ivm60_s: not offered, refused on "run"
    response = client.post(
        f"/requirements/{requirement.pk}/test-cases/{case.pk}/attach-run/",
        {f"case-{case.pk}-run": str(udds_run.pk)},
    )
    assert response.status_code == 400
    assert f'data-field="case-{case.pk}-run"' in response.content.decode()
    assert not case.verifications.exists()
    assert Run.objects.count() == 1

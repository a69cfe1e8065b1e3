"""The requirements and project pages read as text, not as a database dump: with the reference
data judged (its PSC scenarios run, its simulated test cases judged on the design of record's
runs), no page shows a raw status value, a raw figure key or a Python dict."""

from __future__ import annotations

import html
import re
from io import StringIO
from pathlib import Path

import pytest
from django.conf import settings
from django.contrib.auth import get_user_model
from django.core.management import call_command

from evstudy.projects.models import Role, default_project
from requirements_db.models import Requirement, Verification
from requirements_db.reference_data import load_reference_data
from simcore import procedures
from tests.members import join
from tests.requirements_factories import succeeded_run

pytestmark = pytest.mark.django_db

# What the reference study measures, without simulating: every figure meets its requirement
# but the 50-70 mph passing time, so that the pages show a failed verdict too.
FIGURES = {
    "ivm60_s": 6.153,
    "t0_100_kmh_s": 6.4,
    "t50_70_s": 4.21,
    "braking_distance_m": 43.1,
    "max_speed_error_mph": 1.987e-15,
    "rms_speed_error_mph": 1e-16,
    "energy_kwh_per_100mi": 22.84,
    "mpge": 115.3,
    "distance_mi": 7.45,
    "range_mi": 290.2,
    "penalised_cost_kj": 51234.5,
    "unit_switches": 12,
    "range_combined_mi": 300.4,
    "range_adjusted_mi": 294.1,
}
RAW_STATUS = re.compile(r"\b(not_verified|not_run)\b")
RAW_FIGURE = re.compile(r"\b(" + "|".join(map(re.escape, procedures.metric_keys())) + r")\b")


def results_of(test: str) -> dict:
    """A run's results as simcore writes them: the test's figures, a composite's parts under
    their names."""
    proc = procedures.PROCEDURES.get(test)
    results = {f.key: FIGURES[f.key] for f in proc.figures}
    for part in proc.parts:
        results[part] = results_of(part)
    return results


def fake_study_run(study, force=False):
    """The reference study's runs, succeeded with FIGURES, instead of simulating them."""
    made = 0
    for architecture in study.architectures.all():
        for test in study.tests:
            succeeded_run(architecture, results_of(test), test=test, study=study)
            made += 1
    return made, 0, 0


@pytest.fixture
def judged(monkeypatch):
    load_reference_data(Path(settings.BASE_DIR) / "fixtures")
    monkeypatch.setattr(
        "requirements_db.management.commands.run_reference_study.run_study_inline",
        fake_study_run,
    )
    call_command("run_reference_study", stdout=StringIO(), stderr=StringIO())


def text_of(response) -> str:
    """The page's text as a reader sees it: no scripts, styles or tags."""
    page = re.sub(r"<(script|style)\b.*?</\1>", " ", response.content.decode(), flags=re.S)
    return " ".join(html.unescape(re.sub(r"<[^>]+>", " ", page)).split())


def test_it_reads_every_requirements_page_as_text(judged, client):
    verdicts = set(Verification.objects.values_list("verdict", "scenario"))
    assert {v for v, _ in verdicts} == {"passed", "failed"}
    assert any(scenario for _, scenario in verdicts) and any(not s for _, s in verdicts)
    owner = join(get_user_model().objects.create_user("owner"), Role.OWNER)
    client.force_login(owner)
    project = default_project()
    detail = {
        identifier: f"/requirements/{Requirement.objects.get(identifier=identifier).pk}/"
        for identifier in ("PSC-PERF-001", "PSC-PERF-002", "PSC-PM-001", "PSC-PERF-000")
    }
    urls = [
        "/requirements/",
        f"/requirements/?project={project.pk}",  # with the owner's design-of-record form
        *detail.values(),
        "/requirements/matrix/",
        "/requirements/compliance/",
        "/projects/",
        f"/projects/{project.pk}/",
    ]
    texts = {}
    for url in urls:
        response = client.get(url)
        assert response.status_code == 200, url
        texts[url] = text = text_of(response)
        for pattern in (RAW_STATUS, RAW_FIGURE, re.compile(r"\{'")):
            found = pattern.search(text)
            assert found is None, (url, text[max(found.start() - 80, 0) : found.end() + 40])
    # what the raw values became: labels, criteria and values with the figure's unit
    assert "Not verified" in texts["/requirements/"] and "Failed" in texts["/requirements/"]
    assert "IVM to 60 mph \u2264 6.50 s, measured 6.15 s" in texts[detail["PSC-PERF-001"]]
    assert "50-70 mph \u2264 4.00 s, measured 4.21 s" in texts[detail["PSC-PERF-002"]]
    scenario = texts[detail["PSC-PM-001"]]
    assert "precharge_contactor becomes closed" in scenario
    assert "battery_contactors becoming closed" in scenario

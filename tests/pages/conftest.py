"""Fixtures of the page tests: a signed-in browser (Playwright driving Debian's chromium, never
a downloaded browser), the reference data, and the in-process job runner.

Jobs: the page tests always use the in-process runner (REDIS_URL is overridden to None), also
when CI sets REDIS_URL. They test what the browser shows; the Celery path is the same job
functions and is covered with real workers by tests/jobs.
"""

from __future__ import annotations

import os
import shutil
from pathlib import Path

import pytest
from django.conf import settings as django_settings

from tests.api.conftest import no_dispatch  # noqa: F401  (a fixture the page tests share)
from tradestudy.jobs.runner import InProcessRunner

CHROMIUM = shutil.which("chromium")
CHROMIUM_ARGS = [
    "--headless",
    "--no-sandbox",
    "--disable-gpu",
    "--disable-background-networking",
    "--disable-component-update",
    "--disable-sync",
    "--no-first-run",
]
ARTIFACTS = Path(django_settings.BASE_DIR) / "artifacts"
PASSWORD = "a-long-test-password-42"


def pytest_collection_modifyitems(config, items):
    if CHROMIUM is None:
        skip = pytest.mark.skip(reason="no chromium binary on PATH (apt-get install chromium)")
        for item in items:
            if "browser" in getattr(item, "fixturenames", ()):
                item.add_marker(skip)


@pytest.fixture(scope="package")
def browser():
    """One headless chromium for the package, driven by Playwright's Python driver."""
    sync_api = pytest.importorskip("playwright.sync_api", reason="playwright is not installed")
    # Playwright's sync API keeps an event loop in this thread while the browser is open;
    # Django refuses ORM calls from a thread with a running loop unless told it is safe,
    # which it is here: the loop only carries browser messages.
    saved = os.environ.get("DJANGO_ALLOW_ASYNC_UNSAFE")
    os.environ["DJANGO_ALLOW_ASYNC_UNSAFE"] = "true"
    with sync_api.sync_playwright() as playwright:
        chromium = playwright.chromium.launch(executable_path=CHROMIUM, args=CHROMIUM_ARGS)
        yield chromium
        chromium.close()
    if saved is None:
        os.environ.pop("DJANGO_ALLOW_ASYNC_UNSAFE", None)
    else:
        os.environ["DJANGO_ALLOW_ASYNC_UNSAFE"] = saved


@pytest.fixture
def runner(monkeypatch, settings, transactional_db):
    """The in-process runner, whatever REDIS_URL says; drained at the end of the test."""
    settings.REDIS_URL = None
    fresh = InProcessRunner()
    monkeypatch.setattr("tradestudy.jobs.runner.runner", fresh)
    yield fresh
    assert fresh.join(timeout_s=60)


# The reference data and the engineer ask for ``db``: a test that is only the Django client's
# rolls back at its end, and one with a live server or the runner (which ask for
# transactional_db) gets a transactional database instead, flushed at its end.
@pytest.fixture
def reference_data(db):
    from requirements_db.reference_data import load_reference_data

    load_reference_data(Path(django_settings.BASE_DIR) / "fixtures")


@pytest.fixture
def engineer(db):
    """An owner of the default project, where the reference data lands."""
    from django.contrib.auth import get_user_model

    from evstudy.projects.models import Role
    from tests.members import join

    return join(get_user_model().objects.create_user("engineer", password=PASSWORD), Role.OWNER)


@pytest.fixture
def page(browser, live_server, engineer, runner, reference_data):
    """A browser page signed in as ``engineer`` through the login form."""
    tab = sign_in(browser, live_server.url, "engineer", screenshot=True)
    yield tab
    tab.context.close()
    assert tab.js_errors == [], tab.js_errors


def sign_in(browser, base: str, username: str, *, screenshot: bool = False):
    """A new browser context signed in as ``username`` through the login form; its page has
    ``base`` (the live server's URL) and ``js_errors``. Close ``tab.context`` when done."""
    context = browser.new_context(viewport={"width": 1400, "height": 1000})
    context.set_default_timeout(30_000)
    tab = context.new_page()
    errors: list[str] = []
    tab.on("pageerror", lambda error: errors.append(str(error)))
    tab.goto(f"{base}/requirements/")
    assert "/accounts/login/" in tab.url  # every page asks for a login first
    if screenshot:
        shoot(tab, "login")
    tab.fill("#id_username", username)
    tab.fill("#id_password", PASSWORD)
    tab.click("button[type=submit]")
    tab.wait_for_url("**/requirements/")
    tab.base = base
    tab.js_errors = errors
    return tab


def shoot(tab, name: str) -> None:
    """A full-page screenshot in artifacts/ (git-ignored)."""
    ARTIFACTS.mkdir(exist_ok=True)
    tab.screenshot(path=str(ARTIFACTS / f"page-{name}.png"), full_page=True)


def assert_charts_drawn(tab, expected: set[str] | None = None) -> dict[str, int]:
    """Every chart div of the page has plot traces (or heatmaps) in the DOM; returns traces per
    chart."""
    tab.wait_for_selector("body[data-charts=done]", timeout=30_000)
    counts = tab.eval_on_selector_all(
        "div.chart",
        "divs => Object.fromEntries(divs.map(d => "
        "[d.id, d.querySelectorAll('.trace, g.hm').length]))",
    )
    assert counts, "no chart on the page"
    assert all(n > 0 for n in counts.values()), counts
    if expected is not None:
        assert set(counts) == expected, counts
    return counts

"""In a real browser: on a 390 px phone screen no page scrolls sideways (wide tables scroll in
their own box), no page's text holds a raw figure key or status value, and the navigation stays
collapsed behind its menu button until it is pressed; Swagger UI draws the API from the app's own
files, with no request to another host."""

from __future__ import annotations

import re
from urllib.parse import urlsplit

import pytest

from requirements_db.choices import VerificationStatus
from requirements_db.models import Requirement
from simcore.procedures import metric_keys
from tradestudy.jobs.runs import execute_run, queue_run
from tradestudy.models import (
    Architecture,
    DriveCycle,
    RiskMatrix,
    Study,
    Sweep,
    TradeOffMatrix,
)

from .conftest import shoot

# A raw figure key or an underscored status value in a page's text (the plain-word statuses,
# "failed" and the like, are English too: tests/pages/test_no_raw_keys.py checks the badges).
RAW = re.compile(
    r"(?<![\w.-])("
    + "|".join(
        map(re.escape, [*metric_keys(), *(v for v in VerificationStatus.values if "_" in v)])
    )
    + r")(?![\w-])"
)

pytestmark = pytest.mark.django_db(transaction=True)

PHONE = {"width": 390, "height": 844}
DESKTOP = {"width": 1440, "height": 900}


def page_urls() -> dict[str, str]:
    first = Architecture.objects.order_by("name").first()
    three = "&".join(
        f"architectures={Architecture.objects.get(name__startswith=f'Architecture {n}').pk}"
        for n in (1, 2, 3)
    )
    run = execute_run(queue_run(first, "ivm60").id)
    return {
        "home": "/",
        "projects": "/projects/",
        "dashboard": "/requirements/",
        "requirement": f"/requirements/{Requirement.objects.get(identifier='PSC-PM-001').pk}/",
        "matrix": "/requirements/matrix/",
        "compliance": "/requirements/compliance/",
        "architectures": "/architectures/",
        "architecture": f"/architectures/{first.pk}/",
        "compare": f"/architectures/compare/?{three}",
        "run": f"/runs/{run.pk}/",
        "study": f"/studies/{Study.objects.order_by('name').first().uuid}/",
        "sweeps": "/sweeps/",
        "sweep": f"/sweeps/{Sweep.objects.order_by('name').first().uuid}/",
        "cycles": "/cycles/",
        "cycle": f"/cycles/{DriveCycle.objects.order_by('name').first().pk}/",
        "library": "/library/drive-units/",
        "validation": "/validations/",
        "calibration": "/calibrations/",
        "risk": f"/risk/{RiskMatrix.objects.order_by('pk').first().pk}/",
        "trade-off": f"/trade-off/{TradeOffMatrix.objects.order_by('pk').first().pk}/",
    }


def visit(tab, url: str) -> None:
    tab.goto(f"{tab.base}{url}")
    if tab.locator("div.chart").count():  # drawn at the width of the screen
        tab.wait_for_selector("body[data-charts=done]", state="attached", timeout=30_000)


def page_width(tab) -> int:
    return tab.evaluate("document.documentElement.scrollWidth")


def test_no_page_scrolls_sideways_on_a_phone_and_the_menu_opens_on_demand(page):
    urls = page_urls()
    page.set_viewport_size(PHONE)
    menu, nav = page.locator(".menu-toggle"), page.locator("#site-nav")
    for name, url in urls.items():
        visit(page, url)
        assert page_width(page) <= PHONE["width"], (name, page_width(page))
        raw = RAW.findall(page.inner_text("main"))
        assert raw == [], (name, raw)
        assert menu.is_visible() and menu.get_attribute("aria-expanded") == "false", name
        assert not nav.is_visible(), name
        menu.click()
        assert nav.is_visible() and menu.get_attribute("aria-expanded") == "true", name
        assert page_width(page) <= PHONE["width"], name
        if name in ("dashboard", "compare", "requirement"):
            menu.click()
            shoot(page, f"screens-{name}-390")

    # from the keyboard: the skip link first, the menu button opens it, Escape closes it
    visit(page, "/")
    page.keyboard.press("Tab")
    assert page.evaluate("document.activeElement.className") == "skip-link"
    menu.focus()
    page.keyboard.press("Enter")
    assert nav.is_visible()
    page.keyboard.press("Tab")
    assert page.evaluate("document.activeElement.id") == "nav-projects"
    page.keyboard.press("Escape")
    assert not nav.is_visible() and menu.get_attribute("aria-expanded") == "false"
    assert page.evaluate("document.activeElement.className") == "menu-toggle"

    # a desktop screen shows the links and no menu button
    page.set_viewport_size(DESKTOP)
    for name in ("dashboard", "compare", "requirement"):
        visit(page, urls[name])
        assert nav.is_visible() and not menu.is_visible()
        assert page_width(page) <= DESKTOP["width"], name
        shoot(page, f"screens-{name}-1440")


def test_swagger_ui_draws_the_api_from_the_app_alone(browser, live_server):
    context = browser.new_context(viewport=DESKTOP)
    requested: list[str] = []
    context.on("request", lambda request: requested.append(request.url))
    tab = context.new_page()
    errors: list[str] = []
    tab.on("pageerror", lambda error: errors.append(str(error)))
    tab.goto(f"{live_server.url}/api/v1/docs/")
    tab.wait_for_selector(".swagger-ui .opblock", timeout=30_000)
    assert tab.inner_text(".swagger-ui .info .title").startswith("evstudy API")
    assert tab.locator(".swagger-ui button.authorize").is_visible()  # the token scheme
    context.close()
    host = urlsplit(live_server.url).netloc
    assert any(url.endswith("/api/v1/schema/") for url in requested), requested
    elsewhere = [
        url
        for url in requested
        if not url.startswith(("data:", f"blob:{live_server.url}")) and urlsplit(url).netloc != host
    ]
    assert elsewhere == []
    assert errors == []

"""Swagger UI and Redoc are served by the app itself (no CDN) and listed on the API root; the
pages go gzipped to a browser that accepts it; /favicon.ico answers."""

import gzip
import re

import pytest
from django.contrib.staticfiles import finders

pytestmark = pytest.mark.django_db

ASSET = re.compile(r'<(?:script|link)[^>]+(?:src|href)="([^"]+)"')


@pytest.mark.parametrize("url", ["/api/v1/docs/", "/api/v1/redoc/"])
def test_it_serves_the_api_docs_from_local_static_files(client, url):
    response = client.get(url)
    assert response.status_code == 200
    assert response["Content-Type"].startswith("text/html")
    html = response.content.decode()
    assert "/api/v1/schema/" in html
    # nor may their scripts fetch anything from another host (Redoc's logo would)
    assert response["Content-Security-Policy"].startswith("default-src 'self' ")
    assets = ASSET.findall(html)
    assert assets, html
    for asset in assets:
        assert asset.startswith("/static/"), asset  # no CDN, no web fonts from elsewhere
        assert finders.find(asset.removeprefix("/static/")), asset


def test_the_api_root_lists_the_docs_and_pages_go_gzipped(api, client):
    root = api.get("/api/v1/", HTTP_ACCEPT="application/json", HTTP_ACCEPT_ENCODING="gzip")
    assert root.status_code == 200
    assert "Content-Encoding" not in root  # JSON goes as it is
    assert root.json()["docs"].endswith("/api/v1/docs/")
    assert root.json()["redoc"].endswith("/api/v1/redoc/")
    assert root.json()["schema"].endswith("/api/v1/schema/")
    assert "runs" in root.json()

    plain = client.get("/api/v1/docs/")
    page = client.get("/api/v1/docs/", HTTP_ACCEPT_ENCODING="gzip, deflate, br")
    assert page["Content-Encoding"] == "gzip"
    assert "Accept-Encoding" in page["Vary"]
    assert len(page.content) < len(plain.content)
    assert b"swagger-ui-bundle" in gzip.decompress(page.content)


def test_favicon_ico_leads_to_the_svg_icon(client):
    response = client.get("/favicon.ico")
    assert response.status_code == 302
    assert response["Location"] == "/static/web/favicon.svg"
    assert "max-age" in response["Cache-Control"]
    assert finders.find("web/favicon.svg")
    # the pages link it as well
    assert 'rel="icon" href="/static/web/favicon.svg"' in client.get("/accounts/login/").text

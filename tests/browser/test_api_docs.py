"""Swagger UI and ReDoc work with no network (issue 18 item 2: ``/docs`` was blank offline, its
scripts on a CDN; ``/redoc`` was 404). Headless Chromium against ``fairway serve --workers 0`` with
every request off the service's own address refused and recorded: both pages render the API's
operations from ``/openapi.json`` and ask nothing of any other host but for ReDoc's own logo."""
from __future__ import annotations

from urllib.parse import urlparse

import pytest

from tests.browser.test_dashboard import ARTIFACTS, new_page, serve_embedded

pytestmark = [pytest.mark.slow, pytest.mark.timeout(300)]


def offline(page, api) -> list[str]:
    """Refuse every request to another host than the service's; returns the list of refused URLs."""
    own = urlparse(api.base_url).netloc
    refused: list[str] = []

    def route(r):
        if urlparse(r.request.url).netloc == own:
            r.continue_()
        else:
            refused.append(r.request.url)
            r.abort("internetdisconnected")

    page.route("**/*", route)
    return refused


def test_swagger_ui_and_redoc_render_without_network(browser, tmp_path, hull_data_dir):  # noqa: F811
    with serve_embedded(tmp_path, hull_data_dir, workers=0) as (api, _key, _serve):
        page, errors = new_page(browser)
        refused = offline(page, api)
        page.goto(api.base_url + "/docs")
        page.wait_for_selector(".swagger-ui .info .title:has-text('Fairway')", timeout=30_000)
        page.wait_for_selector(".opblock-summary-path[data-path='/v1/squat-studies']", state="attached")
        page.screenshot(path=str(ARTIFACTS / "docs-offline.png"))
        page.goto(api.base_url + "/redoc")
        page.wait_for_selector("h1:has-text('Fairway')", timeout=30_000)
        page.wait_for_function("() => document.body.innerText.includes('/v1/squat-studies')")
        page.screenshot(path=str(ARTIFACTS / "redoc-offline.png"))
        # the one request off the service: ReDoc's bundle shows its maker's logo (an <img> from its CDN)
        # in the side bar; refused, it is a missing image and nothing else
        assert [u for u in refused if not u.endswith("/redoc/logo-mini.svg")] == [], refused
        assert errors == [], errors


def test_docs_pages_name_only_assets_the_service_serves(service):
    """Without a browser: every script, style and icon /docs and /redoc name is a path of this
    service that answers 200 (no absolute URL to another host)."""
    import re

    for page in ("/docs", "/redoc"):
        r = service.client.get(page)
        assert r.status_code == 200, (page, r.status_code)
        assets = re.findall(r'(?:src|href)\s*=\s*["\']([^"\']+)["\']', r.text)
        assets += re.findall(r'url:\s*["\']([^"\']+)["\']', r.text)
        assert assets, r.text[:500]
        for url in assets:
            assert not urlparse(url).netloc, (page, url)
            assert service.client.get(url).status_code == 200, (page, url)

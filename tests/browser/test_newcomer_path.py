"""A newcomer's first hour as one browser test (issue 18, "Done when"): the checkout (in CI a fresh
clone, warmed by the README's test command) served by the README's serve command on a fresh home
(no FAIRWAY_* settings but the hull data: the defaults, ``~/.fairway`` under a new HOME), a key made
as the README says, a squat study with a speed sent as curl would and watched and opened in the
dashboard, a small seakeeping campaign from the dashboard's form, and Swagger UI rendering with
every request off the service refused. Headless Chromium (``tests/browser/test_dashboard.py``)."""
from __future__ import annotations

import os
import re
import time

import httpx
import pytest

from tests.browser.test_api_docs import offline
from tests.browser.test_dashboard import ARTIFACTS, TINY_CAMPAIGN, new_page, sign_in, wait_for_success
from tests.conftest import ROOT
from tests.service._service_procs import Api, Proc, free_port

pytestmark = pytest.mark.slow

README = (ROOT / "README.md").read_text()


def readme_fairway_args(block: str) -> list[str]:
    """The ``fairway`` arguments of the last command of a README command block."""
    cmd = re.search(rf"<!-- {block} -->\n```sh\n(.*?)\n```\n<!-- /{block} -->", README, re.S).group(1)
    words = cmd.split("&&")[-1].split()
    assert words[0].endswith("/fairway"), cmd
    return words[1:]


@pytest.mark.timeout(900)
def test_clone_serve_key_study_with_a_speed_campaign_and_offline_docs(browser, tmp_path, hull_data_dir):
    env = {k: v for k, v in os.environ.items() if not k.startswith("FAIRWAY_")}
    env.update(HOME=str(tmp_path), FAIRWAY_HULL_DATA=str(hull_data_dir), PYTHONUNBUFFERED="1",
               PYTHONPATH=str(ROOT) + os.pathsep + env.get("PYTHONPATH", ""))
    # the README's key command ("the key is the last line printed"), then its serve command
    assert "`.venv/bin/fairway keys create --org NAME` (the key is the last line printed)" in README
    out = Proc.start("keys", env, "keys", "create", "--org", "Port of Example", log_dir=tmp_path)
    assert out.popen.wait(120) == 0, out.tail()
    key = out.log.read_text().strip().splitlines()[-1]
    port = free_port()  # the README's default 8000 may be taken on a CI machine
    serve = Proc.start("serve", env, *readme_fairway_args("serve-command"), "--port", str(port), log_dir=tmp_path)
    api = Api(f"http://127.0.0.1:{port}")
    try:
        t0 = time.monotonic()
        api.wait_healthy(serve, timeout_s=120)
        assert (tmp_path / ".fairway").is_dir()  # FAIRWAY_HOME's default
        page, errors = new_page(browser)
        sign_in(page, api, key)

        # a squat study with a speed, over the API as with curl (the docs' seed study, default mesh)
        body = {"vessel": "mega-jumbo", "canal": {"width_m": 600, "depth_m": 19.65}, "offsets_m": [0, 150],
                "gm_m": 5.0, "required_ukc_m": 2.0, "speeds_m_s": [3.0]}
        r = httpx.post(api.base_url + "/v1/squat-studies", json=body, headers={"X-API-Key": key}, timeout=60)
        assert r.status_code == 202, r.text
        study_url = api.base_url + r.headers["location"]
        page.wait_for_selector("#studies tbody tr", timeout=30_000)
        wait_for_success(page, serve, 420_000, "newcomer-study-timeout.png")
        print(f"first study done {time.monotonic() - t0:.1f} s after serve started")
        page.locator("#studies tbody tr").first.locator("button").click()
        page.wait_for_selector("#result-view", state="visible")
        page.wait_for_selector("#offsets-table tbody tr:nth-child(2)")
        assert page.locator("#offsets-table tbody tr").count() == 2
        study = httpx.get(study_url, headers={"X-API-Key": key}, timeout=30).json()
        assert study["request"]["mesh"] == "medium"
        for o in study["result"]["offsets"]:
            (row,) = o["at_speeds"]
            assert row["speed_m_s"] == 3.0 and row["sinkage_max_m"] > 0 and row["keel_clearance_m"] < 2.65
        page.click("#back")

        # a small campaign from the dashboard's form
        page.wait_for_selector("#list-view", state="visible")
        page.focus("#campaign-form-box summary")
        page.keyboard.press("Enter")
        page.wait_for_selector("#campaign-form", state="visible")
        page.wait_for_selector("#c-vessel option[value='fishing-24']", state="attached")
        for sel, value in TINY_CAMPAIGN.items():
            page.fill(sel, value)
        page.uncheck("#c-hydro")
        page.click("#submit-campaign")
        page.wait_for_selector("#csubmit-status:has-text('Submitted')")
        try:
            page.wait_for_selector("#campaigns tbody tr[data-status='succeeded']", timeout=300_000)
        except Exception:
            page.screenshot(path=str(ARTIFACTS / "newcomer-campaign-timeout.png"))
            raise AssertionError(f"campaign not finished:\n{serve.tail()}") from None
        assert errors == [], errors

        # Swagger UI with no network: everything it loads comes from the service
        docs, _ = new_page(browser)
        refused = offline(docs, api)
        docs.goto(api.base_url + "/docs")
        docs.wait_for_selector(".opblock-summary-path[data-path='/v1/squat-studies']", state="attached",
                               timeout=30_000)
        assert refused == [], refused
        docs.screenshot(path=str(ARTIFACTS / "newcomer-docs-offline.png"))
    finally:
        serve.stop()

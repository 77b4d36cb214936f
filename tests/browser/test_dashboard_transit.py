"""The dashboard's transit plans in headless Chromium (as tests/browser/test_dashboard.py: ``fairway
serve`` on the embedded default with one worker): submit a definition file (not JSON, then a refused
one with the library's field, then a small plan), watch it in the list, open it, see its verdict,
windows, legs and both figures, download the departures and everything as JSON."""
from __future__ import annotations

import csv
import io
import json
import time
from pathlib import Path

import pytest

from tests.browser.test_dashboard import ARTIFACTS, new_page, sign_in
from tests.service.test_transit_api import plan

pytestmark = [pytest.mark.slow, pytest.mark.timeout(400)]


def test_transit_plan_from_file_to_figures_and_downloads(browser, served):
    api, key, serve = served
    page, errors = new_page(browser)
    sign_in(page, api, key)
    page.wait_for_selector("#transits-box", state="visible")
    assert page.is_visible("#transits-empty")
    assert page.is_hidden("#transit-file-form")  # folded until asked for (keyboard: the summary opens it)
    page.focus("#transit-form-box summary")
    page.keyboard.press("Enter")
    page.wait_for_selector("#transit-file-form", state="visible")

    def upload(body: bytes):
        page.set_input_files("#t-file", {"name": "t.json", "mimeType": "application/json", "buffer": body})
        page.click("#submit-transit-file")

    upload(b"{nope")
    page.wait_for_selector("#terr-file:has-text('t.json is not JSON')")
    bad = plan(departures={"start_utc": "2027-03-01T00:00:00Z", "end_utc": "2027-03-01T06:00:00Z", "step_s": 0})
    upload(json.dumps(bad).encode())
    page.wait_for_selector("#terr-file:has-text('departures.step_s:')")
    assert page.get_attribute("#t-file", "aria-invalid") == "true"
    upload(json.dumps(plan()).encode())
    page.wait_for_selector("#tfile-status:has-text('Submitted')")
    assert page.text_content("#terr-file") == "" and page.get_attribute("#t-file", "aria-invalid") is None

    row = page.locator("#transits tbody tr").first
    row.wait_for()
    assert row.locator("td").nth(1).text_content() == "api test"
    assert row.locator("td").nth(3).text_content() == "2"
    t0 = time.monotonic()
    row.locator("button").focus()
    page.keyboard.press("Enter")
    page.wait_for_selector("#transit-view", state="visible")
    page.wait_for_function("() => document.activeElement && document.activeElement.id === 'transit-h'")
    assert page.get_attribute("#transit-progress", "max") == "2"
    try:
        page.wait_for_selector("#transit-body", state="visible", timeout=240_000)
    except Exception:
        page.screenshot(path=str(ARTIFACTS / "transit-timeout.png"))
        raise AssertionError(f"transit plan not finished:\n{serve.tail()}") from None
    print(f"transit plan finished {time.monotonic() - t0:.1f} s after submission")
    assert "2 of 2 legs solved" in page.text_content("#transit-progress-text")
    assert page.is_hidden("#transit-cancel")
    job_id = page.evaluate("location.hash").split("/")[-1]
    import httpx

    shown = httpx.get(f"{api.base_url}/v1/transit-plans/{job_id}", headers={"X-API-Key": key}, timeout=30).json()
    res = shown["result"]
    assert page.text_content("#transit-verdict").startswith(f"{res['n_go']} of 37 departures go, in "
                                                            f"{len(res['windows'])} tidal window(s).")
    assert page.locator("#windows-table tbody tr").count() == len(res["windows"]) > 0
    assert page.locator("#legs-table tbody tr").count() == 2
    assert page.locator("#legs-table tbody tr").first.locator("td").first.text_content() == "a"
    for fig in ("#tplot-p-touch", "#tplot-clearance"):
        img = page.wait_for_selector(f"{fig} img", timeout=60_000)
        page.wait_for_function("i => i.complete && i.naturalWidth > 0", arg=img)
        assert img.get_attribute("src").startswith("blob:")
    page.screenshot(path=str(ARTIFACTS / "transit-result.png"), full_page=True)

    with page.expect_download() as dl:
        page.click("#dl-departures-csv")
    rows = list(csv.DictReader(io.StringIO(Path(dl.value.path()).read_text())))
    assert len(rows) == 37 and sum(r["go"] == "true" for r in rows) == res["n_go"]
    assert dl.value.suggested_filename == f"transit-plan-{job_id}-departures.csv"
    with page.expect_download() as dl:
        page.click("#dl-transit-json")
    body = json.loads(Path(dl.value.path()).read_text())
    assert body["status"] == "succeeded" and len(body["departures"]) == 37

    page.focus("#tback")
    page.keyboard.press("Enter")
    page.wait_for_selector("#list-view", state="visible")
    assert page.locator("#transits tbody tr[data-status='succeeded'] progress").first.get_attribute("value") == "2"
    assert errors == [], errors

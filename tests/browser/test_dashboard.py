"""The dashboard in headless Chromium (Debian's ``chromium``, driven by Playwright's Python package,
whose bundled driver needs no browser download): ``fairway serve`` on the embedded default (temporary
FAIRWAY_HOME, free port, one worker), a key from ``fairway keys create``; sign in, see a 422 shown
next to its field, submit a squat study (MEGA JUMBO, coarse mesh, two offsets), watch it finish, open
it, see the allowable-speed figure, download the CSV. Screenshots go to ``test-artifacts/``.

Skipped locally without Chromium or Playwright, failed under CI=true (``tests.conftest.require``).
"""
from __future__ import annotations

import contextlib
import csv
import io
import json
import os
import re
import shutil
import time
from pathlib import Path

import pytest

from tests.conftest import ROOT
from tests.service._service_procs import Api, Proc, create_key, free_port, service_env

#: Debian's chromium; FAIRWAY_TEST_CHROMIUM names another build
CHROMIUM = os.environ.get("FAIRWAY_TEST_CHROMIUM") or shutil.which("chromium") or "/usr/bin/chromium"
CHROMIUM_ARGS = ["--headless", "--no-sandbox", "--disable-gpu", "--disable-quic", "--no-first-run",
                 "--disable-background-networking", "--disable-component-update", "--disable-sync"]
ARTIFACTS = ROOT / "test-artifacts"

pytestmark = [pytest.mark.slow, pytest.mark.timeout(300)]


@contextlib.contextmanager
def serve_embedded(tmp_path, hull_data_dir, workers: int):
    """``fairway serve --workers N`` on a fresh FAIRWAY_HOME; yields (api, key, proc)."""
    env = service_env(tmp_path / "home", FAIRWAY_HULL_DATA=str(hull_data_dir))
    key = create_key(env, "Port of Example")
    port = free_port()
    serve = Proc.start("serve", env, "serve", "--port", str(port), "--workers", str(workers), log_dir=tmp_path)
    api = Api(f"http://127.0.0.1:{port}")
    try:
        api.wait_healthy(serve)
        yield api, key, serve
    finally:
        serve.stop()


def new_page(browser, height: int = 900):
    """A laptop-sized page recording uncaught script errors; returns (page, errors)."""
    ARTIFACTS.mkdir(exist_ok=True)
    page = browser.new_page(viewport={"width": 1366, "height": height}, accept_downloads=True)
    errors: list[str] = []
    page.on("pageerror", lambda exc: errors.append(str(exc)))
    page.set_default_timeout(30_000)
    return page, errors


def wait_for_success(page, serve, timeout_ms: int, screenshot: str) -> None:
    """Wait for the newest study's row to succeed; on timeout a screenshot and the server's log tail."""
    try:
        page.wait_for_selector("#studies tbody tr[data-status='succeeded']", timeout=timeout_ms)
    except Exception:
        page.screenshot(path=str(ARTIFACTS / screenshot))
        raise AssertionError(f"study not finished in the list:\n{serve.tail()}") from None


def sign_in(page, api, key, query: str = "") -> None:
    page.goto(api.base_url + "/" + query)
    page.fill("#apikey", key)
    page.keyboard.press("Enter")
    page.wait_for_selector("#app", state="visible")


def test_sign_in_submit_watch_open_and_download(browser, served, tmp_path):
    api, key, serve = served
    page, errors = new_page(browser)
    page.goto(api.base_url + "/")

    # a wrong key is refused next to the field (keyboard only: the key field has the focus, Tab
    # reaches the button); the right one signs in
    page.wait_for_function("() => document.activeElement && document.activeElement.id === 'apikey'")
    page.keyboard.type("fw_not-a-key")
    page.keyboard.press("Tab")
    assert page.evaluate("document.activeElement.textContent") == "Sign in"
    page.keyboard.press("Enter")
    page.wait_for_selector("#apikey-err:has-text('not valid')")
    page.fill("#apikey", key)
    page.keyboard.press("Enter")
    page.wait_for_selector("#app", state="visible")
    page.wait_for_selector("#f-vessel option[value='mega-jumbo']", state="attached")
    assert page.evaluate("sessionStorage.getItem('fairway.apiKey')") == key

    # the solver's input check answers 422 on canal.width_m: shown next to that field
    page.select_option("#f-vessel", "mega-jumbo")
    page.fill("#f-width", "40")
    page.click("#submit-study")
    page.wait_for_selector("#err-canal\\.width_m:not(:empty)")
    assert "beam" in page.text_content("#err-canal\\.width_m")
    assert page.get_attribute("#f-width", "aria-invalid") == "true"
    assert page.evaluate("document.activeElement.id") == "f-width"
    page.screenshot(path=str(ARTIFACTS / "dashboard-validation.png"))
    # a list entry's error names the entry
    page.fill("#f-width", "600")
    page.fill("#f-offsets", "0, abc")
    page.click("#submit-study")
    page.wait_for_selector("#err-offsets_m:not(:empty)")
    assert page.text_content("#err-offsets_m").startswith("offset 2: "), page.text_content("#err-offsets_m")

    # a good study: MEGA JUMBO, coarse mesh, two offsets
    page.fill("#f-width", "600")
    page.fill("#f-depth", "19.65")
    page.fill("#f-offsets", "0, 150")
    page.fill("#f-ukc", "1.0")
    page.select_option("#f-mesh", "coarse")
    page.click("#submit-study")
    page.wait_for_selector("#submit-status:has-text('Submitted')")
    assert page.text_content("#err-canal\\.width_m") == ""
    row = page.locator("#studies tbody tr").first
    t0 = time.monotonic()
    wait_for_success(page, serve, 180_000, "dashboard-timeout.png")
    print(f"study finished {time.monotonic() - t0:.1f} s after submission")
    assert row.locator("progress").get_attribute("value") == "2"
    assert page.is_hidden("#banner")  # healthy, worker running

    # the result page: the allowable-speed figure (an SVG fetched with the key, shown from a blob URL)
    row.locator("button").click()
    page.wait_for_selector("#result-view", state="visible")
    img = page.wait_for_selector("#plot-allowable-speed img", timeout=60_000)
    page.wait_for_function("i => i.complete && i.naturalWidth > 0", arg=img)
    src = img.get_attribute("src")
    assert src.startswith("blob:")
    svg = page.evaluate("async u => { const r = await fetch(u); return "
                        "[r.headers.get('content-type'), await r.text()]; }", src)
    assert svg[0] == "image/svg+xml" and "<svg" in svg[1]
    assert page.locator("#offsets-table tbody tr").count() == 2
    assert page.locator("#offsets-table thead th").first.text_content() == "offset [m]"
    figures = ["sinkage-speed", "sinkage-offset", "side-force"]
    if has_route(api, "/v1/squat-studies/{job_id}/plots/pressure.svg"):
        figures.append("pressure")
    for name in figures:
        page.wait_for_selector(f"#plot-{name} img", timeout=60_000)
    page.wait_for_function("() => [...document.querySelectorAll('figure.plot img')].every(i => "
                           "i.complete && i.naturalWidth > 0)")
    page.screenshot(path=str(ARTIFACTS / "dashboard-result.png"), full_page=True)

    # redraw the offset figures at another speed; a speed beyond the model's limit is refused on the field
    page.fill("#f-speed", "12")
    page.click("#speed-form button[type=submit]")
    page.wait_for_selector("#err-speed:not(:empty)")
    assert "depth Froude" in page.text_content("#err-speed")
    page.wait_for_selector("#plot-side-force .plot-box[aria-busy='false'] .field-error")
    page.fill("#f-speed", "4")
    page.select_option("#f-quantity", "deepest")
    page.click("#speed-form button[type=submit]")
    page.wait_for_selector("#plot-side-force img")
    assert page.text_content("#err-speed") == ""

    # CSV download (fetched with the key, saved from a blob)
    with page.expect_download() as dl:
        page.click("#dl-csv")
    path = dl.value.path()
    rows = list(csv.DictReader(io.StringIO(Path(path).read_text())))
    assert [float(r["offset_m"]) for r in rows] == [0.0, 150.0]
    assert all(float(r["allowable_speed_m_s"]) > 0 for r in rows)
    assert dl.value.suggested_filename.endswith(".csv")

    # keyboard: back to the list with the button, focus lands on the list heading
    page.focus("#back")
    page.keyboard.press("Enter")
    page.wait_for_selector("#list-view", state="visible")
    assert errors == [], errors


def test_a_study_waiting_with_no_worker_is_reported(browser, tmp_path, hull_data_dir):
    """``--workers 0``: the API alone. No worker heartbeat: ``/healthz`` says degraded and the banner
    says no worker runs, whatever waits; so does a failing ``/healthz``."""
    with serve_embedded(tmp_path, hull_data_dir, workers=0) as (api, key, serve):
        api.keys["org"] = key
        body = {"vessel": "mega-jumbo", "canal": {"width_m": 600, "depth_m": 19.65}, "offsets_m": [0.0],
                "gm_m": 5.0, "mesh": "coarse"}
        api.submit_squat("org", body)
        import httpx

        from tests.service.test_campaign_api import campaign

        r = httpx.post(api.base_url + "/v1/seakeeping-campaigns", json=campaign(), headers={"X-API-Key": key},
                       timeout=60)
        assert r.status_code == 202, r.text
        page, _ = new_page(browser, height=700)
        sign_in(page, api, key, "?queued_warn_s=2")
        page.wait_for_selector("#studies tbody tr[data-status='queued']")
        page.wait_for_selector("#campaigns tbody tr[data-status='queued']")
        assert httpx.get(api.base_url + "/healthz", timeout=30).json()["status"] == "degraded"
        page.wait_for_selector("#banner:has-text('No worker is running')", timeout=20_000)
        page.screenshot(path=str(ARTIFACTS / "dashboard-no-worker.png"))
        page.click("#campaigns tbody tr button")  # the campaign's page says it waits
        page.wait_for_selector("#camp-progress-text:has-text('0 of 4 realisations done (0 %), waiting for a worker')")
        assert page.is_visible("#camp-cancel") and page.is_hidden("#camp-body")
        assert "No worker is running" in page.text_content("#banner")
        page.click("#camp-cancel")  # a queued campaign cancelled from its page
        page.wait_for_selector("#camp-summary:has-text('Status: cancelled')")
        assert page.is_hidden("#camp-cancel")
        page.click("#cback")
        page.wait_for_selector("#campaigns tbody tr[data-status='cancelled']")
        # /healthz failing (simulated in the browser: the real broker is up) is said as such
        problem = {"type": "/problems/unhealthy", "title": "Service unhealthy", "status": 503,
                   "detail": "not answering: broker", "instance": "/healthz"}
        page.route("**/healthz", lambda route: route.fulfill(
            status=503, content_type="application/problem+json", body=json.dumps(problem)))
        page.wait_for_selector("#banner:has-text('unhealthy')", timeout=10_000)
        assert "not answering: broker" in page.text_content("#banner")


#: the tiny campaign of the service tests, entered in the form: 2 cells x 1 realisation of 46 s
#: (600 panels, no radiation or diffraction, dt 0.1 s): seconds on the test worker
TINY_CAMPAIGN = {"#c-name": "dashboard test", "#c-speed": "6", "#c-kg": "2.24", "#c-seas": "0.5 2.5; 1 2.5",
                 "#c-headings": "90", "#c-real": "1", "#c-duration": "46", "#c-seed": "7", "#c-dt": "0.1",
                 "#c-hull-panels": "600", "#c-roll": "30", "#c-zr": "", "#c-vm": "", "#c-pcap": "0.5"}


def has_route(api, path: str) -> bool:
    import httpx

    return path in httpx.get(api.base_url + "/openapi.json", timeout=30).json()["paths"]


def test_campaign_submit_watch_progress_open_matrices_and_download(browser, served, tmp_path):
    api, key, serve = served
    page, errors = new_page(browser)
    sign_in(page, api, key)
    page.wait_for_selector("#c-vessel option[value='fishing-24']", state="attached")
    assert page.input_value("#c-vessel") == "fishing-24"
    assert page.is_hidden("#campaign-form")  # folded until asked for (keyboard: the summary opens it)
    page.focus("#campaign-form-box summary")
    page.keyboard.press("Enter")
    page.wait_for_selector("#campaign-form", state="visible")

    # a breaking sea state is refused by the library: the rule under the sea states, naming which one
    page.fill("#c-seas", "1 4; 9 5")
    page.click("#submit-campaign")
    page.wait_for_selector("#cerr-sea_states:not(:empty)")
    assert page.text_content("#cerr-sea_states").startswith("sea state 2, hs_m: ")
    assert page.get_attribute("#c-seas", "aria-invalid") == "true"
    assert page.evaluate("document.activeElement.id") == "c-seas"
    # no criterion at all: the rule under the criteria
    for sel in ("#c-roll", "#c-zr", "#c-vm", "#c-pcap", "#c-pfail"):
        page.fill(sel, "")
    page.fill("#c-seas", "1 4")
    page.click("#submit-campaign")
    page.wait_for_selector("#cerr-criteria:not(:empty)")
    assert page.text_content("#cerr-sea_states") == "" and page.get_attribute("#c-seas", "aria-invalid") is None
    page.screenshot(path=str(ARTIFACTS / "campaign-validation.png"), full_page=True)

    # a definition file: not JSON, then the library's rule with the file's own field name
    from tests.service.test_campaign_api import campaign

    page.set_input_files("#c-file", {"name": "c.json", "mimeType": "application/json", "buffer": b"{nope"})
    page.click("#submit-campaign-file")
    page.wait_for_selector("#cerr-file:has-text('c.json is not JSON')")
    bad = json.dumps(campaign(options={"hull_panels": 600, "colour": "red"})).encode()
    page.set_input_files("#c-file", {"name": "c.json", "mimeType": "application/json", "buffer": bad})
    page.click("#submit-campaign-file")
    page.wait_for_selector("#cerr-file:has-text('options.colour: unknown key')")
    assert page.get_attribute("#c-file", "aria-invalid") == "true"

    for sel, value in TINY_CAMPAIGN.items():
        page.fill(sel, value)
    page.uncheck("#c-hydro")
    page.click("#submit-campaign")
    page.wait_for_selector("#csubmit-status:has-text('Submitted')")
    assert page.text_content("#cform-err") == "" and page.text_content("#cerr-criteria") == ""
    row = page.locator("#campaigns tbody tr").first
    row.wait_for()
    row.locator("button").focus()
    page.wait_for_timeout(2500)  # a redraw of the list (every 2 s) keeps the focus on the row's button
    assert page.evaluate("document.activeElement.closest('tr') && document.activeElement.closest('tr').dataset.id") \
        == row.get_attribute("data-id")
    assert row.locator("td").nth(1).text_content() == "dashboard test"
    assert row.locator("td").nth(3).text_content() == "2"

    # open it at once (keyboard) and watch its progress bar reach the end
    t0 = time.monotonic()
    row.locator("button").focus()
    page.keyboard.press("Enter")
    page.wait_for_selector("#campaign-view", state="visible")
    page.wait_for_function("() => document.activeElement && document.activeElement.id === 'camp-h'")
    assert page.get_attribute("#camp-progress", "max") == "2"
    try:
        page.wait_for_selector("#camp-body", state="visible", timeout=180_000)
    except Exception:
        page.screenshot(path=str(ARTIFACTS / "campaign-timeout.png"))
        raise AssertionError(f"campaign not finished:\n{serve.tail()}") from None
    print(f"campaign finished {time.monotonic() - t0:.1f} s after submission")
    assert page.evaluate("[document.querySelector('#camp-progress').value, "
                         "document.querySelector('#camp-progress').max]") == [2, 2]
    assert "2 of 2 realisations done (100 %)" in page.text_content("#camp-progress-text")
    assert page.is_hidden("#camp-cancel")

    # the Table-1 matrix: one heading row, two sea-state columns, Z_re / phi_e / V_m or "cap" per cell
    matrix = page.locator("#matrix-0")
    assert matrix.locator("tbody tr").count() == 1
    assert matrix.locator("thead th").all_text_contents() == ["heading [deg]", "Hs 0.5 m, Tz 2.5 s", "Hs 1 m, Tz 2.5 s"]
    for cell in matrix.locator("tbody td").all():
        text = cell.text_content()
        assert re.fullmatch(r"(-|\d+\.\d\d) / (-|\d+\.\d) / (-|\d+\.\d)( \(fails a criterion\))?|cap \(capsized\)",
                            text), text
        assert cell.get_attribute("class") in ("pass", "fail", "cap")
    assert page.locator("#limits-table tbody tr").count() == 1
    assert page.locator("#polar-table tbody tr").count() == 2
    assert page.locator("#c-cell option").count() == 2

    # the figures: images once the plot routes exist, a placeholder otherwise
    if has_route(api, "/v1/seakeeping-campaigns/{job_id}/plots/table1.svg"):
        for fig in ("#cplot-table1", "#cplot-polar", "#cplot-time-history"):
            img = page.wait_for_selector(f"{fig} img", timeout=60_000)
            page.wait_for_function("i => i.complete && i.naturalWidth > 0", arg=img)
        # a cell with too few water-on-deck events has no Weibull fit: the API's reason in the frame
        page.wait_for_selector("#cplot-weibull img, #cplot-weibull .plot-missing", timeout=60_000)
        # the second cell from its button in the matrix (keyboard): its figures below, focus on their heading
        page.focus("#matrix-0 td[data-cell='1'] button")
        page.keyboard.press("Enter")
        page.wait_for_function("() => document.activeElement && document.activeElement.id === 'cell-h'")
        assert page.input_value("#c-cell") == "1"
        page.wait_for_selector("#cplot-time-history .plot-box[aria-busy='false'] img", timeout=60_000)
        page.select_option("#c-cell", "0")
        page.click("#cell-form button[type=submit]")
        page.wait_for_selector("#cplot-time-history .plot-box[aria-busy='false'] img", timeout=60_000)
    else:
        page.wait_for_selector("#cplot-table1 .plot-missing")
    page.screenshot(path=str(ARTIFACTS / "campaign-result.png"), full_page=True)

    # CSV of the cells and of the limits, and the JSON (fetched with the key, saved from a blob)
    with page.expect_download() as dl:
        page.click("#dl-cells-csv")
    rows = list(csv.DictReader(io.StringIO(Path(dl.value.path()).read_text())))
    assert [(float(r["hs_m"]), float(r["heading_deg"])) for r in rows] == [(0.5, 90.0), (1.0, 90.0)]
    assert dl.value.suggested_filename.endswith("-cells.csv")
    with page.expect_download() as dl:
        page.click("#dl-limits-csv")
    lim = list(csv.DictReader(io.StringIO(Path(dl.value.path()).read_text())))
    assert len(lim) == 1 and lim[0]["status"] in ("interpolated", "extrapolated", "bounded_above", "bounded_below")
    with page.expect_download() as dl:
        page.click("#dl-camp-json")
    body = json.loads(Path(dl.value.path()).read_text())
    assert body["status"] == "succeeded" and len(body["cells"]) == 2

    page.focus("#cback")
    page.keyboard.press("Enter")
    page.wait_for_selector("#list-view", state="visible")
    assert page.locator("#campaigns tbody tr[data-status='succeeded'] progress").first.get_attribute("value") == "2"
    assert errors == [], errors


@pytest.mark.timeout(600)
def test_free_surface_study_from_the_form_to_its_elevation_figure(browser, served, tmp_path):
    """Choose the free-surface method: its grid fields appear, a grid out of bounds is refused next
    to its field; a small study (24.6 m fishing vessel, 30 m x 3.5 m canal, two offsets, the
    smallest grid) runs; its page names the method, the critical speed and the feedback
    iterations and shows the elevation figure instead of the double body's."""
    api, key, serve = served
    page, errors = new_page(browser)
    sign_in(page, api, key)
    page.wait_for_selector("#f-vessel option[value='fishing-24']", state="attached")
    assert page.is_hidden("#fs-grid")
    page.select_option("#f-method", "free_surface")
    page.wait_for_selector("#fs-grid", state="visible")
    page.select_option("#f-vessel", "fishing-24")
    page.fill("#f-width", "30")
    page.fill("#f-depth", "3.5")
    page.fill("#f-offsets", "0, 5")
    page.fill("#f-ukc", "")
    page.fill("#f-gm", "")
    page.select_option("#f-mesh", "coarse")
    page.fill("#f-fs-lpp", "5")
    page.click("#submit-study")
    page.wait_for_selector("#err-free_surface\\.cells_per_lpp:not(:empty)")
    assert page.get_attribute("#f-fs-lpp", "aria-invalid") == "true"
    page.fill("#f-fs-lpp", "40")
    page.fill("#f-fs-beam", "6")
    page.fill("#f-fs-trunc", "3")
    page.click("#submit-study")
    page.wait_for_selector("#submit-status:has-text('Submitted')")
    wait_for_success(page, serve, 420_000, "dashboard-free-surface-timeout.png")
    page.locator("#studies tbody tr").first.locator("button").click()
    page.wait_for_selector("#result-view", state="visible")
    page.wait_for_selector("#result-summary:has-text('Status')")  # filled once the study is fetched
    summary = page.text_content("#result-summary")
    assert "free surface" in summary and "Critical (Schijf) speed" in summary and "iterations" in summary
    assert "feedback iterations" in page.text_content("#offsets-table thead")
    img = page.wait_for_selector("#plot-free-surface img", timeout=60_000)
    page.wait_for_function("i => i.complete && i.naturalWidth > 0", arg=img)
    assert page.is_hidden("#double-body-figures") and page.is_visible("#free-surface-figures")
    page.select_option("#f-fs-offset", "5")
    page.click("#free-surface-form button[type=submit]")
    page.wait_for_function("() => { const i = document.querySelector('#plot-free-surface img'); "
                           "return i && i.complete && i.naturalWidth > 0; }")
    page.screenshot(path=str(ARTIFACTS / "dashboard-free-surface.png"), full_page=True)
    assert errors == [], errors


@pytest.mark.timeout(600)
def test_lifting_study_from_the_form_to_its_drift_columns(browser, served, tmp_path):
    """Choose the lifting method: the drift field appears (and hides again with another method), a
    drift beyond 12 deg is refused next to it; a small study (the DTC in the seed canal, coarse,
    two offsets, 5 deg) runs; its page names the drift and shows Y', N', the cross-flow and total
    columns, the U^2 figures and no pressure figure (a lifting study stores none)."""
    api, key, serve = served
    page, errors = new_page(browser)
    sign_in(page, api, key)
    page.wait_for_selector("#f-vessel option[value='dtc']", state="attached")
    assert page.is_hidden("#drift-field")
    page.select_option("#f-method", "lifting")
    page.wait_for_selector("#drift-field", state="visible")
    assert page.is_hidden("#fs-grid")
    page.select_option("#f-method", "free_surface")
    assert page.is_hidden("#drift-field")
    page.select_option("#f-method", "lifting")
    page.select_option("#f-vessel", "dtc")
    page.fill("#f-offsets", "0, 150")
    page.select_option("#f-mesh", "coarse")
    page.fill("#f-drift", "15")
    page.click("#submit-study")
    page.wait_for_selector("#err-drift_deg:not(:empty)")
    assert page.get_attribute("#f-drift", "aria-invalid") == "true"
    page.fill("#f-drift", "5")
    page.click("#submit-study")
    page.wait_for_selector("#submit-status:has-text('Submitted')")
    wait_for_success(page, serve, 420_000, "dashboard-lifting-timeout.png")
    page.locator("#studies tbody tr").first.locator("button").click()
    page.wait_for_selector("#result-view", state="visible")
    page.wait_for_selector("#result-summary:has-text('Status')")  # filled once the study is fetched
    assert "lifting (Kutta wake) at a drift of 5 deg" in page.text_content("#result-summary")
    page.wait_for_selector("#offsets-table tbody tr")
    head = page.text_content("#offsets-table thead")
    for h in ("drift [deg]", "Y' (+ port)", "N' (+ bow to port)", "cross-flow F2 [kN]", "cross-flow Y'",
              "total F2 [kN]", "total Y'", "total N'"):
        assert h in head, h
    assert "feedback iterations" not in head
    assert page.locator("#offsets-table tbody tr").count() == 2
    assert "Kutta wake" in page.text_content("#table-note")
    img = page.wait_for_selector("#plot-side-force img", timeout=60_000)
    page.wait_for_function("i => i.complete && i.naturalWidth > 0", arg=img)
    assert page.is_hidden("#pressure-figures") and page.is_hidden("#free-surface-figures")
    page.screenshot(path=str(ARTIFACTS / "dashboard-lifting.png"), full_page=True)
    assert errors == [], errors

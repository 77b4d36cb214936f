"""Fixtures of the browser tests: headless Chromium, and ``fairway serve`` on the embedded default
(``tests.browser.test_dashboard.serve_embedded``)."""
from __future__ import annotations

from pathlib import Path

import pytest

from tests.browser.test_dashboard import CHROMIUM, CHROMIUM_ARGS, serve_embedded
from tests.conftest import require


@pytest.fixture
def browser():
    require(Path(CHROMIUM).is_file(), f"Chromium not installed at {CHROMIUM} (apt-get install chromium)")
    try:
        from playwright.sync_api import sync_playwright
    except ImportError:
        require(False, "the playwright Python package is not installed (pip install -e '.[test]')")
    with sync_playwright() as pw:
        b = pw.chromium.launch(executable_path=CHROMIUM, args=CHROMIUM_ARGS, headless=True)
        try:
            yield b
        finally:
            b.close()


@pytest.fixture
def served(tmp_path, hull_data_dir):
    with serve_embedded(tmp_path, hull_data_dir, workers=1) as s:
        yield s

"""mypy is clean on the service: ``mypy`` from the repository root with ``[tool.mypy]`` of
pyproject.toml (app/ and workers/; solvers/ followed silently)."""
import importlib.util
import subprocess
import sys

import pytest

from tests.conftest import ROOT, require

pytestmark = pytest.mark.slow  # a cold check of the service takes 15-30 s


def test_mypy_is_clean(tmp_path):
    require(importlib.util.find_spec("mypy") is not None, "mypy not installed (the dev extra)")
    run = subprocess.run([sys.executable, "-m", "mypy", "--cache-dir", str(tmp_path / "mypy-cache")],
                         cwd=ROOT, capture_output=True, text=True, timeout=300)
    assert run.returncode == 0, run.stdout + run.stderr
    assert "Success: no issues found" in run.stdout

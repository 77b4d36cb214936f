"""Packaging: the library installs alone. Every third-party package solvers/ imports is a base
dependency, every solvers module imports with the service and plotting packages absent, and the
CLI names the missing extra instead of printing a traceback."""
import ast
import os
import re
import subprocess
import sys
import tomllib
from pathlib import Path

from app.cli import EXTRA_OF_MODULE

ROOT = Path(__file__).resolve().parents[1]
PYPROJECT = tomllib.loads((ROOT / "pyproject.toml").read_text())

# Packages of the optional extras (the CLI's list) and the service's own layers: solvers/ imports none.
BLOCKED = (*EXTRA_OF_MODULE, "app", "workers")

# A meta-path finder that makes the BLOCKED packages look uninstalled (ModuleNotFoundError, as
# on a base install), put first so an installed copy is never found.
_BLOCKER = """
import importlib.abc, sys
BLOCKED = set({blocked!r})
class Block(importlib.abc.MetaPathFinder):
    def find_spec(self, name, path=None, target=None):
        if name.partition(".")[0] in BLOCKED:
            raise ModuleNotFoundError(f"No module named {{name!r}}", name=name)
        return None
sys.meta_path.insert(0, Block())
"""


def _requirement_name(req: str) -> str:
    return re.match(r"[A-Za-z0-9_.-]+", req).group(0).lower().replace("_", "-")


def _run_blocked(code: str, blocked=BLOCKED, **env) -> subprocess.CompletedProcess:
    script = _BLOCKER.format(blocked=tuple(blocked)) + code
    return subprocess.run([sys.executable, "-c", script], cwd=ROOT, capture_output=True, text=True, timeout=300,
                          env={**os.environ, "PYTHONPATH": str(ROOT), **env})


def test_every_third_party_import_of_solvers_is_a_base_dependency():
    base = {_requirement_name(r) for r in PYPROJECT["project"]["dependencies"]}
    imported: dict[str, str] = {}
    for path in sorted((ROOT / "solvers").rglob("*.py")):
        for node in ast.walk(ast.parse(path.read_text())):
            names = ([a.name for a in node.names] if isinstance(node, ast.Import)
                     else [node.module] if isinstance(node, ast.ImportFrom) and node.level == 0 and node.module
                     else [])
            for name in names:
                top = name.partition(".")[0]
                if top not in sys.stdlib_module_names and top not in ("solvers", "__future__"):
                    imported.setdefault(top, str(path.relative_to(ROOT)))
    assert imported, "no third-party import found: the scan is broken"
    missing = {m: f for m, f in imported.items() if m.lower().replace("_", "-") not in base}
    assert not missing, f"imported by solvers/ but not a base dependency in pyproject.toml: {missing}"


def test_no_service_package_among_base_dependencies():
    base = {_requirement_name(r) for r in PYPROJECT["project"]["dependencies"]}
    extras = PYPROJECT["project"]["optional-dependencies"]
    service = {_requirement_name(r) for r in extras["service"]}
    assert {"fastapi", "celery", "sqlalchemy", "pydantic", "matplotlib"}.isdisjoint(base)
    assert {"fastapi", "celery", "sqlalchemy", "pydantic", "psycopg", "redis"} <= service
    assert "fairway[plots]" in extras["service"]  # the API serves figures
    assert "fairway[service,plots]" in extras["test"] and "fairway[test]" in extras["dev"]


def test_every_solvers_module_imports_without_the_service_packages():
    proc = _run_blocked(
        "import importlib, pkgutil, solvers\n"
        "names = [m.name for m in pkgutil.walk_packages(solvers.__path__, 'solvers.')]\n"
        "for name in names:\n"
        "    importlib.import_module(name)\n"
        "leaked = sorted(m for m in sys.modules if m.partition('.')[0] in BLOCKED)\n"
        "assert not leaked, leaked\n"
        "print(len(names))\n"
    )
    assert proc.returncode == 0, proc.stderr[-3000:]
    assert int(proc.stdout.split()[-1]) > 50  # the walk found the library, not an empty package


def test_the_blocker_blocks():
    """The check above can fail: the same finder stops an import of a blocked package."""
    proc = _run_blocked("import fastapi\n")
    assert proc.returncode != 0 and "ModuleNotFoundError" in proc.stderr


def test_cli_names_the_missing_extra(tmp_path):
    proc = _run_blocked(
        # were the extra there, serve would start and the subprocess timeout would end it
        "from app.cli import main\nsys.exit(main(['serve', '--port', '1']))\n",
        blocked=EXTRA_OF_MODULE, FAIRWAY_HOME=str(tmp_path),
    )
    assert proc.returncode == 2, proc.stderr[-3000:]
    assert "Traceback" not in proc.stderr
    assert "needs the 'service' extra" in proc.stderr and "pip install 'fairway[service]'" in proc.stderr

"""README: every doc listed, the catalogue's hull data said, no stale promises; its two set-up
command blocks (CI extracts the test command from them) unchanged."""
import json
import re
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
README = (ROOT / "README.md").read_text()


def test_every_doc_is_listed():
    docs = sorted(p.relative_to(ROOT / "docs").as_posix() for p in (ROOT / "docs").rglob("*.md"))
    assert docs
    for d in docs:
        name = d.split("/")[-1] if d.startswith("validation/") else d
        assert f"`docs/{d}`" in README or (d.startswith("validation/") and f"`{name}`" in README), d


def test_catalogue_vessels_and_their_hull_data():
    from solvers.hull.vessel import CATALOGUE_DIR

    for f in sorted(CATALOGUE_DIR.glob("*.json")):
        d = json.loads(f.read_text())
        mesh = (d.get("hull") or {}).get("mesh")
        row = next((ln for ln in README.splitlines() if ln.startswith(f"| `{f.stem}` |")), None)
        assert row is not None, f.stem
        if isinstance(mesh, str):
            assert f"`{mesh}`" in row and row.rstrip().endswith("| yes |"), row
        else:
            assert row.rstrip().endswith("| no |"), row


def test_home_and_no_stale_promises():
    assert "in progress" not in README
    assert "`FAIRWAY_HOME` (default `~/.fairway`)" in README
    assert "same `FAIRWAY_HOME`" in README


def test_set_up_command_blocks_unchanged():
    blocks = dict(re.findall(r"<!-- (serve-command|test-command) -->\n```sh\n(.*?)\n```\n<!-- /\1 -->", README, re.S))
    assert blocks == {
        "serve-command": "python3 -m venv .venv && .venv/bin/pip install -e '.[service]' && .venv/bin/fairway serve",
        "test-command": "python3 -m venv .venv && .venv/bin/pip install -c constraints.txt -e '.[dev]' && "
                        ".venv/bin/fairway warm && .venv/bin/python -m pytest",
    }


def test_constraints_pin_every_package_the_extras_name():
    """constraints.txt (used by the test command and the Dockerfile) pins each direct dependency of
    every extra to one version: a dependency added to pyproject.toml without regenerating it fails."""
    import tomllib

    pins = {}
    for line in (ROOT / "constraints.txt").read_text().splitlines():
        if line and not line.startswith("#"):
            name, sep, version = line.partition("==")
            assert sep and version, line
            pins[re.sub(r"[-_.]+", "-", name).lower()] = version
    project = tomllib.loads((ROOT / "pyproject.toml").read_text())["project"]
    reqs = project["dependencies"] + [r for extra in project["optional-dependencies"].values() for r in extra]
    for req in reqs:
        name = re.sub(r"[-_.]+", "-", re.match(r"[A-Za-z0-9_.-]+", req).group(0)).lower()
        if name != "fairway":
            assert name in pins, f"{req} is not pinned in constraints.txt"
    assert "-c constraints.txt" in (ROOT / "Dockerfile").read_text()

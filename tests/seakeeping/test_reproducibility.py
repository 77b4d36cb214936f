"""Bit-for-bit reproducibility of model builds (issue 6: "a rerun reproduces it
bit for bit"), and nothing but JSON on stdout with ``--json``.

The radiation fit used ``scipy.linalg.logm``, whose randomised norm estimates
draw from NumPy's global random state: two builds of one model differed in
the last bits of ``radiation.a`` and a record near a capsize could change its
outcome. Coarse meshes and short records keep this file to well under a minute.
"""
import json
import math
import os
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from solvers.seakeeping.hydrodb import publish_npz
from solvers.seakeeping.model import build_model
from solvers.seakeeping.radiation import era_fit, fit_radiation

pytestmark = pytest.mark.slow

ROOT = Path(__file__).resolve().parents[2]
BUILD = {"kg_m": 2.24, "speed_m_s": 3.0, "hull_panels": 600, "wetted_panels": 200, "headings_rad": [math.pi / 2]}
SEA = {"hs_m": 3.0, "tz_s": 6.0, "heading_rad": math.pi / 2, "duration_s": 90.0, "seed": 7, "dt_s": 0.1}

FINGERPRINT = """
import hashlib, json, sys
import numpy as np
from solvers.seakeeping.model import build_model
from solvers.seakeeping.run import run_realisation

def fingerprint(model, sea):
    h = {}
    for name in ("a", "b", "c"):
        data = np.ascontiguousarray(getattr(model.radiation, name)).tobytes()
        h["radiation_" + name] = hashlib.sha256(data).hexdigest()
    result, _ = run_realisation(model, **sea)
    for name in ("t_s", "motions", "relative_deck_m", "deck_water_m3", "wave_elevation_m"):
        h[name] = hashlib.sha256(np.ascontiguousarray(getattr(result, name)).tobytes()).hexdigest()
    return h

if __name__ == "__main__":
    build, sea, cache_dir, seed = json.loads(sys.argv[1])
    np.random.seed(seed)
    print(json.dumps(fingerprint(build_model("fishing-24", cache_dir=cache_dir, **build), sea)))
"""
_ns: dict = {}
exec(compile(FINGERPRINT, "fingerprint", "exec"), _ns)
fingerprint = _ns["fingerprint"]


def _in_subprocess(cache_dir, seed, threads="2"):
    p = subprocess.run([sys.executable, "-c", FINGERPRINT, json.dumps([BUILD, SEA, str(cache_dir), seed])],
                       capture_output=True, text=True, timeout=300, cwd=ROOT,
                       env={**os.environ, "OMP_NUM_THREADS": threads, "OPENBLAS_NUM_THREADS": threads})
    assert p.returncode == 0, p.stderr
    return json.loads(p.stdout)


def test_builds_are_bit_identical_in_one_process_and_in_another(tmp_path):
    cache = tmp_path / "hydrodb"
    # whatever the caller did with NumPy's global random state, the model is the same
    np.random.seed(1)
    first = build_model("fishing-24", cache_dir=cache, **BUILD)  # solves and fits, publishes both files
    np.random.seed(2)
    second = build_model("fishing-24", cache_dir=cache, **BUILD)  # loads them
    assert sorted(p.name.split("-")[0] for p in cache.iterdir()) == ["hydrodb", "radiation"]
    for name in ("a", "b", "c"):
        assert np.array_equal(getattr(first.radiation, name), getattr(second.radiation, name)), name
    for name in ("added_mass", "damping", "added_mass_inf", "diffraction"):
        assert np.array_equal(getattr(first.hydrodb, name), getattr(second.hydrodb, name)), name
    # the fit alone, again, under another random state: the cache is not hiding a non-deterministic fit
    np.random.seed(9)
    db = first.hydrodb
    again = fit_radiation(db.omega_rad_s, db.added_mass, db.damping, db.added_mass_inf, length_scale_m=4.0)
    refit = fit_radiation(db.omega_rad_s, db.added_mass, db.damping, db.added_mass_inf, length_scale_m=4.0)
    assert np.array_equal(again.a, refit.a) and np.array_equal(again.c, refit.c)
    here = fingerprint(first, SEA)
    assert fingerprint(second, SEA) == here
    # another process on the same cache (a campaign worker), other thread count and random state
    assert _in_subprocess(cache, seed=3, threads="1") == here


def test_the_fit_neither_uses_nor_depends_on_the_global_random_state():
    """The root cause: ``scipy.linalg.logm`` drew its norm estimates from
    NumPy's global random state (at order >= 4), so the fit's last bits
    depended on what else the process had drawn."""
    t = np.arange(0.0, 40.0, 0.05)
    poles = [(1.0, 0.3, 0.8, 0.1), (0.5, 0.6, 1.7, 0.9), (0.3, 0.2, 2.9, -0.4), (0.2, 1.0, 4.1, 0.3)]
    kernel = sum(a * np.exp(-z * t) * np.cos(w * t + ph) for a, z, w, ph in poles)
    fits = []
    for seed in (0, 1):
        np.random.seed(seed)
        before = np.random.get_state()
        fits.append(era_fit(t, kernel, 8))
        after = np.random.get_state()
        assert np.array_equal(before[1], after[1]) and before[2:] == after[2:]
    assert np.array_equal(fits[0].a, fits[1].a)
    # and it is still the kernel: K(t) = C exp(A t) B
    assert np.max(np.abs(fits[0].kernel(t[::40]) - kernel[::40])) < 1e-6 * np.max(np.abs(kernel))


def test_the_first_writer_wins_and_a_bad_file_is_replaced(tmp_path):
    path = tmp_path / "x.npz"

    def ok(p):
        try:
            with np.load(p) as d:
                return "x" in d
        except Exception:
            return False

    publish_npz(path, {"x": np.array([1.0])}, ok)
    publish_npz(path, {"x": np.array([2.0])}, ok)  # a second writer of the same key keeps the first file
    with np.load(path) as d:
        assert d["x"].tolist() == [1.0]
    path.write_bytes(b"half a file")
    publish_npz(path, {"x": np.array([3.0])}, ok)
    with np.load(path) as d:
        assert d["x"].tolist() == [3.0]
    assert [p.name for p in tmp_path.iterdir()] == ["x.npz"]  # no temporary files left


def test_seakeeping_run_json_is_the_only_thing_on_stdout(tmp_path):
    """A fresh cache: Capytaine solves the database in the CLI's process and its
    warnings (the coarse mesh) go to stderr, not into the JSON."""
    p = subprocess.run([sys.executable, "-m", "app.cli", "seakeeping", "run", "--vessel", "fishing-24", "--kg-m",
                        "2.24", "--hs-m", "2", "--tz-s", "6", "--heading-deg", "90", "--duration-s", "81",
                        "--seed", "1", "--hull-panels", "600", "--wetted-panels", "200", "--dt-s", "0.1", "--json"],
                       capture_output=True, text=True, timeout=300, cwd=ROOT,
                       env={**os.environ, "FAIRWAY_HOME": str(tmp_path), "OMP_NUM_THREADS": "1"})
    assert p.returncode == 0, p.stderr
    assert list((tmp_path / "cache" / "hydrodb").glob("hydrodb-*.npz"))  # it did solve here
    out = json.loads(p.stdout)
    assert out["seed"] == 1 and "roll_m0_rad2" in out
    assert "Mesh resolution" in p.stderr  # Capytaine's warning is shown, on stderr


def test_campaign_on_two_workers_solving_at_once_is_json_and_bit_for_bit(tmp_path):
    """Two workers build the same model at the same moment on an empty cache;
    stdout is one JSON object and each record is what this process computes
    again from the cache, bit for bit."""
    from solvers.seakeeping.campaign import load_campaign, run_campaign_realisation

    tiny = {"vessel": "fishing-24", "speed_kn": 6, "loadings_kg_m": [2.24], "sea_states": [{"hs_m": 2.0, "tz_s": 5.0}],
            "headings_deg": [90], "realisations_per_cell": 2, "duration_s": 71, "seed": 3,
            "options": {"hydrodynamics": True, "hull_panels": 600, "wetted_panels": 200, "dt_s": 0.1},
            "criteria": {"roll_limit_deg": 30}}
    f = tmp_path / "tiny.json"
    f.write_text(json.dumps(tiny))
    home = tmp_path / "home"
    p = subprocess.run([sys.executable, "-m", "app.cli", "campaign", "run", str(f), "--workers", "2", "--json",
                        "--out", str(tmp_path / "out")], capture_output=True, text=True, timeout=300, cwd=ROOT,
                       env={**os.environ, "FAIRWAY_HOME": str(home), "OMP_NUM_THREADS": "1"})
    assert p.returncode == 0, p.stderr
    out = json.loads(p.stdout)
    assert out["cells"][0]["n_realisations"] == 2
    records = [json.loads(x) for x in (tmp_path / "out" / "records.jsonl").read_text().splitlines()]
    c = load_campaign(tiny)
    volatile = {"wall_s", "realtime_factor"}
    for rec in records:
        again = run_campaign_realisation(c, 0, rec["realisation_index"], cache_dir=home / "cache" / "hydrodb")
        assert {k: v for k, v in again.items() if k not in volatile} == {k: v for k, v in rec.items()
                                                                          if k not in volatile}
    assert len(list((home / "cache" / "hydrodb").iterdir())) == 2  # one database, one fit: no temporaries

"""Cold start (issue 18 item 1): after ``fairway warm``, a fresh process runs the seed squat study the
way a worker does (the API's canal, float offsets, allowable speeds, panels) without compiling a
single numba kernel: everything comes from the on-disk cache."""
from __future__ import annotations

import json
import subprocess
import sys

import pytest

from tests.conftest import ROOT

pytestmark = [pytest.mark.slow,
              pytest.mark.timeout(1200)]  # the first run on a fresh checkout compiles (minutes on 2 busy cores)

COUNT_COMPILATIONS = r"""
import json, sys, time
import numba.core.compiler as compiler

compiled = []
real = compiler.compile_extra


def counting(typingctx, targetctx, func, *args, **kwargs):
    compiled.append(f"{func.__module__}.{func.__qualname__}")
    return real(typingctx, targetctx, func, *args, **kwargs)


compiler.compile_extra = counting
import numba.core.dispatcher as dispatcher  # the dispatcher calls compiler.compile_extra by attribute
from app.schemas.squat import SquatStudyRequest
from solvers.squat.study import run_squat_study

body = SquatStudyRequest.model_validate({"vessel": "mega-jumbo", "canal": {"width_m": 600, "depth_m": 19.65},
                                         "offsets_m": [0, 75, 150, 225], "gm_m": 5.0,
                                         "required_ukc_m": 2.0, "mesh": "coarse"})
t = time.perf_counter()
run_squat_study("mega-jumbo", body.canal.for_solver(), [float(y) for y in body.offsets_m], gm_m=body.gm_m,
                required_ukc_m=body.required_ukc_m, mesh=body.mesh, include_panels=True)
print(json.dumps({"compiled": compiled, "study_s": time.perf_counter() - t}))
"""


def run(*args: str, timeout_s: float) -> subprocess.CompletedProcess:
    return subprocess.run([sys.executable, *args], cwd=ROOT, capture_output=True, text=True, timeout=timeout_s,
                          env={**__import__("os").environ, "OMP_NUM_THREADS": "1"})


def test_after_fairway_warm_the_seed_study_compiles_nothing():
    warm = run("-c", "import sys; from app.cli import main; sys.exit(main(sys.argv[1:]))",
               "warm", "--only", "squat", "--jobs", "2", timeout_s=1100)
    assert warm.returncode == 0, warm.stderr[-3000:]
    assert "squat: warm in" in warm.stderr, warm.stderr
    out = run("-c", COUNT_COMPILATIONS, timeout_s=300)
    assert out.returncode == 0, out.stderr[-3000:]
    got = json.loads(out.stdout.strip().splitlines()[-1])
    print(f"warm: {warm.stderr.strip().splitlines()[-1]}; seed study afterwards {got['study_s']:.2f} s")
    assert got["compiled"] == [], got["compiled"]
    from solvers.warmup import is_warm

    assert is_warm("squat")  # recorded: the next worker start skips the warm-up


def test_an_edit_of_a_solver_source_makes_the_cache_cold(tmp_path, monkeypatch):
    from solvers import warmup

    monkeypatch.setenv("NUMBA_CACHE_DIR", str(tmp_path))
    assert not warmup.is_warm("squat")
    warmup._marker("squat").write_text(warmup.source_digest())
    assert warmup.is_warm("squat")
    monkeypatch.setattr(warmup, "source_digest", lambda: "an edited source")
    assert not warmup.is_warm("squat")


def test_the_counter_sees_a_compilation():
    """The check above can fail: a fresh kernel compiled in the same harness is counted."""
    probe = COUNT_COMPILATIONS.split("import numba.core.dispatcher")[0] + (
        "import numba\n"
        "f = numba.njit(lambda x: x + 1)\n"
        "f(1.5)\n"
        "print(json.dumps({'compiled': compiled}))\n")
    out = run("-c", probe, timeout_s=120)
    assert out.returncode == 0, out.stderr[-3000:]
    assert len(json.loads(out.stdout.strip().splitlines()[-1])["compiled"]) >= 1


def test_warm_refuses_unknown_groups():
    from solvers.warmup import warm

    with pytest.raises(ValueError, match="groups"):
        warm(["squat", "nonsense"])


def test_the_seakeeping_group_campaign_is_one_the_library_accepts():
    """The seakeeping group warms with a campaign the library takes (its 30 s realisation was refused:
    the 20 s ramp needs ten wave periods more), so fairway warm with the hull data does not fail."""
    from solvers.seakeeping.campaign import load_campaign
    from solvers.warmup import SEAKEEPING_CAMPAIGN

    c = load_campaign(SEAKEEPING_CAMPAIGN)
    assert len(c.cells) == 1


def test_an_input_error_crosses_a_process_pool():
    """fairway warm runs its pieces in a process pool: an InputError raised there reaches the parent
    with its field and rule (it broke the pool: its two-argument constructor was not picklable)."""
    import pickle

    from solvers.errors import InputError, LimitError

    for exc in (InputError("duration_s", "too short"), LimitError("options.hull_panels", "at most 4000")):
        back = pickle.loads(pickle.dumps(exc))
        assert type(back) is type(exc) and (back.field, back.rule) == (exc.field, exc.rule)

"""Warm-up: compile the numba kernels (``cache=True``: written to the on-disk cache) before real work.

A fresh install compiles every kernel on first use: the seed squat study took
127 s instead of 0.4 s, a campaign's first realisations minutes. Each kernel
compiles once per signature; the cache (``__pycache__`` next to the source, or
``NUMBA_CACHE_DIR``) then serves every later process in a fraction of a second.

:func:`warm` runs small problems that call the same kernels with the same
signatures as real work, in ``jobs`` processes at once (numba compiles one
function at a time per process, so two cores need two processes):

``squat``     the seed study's kernels (MEGA JUMBO, coarse mesh, rectangular
              canal): own block and walls + gradient stencils compiled side by
              side, then the whole seed study (from the cache) as the check.
``panelled``  a study in a trapezoidal section (panelled canal solver).
``seakeeping`` one short realisation of a tiny campaign (fishing-24: needs the
              hull files, ``FAIRWAY_HULL_DATA``; skipped without them).

A warmed group is recorded next to the cache with a digest of the solver
sources (:func:`is_warm`), so that ``fairway worker`` skips what is warm already.
"""
from __future__ import annotations

import contextlib
import ctypes
import hashlib
import os
import signal
import time
from collections.abc import Callable
from concurrent.futures import ProcessPoolExecutor
from multiprocessing import get_context
from pathlib import Path

from .errors import InputError

#: The seed study: MEGA JUMBO in the 600 m x 19.65 m canal (docs/service.md), coarse mesh (the docs' seed study).
SEED_VESSEL = "mega-jumbo"
SEED_CANAL = {"width_m": 600.0, "depth_m": 19.65}
SEED_OFFSETS_M = (0.0, 75.0, 150.0, 225.0)
SEED_MESH = "coarse"
#: A trapezoidal canal section for the panelled solver (water frame: z = 0 at the surface), m.
TRAPEZOID_Y_Z_M = ((-300.0, 0.0), (-150.0, -19.65), (150.0, -19.65), (300.0, 0.0))

GROUPS = ("squat", "panelled", "seakeeping")
#: The seakeeping group's campaign: one realisation of 46 s (the 20 s ramp and ten 2.5 s wave periods).
SEAKEEPING_CAMPAIGN = {"name": "warm-up", "vessel": "fishing-24", "speed_kn": 6, "loadings_kg_m": [2.24],
                       "sea_states": [{"hs_m": 1.0, "tz_s": 2.5}], "headings_deg": [90],
                       "realisations_per_cell": 1, "duration_s": 46, "seed": 1,
                       "options": {"dt_s": 0.1, "hull_panels": 600, "hydrodynamics": False},
                       "criteria": {"roll_limit_deg": 30, "capsize_probability_limit": 0.5}}


def _seed_solver():
    from .hull.panelling import MESH_DENSITIES, panel_wetted_hull  # noqa: PLC0415 the CLI's parser imports warmup: each piece loads its own solver
    from .squat.double_body import DoubleBodySolver  # noqa: PLC0415 the CLI's parser imports warmup: each piece loads its own solver
    from .squat.study import prepare  # noqa: PLC0415 the CLI's parser imports warmup: each piece loads its own solver

    v, canal, _offsets, _ship, _speed = prepare(SEED_VESSEL, dict(SEED_CANAL), list(SEED_OFFSETS_M), 1.0, 5.0,
                                                2.0, SEED_MESH)
    wet = panel_wetted_hull(v.hull.mesh, v.draft_m, n_panels=MESH_DENSITIES[SEED_MESH])
    return DoubleBodySolver(wet, canal)


def squat_own_block() -> None:
    """The hull's self-influence with its still-water, bed and depth images (``_assemble``)."""
    _seed_solver().own_block()


def squat_walls() -> None:
    """The wall images at an off-centre offset (near pairs, periodic blocks) and the gradient stencils."""
    solver = _seed_solver()
    solver.wall_matrices(SEED_OFFSETS_M[1])
    solver.gradient()


def squat_study() -> None:
    """The whole seed study (allowable speeds and panels too, as a job asks)."""
    from .squat.study import run_squat_study  # noqa: PLC0415 the CLI's parser imports warmup: each piece loads its own solver

    run_squat_study(SEED_VESSEL, dict(SEED_CANAL), list(SEED_OFFSETS_M), gm_m=5.0, required_ukc_m=2.0,
                    mesh=SEED_MESH, include_panels=True)


def panelled_study() -> None:
    from .squat.study import run_squat_study  # noqa: PLC0415 the CLI's parser imports warmup: each piece loads its own solver

    run_squat_study(SEED_VESSEL, {"points_y_z_m": [list(p) for p in TRAPEZOID_Y_Z_M]}, [0.0], gm_m=5.0,
                    required_ukc_m=2.0, mesh=SEED_MESH, include_panels=True)


def seakeeping_realisation() -> None:
    from .seakeeping.campaign import load_campaign, run_campaign_realisation  # noqa: PLC0415 the CLI's parser imports warmup: each piece loads its own solver

    run_campaign_realisation(load_campaign(SEAKEEPING_CAMPAIGN), 0, 0)


#: Each group: stages run one after the other; the pieces of a stage run side by side.
PLAN: dict[str, tuple[tuple[Callable[[], None], ...], ...]] = {
    "squat": ((squat_own_block, squat_walls), (squat_study,)),
    "panelled": ((panelled_study,),),
    "seakeeping": ((seakeeping_realisation,),),
}


def source_digest() -> str:
    """sha256 of every solver source file and of numba's version: what the cached kernels depend on."""
    import numba  # noqa: PLC0415 the CLI parser imports this module; numba loads with the solvers

    h = hashlib.sha256(numba.__version__.encode())
    root = Path(__file__).parent
    for path in sorted(root.rglob("*.py")):
        h.update(str(path.relative_to(root)).encode())
        h.update(path.read_bytes())
    return h.hexdigest()


def _marker(group: str):
    """The file saying that ``group`` was warmed, next to numba's cache of these sources."""
    base = os.environ.get("NUMBA_CACHE_DIR") or Path(__file__).parent / "__pycache__"
    return Path(base) / f"fairway-warm-{group}.txt"


def is_warm(group: str) -> bool:
    """True when :func:`warm` completed ``group`` for the current sources (any edit makes it cold again)."""
    try:
        return _marker(group).read_text() == source_digest()
    except OSError:
        return False


def hull_data_available() -> bool:
    """True when the fishing-24 hull files can be read (the seakeeping warm-up needs them)."""
    from .hull.vessel import load_vessel  # noqa: PLC0415 the CLI's parser imports warmup: each piece loads its own solver

    try:
        load_vessel("fishing-24")
    except (InputError, OSError, ValueError):
        return False
    return True


def _die_with_parent() -> None:  # pragma: no cover - runs in the pool processes
    """Linux: a warm-up process is killed with the process that started it (no orphan compiling on)."""
    try:
        ctypes.CDLL("libc.so.6", use_errno=True).prctl(1, signal.SIGKILL)  # PR_SET_PDEATHSIG
    except (OSError, AttributeError):
        pass


def _timed(piece: Callable[[], None]) -> tuple[str, float]:
    t = time.perf_counter()
    piece()
    return piece.__name__, time.perf_counter() - t


def warm(groups=GROUPS, jobs: int = 2, log: Callable[[str], None] | None = None) -> dict[str, float]:
    """Compile the kernels of ``groups`` (names of :data:`PLAN`) with ``jobs`` processes.

    Returns the wall time of each piece and of each group (``<group>``), s. A
    group that cannot run here (seakeeping without hull files) is left out
    and said in ``log``. With ``jobs`` > 1 pieces run in spawned processes
    (fresh interpreters: the compiled code of one reaches the others through the
    cache only); with 1, in this process.
    """
    say = log or (lambda _msg: None)
    unknown = [g for g in groups if g not in PLAN]
    if unknown:
        raise ValueError(f"groups: must be among {list(PLAN)}, got {unknown}")
    out: dict[str, float] = {}
    if int(jobs) <= 1:  # in this process
        pool = contextlib.nullcontext(type("InProcess", (), {"map": staticmethod(map)})())
    else:
        pool = ProcessPoolExecutor(max_workers=int(jobs), mp_context=get_context("spawn"),
                                   initializer=_die_with_parent)
    with pool as pool:
        for group in groups:
            if group == "seakeeping" and not hull_data_available():
                say("seakeeping: skipped (the fishing-24 hull files are not found: set FAIRWAY_HULL_DATA)")
                continue
            t = time.perf_counter()
            for stage in PLAN[group]:
                for name, seconds in pool.map(_timed, stage):
                    out[name] = seconds
                    say(f"{group}: {name} {seconds:.1f} s")
            out[group] = time.perf_counter() - t
            say(f"{group}: warm in {out[group]:.1f} s")
            try:
                _marker(group).parent.mkdir(parents=True, exist_ok=True)
                _marker(group).write_text(source_digest())
            except OSError as exc:  # a read-only install: the next start warms (from the cache) again
                say(f"{group}: warm, but not recorded ({exc})")
    return out

"""The non-solver part of a squat study, piece by piece (best of several runs).

    OMP_NUM_THREADS=1 python benchmarks/squat_overhead.py [--mesh medium] [--repeat 7] [--json]

The seed study of benchmarks/squat.py (MEGA JUMBO, canal 600 m x 19.65 m)
spends, besides assembly, LU and GMRES: loading the vessel (with the
hydrostatics for KM), ``prepare`` (input checks and the ship particulars),
panelling the wetted hull, the solver's panel arrays and mirror map, and
the least-squares surface gradient. Each is timed here on its own, every
repetition from scratch (nothing is reused between repetitions), after a
JIT warm-up. A dense LU of the study's unknowns, measured in the same run,
is printed for scale.
"""
from __future__ import annotations

import argparse
import json

import numpy as np
import scipy.linalg as sl
from squat import best_time  # benchmarks/squat.py (this script's folder is on sys.path when run)


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--mesh", default="medium", choices=("coarse", "medium", "fine"))
    ap.add_argument("--repeat", type=int, default=7)
    ap.add_argument("--json", action="store_true")
    args = ap.parse_args(argv)

    from solvers.hull.hydrostatics import hydrostatics
    from solvers.hull.panelling import MESH_DENSITIES, panel_wetted_hull
    from solvers.hull.vessel import load_vessel
    from solvers.squat import DoubleBodySolver, RectangularCanal, SurfaceGradient, run_squat_study
    from solvers.squat.study import prepare

    canal = {"width_m": 600.0, "depth_m": 19.65}
    offsets = [0.0, 75.0, 150.0, 225.0]
    run_squat_study("mega-jumbo", canal, [0.0], gm_m=5.0, mesh="coarse")  # JIT warm-up (cached)
    r = args.repeat
    t_load, v = best_time(lambda: load_vessel("mega-jumbo"), r)
    t_prep, _ = best_time(lambda: prepare("mega-jumbo", canal, offsets, 1.0, 5.0, None, args.mesh), r)
    t_hs, _ = best_time(lambda: hydrostatics(v.hull.mesh, v.draft_m), r)
    t_wet, wet = best_time(lambda: panel_wetted_hull(v.hull.mesh, v.draft_m, n_panels=MESH_DENSITIES[args.mesh]), r)

    def solver_setup():
        s = DoubleBodySolver(wet, RectangularCanal(canal["width_m"], canal["depth_m"]))
        s.mirror_map  # noqa: B018 - computed on first use
        return s

    t_init, s = best_time(solver_setup, r)
    t_grad, _ = best_time(lambda: SurfaceGradient(s.mesh, centers=s._arrays[2]), r)
    n = s.n_unknowns
    a = np.random.default_rng(0).standard_normal((n, n)) + n * np.eye(n)
    t_lu, _ = best_time(lambda: sl.lu_factor(a), 3)
    parts = {"load_vessel": t_load, "prepare (loads the vessel)": t_prep, "panel_wetted_hull": t_wet,
             "solver panel arrays + mirror map": t_init, "surface gradient": t_grad}
    total = t_prep + t_wet + t_init + t_grad
    out = {"mesh": args.mesh, "n_unknowns": n, "parts_s": parts, "hydrostatics_s": t_hs,
           "overhead_total_s": total, "dense_lu_s": t_lu, "overhead_over_lu": total / t_lu}
    if args.json:
        print(json.dumps(out))
        return 0
    print(f"mesh {args.mesh}: {n} unknowns, best of {r}")
    for k, val in parts.items():
        print(f"  {k:34s} {val * 1e3:7.1f} ms")
    print(f"  {'(hydrostatics of the closed hull)':34s} {t_hs * 1e3:7.1f} ms")
    print(f"  overhead total (prepare + panelling + solver setup + gradient): {total * 1e3:.1f} ms; "
          f"one dense LU of {n}: {t_lu * 1e3:.1f} ms -> overhead/LU = {total / t_lu:.2f}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())

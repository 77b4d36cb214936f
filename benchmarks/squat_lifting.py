"""Lifting squat study (Kutta wake) against the double-body study, same run.

    OMP_NUM_THREADS=1 FAIRWAY_HULL_DATA=/work/shared/hulls python benchmarks/squat_lifting.py \\
        [--mesh medium] [--drift-deg 0]

A 4-offset study (DTC, the seed canal 600 m x 19.65 m, offsets 0/75/150/225
m) by :func:`solvers.squat.study.run_lifting_study` with the wake at the
default mesh, against :func:`solvers.squat.run_squat_study` (target: the
lifting study within 3x the double-body one). The mega-jumbo seed ship has
no thin trailing edge (the lifting solver refuses it), so the DTC stands in.
"""
from __future__ import annotations

import argparse
import json
import sys
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
if str(ROOT) not in sys.path:
    sys.path.insert(0, str(ROOT))


def best_time(f, repeat=2):
    best, out = float("inf"), None
    for _ in range(repeat):
        t = time.perf_counter()
        res = f()
        dt = time.perf_counter() - t
        if dt < best:
            best, out = dt, res
    return best, out


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--mesh", default="medium", choices=("coarse", "medium", "fine"))
    ap.add_argument("--drift-deg", type=float, default=0.0)
    ap.add_argument("--json", action="store_true")
    args = ap.parse_args(argv)

    from solvers.squat import run_squat_study
    from solvers.squat.study import run_lifting_study

    vessel, gm = "dtc", 5.0  # GM only sets the heel, not the forces
    canal = {"width_m": 600.0, "depth_m": 19.65}
    offsets = [0.0, 75.0, 150.0, 225.0]
    run_squat_study(vessel, canal, [0.0], gm_m=gm, mesh="coarse")  # JIT warm-up (cached)
    run_lifting_study(vessel, canal, [0.0, 75.0], gm_m=gm, mesh="coarse")
    t_db, db = best_time(lambda: run_squat_study(vessel, canal, offsets, gm_m=gm, mesh=args.mesh))
    t_lift, lift = best_time(lambda: run_lifting_study(vessel, canal, offsets, args.drift_deg, gm_m=gm,
                                                       mesh=args.mesh))
    out = {
        "vessel": vessel, "mesh": args.mesh, "drift_deg": args.drift_deg, "n_panels": db["n_panels"],
        "n_wake_panels": lift["n_wake_panels"], "n_wake_strips": lift["n_wake_strips"],
        "double_body_study_s": t_db, "lifting_study_s": t_lift, "lifting_over_double_body": t_lift / t_db,
        "lifting_timings_s": lift["timings_s"], "double_body_timings_s": db["timings_s"],
        "side_force_kN": {"double_body": [r["F2_N"] / 1e3 for r in db["results"]],
                          "lifting": [r["F2_N"] / 1e3 for r in lift["results"]]},
        "yaw_moment_MNm": {"double_body": [r["F6_Nm"] / 1e6 for r in db["results"]],
                           "lifting": [r["F6_Nm"] / 1e6 for r in lift["results"]]},
        "sinkage_mm": {"double_body": [r["sinkage_m"] * 1e3 for r in db["results"]],
                       "lifting": [r["sinkage_m"] * 1e3 for r in lift["results"]]},
    }
    if args.json:
        print(json.dumps(out))
        return 0
    print(f"{vessel}, mesh {args.mesh}: {out['n_panels']} hull panels, {out['n_wake_panels']} wake panels "
          f"({out['n_wake_strips']} strips), drift {args.drift_deg:g} deg, 4 offsets")
    print(f"  double-body study {t_db:.2f} s, lifting study {t_lift:.2f} s -> {t_lift / t_db:.2f}x (target <= 3)")
    lt = lift["timings_s"]
    print("  lifting parts: " + ", ".join(f"{k} {v:.2f}" for k, v in lt.items()))
    for key, unit in (("side_force_kN", "kN"), ("yaw_moment_MNm", "MN m"), ("sinkage_mm", "mm")):
        d, w = out[key]["double_body"], out[key]["lifting"]
        print(f"  {key}: double body {', '.join(f'{x:.4g}' for x in d)}; lifting "
              f"{', '.join(f'{x:.4g}' for x in w)} {unit}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())

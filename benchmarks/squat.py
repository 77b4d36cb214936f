"""Squat solver performance, with ratios measured in the same run.

    python benchmarks/squat.py [--mesh coarse|medium|fine] [--skip-capytaine]

1. The seed study (MEGA JUMBO, canal 600 m x 19.65 m, offsets 0/75/150/225 m,
   warm) against one dense LU factorisation of a matrix with the same
   unknowns (target: study within 4x one LU, goal 2x), at two thread
   settings in the same process, side by side: the machine's default
   (numba's and BLAS's thread counts as found) and one thread (BLAS limited
   by threadpoolctl, numba by ``numba.set_num_threads``); and, at the
   default threads, the solver part with and without
   the shortcuts (starboard rows mirrored and the symmetric/antisymmetric
   split, far own-block columns as log modes alone, wall images in low rank
   plus sparse evanescent pairs), forces compared.
2. Deep-water zero-frequency (double-body) surge added mass of the same
   wetted mesh: Fairway against Capytaine (target: Fairway at least 2x
   faster), values side by side.

Needs FAIRWAY_HULL_DATA only for catalogue hulls stored as meshes (the
mega-jumbo hull is parametric).
"""
from __future__ import annotations

import argparse
import json
import os
import sys
import time
from pathlib import Path

import numpy as np
import scipy.linalg as sl

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))  # the solvers of this tree, not an installed copy


def best_time(f, repeat=3):
    """(shortest wall time in s, its result) of ``repeat`` calls of ``f``."""
    best = np.inf
    out = None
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
    ap.add_argument("--skip-capytaine", action="store_true")
    ap.add_argument("--json", action="store_true")
    args = ap.parse_args(argv)

    import numba
    from threadpoolctl import threadpool_info, threadpool_limits

    from solvers.hull.panelling import MESH_DENSITIES, panel_wetted_hull
    from solvers.hull.vessel import load_vessel
    from solvers.squat import added_mass, run_squat_study
    from solvers.squat.double_body import offset_threads

    canal = {"width_m": 600.0, "depth_m": 19.65}
    offsets = [0.0, 75.0, 150.0, 225.0]
    run_squat_study("mega-jumbo", canal, [0.0], gm_m=5.0, mesh="coarse")  # JIT warm-up (cached)
    default_threads = {"numba": numba.get_num_threads(),
                       "blas": max((p["num_threads"] for p in threadpool_info() if p["user_api"] == "blas"), default=1)}

    import solvers.squat.double_body as double_body

    def study_and_lu(threads: int | None, offsets_serial: bool = False) -> dict:
        """Warm study and one LU of its size at ``threads`` (None: the defaults); ``offsets_serial``:
        the offsets one after another (as before they were taken on several threads)."""
        double_body.offset_threads = (lambda n: 1) if offsets_serial else offset_threads
        numba.set_num_threads(default_threads["numba"] if threads is None else threads)
        with threadpool_limits(threads):
            t_study, study = best_time(lambda: run_squat_study("mega-jumbo", canal, offsets, gm_m=5.0,
                                                               mesh=args.mesh), 3)
            n = study["n_unknowns"]
            a = np.random.default_rng(0).standard_normal((n, n)) + n * np.eye(n)
            t_lu, _ = best_time(lambda: sl.lu_factor(a), 5)
        numba.set_num_threads(default_threads["numba"])
        double_body.offset_threads = offset_threads
        tim = study["timings_s"]
        solver_s = tim.get("assemble_own", 0) + tim.get("assemble_walls", 0) + tim.get("solve", 0)
        return {"threads": threads or default_threads, "n_unknowns": n, "study_total_s": t_study,
                "study_solver_s": solver_s, "timings_s": tim, "gmres_iterations": study["solver_stats"].get(
                    "gmres_iterations", 0), "dense_lu_s": t_lu, "study_over_lu": t_study / t_lu,
                "solver_over_lu": solver_s / t_lu, "sinkage_mm": [r["sinkage_m"] * 1e3 for r in study["results"]]}

    settings = {"default": study_and_lu(None), "one_thread": study_and_lu(1),
                "default_offsets_serial": study_and_lu(None, offsets_serial=True)}
    n = settings["default"]["n_unknowns"]
    out = {"mesh": args.mesh, "n_unknowns": n, "load_average": list(os.getloadavg()), "settings": settings,
           # threads over the offsets change no bit; BLAS at one thread sums its LU in another order
           "offsets_threaded_same_as_serial": settings["default"]["sinkage_mm"] == settings[
               "default_offsets_serial"]["sinkage_mm"],
           "one_thread_max_relative_sinkage_difference": max(
               abs(a - b) / abs(a) for a, b in zip(settings["default"]["sinkage_mm"],
                                                   settings["one_thread"]["sinkage_mm"], strict=False))}
    # the assembly shortcuts against the previous path, same mesh, same run
    from solvers.squat import DoubleBodySolver, RectangularCanal

    v = load_vessel("mega-jumbo")
    wet = panel_wetted_hull(v.hull.mesh, v.draft_m, n_panels=MESH_DENSITIES[args.mesh])

    def solver_study(fast: bool):
        s = DoubleBodySolver(wet, RectangularCanal(canal["width_m"], canal["depth_m"]))
        s.use_symmetry = s.use_far_log_modes = s.use_low_rank = fast
        return np.array([s.solve(offset_m=y).forces(1025.0) for y in offsets])

    t_prev, f_prev = best_time(lambda: solver_study(False), 2)
    t_fast, f_fast = best_time(lambda: solver_study(True), 2)
    out.update({"solver_previous_path_s": t_prev, "solver_fast_path_s": t_fast,
                "fast_path_max_relative_force_difference": float(np.max(np.abs(f_fast - f_prev))
                                                                  / np.max(np.abs(f_prev)))})
    if not args.skip_capytaine:
        import capytaine as cpt

        t_fw, ma = best_time(lambda: added_mass(wet, 1025.0), 2)
        def capy():  # a fresh body and solver each time: no cached matrices
            body = cpt.FloatingBody(mesh=cpt.Mesh(vertices=wet.vertices, faces=wet.faces),
                                    dofs=cpt.rigid_body_dofs(rotation_center=(0, 0, 0)))
            solver = cpt.BEMSolver(method="direct")  # source-and-dipole Green identity, like ours
            pb = cpt.RadiationProblem(body=body, omega=0.0, radiating_dof="Surge", water_depth=np.inf, rho=1025.0)
            return solver.solve(pb, keep_details=False).added_masses["Surge"]

        t_cp, m_cp = best_time(capy, 2)
        out.update({"n_panels_added_mass": wet.n_panels, "fairway_surge_added_mass_kg": float(ma[0, 0]),
                    "capytaine_surge_added_mass_kg": float(m_cp), "fairway_added_mass_s": t_fw,
                    "capytaine_s": t_cp, "capytaine_over_fairway": t_cp / t_fw,
                    "note": "Fairway solves surge, sway and yaw together; Capytaine surge only"})
    if args.json:
        print(json.dumps(out))
        return 0
    la = out["load_average"]
    print(f"mesh {args.mesh}: {n} unknowns; load average {la[0]:.2f} {la[1]:.2f} {la[2]:.2f}")
    for name, r in settings.items():
        thr = r["threads"]
        if name == "one_thread":
            label = "one thread (numba 1, BLAS 1)"
        else:
            label = f"default threads (numba {thr['numba']}, BLAS {thr['blas']})"
            label += ", offsets one after another" if name == "default_offsets_serial" else ", offsets on threads"
        tim = r["timings_s"]
        print(f"  {label}: seed study (4 offsets, warm) {r['study_total_s']:.3f} s, solver {r['study_solver_s']:.3f} s "
              f"(summed over threads: assemble own {tim.get('assemble_own', 0):.3f}, "
              f"walls {tim.get('assemble_walls', 0):.3f}, LU {tim.get('lu', 0):.3f}, solves {tim.get('solve', 0):.3f}, "
              f"GMRES iterations {r['gmres_iterations']}); "
              f"one dense LU of {n}: {r['dense_lu_s']:.3f} s -> study/LU = {r['study_over_lu']:.1f} "
              f"(target <= 4, goal 2), solver/LU = {r['solver_over_lu']:.1f}")
    print(f"  sinkage at 1 m/s [mm]: {', '.join(f'{s:.2f}' for s in settings['default']['sinkage_mm'])}; offsets "
          f"on threads {'bit for bit as' if out['offsets_threaded_same_as_serial'] else 'DIFFERENT from'} one after "
          f"another; one thread differs by {out['one_thread_max_relative_sinkage_difference']:.1e} (relative: "
          f"BLAS's LU at one thread, as before the offsets were threaded)")
    print(f"  solver, 4 offsets: plain assembly (all rows, five point images on far columns, full wall blocks) "
          f"{t_prev:.3f} s, with the shortcuts {t_fast:.3f} s -> {t_prev / t_fast:.2f}x; forces differ by "
          f"{out['fast_path_max_relative_force_difference']:.1e} (relative)")
    if "capytaine_s" in out:
        print(f"  deep-water double-body surge added mass, {out['n_panels_added_mass']} panels: "
              f"Fairway {out['fairway_surge_added_mass_kg']:.4g} kg in {out['fairway_added_mass_s']:.3f} s, "
              f"Capytaine {out['capytaine_surge_added_mass_kg']:.4g} kg in {out['capytaine_s']:.3f} s -> "
              f"Capytaine/Fairway = {out['capytaine_over_fairway']:.2f} (target >= 2)")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())

"""Validation of the free-surface squat method (solvers.squat.free_surface).

Writes ``docs/validation/squat_free_surface.md`` (and its figure): convergence
in the depth-averaged grid and its truncation with a Richardson estimate;
Tuck's slender-body theory for a Wigley hull in a wide canal; the double body
recovered as F_nh -> 0; the model's critical speed against the
one-dimensional (Schijf) value; the seed paper's Table 2 offset trends; the
DTC, KCS and FHR container models in a 7 m wide tank beside the double body,
and the FHR model's tracks towards a sloped bank (predictions only). Nothing
here is fitted to measurements. Run from the repository root (FAIRWAY_HULL_DATA pointing at the benchmark hulls):

    FAIRWAY_HULL_DATA=../shared/hulls .venv/bin/python docs/validation/squat_free_surface.py
"""
from __future__ import annotations

import math
import os
import platform
import subprocess
import sys
import time
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[2]
HERE = Path(__file__).resolve().parent
if str(ROOT) not in sys.path:
    sys.path.insert(0, str(ROOT))

from solvers.constants import G_M_S2  # noqa: E402
from solvers.hull.analytic import wigley  # noqa: E402
from solvers.hull.clip import clip_below  # noqa: E402
from solvers.hull.hydrostatics import to_water_frame  # noqa: E402
from solvers.hull.mesh import Mesh  # noqa: E402
from solvers.hull.panelling import MESH_DENSITIES, panel_wetted_hull  # noqa: E402
from solvers.hull.vessel import load_vessel  # noqa: E402
from solvers.squat.canal import RectangularCanal  # noqa: E402
from solvers.squat.double_body import DoubleBodySolver  # noqa: E402
from solvers.squat.free_surface import FreeSurfaceSquatSolver, midship_area_m2  # noqa: E402
from solvers.squat.hydraulics import schijf_critical_speed_m_s  # noqa: E402
from solvers.squat.shallow_water import ChokedFlowError, ShallowWaterGrid, ShallowWaterSolver  # noqa: E402
from solvers.squat.slender_body import sectional_curves, slender_body_squat  # noqa: E402
from solvers.squat.squat import ShipParticulars, sinkage_trim  # noqa: E402
from solvers.squat.study import elevation_lines, prepare  # noqa: E402

REPORT = HERE / "squat_free_surface.md"
FIGURE = HERE / "squat_free_surface.elevation.png"
SEED_CANAL = {"width_m": 600.0, "depth_m": 19.65}
TABLE2_S_MM = [13.49, 13.69, 14.64, 18.72]
OFFSETS = [0.0, 75.0, 150.0, 225.0]
G = G_M_S2


def git_revision() -> str:
    try:
        return subprocess.run(["git", "rev-parse", "--short", "HEAD"], cwd=ROOT, capture_output=True, text=True,
                              check=True).stdout.strip()
    except (OSError, subprocess.CalledProcessError):
        return "unknown"


def seed_solver(grid: ShallowWaterGrid, mesh: str = "medium"):
    v, canal, _, ship, _ = prepare("mega-jumbo", SEED_CANAL, [0.0], 1.0, None, None, mesh)
    return FreeSurfaceSquatSolver(v.hull.mesh, v.draft_m, ship, canal, MESH_DENSITIES[mesh], grid), ship


def s_of(f, ship) -> float:
    return sinkage_trim(f[2], f[4], ship.waterplane_area_m2, ship.sf_m3, ship.if_m4)[0]


# ----------------------------------------------------------------------------------------------
def convergence(out: list[str]) -> dict:
    U, y = 5.0, 225.0
    out.append("## 1. Convergence in the free-surface grid and its truncation\n")
    out.append(f"Seed ship (mega-jumbo, medium double-body panels) in the 600 m x 19.65 m canal, offset {y:g} m, "
               f"{U:g} m/s (F_nh {U / math.sqrt(G * 19.65):.3f}), sinkage and trim fed back. Grid: cells along Lpp / "
               "across B, truncation in Lpp ahead and astern.\n")
    out.append("| grid | cells | truncation | sinkage s [m] | trim [1e-4 rad] | F2 [MN] | feedback | time [s] |")
    out.append("|---|---|---|---|---|---|---|---|")
    rows = {}
    for n, nb, tr in ((50, 6, 4.0), (100, 12, 4.0), (200, 24, 4.0), (100, 12, 2.0), (100, 12, 8.0)):
        fs, ship = seed_solver(ShallowWaterGrid(n, nb, tr))
        t0 = time.perf_counter()
        r = fs.solve(y, U)
        dt = time.perf_counter() - t0
        sw = ShallowWaterSolver(fs._meshes(0.0, 0.0)[1], fs.bed_depth, *fs.y_range_m, ship.lpp_m, ship.beam_m, y,
                                ShallowWaterGrid(n, nb, tr))
        rows[(n, tr)] = r
        out.append(f"| {n} / {nb} | {sw.shape[0]} x {sw.shape[1]} | {tr:g} | {r.sinkage_m:.4f} | "
                   f"{r.trim_rad * 1e4:.3f} | {r.forces[1] / 1e6:.3f} | {r.iterations} | {dt:.1f} |")
    s1, s2, s3 = (rows[(n, 4.0)].sinkage_m for n in (50, 100, 200))
    p = math.log(abs((s1 - s2) / (s3 - s2))) / math.log(2.0) if (s3 - s2) != 0 and (s1 - s2) / (s2 - s3) > 0 else None
    rich = s3 + (s3 - s2) / (2.0 ** p - 1.0) if p else s3
    out.append("")
    out.append(f"Observed order in the grid: {p:.2f}" if p else "Observed order: not monotone")
    out.append(f"; Richardson estimate of the sinkage {rich:.4f} m: the default grid (100 / 12) is "
               f"{100 * (s2 / rich - 1):+.2f} % from it, the fine one {100 * (s3 / rich - 1):+.2f} %. "
               f"Truncation 2 / 4 / 8 Lpp: {rows[(100, 2.0)].sinkage_m:.4f} / {s2:.4f} / "
               f"{rows[(100, 8.0)].sinkage_m:.4f} m.\n")
    return {"default": s2, "richardson": rich, "order": p}


# ----------------------------------------------------------------------------------------------
L, B, T = 100.0, 10.0, 6.25


def wigley_case():
    hull = wigley(L, B, T, 10.0, 60, 12)
    ship = ShipParticulars(L, B, T, 2 / 3 * L * B, 0.0, L**3 * B / 30, 4 / 9 * L * B * T, 1.0)
    return hull, ship


def tuck(out: list[str]) -> float:
    hull, ship = wigley_case()
    curves = sectional_curves(hull, T, L)
    worst = 0.0
    out.append("## 2. Slender-body theory (Tuck 1966, 1967) for a Wigley hull\n")
    out.append("Wigley hull L = 100 m, B/L = 0.1, T/L = 0.0625, in a rectangular canal W = 10 L wide; at rest "
               "attitude (linear theory has no feedback), then with the feedback. Tuck: "
               "`solvers.squat.slender_body` with the same canal.\n")
    out.append("| h/T | F_nh | Tuck s [m] | free surface s [m] | ratio | double body x 1/sqrt(1-F^2) "
               "[m] | with feedback [m] |")
    out.append("|---|---|---|---|---|---|---|")
    for hT in (1.5, 2.0):
        h = hT * T
        canal = RectangularCanal(10 * L, h)
        fs = FreeSurfaceSquatSolver(hull, T, ship, canal, MESH_DENSITIES["medium"], ShallowWaterGrid())
        for F in (0.2, 0.3, 0.4, 0.5, 0.6):
            U = F * math.sqrt(G * h)
            f, fdb, _, _ = fs.forces_at(0.0, U, 0.0, 0.0)
            s = s_of(f, ship)
            st = slender_body_squat(curves, h, 10 * L, 0.0, U).sinkage_m
            fb = fs.solve(0.0, U).sinkage_m
            worst = max(worst, abs(s / st - 1))
            out.append(f"| {hT:g} | {F:.1f} | {st:.4f} | {s:.4f} | {s / st:.3f} | "
                       f"{s_of(fdb, ship) / math.sqrt(1 - F * F):.4f} | {fb:.4f} |")
    out.append(f"\nLargest difference from Tuck at rest attitude: {100 * worst:.1f} % (target 5 %).\n")
    return worst


# ----------------------------------------------------------------------------------------------
def low_froude(out: list[str]) -> None:
    fs, ship = seed_solver(ShallowWaterGrid())
    v = load_vessel("mega-jumbo")
    canal = RectangularCanal(600.0, 19.65)
    db = DoubleBodySolver(panel_wetted_hull(v.hull.mesh, v.draft_m, n_panels=MESH_DENSITIES["medium"]), canal)
    f1 = db.solve(0.0).forces()
    out.append("## 3. The double body recovered as F_nh -> 0\n")
    out.append("Seed ship on the centre line: free-surface sinkage (fed back) over the double body's U^2 scaling.\n")
    out.append("| F_nh | U [m/s] | double body s [mm] | free surface s [mm] | ratio |")
    out.append("|---|---|---|---|---|")
    for F in (0.02, 0.05, 0.1, 0.2, 0.3):
        U = F * math.sqrt(G * 19.65)
        s_db = s_of(f1 * U * U, ship)
        r = fs.solve(0.0, U)
        out.append(f"| {F:.2f} | {U:.3f} | {1e3 * s_db:.3f} | {1e3 * r.sinkage_m:.3f} | {r.sinkage_m / s_db:.4f} |")
    out.append("")


# ----------------------------------------------------------------------------------------------
def critical(out: list[str]) -> None:
    hull, ship = wigley_case()
    h = 1.5 * T
    wet = clip_below(Mesh(to_water_frame(hull.vertices, T, 0, 0), hull.faces), (0, 0, 1.0), 0.0).mesh
    am = midship_area_m2(hull, T, L)
    out.append("## 4. Critical speed of high-blockage rectangular sections\n")
    out.append("Wigley hull (as section 2) in h = 1.5 T. *Held*: the hull at its rest attitude; the one-dimensional "
               "limit is then Schijf's with the drop acting on W - B only. *Free*: sinkage and trim fed back, "
               "against Schijf's limit (the ship sinking with the water level). The model's critical speed: the "
               "largest speed with a subcritical steady solution (bisection to 0.2 %).\n")
    out.append("| W/B | blockage m | Schijf U_L [m/s] | model, free [m/s] | ratio | 1-D held [m/s] | "
               "model, held [m/s] | ratio |")
    out.append("|---|---|---|---|---|---|---|---|")
    for wb in (2.0, 3.0, 6.0):
        W = wb * B
        ul = schijf_critical_speed_m_s(W * h, W, am)
        ul_held = schijf_critical_speed_m_s(W * h, W - B, am)
        sw = ShallowWaterSolver(wet, lambda y: np.full_like(y, h), -W / 2, W / 2, L, B, 0.0, ShallowWaterGrid())

        def held_ok(U, sw=sw):
            try:
                lid = sw.solve(U, free_surface=False)
                sw.solve(U, free_surface=True, phi0=lid.phi_m2_s.ravel())
                return True
            except ChokedFlowError:
                return False

        fs = FreeSurfaceSquatSolver(hull, T, ship, RectangularCanal(W, h), MESH_DENSITIES["coarse"], ShallowWaterGrid())

        def free_ok(U, fs=fs):
            try:
                fs.solve(0.0, U, enforce_limit=False)
                return True
            except (ChokedFlowError, ValueError):
                return False

        def bisect(ok, lo, hi, ul=ul):
            while hi - lo > 2e-3 * ul:
                mid = 0.5 * (lo + hi)
                lo, hi = (mid, hi) if ok(mid) else (lo, mid)
            return lo

        held = bisect(held_ok, 0.5 * ul, 1.6 * ul)
        free = bisect(free_ok, 0.5 * ul, 1.3 * ul)
        out.append(f"| {wb:g} | {am / (W * h):.3f} | {ul:.3f} | {free:.3f} | {free / ul:.3f} | {ul_held:.3f} | "
                   f"{held:.3f} | {held / ul_held:.3f} |")
    out.append("")


# ----------------------------------------------------------------------------------------------
def table2(out: list[str]) -> float:
    fs, ship = seed_solver(ShallowWaterGrid())
    out.append("## 5. Seed Table 2: growth of sinkage with offset\n")
    out.append("Seed ship at 1 m/s (the paper's unit speed), free-surface method with feedback: sinkage over the "
               "centre-line value against the paper's.\n")
    out.append("| offset [m] | s [mm] | s / s(0) | Table 2 s / s(0) | difference |")
    out.append("|---|---|---|---|---|")
    s0 = None
    worst = 0.0
    start = (0.0, 0.0)
    for y, ref in zip(OFFSETS, TABLE2_S_MM, strict=False):
        r = fs.solve(y, 1.0, start=start)
        start = (r.sinkage_m, r.trim_rad)
        s0 = s0 or r.sinkage_m
        g, gr = r.sinkage_m / s0, ref / TABLE2_S_MM[0]
        worst = max(worst, abs(g / gr - 1))
        out.append(f"| {y:g} | {1e3 * r.sinkage_m:.2f} | {g:.4f} | {gr:.4f} | {100 * (g / gr - 1):+.2f} % |")
    out.append(f"\nLargest difference in the offset growth: {100 * worst:.2f} % (target 5 %).\n")
    return worst


# ----------------------------------------------------------------------------------------------
MODELS = [
    ("DTC 1:59.407", {"name": "dtc-model", "lpp_m": 355.0 / 59.407, "beam_m": 51.0 / 59.407, "draft_m": 14.5 / 59.407,
                      "gm_m": 0.02, "hull": {"mesh": "dtc/DTC-scaled.stl.gz", "x_origin": "aft_perpendicular",
                                             "z_origin": "keel"}}),
    ("KCS 1:52.667", "kcs-model"),
    ("FHR 8000 TEU", {"name": "fhr-container", "lpp_m": 4.10, "draft_m": 0.180, "gm_m": 0.02,
                      "hull": {"mesh": "fhr-container/hull.stl.gz", "x_origin": "aft_perpendicular",
                               "z_origin": "keel"}}),
]


def tank(out: list[str]) -> None:
    from solvers.squat import run_squat_study

    out.append("## 6. Container models in a 7 m wide tank (predictions)\n")
    out.append("Centre line of a rectangular tank 7 m wide, medium panels, default grid. Double body: U^2 scaling "
               "with Tuck's 1/sqrt(1 - F_nh^2); free surface: solved at the speed, fed back. Midship sinkage in mm. "
               "No measured value is used here.\n")
    out.append("| model | h/T | F_nh | U [m/s] | double body s [mm] | free surface s [mm] | ratio | "
               "feedback | critical [m/s] |")
    out.append("|---|---|---|---|---|---|---|---|---|")
    for label, spec in MODELS:
        try:
            v = load_vessel(spec)
        except Exception as exc:  # hull data not present: say so in the table
            out.append(f"| {label} | - | - | - | - | - | {type(exc).__name__} | - | - |")
            continue
        for hT in (1.2, 1.5, 2.0):
            h = hT * v.draft_m
            canal = {"width_m": 7.0, "depth_m": h}
            for F in (0.3, 0.45):
                U = F * math.sqrt(G * h)
                db = run_squat_study(v, canal, [0.0], speed_m_s=U)["results"][0]
                try:
                    fs = run_squat_study(v, canal, [0.0], speed_m_s=U, method="free_surface")["results"][0]
                    s_fs, it = fs["sinkage_m"], fs["feedback_iterations"]
                    crit = fs["critical_speed_m_s"]
                except ValueError as exc:
                    out.append(f"| {label} | {hT:g} | {F:.2f} | {U:.3f} | "
                               f"{1e3 * db['sinkage_m'] * db['shallow_water_factor']:.2f} | refused: {exc} | | | |")
                    continue
                s_db = db["sinkage_m"] * db["shallow_water_factor"]
                out.append(f"| {label} | {hT:g} | {F:.2f} | {U:.3f} | {1e3 * s_db:.2f} | {1e3 * s_fs:.2f} | "
                           f"{s_fs / s_db:.3f} | {it} | {crit:.3f} |")
    out.append("")


# ----------------------------------------------------------------------------------------------
BANK_OFFSETS_M = [-1.0, 0.6, 1.2, 1.8]


def sloped_bank(out: list[str]) -> None:
    from solvers.squat import run_squat_study

    spec = MODELS[2][1]
    out.append("## 7. A sloped bank in a 7 m tank (predictions)\n")
    out.append("FHR 8000 TEU model (T = 0.18 m) in a section 7 m wide at the waterline: a vertical wall at "
               "y = -3.5 m (starboard) and a 1:4 bank rising to the waterline at y = +3.5 m (port), flat bed "
               "between. Tracks from the far side (y = -1.0 m) towards the bank (the hull's port side is "
               "0.35 m from the bank's toe at y = 1.8 m). Double body: U^2 scaling with Tuck's factor on the "
               "section's mean depth; free surface: solved at the speed, fed back. Midship sinkage in mm and its "
               "growth over the far track. No measured value is used; the acceptance tests quoted in issue 15 "
               "show a far-to-bank growth of 1.26-1.41 near a sloped bank at F_nh 0.37-0.52, where the double "
               "body gave 1.20.\n")
    out.append("| h/T | F_nh | y [m] | double body s [mm] | growth | free surface s [mm] | growth | feedback |")
    out.append("|---|---|---|---|---|---|---|---|")
    try:
        v = load_vessel(spec)
    except Exception as exc:  # hull data not present: say so
        out.append(f"| - | - | - | {type(exc).__name__} | | | | |\n")
        return
    for hT in (1.5, 1.2):
        h = hT * v.draft_m
        sec = {"points_y_z_m": [[-3.5, 0.0], [-3.5, -h], [3.5 - 4 * h, -h], [3.5, 0.0]]}
        for F in (0.37, 0.52):
            U = F * math.sqrt(G * h)
            try:
                db = run_squat_study(v, sec, BANK_OFFSETS_M, speed_m_s=U)["results"]
                fs = run_squat_study(v, sec, BANK_OFFSETS_M, speed_m_s=U, method="free_surface")["results"]
            except ValueError as exc:
                out.append(f"| {hT:g} | {F:.2f} | - | refused: {exc} | | | | |")
                continue
            s_db = [r["sinkage_m"] * r["shallow_water_factor"] for r in db]
            s_fs = [r["sinkage_m"] for r in fs]
            for k, y in enumerate(BANK_OFFSETS_M):
                out.append(f"| {hT:g} | {F:.2f} | {y:g} | {1e3 * s_db[k]:.2f} | {s_db[k] / s_db[0]:.3f} | "
                           f"{1e3 * s_fs[k]:.2f} | {s_fs[k] / s_fs[0]:.3f} | {fs[k]['feedback_iterations']} |")
    out.append("")


# ----------------------------------------------------------------------------------------------
def figure(out: list[str]) -> None:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fs, ship = seed_solver(ShallowWaterGrid())
    r = fs.solve(225.0, 5.0)
    e = elevation_lines(r.flow)
    fig, ax = plt.subplots(1, 2, figsize=(11, 4))
    ax[0].plot(e["x_m"], e["port_m"], label="port (bank side)")
    ax[0].plot(e["x_m"], e["starboard_m"], label="starboard")
    ax[0].set_xlabel("x from midship [m]")
    ax[0].set_ylabel("free-surface elevation [m]")
    ax[0].legend()
    ax[0].set_title("along the hull")
    y = np.array(e["midship_y_m"])
    z = np.array([np.nan if v is None else v for v in e["midship_m"]], float)
    ax[1].plot(y, z)
    ax[1].axvspan(225.0 - ship.beam_m / 2, 225.0 + ship.beam_m / 2, color="0.8", label="hull")
    ax[1].set_xlabel("y from the canal centre line [m]")
    ax[1].set_title("across the section at midship")
    ax[1].legend()
    fig.suptitle("Seed ship, 600 m x 19.65 m canal, offset 225 m, 5 m/s (free-surface method)")
    fig.tight_layout()
    fig.savefig(FIGURE, dpi=110)
    out.append("## 8. Free-surface elevation\n")
    out.append(f"![elevation]({FIGURE.name})\n")
    out.append(f"Seed ship at 225 m offset, 5 m/s: sinkage {r.sinkage_m:.3f} m after {r.iterations} re-solves; the "
               f"water level beside the hull drops to {min(e['port_m']):.2f} m on the bank side and "
               f"{min(e['starboard_m']):.2f} m on the other.\n")


def main() -> None:
    t0 = time.perf_counter()
    out = ["# Free-surface squat: validation\n",
           f"Generated by `docs/validation/squat_free_surface.py` at {git_revision()} on {platform.node()} "
           f"({os.cpu_count()} cores, default threads). Method: docs/squat-free-surface.md.\n"]
    convergence(out)
    tuck(out)
    low_froude(out)
    critical(out)
    table2(out)
    tank(out)
    sloped_bank(out)
    figure(out)
    out.append(f"Total run time {time.perf_counter() - t0:.0f} s.\n")
    REPORT.write_text("\n".join(out))
    print(REPORT.read_text())


if __name__ == "__main__":
    main()

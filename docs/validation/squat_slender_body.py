"""Slender-body cross-check of the canal's effect on squat: the seed case.

Writes ``docs/validation/squat_slender_body.md``: Tuck's linear shallow-water
slender-body theory (:mod:`solvers.squat.slender_body`, open water and the
rectangular canal by wall images) for the catalogue ``mega-jumbo`` beside
Fairway's 3-D double-body panel method (:func:`solvers.squat.run_squat_study`)
and the paper's Table 2 (constants imported from ``docs/validation/squat.py``),
and a diagnosis of where the two theories differ. Run from the repository root:

    OMP_NUM_THREADS=1 /work/venv/bin/python docs/validation/squat_slender_body.py [--mesh medium]
"""
from __future__ import annotations

import argparse
import math
import platform
import sys
import time
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[2]
HERE = Path(__file__).resolve().parent
for p in (ROOT, HERE):
    if str(p) not in sys.path:
        sys.path.insert(0, str(p))

from squat import CANAL, GM_M, PAPER, PAPER_OFFSETS_M, VESSEL, git_revision  # noqa: E402

from solvers.constants import G_M_S2, RHO_SEA_WATER_KG_M3  # noqa: E402
from solvers.hull.vessel import load_vessel  # noqa: E402
from solvers.squat import run_squat_study  # noqa: E402
from solvers.squat.empirical import TUCK_CZ  # noqa: E402
from solvers.squat.slender_body import sectional_curves, slender_body_squat  # noqa: E402

REPORT = HERE / "squat_slender_body.md"
N_STATIONS = 400
#: widths of the diagnosis (the walls' increment against the width)
WIDTHS_M = [600.0, 900.0, 1200.0, 2400.0, 4800.0]
#: closing lengths of the closed-transom sensitivity (m)
CLOSURES_M = [0.5, 1.36, 5.0]
SPEED = 1.0


def surge_added_mass_ratio(vessel, depth_m: float, mesh: str) -> float:
    """k11 = A11 / (rho V) of the wetted double body between the still-water
    plane and the bed (open water of depth ``depth_m``), by Fairway's panel
    solver (unit surge: dphi/dn = n_x, A11 = -rho int phi n_x dS)."""
    from solvers.hull.panelling import MESH_DENSITIES, panel_wetted_hull
    from solvers.squat.canal import RectangularCanal
    from solvers.squat.double_body import DoubleBodySolver

    wet = panel_wetted_hull(vessel.hull.mesh, vessel.draft_m, n_panels=MESH_DENSITIES[mesh])
    solver = DoubleBodySolver(wet, RectangularCanal(math.inf, depth_m))
    n = solver.mesh.normals
    phi = solver.solve_potential(np.ascontiguousarray(n[:, 0]))
    return float(-(phi * n[:, 0]) @ solver.mesh.areas / vessel.upright_hydrostatics().displacement_m3)


def f(x, d=4):
    return f"{x:.{d}g}" if x != 0 and math.isfinite(x) else f"{x:g}"


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--mesh", default="medium", choices=["coarse", "medium", "fine"])
    args = ap.parse_args(argv)
    t_all = time.perf_counter()
    h, W = float(CANAL["depth_m"]), float(CANAL["width_m"])
    v = load_vessel(VESSEL)
    t = time.perf_counter()
    curves = sectional_curves(v.hull.mesh, v.draft_m, v.lpp_m, N_STATIONS)
    t_curves = time.perf_counter() - t
    hs = v.upright_hydrostatics()
    L, V = v.lpp_m, curves.volume_m3
    fr = SPEED / math.sqrt(G_M_S2 * h)
    beta = math.sqrt(1 - fr * fr)

    # slender body
    t = time.perf_counter()
    sb_open = slender_body_squat(curves, h, speed_m_s=SPEED)
    sb = {y: slender_body_squat(curves, h, W, y, SPEED) for y in PAPER_OFFSETS_M}
    t_sb = time.perf_counter() - t
    conv = {n: sectional_curves(v.hull.mesh, v.draft_m, L, n) for n in (200, 800)}
    conv = {n: (slender_body_squat(c, h, speed_m_s=SPEED), slender_body_squat(c, h, W, 0.0, SPEED))
            for n, c in conv.items()}
    conv[N_STATIONS] = (sb_open, sb[0.0])
    closed = {d: (slender_body_squat(curves, h, speed_m_s=SPEED, transom="closed", transom_closure_m=d),
                  slender_body_squat(curves, h, W, 0.0, SPEED, transom="closed", transom_closure_m=d))
              for d in CLOSURES_M}

    # panel method
    t = time.perf_counter()
    pan_open = run_squat_study(VESSEL, {"width_m": "inf", "depth_m": h}, [0.0], gm_m=GM_M, mesh=args.mesh)
    pan = run_squat_study(VESSEL, CANAL, PAPER_OFFSETS_M, gm_m=GM_M, mesh=args.mesh)
    widths = {w: run_squat_study(VESSEL, {"width_m": w, "depth_m": h}, [0.0], gm_m=GM_M, mesh=args.mesh)
              for w in WIDTHS_M if w != W}
    t_pan = time.perf_counter() - t
    po = pan_open["results"][0]
    pr = {round(r["offset_m"], 6): r for r in pan["results"]}
    pw = {w: s["results"][0] for w, s in widths.items()}
    pw[W] = pr[0.0]
    k11 = surge_added_mass_ratio(v, h, args.mesh)
    aw = pan["ship"]["waterplane_area_m2"]
    cp_own = 2 * abs(po["F3_N"]) / (RHO_SEA_WATER_KG_M3 * SPEED**2 * aw)
    predicted = (1 + k11) * (1 + cp_own)

    paper = {k: dict(zip(PAPER_OFFSETS_M, vals, strict=False)) for k, (vals, _, _) in PAPER.items()}
    t2_s = paper["sinkage_m"]  # mm
    tuck_mm = 1e3 * TUCK_CZ * v.definition["published"]["displacement_m3"] / L**2 * fr**2 / beta
    s_sb = {y: 1e3 * sb[y].sinkage_m for y in PAPER_OFFSETS_M}
    s_pn = {y: 1e3 * pr[y]["sinkage_m"] for y in PAPER_OFFSETS_M}
    so_sb, so_pn = 1e3 * sb_open.sinkage_m, 1e3 * po["sinkage_m"]

    o = []
    o.append("# Squat: slender-body theory beside the panel method (seed case)\n")
    o.append("Regenerated by `docs/validation/squat_slender_body.py` (do not edit by hand):\n")
    o.append("    OMP_NUM_THREADS=1 /work/venv/bin/python docs/validation/squat_slender_body.py"
             f" --mesh {args.mesh}\n")
    o.append(f"Vessel `{VESSEL}` (catalogue parametric hull to the paper's coefficients), canal "
             f"{W:g} m x {h:g} m, {SPEED:g} m/s (F_nh = {fr:.4f}), GM {GM_M:g} m, rho "
             f"{RHO_SEA_WATER_KG_M3:g} kg/m^3. Slender body: `solvers/squat/slender_body.py` (Tuck 1966 "
             "open water, Tuck 1967 finite width by the closed-form wall-image sum, Beck, Newman & Tuck 1975 "
             f"off-centre side force; linear, leading order in slenderness), {N_STATIONS} stations cut from "
             f"the hull mesh. Panel method: `run_squat_study(..., mesh=\"{args.mesh}\")`, "
             f"{pan['n_panels']} panels, canal by image Green function. Table 2: de Koning Gans (MASHCON 2) as "
             "decoded in shared/docs/physics.md part B. Nothing here is tuned to Table 2.\n")
    o.append(f"Run: {time.perf_counter() - t_all:.1f} s wall on {platform.machine()} / Python "
             f"{platform.python_version()} (sectional curves {t_curves:.2f} s, slender body 5 cases "
             f"{t_sb:.2f} s, panel studies {t_pan:.1f} s), repository at {git_revision()}.\n")

    o.append("## The hull's sectional curves\n")
    o.append("| | from the curves | hull mesh hydrostatics |\n|---|---|---|")
    o.append(f"| V [m^3] | {curves.volume_m3:.0f} | {hs.displacement_m3:.0f} |")
    o.append(f"| A_w [m^2] | {curves.waterplane_area_m2:.1f} | {hs.waterplane_area_m2:.1f} |")
    o.append(f"| S_f [m^3] | {curves.sf_m3:.0f} | {hs.sf_m3:.0f} |")
    o.append(f"| I_f [m^4] | {curves.if_m4:.4g} | {hs.if_m4:.4g} |\n")
    o.append(f"Transom (aft station, x = {curves.x_m[0]:.2f} m): S = {curves.area_m2[0]:.1f} m^2, "
             f"B = {curves.beam_m[0]:.2f} m; midship S = {float(np.max(curves.area_m2)):.0f} m^2, "
             f"blockage S_max/(W h) = {float(np.max(curves.area_m2)) / (W * h):.3f}.\n")

    o.append("## Open water (h = 19.65 m, W = inf)\n")
    o.append("| | slender body | Fairway panel | Tuck formula C_s = 1.46 | Table 2 (canal) |\n|---|---|---|---|---|")
    o.append(f"| s midship [mm] | {so_sb:.3f} | {so_pn:.3f} | {tuck_mm:.3f} | ({t2_s[0.0]:.2f}) |")
    cs_pn = so_pn * 1e-3 * L**2 * beta / (V * fr**2)
    o.append(f"| C_s = s L^2 sqrt(1-F^2)/(V F^2) | {sb_open.sinkage_coefficient:.4f} | {cs_pn:.4f} | "
             f"{TUCK_CZ} | - |")
    o.append(f"| F3 [MN] | {sb_open.forces.F3_N / 1e6:.4f} | {po['F3_N'] / 1e6:.4f} | - | - |")
    o.append(f"| F5 [MN m] | {sb_open.forces.F5_Nm / 1e6:.3f} | {po['F5_Nm'] / 1e6:.3f} | - | - |")
    o.append(f"| trim [1e-6 rad] | {sb_open.trim_rad * 1e6:.2f} | {po['trim_rad'] * 1e6:.2f} | - | - |\n")
    o.append("The slender-body C_s is the hull's own (Tuck's integral of its S(x), B(x)); the 1.46 of "
             "Tuck & Taylor (1970) is an average over merchant hulls. For parabolic S and B (Wigley) the "
             "same code gives 9/(2 pi) = 1.432 (tests/squat/test_slender_body.py).\n")
    o.append("Transom: the default lets the flow leave the transom (no closing sink). Closing the body "
             "linearly behind it (closure length d, as a double body does; log-singular as d -> 0):\n")
    o.append("| d [m] | s open [mm] | s canal y=0 [mm] | canal/open |\n|---|---|---|---|")
    o.append(f"| open transom | {so_sb:.3f} | {s_sb[0.0]:.3f} | {s_sb[0.0] / so_sb:.4f} |")
    for d, (a, b) in closed.items():
        o.append(f"| {d:g} | {a.sinkage_m * 1e3:.3f} | {b.sinkage_m * 1e3:.3f} | {b.sinkage_m / a.sinkage_m:.4f} |")
    o.append("")
    o.append("Station convergence (open transom):\n")
    o.append("| stations | s open [mm] | s canal y=0 [mm] | canal/open | C_s |\n|---|---|---|---|---|")
    for n in sorted(conv):
        a, b = conv[n]
        o.append(f"| {n} | {a.sinkage_m * 1e3:.4f} | {b.sinkage_m * 1e3:.4f} | {b.sinkage_m / a.sinkage_m:.5f} | "
                 f"{a.sinkage_coefficient:.5f} |")
    o.append("")

    o.append(f"## Canal {W:g} m: the four offsets\n")
    o.append("| quantity | method | " + " | ".join(f"y = {y:g} m" for y in PAPER_OFFSETS_M) + " |")
    o.append("|---|---|" + "---|" * len(PAPER_OFFSETS_M))

    def row(label, name, vals):
        o.append(f"| {label} | {name} | " + " | ".join(vals) + " |")

    row("s midship [mm]", "slender body", [f"{s_sb[y]:.3f}" for y in PAPER_OFFSETS_M])
    row("", "Fairway panel", [f"{s_pn[y]:.3f}" for y in PAPER_OFFSETS_M])
    row("", "Table 2", [f"{t2_s[y]:.2f}" for y in PAPER_OFFSETS_M])
    row("s(y)/s(0)", "slender body", [f"{s_sb[y] / s_sb[0.0]:.4f}" for y in PAPER_OFFSETS_M])
    row("", "Fairway panel", [f"{s_pn[y] / s_pn[0.0]:.4f}" for y in PAPER_OFFSETS_M])
    row("", "Table 2", [f"{t2_s[y] / t2_s[0.0]:.4f}" for y in PAPER_OFFSETS_M])
    row("s(y)/s(open)", "slender body", [f"{s_sb[y] / so_sb:.4f}" for y in PAPER_OFFSETS_M])
    row("", "Fairway panel", [f"{s_pn[y] / so_pn:.4f}" for y in PAPER_OFFSETS_M])
    row("", "Table 2 / Fairway open", [f"{t2_s[y] / so_pn:.4f}" for y in PAPER_OFFSETS_M])
    row("F3 [MN]", "slender body", [f"{sb[y].forces.F3_N / 1e6:.4f}" for y in PAPER_OFFSETS_M])
    row("", "Fairway panel", [f"{pr[y]['F3_N'] / 1e6:.4f}" for y in PAPER_OFFSETS_M])
    row("", "Table 2", [f"{paper['F3_N'][y]:.4g}" for y in PAPER_OFFSETS_M])
    row("F5 [MN m]", "slender body", [f"{sb[y].forces.F5_Nm / 1e6:.3f}" for y in PAPER_OFFSETS_M])
    row("", "Fairway panel", [f"{pr[y]['F5_Nm'] / 1e6:.3f}" for y in PAPER_OFFSETS_M])
    row("", "Table 2", [f"{paper['F5_Nm'][y]:.4g}" for y in PAPER_OFFSETS_M])
    row("t trim [1e-6 rad]", "slender body", [f"{sb[y].trim_rad * 1e6:.2f}" for y in PAPER_OFFSETS_M])
    row("", "Fairway panel", [f"{pr[y]['trim_rad'] * 1e6:.2f}" for y in PAPER_OFFSETS_M])
    row("", "Table 2", [f"{paper['trim_rad'][y]:.4g}" for y in PAPER_OFFSETS_M])
    row("F2 side force [kN]", "slender body", [f"{sb[y].forces.F2_N / 1e3:.3f}" for y in PAPER_OFFSETS_M])
    row("", "Fairway panel", [f"{pr[y]['F2_N'] / 1e3:.3f}" for y in PAPER_OFFSETS_M])
    row("", "Table 2", [f"{paper['F2_N'][y]:.4g}" for y in PAPER_OFFSETS_M])
    o.append("")
    ys = PAPER_OFFSETS_M

    def growth(get):
        return f"{get(ys[2]) / get(ys[1]):.2f}, {get(ys[3]) / get(ys[2]):.2f}"

    o.append("Side-force growth F2(150)/F2(75), F2(225)/F2(150): slender body "
             f"{growth(lambda y: sb[y].forces.F2_N)}; Fairway {growth(lambda y: pr[y]['F2_N'])}; Table 2 "
             f"{growth(lambda y: paper['F2_N'][y])}.\n")

    # diagnosis
    o.append("## Why the two theories differ: the walls' increment against the width\n")
    o.append("Walls' increment Delta s = s(canal, y = 0) - s(open water) by each method, and their ratio:\n")
    o.append("| W [m] | slender Delta s [mm] | panel Delta s [mm] | panel/slender | slender "
             "canal/open | panel canal/open |")
    o.append("|---|---|---|---|---|---|")
    ratios = {}
    for w in WIDTHS_M:
        s_w = 1e3 * (sb[0.0].sinkage_m if w == W else slender_body_squat(curves, h, w, 0.0, SPEED).sinkage_m)
        p_w = 1e3 * pw[w]["sinkage_m"]
        ratios[w] = (p_w - so_pn) / (s_w - so_sb)
        o.append(f"| {w:g} | {s_w - so_sb:.4f} | {p_w - so_pn:.4f} | {ratios[w]:.4f} | {s_w / so_sb:.4f} | "
                 f"{p_w / so_pn:.4f} |")
    o.append("")
    o.append("Offset-dependent part s(y) - s(0) in the 600 m canal [mm]:\n")
    o.append("| y [m] | slender | panel | panel/slender | Table 2 |\n|---|---|---|---|---|")
    for y in ys[1:]:
        ds, dp = s_sb[y] - s_sb[0.0], s_pn[y] - s_pn[0.0]
        o.append(f"| {y:g} | {ds:.4f} | {dp:.4f} | {dp / ds:.3f} | {t2_s[y] - t2_s[0.0]:.2f} |")
    o.append("")
    o.append(
        "Two effects that leading-order slender-body theory leaves out scale a distant wall's contribution:\n\n"
        "1. *The ship's far field.* The images are the ship's far field reflected, and a body's far-field "
        "dipole is (V + A11/rho) U (Taylor's theorem; the source line alone has V U): the longitudinal "
        f"added mass in this shallow water, from Fairway's panel solver, is k11 = A11/(rho V) = {k11:.4f} "
        "(0.036 in deep water).\n"
        "2. *The ship's own disturbance in the walls' stream.* A nearly uniform return flow Delta u from "
        "the walls adds -rho U Delta u to the pressure (all slender-body theory keeps) and, through "
        "Bernoulli's quadratic term, scales the ship's own disturbance by (1 + Delta u/U)^2, i.e. adds "
        "2 (Delta u/U) times the open-water suction: a relative |C_p| = 2 |F3_open|/(rho U^2 A_w) = "
        f"{cp_own:.4f} (Fairway's open-water F3).\n\n"
        f"Together (1 + k11)(1 + |C_p|) = {predicted:.4f}; the panel/slender ratio of the walls' increment "
        f"tends to {ratios[max(WIDTHS_M)]:.4f} for the widest canal ({max(WIDTHS_M):g} m, where the walls' "
        f"stream is uniform over the hull and the blockage negligible) and is {ratios[W]:.4f} at {W:g} m, "
        "the excess there being the finite blockage and the walls' stream varying along the hull. "
        "So the panel method's larger canal effect is what these two higher-order terms predict, not a "
        "defect of either method's walls: the slender-body canal is checked against brute-force image sums "
        "to 1e-9 (tests/squat/test_slender_body.py), the panel method's against brute-force image sums "
        "and a panelled canal (docs/validation/panelled_canal.md). For the open-water sinkage itself the "
        f"panel method is {so_pn / so_sb:.3f} x the slender body (near-field 3-D flow at h/T = "
        f"{h / v.draft_m:.3f}).\n")

    # Table 2
    f2_ratio = ", ".join(f"{sb[y].forces.F2_N / pr[y]['F2_N']:.2f}" for y in ys[1:])
    off_ratio = [(s_pn[y] - s_pn[0.0]) / (s_sb[y] - s_sb[0.0]) for y in ys[1:]]
    lin_open = t2_s[0.0] / (s_sb[0.0] / so_sb)
    pan_open_req = t2_s[0.0] / (s_pn[0.0] / so_pn)
    o.append("## What this says about Table 2\n")
    o.append(
        f"* Both theories make the canal **add** sinkage at the centre line: x{s_sb[0.0] / so_sb:.3f} by "
        f"linear slender-body theory (smaller: it lacks the two terms above, both of which raise the walls' "
        f"effect), x{s_pn[0.0] / so_pn:.3f} by the panel method. The slender-body ratio hardly depends on the "
        f"hull's ends (closed transom: {min(b.sinkage_m / a.sinkage_m for a, b in closed.values()):.4f} to "
        f"{max(b.sinkage_m / a.sinkage_m for a, b in closed.values()):.4f}).\n"
        f"* For Table 2's {t2_s[0.0]:.2f} mm in the canal to be consistent with either ratio, the paper's "
        f"hull would need an open-water sinkage of {lin_open:.2f} mm (slender ratio) or {pan_open_req:.2f} mm "
        f"(panel ratio): C_s = {lin_open * 1e-3 * L**2 * beta / (V * fr**2):.3f} or "
        f"{pan_open_req * 1e-3 * L**2 * beta / (V * fr**2):.3f} in Tuck's form, against 1.46 for the "
        f"Tuck & Taylor average and {cs_pn:.3f} for Fairway's panel method on this hull, i.e. "
        f"{100 * (1 - pan_open_req / so_pn):.0f} % below Fairway's open-water {so_pn:.2f} mm.\n"
        f"* Table 2 is {100 * (t2_s[0.0] / s_sb[0.0] - 1):+.1f} % from the slender body's canal value. That "
        "closeness does not support Table 2's level: Table 2 is a 3-D panel computation, and the "
        f"leading-order theory is {100 * (1 - so_sb / so_pn):.0f} % below the panel method ("
        f"{100 * (1 - so_sb / tuck_mm):.0f} % below Tuck & Taylor's 1.46) already in open water, and its canal effect "
        "is smaller for the reasons above.\n"
        "* Growth with offset: Table 2's s(y)/s(0) "
        f"({', '.join(f'{t2_s[y] / t2_s[0.0]:.3f}' for y in ys[1:])}) is close to the panel method's "
        f"({', '.join(f'{s_pn[y] / s_pn[0.0]:.3f}' for y in ys[1:])}) and above the slender body's "
        f"({', '.join(f'{s_sb[y] / s_sb[0.0]:.3f}' for y in ys[1:])}), whose offset-dependent part is "
        f"{min(off_ratio):.2f}-{max(off_ratio):.2f} x smaller than the panel method's: the factor above, "
        "growing towards the wall, where at 225 m the wall is "
        f"{0.5 * W - 225.0 - 0.5 * v.beam_m:.1f} m from the ship's side, of the order of the beam and so "
        "outside the slender-body assumption of walls in the far field. The side force behaves alike "
        f"(slender/panel {f2_ratio}).\n"
        "* Trim: the slender-body F5 is about half the panel method's; trim is set by the ends (bulb, "
        "transom), where slender-body theory is weakest, and no conclusion is drawn from it.\n"
        "* So the slender body supports the panel method's reading: a canal of this size raises the "
        f"centre-line sinkage by {100 * (s_sb[0.0] / so_sb - 1):.0f}-{100 * (s_pn[0.0] / so_pn - 1):.0f} %, "
        "and Table 2's centre-line value sits below the open-water value "
        "of both Fairway's panel method and Tuck's C_s = 1.46 formula. Slender-body theory cannot tell "
        "whether the paper's canal model lost part of the return flow (docs/validation/squat.md) or the "
        "paper's hull lines have a much smaller open-water sinkage than ours.\n")
    REPORT.write_text("\n".join(o) + "\n")
    print(f"wrote {REPORT.relative_to(ROOT)} in {time.perf_counter() - t_all:.1f} s")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())

"""Convergence of the panelled canal (PanelledCanalSolver: bed, banks and
end caps panelled) to the image Green function (DoubleBodySolver) in
rectangular canals given to the panelled solver as polylines: differences
in F3 (sinkage force), F2 (side force), F6 (yaw moment) and F5 (trim
moment) against canal panel count, in a strongly confined and an open
canal, plus the seed ship through run_squat_study when the hull data are
there (FAIRWAY_HULL_DATA).

    OMP_NUM_THREADS=1 NUMBA_NUM_THREADS=1 python docs/validation/panelled_canal_convergence.py \
        > docs/validation/panelled_canal.md
"""
from __future__ import annotations

import os
import time

import solvers.squat.panelled_canal as pc
from solvers.hull.analytic import spheroid, wigley
from solvers.hull.mesh import Mesh
from solvers.squat import DoubleBodySolver, RectangularCanal

RHO = 1000.0
NOTES = """## What was wrong, and what changed

Until commit 897971d the canal carried constant **source** panels with a
zero-normal-flux condition, on uniform panels, truncated at 1.5-2 Lpp. On
these cases that gave: the (unskewed) spheroid's side force 5-6 % high at
1.5 Lpp truncation but 2 % low at 3 and 6 Lpp (the truncation was most of
that error); the seed ship's sinkage 21 / 15 / 13 % low at 1000 / 3000 /
4600 canal panels (docs/performance.md before this change); the confined
Wigley's sinkage force 15-21 % low (sources on this version's graded
panels), and *lower* with a longer canal (truncation 1 -> 2 Lpp:
14.9 -> 17.5 %), not closing with finer bed panels. That last symptom is the
cause: in a canal the perturbation tends to different constants far
ahead of and behind the ship (the blockage step). A source sheet holds a
constant potential inside only through its capacitance, a weak mode
spread over the whole canal surface, so its discretisation error grew with
canal length, and refining the bed under the keel (the first suspect,
panels larger than the gap) could not close it.

Now phi itself is the Morino unknown on the canal panels (as on the
hull): the step is just the canal panels' values. The canal blocks use
the exact panel integrals out to 20 panel sizes (the hull's point-dipole
form beyond 5 sizes, summed over thousands of canal panels that must
close the box, left 0.5-2 % in F2 and F6 on the confined case and a
drift with canal length). The canal is panelled by a quadtree graded by
the distance to the hull, and truncated one section width (or depth)
beyond the hull's ends, closed by end caps.

## Reading the tables

* Refining the canal (base size and ratio halved together) reduces every
  difference; F3 and F5 about 3-4x per step, F2 and F6 more slowly on
  the 16 x 4 hull.
* The floor on the 16 x 4 Wigley (F2 +0.4 to +0.8 % however fine the
  canal: uniform 0.15 m, 6632 panels, still +0.73 %) is not the canal:
  with the hull refined to 32 x 8 the same canal levels give
  +1.0 / +0.2 / +0.04 % in F2 and +0.09 % in F3 at the finest. The two
  solvers discretise the same hull differently near the bed (the image
  solver integrates the hull's mirror image in the bed panel by panel;
  here the bed is a surface of its own, seen from the hull centroids),
  and the difference vanishes with the hull mesh.
* Grading: at the same base size, refining near the hull mainly helps
  F2 and F6 (confined, 0.6 m base: F6 -4.9 % uniform, +0.8 % graded with
  751 instead of 474 panels); F3 is already within 0.5 % on uniform 0.6 m
  panels three times the 0.2 m gap, once the formulation is right.
* Truncation: 1 width beyond the hull ends against 3 Lpp (confined) or
  4.5 Lpp (open) moves F3 by at most 0.02 % and F2 by 0.2-0.3 %.
* The automatic panelling (what `run_squat_study` uses for
  `points_y_z_m`) keeps the canal within `MAX_CANAL_PANELS` = 3000
  (coarsening base size and ratio by 1.2 per step to fit, LimitError if
  it cannot). On the seed ship it is within 0.5 % in sinkage, 0.3 % in
  side force, 2 % in yaw moment and 1.2 % in trim at the default bound,
  in 3 s.

CI: `tests/squat/test_panelled_canal.py` (the confined case at the first
two levels: both differences bounded, and refining reduces each of F2, F3,
F5, F6; the open case at the default panelling; truncation; the bound)
and `tests/squat/test_polyline_canal_study.py` (the seed ship at the
1000-panel bound).
"""


def skewed(mesh: Mesh, lpp_m: float) -> Mesh:
    """Beam growing forward (y scaled by 1 + x / (2 Lpp)): fore-aft
    asymmetric, so the yaw moment off the centre line is not zero."""
    v = mesh.vertices.copy()
    v[:, 1] *= 1.0 + 0.5 * v[:, 0] / lpp_m
    return Mesh(v, mesh.faces, "skewed " + mesh.name)


def pct(f, ref, k):
    return 100.0 * (f[k] - ref[k]) / abs(ref[k])


def case(title, hull, canal, offset_m, levels):
    t = time.perf_counter()
    ref = DoubleBodySolver(hull, canal).solve(offset_m=offset_m).forces(RHO)
    t_img = time.perf_counter() - t
    print(f"### {title}\n")
    print(f"Image solver ({hull.n_panels} hull panels, {t_img:.2f} s): F2 {ref[1]:.4g} N, F3 {ref[2]:.5g} N, "
          f"F5 {ref[4]:.4g} N m, F6 {ref[5]:.4g} N m (rho {RHO:g}, 1 m/s).\n")
    print("| canal panelling | canal panels | dF3 % | dF2 % | dF6 % | dF5 % | time s |")
    print("|---|---:|---:|---:|---:|---:|---:|")
    for label, kw in levels:
        t = time.perf_counter()
        s = pc.PanelledCanalSolver(hull, canal, max_canal_panels=7500, **kw)
        f = s.solve(offset_m=offset_m).forces(RHO)
        dt = time.perf_counter() - t
        print(f"| {label} | {s.n_canal_panels} | {pct(f, ref, 2):+.2f} | {pct(f, ref, 1):+.2f} | "
              f"{pct(f, ref, 5):+.2f} | {pct(f, ref, 4):+.2f} | {dt:.1f} |")
    print()


def seed_ship():
    from solvers.squat import run_squat_study

    W, H, y = 300.0, 19.65, 90.0
    rect = [[-W / 2, 0.0], [-W / 2, -H], [W / 2, -H], [W / 2, 0.0]]
    img = run_squat_study("mega-jumbo", {"width_m": W, "depth_m": H}, [y], gm_m=5.0, mesh="coarse")["results"][0]
    print("### Seed ship (MEGA JUMBO, coarse mesh, 588 hull panels) in a 300 m x 19.65 m rectangle as a polyline, "
          "offset 90 m, 1.75 m under the keel\n")
    print("Through `run_squat_study` with the automatic panelling at the panel bound "
          "`MAX_CANAL_PANELS` given; ratios to the image solver's results.\n")
    print("| bound | canal panels | sinkage | F3 | F2 | F6 | trim | sinkage_max | time s |")
    print("|---:|---:|---:|---:|---:|---:|---:|---:|---:|")
    keep = pc.MAX_CANAL_PANELS
    try:
        for bound in (1000, 2000, 3000):
            pc.MAX_CANAL_PANELS = bound
            t = time.perf_counter()
            out = run_squat_study("mega-jumbo", {"points_y_z_m": rect}, [y], gm_m=5.0, mesh="coarse")
            r = out["results"][0]
            q = [r[k] / img[k] for k in ("sinkage_m", "F3_N", "F2_N", "F6_Nm", "trim_rad", "sinkage_max_m")]
            print(f"| {bound} | {out['n_unknowns'] - out['n_panels']} | " + " | ".join(f"{v:.4f}" for v in q)
                  + f" | {time.perf_counter() - t:.1f} |")
    finally:
        pc.MAX_CANAL_PANELS = keep
    print()


def main() -> None:
    print("# Panelled canal against the image Green function\n")
    print("Generated by `docs/validation/panelled_canal_convergence.py` "
          "(OMP_NUM_THREADS=1, one core). Differences are (panelled - image) / |image| for the same hull mesh "
          "(F3 < 0 here, so dF3 > 0 is a smaller sinkage force; F2, F6 > 0: toward the near wall, bow to port); "
          "canal panelling 'base b, ratio r' = base panels b m over the ship, refined until each side is at most "
          "r x its distance to the hull; 'uniform' = no refinement (ratio 100). Truncation: the default "
          "(hull ends + max(width, depth)) unless given.\n")
    print("## Convergence\n")
    confined = RectangularCanal(6.0, 1.2)
    hull = skewed(wigley(12.0, 1.6, 1.0, 1.0, 16, 4, below_waterline=True), 12.0)
    grading = [("base 1.2, ratio 2", dict(panel_size_m=1.2, distance_ratio=2.0)),
               ("base 0.6, ratio 1", dict(panel_size_m=0.6, distance_ratio=1.0)),
               ("base 0.3, ratio 0.5", dict(panel_size_m=0.3, distance_ratio=0.5))]
    case("Confined: skewed Wigley 12 m x 1.6 m x 1 m (16 x 4 per side) in a 6 m x 1.2 m canal, offset 1 m "
         "(0.2 m under the keel, 1.2 m to the near wall)", hull, confined, 1.0,
         grading + [("uniform 0.6", dict(panel_size_m=0.6, distance_ratio=100.0)),
                    ("uniform 0.3", dict(panel_size_m=0.3, distance_ratio=100.0)),
                    ("uniform 0.15", dict(panel_size_m=0.15, distance_ratio=100.0)),
                    ("base 0.3, ratio 1, truncation 3 Lpp", dict(panel_size_m=0.3, distance_ratio=1.0,
                                                                 truncation_lpp=3.0)),
                    ("automatic (default)", {})])
    fine_hull = skewed(wigley(12.0, 1.6, 1.0, 1.0, 32, 8, below_waterline=True), 12.0)
    case("Confined, hull refined: the same with 32 x 8 panels per side", fine_hull, confined, 1.0, grading)
    sph = skewed(spheroid(6.0, 2.0, 8, below_waterline=True), 12.0)
    case("Open: skewed spheroid 12 m x 4 m (192 panels) in a 30 m x 12 m canal, offset 8 m", sph,
         RectangularCanal(30.0, 12.0), 8.0,
         [("base 4, ratio 2", dict(panel_size_m=4.0, distance_ratio=2.0)),
          ("base 2, ratio 1", dict(panel_size_m=2.0, distance_ratio=1.0)),
          ("base 1, ratio 0.5", dict(panel_size_m=1.0, distance_ratio=0.5)),
          ("base 2, ratio 1, truncation 4.5 Lpp", dict(panel_size_m=2.0, distance_ratio=1.0, truncation_lpp=4.5)),
          ("automatic (default)", {})])
    if os.path.isdir(os.environ.get("FAIRWAY_HULL_DATA", "/work/shared/hulls")):
        os.environ.setdefault("FAIRWAY_HULL_DATA", "/work/shared/hulls")
        seed_ship()
    print(NOTES)


if __name__ == "__main__":
    main()

"""What the paper's Table 2 (de Koning Gans, MASHCON 2) is consistent with.

Two studies on the seed case (canal 600 m x 19.65 m, offsets 0/75/150/225 m,
1 m/s, GM 5 m), beside Fairway's converged double-body solution and Table 2:

1. **Truncated image series.** The canal's Green function (exact, with tails
   and modal forms, solvers/squat/green.py) replaced by a plainly truncated
   sum of mirror images of every source panel: double-body copies in depth
   (z' + 2hk and -z' + 2hk, |k| <= K) times wall copies (y' + 2Wm, |m| <= M,
   and the wall mirrors W(2m+1) - y', m = -M-1..M), or every copy whose centre
   lies within a radius R of the ship. Each image is an explicit field-point
   isometry integrated over the panels by the solver's own kernel
   (DoubleBodySolver._assemble_part with part 0: no remainder), so the only
   change from the production solver is the truncation.
2. **Real hull lines.** DTC, KCS and the FHR 8000 TEU container ship stretched
   affinely to the paper's Lpp, B, T (x, y, z scaled separately; C_b stays
   the real hull's), in the same canal, beside the catalogue mega-jumbo
   (a parametric hull designed to the paper's coefficients).

Nothing is fitted to Table 2: the truncations are a fixed ladder, the hulls
are the published lines.

    OMP_NUM_THREADS=1 FAIRWAY_HULL_DATA=/work/shared/hulls \
        python docs/validation/squat_table2_consistency.py > docs/validation/squat_table2_consistency.md

(FAIRWAY_HULL_DATA defaults to ../shared/hulls beside the repository.) About 7 minutes with
OMP_NUM_THREADS=1 (395 s on the shared machine).
``--cache PATH`` pickles the computed tables after computing and, if PATH exists, renders from it
instead of computing (to re-render the conclusions; the run time printed is the computing run's).
"""
from __future__ import annotations

import dataclasses
import math
import os
import sys
import time
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[2]
os.environ.setdefault("FAIRWAY_HULL_DATA", str(ROOT.parent / "shared" / "hulls"))
sys.path.insert(0, str(ROOT))

from solvers.hull.mesh import Mesh  # noqa: E402
from solvers.hull.panelling import MESH_DENSITIES, panel_wetted_hull  # noqa: E402
from solvers.hull.vessel import load_vessel  # noqa: E402
from solvers.squat import run_squat_study  # noqa: E402
from solvers.squat.canal import RectangularCanal  # noqa: E402
from solvers.squat.double_body import DoubleBodySolver, FlowSolution  # noqa: E402
from solvers.squat.squat import squat_from_forces  # noqa: E402
from solvers.squat.study import prepare  # noqa: E402

WIDTH_M, DEPTH_M = 600.0, 19.65
CANAL = {"width_m": WIDTH_M, "depth_m": DEPTH_M}
OFFSETS_M = [0.0, 75.0, 150.0, 225.0]
GM_M = 5.0
T2_SINKAGE_MM = [13.49, 13.69, 14.64, 18.72]
T2_F3_MN = [-2.246, -2.280, -2.438, -3.111]
T2_TRIM_URAD = [11.88, 12.06, 13.04, 18.89]
PAPER = {"lpp_m": 364.9, "beam_m": 57.0, "draft_m": 17.0, "displacement_m3": 242911.0}

# study 1 ladders
K_LADDER = [5, 10, 20, 40, 80, 160]  # depth copies |k| <= K
M_LADDER = [None, 0, 1, 2, 5, 10]  # wall copies; None: no walls (infinitely wide canal)
R_LADDER_M = [300.0, 600.0, 1200.0, 2400.0, 4800.0, 9600.0]  # radius truncation
R_LADDER_MEDIUM_M = [300.0, 600.0, 1200.0, 2400.0, 4800.0]
K_LADDER_MEDIUM = [5, 10, 20, 40]
M_LADDER_MEDIUM = [None, 0, 2]


# ----------------------------------------------------------------------------- study 1: truncated image series

def z_copy_maps(k: int, h: float) -> list[tuple[float, float]]:
    """Field-point z maps (sz, tz) of depth copy k of the double body: the
    images z' + 2hk and -z' + 2hk (1/|x - I(c)| = 1/|I^-1(x) - c|)."""
    return [(1.0, -2.0 * h * k), (-1.0, 2.0 * h * k)]


def y_copies(W: float, y0: float, m_lo: int, m_hi: int, with_mirrors: bool = True):
    """Wall copies in the ship's y (canal centre at -y0): translations
    y' + 2Wm (field map y -> y - 2Wm) for |m| in [m_lo, m_hi] and wall
    mirrors W(2m+1) - 2 y0 - y' (an involution) for m in [-m_hi-1, m_hi]
    not in [-m_lo, m_lo-1]. Returns [(sy, ty, centre_y)]."""
    out = []
    for m in range(-m_hi, m_hi + 1):
        if abs(m) >= m_lo:
            out.append((1.0, -2.0 * W * m, 2.0 * W * m))
    if with_mirrors:
        for m in range(-m_hi - 1, m_hi + 1):
            if not (-m_lo <= m <= m_lo - 1):
                c = W * (2 * m + 1) - 2.0 * y0
                out.append((-1.0, c, c))
    return out


def product_maps(ys, zs) -> tuple[np.ndarray, bool]:
    """Rows (sy, ty, sz, tz) of all y x z copies, the identity first if present."""
    rows = [(sy, ty, sz, tz) for sy, ty, *_ in ys for sz, tz in zs]
    ident = (1.0, 0.0, 1.0, 0.0)
    own_first = ident in rows
    if own_first:
        rows.remove(ident)
        rows.insert(0, ident)
    return np.array(rows, float).reshape(-1, 4), own_first


class TruncatedSeries:
    """Double-body solution of one wetted hull with a truncated image sum.

    Uses the production solver's kernel and surface gradient; the matrices
    are sums over image shells so a ladder of truncations costs one pass."""

    def __init__(self, wet: Mesh, ship, h: float = DEPTH_M, W: float = WIDTH_M):
        self.solver = DoubleBodySolver(wet, RectangularCanal(W, h))
        self.ship, self.h, self.W = ship, h, W
        n = self.solver.mesh.normals
        self.onset = np.array([-1.0, 0.0, 0.0])
        self.sigma = -(n @ self.onset)
        self.n_maps = 0

    def block(self, ys, zs, offset_m: float):
        """(S, D) of the images ys x zs (unit source, 1/(4 pi) included)."""
        maps, own_first = product_maps(ys, zs)
        n = self.solver.n_panels
        if len(maps) == 0:
            return np.zeros((n, n)), np.zeros((n, n))
        self.n_maps += len(maps)
        return self.solver._assemble_part(maps, 0, float(offset_m), own_first, True)

    def result(self, S, D, offset_m: float):
        """Squat (SquatResult at 1 m/s) from the assembled (S, D)."""
        phi = np.linalg.solve(D, S @ self.sigma)
        n = self.solver.mesh.normals
        vel = self.onset - (n @ self.onset)[:, None] * n + self.solver.gradient().apply(phi)
        f = FlowSolution(self.solver.mesh, 1.0, phi, vel, self.solver._arrays[2]).forces()
        return squat_from_forces(f, self.ship, self.h, offset_m, 1.0)

    def rectangle(self, offset_m: float, k_ladder, m_ladder) -> dict:
        """{(K, M): SquatResult} over the ladders (M None: no walls)."""
        levels = []  # y shells: (M, the copies added at this level)
        seen: set = set()
        for M in m_ladder:
            full = (y_copies(self.W, offset_m, 0, 0, with_mirrors=False) if M is None
                    else y_copies(self.W, offset_m, 0, M))
            shell = [c for c in full if c[:2] not in seen]
            seen.update(c[:2] for c in shell)
            levels.append((M, shell))
        acc = [None] * len(levels)
        out = {}
        k_prev = -1
        for K in k_ladder:
            zs = [zm for k in range(-K, K + 1) if abs(k) > k_prev for zm in z_copy_maps(k, self.h)]
            for i, (_, ys) in enumerate(levels):
                S, D = self.block(ys, zs, offset_m)
                acc[i] = (S, D) if acc[i] is None else (acc[i][0] + S, acc[i][1] + D)
            S = np.zeros_like(acc[0][0])
            D = np.zeros_like(acc[0][1])
            for i, (M, _) in enumerate(levels):
                S = S + acc[i][0]
                D = D + acc[i][1]
                out[(K, M)] = self.result(S, D, offset_m)
            k_prev = K
        return out

    def radius(self, offset_m: float, r_ladder) -> dict:
        """{R: SquatResult}: every double-body copy whose centre (y, 2hk) in
        the ship's cross-plane lies within R of the ship."""
        r_max = max(r_ladder)
        m_max = int(math.ceil(r_max / (2.0 * self.W))) + 1
        k_max = int(math.ceil(r_max / (2.0 * self.h))) + 1
        ycs = y_copies(self.W, offset_m, 0, m_max)
        copies = []  # (distance, (sy, ty), k)
        for sy, ty, cy in ycs:
            for k in range(-k_max, k_max + 1):
                copies.append((math.hypot(cy, 2.0 * self.h * k), (sy, ty, cy), k))
        out = {}
        S = D = None
        r_prev = -1.0
        for R in sorted(r_ladder):
            shell = [c for c in copies if r_prev < c[0] <= R]
            by_y = {}
            for _, yc, k in shell:
                by_y.setdefault(yc, []).extend(z_copy_maps(k, self.h))
            for yc, zs in by_y.items():
                s_, d_ = self.block([yc], zs, offset_m)
                S, D = (s_, d_) if S is None else (S + s_, D + d_)
            out[R] = self.result(S, D, offset_m)
            r_prev = R
        return out


def richardson(coarse: float, fine: float, ratio: float, p: float) -> float:
    """Extrapolation of a series with error ~ N^-p from N and ratio*N."""
    return fine + (fine - coarse) / (ratio**p - 1.0)


def observed_order(a: float, b: float, c: float, ratio: float) -> float | None:
    """p from three terms at N, rN, r^2 N (None if not monotone)."""
    d1, d2 = b - a, c - b
    if d1 == 0 or d2 == 0 or d1 / d2 <= 1:
        return None
    return math.log(d1 / d2) / math.log(ratio)


def _mm(x):
    return f"{x * 1e3:.2f}"


def study_truncated(mesh_name: str, k_ladder, m_ladder, r_ladder, out: list[str]) -> dict:
    v = load_vessel("mega-jumbo")
    _, _, _, ship, _ = prepare(v, CANAL, OFFSETS_M, 1.0, GM_M, None, mesh_name)
    wet = panel_wetted_hull(v.hull.mesh, v.draft_m, n_panels=MESH_DENSITIES[mesh_name])
    t0 = time.perf_counter()
    ts = TruncatedSeries(wet, ship)
    rect = {y: ts.rectangle(y, k_ladder, m_ladder) for y in OFFSETS_M} if k_ladder else {}
    rad = {y: ts.radius(y, r_ladder) for y in OFFSETS_M} if r_ladder else {}
    elapsed = time.perf_counter() - t0
    conv = run_squat_study(v, CANAL, OFFSETS_M, gm_m=GM_M, mesh=mesh_name)["results"]
    open_w = run_squat_study(v, {"width_m": "inf", "depth_m": DEPTH_M}, [0.0], gm_m=GM_M, mesh=mesh_name)["results"][0]
    s_conv = [r["sinkage_m"] for r in conv]
    f3_conv = [r["F3_N"] for r in conv]
    out.append(f"\n### Mesh {mesh_name} ({ts.solver.n_panels} panels)\n")
    out.append(f"{ts.n_maps} image maps integrated over all panels, {elapsed:.0f} s. Converged Fairway values "
               f"(`run_squat_study(..., mesh=\"{mesh_name}\")`, exact Green function): sinkage "
               + ", ".join(_mm(s) for s in s_conv) + " mm at offsets 0/75/150/225 m; in an infinitely wide canal "
               f"of the same depth {_mm(open_w['sinkage_m'])} mm.\n")
    if rect:
        out.append("#### Rectangular truncation: sinkage at the centre line [mm] (Table 2: 13.49)\n")
        out.append("Rows: depth copies |k| <= K (images z' + 2hk, -z' + 2hk). Columns: wall copies, "
                   "translations |m| <= M and wall mirrors m = -M-1..M (M = 0: the two nearest wall mirrors "
                   "only); 'no walls': none at all (compare with the infinitely wide canal).\n")
        labels = ["no walls" if M is None else f"M = {M}" for M in m_ladder]
        out.append("| K | " + " | ".join(labels) + " |\n|---|" + "---|" * len(labels))
        for K in k_ladder:
            out.append(f"| {K} | " + " | ".join(_mm(rect[0.0][(K, M)].sinkage_m) for M in m_ladder) + " |")
        out.append("")
        # Richardson in 1/K at each M from the last three K
        out.append("Convergence in K (last three K, ratio 2): observed order p and the extrapolated "
                   "centre-line sinkage [mm]; converged reference in the last column.\n")
        out.append("| walls | s(K=" + str(k_ladder[-3]) + ") | s(K=" + str(k_ladder[-2]) + ") | s(K="
                   + str(k_ladder[-1]) + ") | p | extrapolated (p observed) | extrapolated (p = 1) | reference "
                     "|\n|---|---|---|---|---|---|---|---|")
        for M in m_ladder:
            a, b, c = (rect[0.0][(K, M)].sinkage_m for K in k_ladder[-3:])
            p = observed_order(a, b, c, 2.0)
            ex = richardson(b, c, 2.0, p) if p else float("nan")
            ex1 = richardson(b, c, 2.0, 1.0)
            ref = _mm(open_w["sinkage_m"]) + " (inf. wide)" if M is None else _mm(s_conv[0]) + " (all walls)"
            out.append(f"| {'none' if M is None else 'M = ' + str(M)} | {_mm(a)} | {_mm(b)} | {_mm(c)} | "
                       f"{'-' if p is None else f'{p:.2f}'} | {_mm(ex) if p else '-'} | {_mm(ex1)} | {ref} |")
        out.append("")
        Mw = max(m for m in m_ladder if m is not None)
        out.append(f"#### All offsets with walls M = {Mw}: sinkage [mm], F3 [MN], s(y)/s(0)\n")
        out.append("| K | " + " | ".join(f"s({y:g})" for y in OFFSETS_M) + " | "
                   + " | ".join(f"F3({y:g})" for y in OFFSETS_M) + " | s75/s0 | s150/s0 | s225/s0 |\n|---|"
                   + "---|" * 11)
        for K in k_ladder:
            rs = [rect[y][(K, Mw)] for y in OFFSETS_M]
            out.append(f"| {K} | " + " | ".join(_mm(r.sinkage_m) for r in rs) + " | "
                       + " | ".join(f"{r.F3_N * 1e-6:.3f}" for r in rs) + " | "
                       + " | ".join(f"{r.sinkage_m / rs[0].sinkage_m:.3f}" for r in rs[1:]) + " |")
        _ref_rows(out, s_conv, f3_conv, 11)
    if rad:
        out.append("#### Radius truncation: every double-body copy within R of the ship\n")
        out.append("(The copy centres form a lattice of spacing 2h = 39.3 m in depth and W = 600 m across; "
                   "for R < 600 m - 2y there are no wall images.)\n")
        out.append("| R [m] | " + " | ".join(f"s({y:g}) [mm]" for y in OFFSETS_M) + " | "
                   + " | ".join(f"F3({y:g}) [MN]" for y in OFFSETS_M) + " | s75/s0 | s150/s0 | s225/s0 "
                                                                        "| trim(0) [urad] |\n|---|"
                   + "---|" * 12)
        for R in r_ladder:
            rs = [rad[y][R] for y in OFFSETS_M]
            out.append(f"| {R:g} | " + " | ".join(_mm(r.sinkage_m) for r in rs) + " | "
                       + " | ".join(f"{r.F3_N * 1e-6:.3f}" for r in rs) + " | "
                       + " | ".join(f"{r.sinkage_m / rs[0].sinkage_m:.3f}" for r in rs[1:])
                       + f" | {rs[0].trim_rad * 1e6:.2f} |")
        _ref_rows(out, s_conv, f3_conv, 12, trim=[conv[0]["trim_rad"]])
        out.append("Richardson in 1/R from the last two radii (p = 1) and with the order "
                   "observed from the last three:\n")
        out.append("| offset [m] | s(R=" + f"{r_ladder[-2]:g}" + ") | s(R=" + f"{r_ladder[-1]:g}"
                   + ") | extrapolated p = 1 | p observed | extrapolated (p observed) | converged | "
                     "extrapolated / converged - 1 |"
                   "\n|---|---|---|---|---|---|---|---|")
        for i, y in enumerate(OFFSETS_M):
            a, b, c = (rad[y][R].sinkage_m for R in r_ladder[-3:])
            ex1 = richardson(b, c, 2.0, 1.0)
            p = observed_order(a, b, c, 2.0)
            exp_ = richardson(b, c, 2.0, p) if p else float("nan")
            out.append(f"| {y:g} | {_mm(b)} | {_mm(c)} | {_mm(ex1)} | {'-' if p is None else f'{p:.2f}'} | "
                       f"{_mm(exp_) if p else '-'} | {_mm(s_conv[i])} | {(ex1 / s_conv[i] - 1) * 100:+.2f} % |")
        out.append("")
    return {"rect": rect, "rad": rad, "conv": conv, "open": open_w}


def _ref_rows(out, s_conv, f3_conv, ncols, trim=None):
    rat = [s / s_conv[0] for s in s_conv[1:]]
    row = ("| converged | " + " | ".join(_mm(s) for s in s_conv) + " | "
           + " | ".join(f"{f * 1e-6:.3f}" for f in f3_conv) + " | " + " | ".join(f"{r:.3f}" for r in rat))
    t2 = ("| Table 2 | " + " | ".join(f"{s:.2f}" for s in T2_SINKAGE_MM) + " | "
          + " | ".join(f"{f:.3f}" for f in T2_F3_MN) + " | "
          + " | ".join(f"{s / T2_SINKAGE_MM[0]:.3f}" for s in T2_SINKAGE_MM[1:]))
    if trim is not None:
        row += f" | {trim[0] * 1e6:.2f}"
        t2 += f" | {T2_TRIM_URAD[0]:.2f}"
    out.append(row + " |")
    out.append(t2 + " |\n")


# ----------------------------------------------------------------------------- study 2: real hull lines

FHR_DEFINITION = {
    "name": "fhr-container",
    "description": "FHR 8000 TEU container-ship model (MASHCON 2009 bank-effect open data), model scale",
    "lpp_m": 4.10,  # not stated by the source; about 4.10 m from the geometry (shared/hulls/README.md)
    "draft_m": 0.180,
    "hull": {"mesh": "fhr-container/hull.stl.gz", "x_origin": "aft_perpendicular", "z_origin": "keel"},
}


def stretched_vessel(v, lpp_m: float, beam_m: float, draft_m: float, gm_m: float, name: str):
    """``v`` with its hull stretched affinely about midship, centre line and
    keel (x by lpp_m / Lpp, y by beam_m / B, z by draft_m / T): C_b, C_wp,
    LCB/Lpp and the shape of every section stay those of ``v``."""
    f = np.array([lpp_m / v.lpp_m, beam_m / v.beam_m, draft_m / v.draft_m])
    m = v.hull.mesh
    mesh = Mesh(m.vertices * f, m.faces, name, dict(m.meta))
    hull = dataclasses.replace(v.hull, mesh=mesh, lpp_m=lpp_m, beam_m=beam_m, depth_m=v.hull.depth_m * f[2],
                               design_draft_m=draft_m, name=name, deck_edge_m=None, bulwark=None, freeing_ports=[])
    return dataclasses.replace(v, name=name, lpp_m=lpp_m, beam_m=beam_m, draft_m=draft_m, depth_m=v.depth_m * f[2],
                               kg_m=None, gm_m=gm_m, hull=hull, _upright=None)


def wetted_closure_m2(v) -> tuple[float, float]:
    """|sum n_x A| of the medium wetted panels and of the exact clip of the
    hull below the waterline (m^2)."""
    from solvers.hull.hydrostatics import clip_at_waterline

    wet = panel_wetted_hull(v.hull.mesh, v.draft_m, n_panels=MESH_DENSITIES["medium"])
    clip = clip_at_waterline(v.hull.mesh, v.draft_m).mesh
    return (abs(float(wet.normals[:, 0] @ wet.areas)), abs(float(clip.normals[:, 0] @ clip.areas)))


def study_real_lines(out: list[str]) -> list:
    t0 = time.perf_counter()
    sources = [("mega-jumbo (catalogue, parametric)", "mega-jumbo"), ("DTC", "dtc"), ("KCS", "kcs-model"),
               ("FHR 8000 TEU", FHR_DEFINITION)]
    rows = []
    closure = {}
    for label, src in sources:
        v0 = load_vessel(src)
        v = v0 if src == "mega-jumbo" else stretched_vessel(v0, PAPER["lpp_m"], PAPER["beam_m"], PAPER["draft_m"], GM_M,
                                                             f"{v0.name}-stretched")
        hs0 = v0.upright_hydrostatics()
        hs = v.upright_hydrostatics()
        study = run_squat_study(v, CANAL, OFFSETS_M, gm_m=GM_M, mesh="medium")
        rows.append((label, v0, hs0, hs, study))
        closure[label] = wetted_closure_m2(v)
    elapsed = time.perf_counter() - t0
    L, B, T = PAPER["lpp_m"], PAPER["beam_m"], PAPER["draft_m"]
    out.append(f"Medium meshes, {elapsed:.0f} s for the four studies. Factors: x by 364.9 / Lpp, y by 57 / B, "
               "z by 17 / T of each hull's own particulars (DTC 355 / 51 / 14.5 m full scale; KCS model 4.367 / "
               "0.611 / 0.205 m; FHR model Lpp 4.10 m (not stated by the source; from the geometry, "
               "shared/hulls/README.md), B 0.531 m from the mesh, T 0.180 m).\n")
    out.append("#### The stretched hulls\n")
    out.append("Closure: |sum n_x A| over the medium wetted panels (the x-projected area that does not cancel; "
               "zero for a closed double body, whose net source must vanish for the image Green function), beside "
               "the same for the exact clip of the hull at the waterline.\n")
    out.append("| hull | scale factors x, y, z | V [m^3] | C_b | C_wp | LCB [% Lpp] | LCF [% Lpp] "
               "| I_f [1e8 m^4] | panels "
               "| closure panels / clip [m^2] |\n|---|---|---|---|---|---|---|---|---|---|")
    for label, v0, _hs0, hs, st in rows:
        f = (L / v0.lpp_m, B / v0.beam_m, T / v0.draft_m)
        out.append(f"| {label} | {f[0]:.4g}, {f[1]:.4g}, {f[2]:.4g} | {hs.displacement_m3:.0f} | "
                   f"{hs.displacement_m3 / (L * B * T):.4f} | {hs.waterplane_area_m2 / (L * B):.4f} | "
                   f"{hs.lcb_m / L * 100:+.2f} | {hs.lcf_m / L * 100:+.2f} | "
                   f"{hs.if_m4 * 1e-8:.3f} | {st['n_panels']} | "
                   f"{closure[label][0]:.2f} / {closure[label][1]:.2g} |")
    out.append(f"| paper (Table 1) | - | {PAPER['displacement_m3']:.0f} | 0.6870 | 0.8126 | -1.55 "
               "| -4.51 | 1.38 | - | - |\n")
    out.append("#### Squat at 1 m/s\n")
    out.append("Sinkage s at midship [mm] per offset; s x V_paper / V: the sinkage scaled to the paper's "
               "displacement 242911 m^3 (Tuck: s proportional to V / L^2 at fixed depth Froude number, and L is the "
               "same for all); relative to mega-jumbo: (s / V) / (s / V)_mega-jumbo at the centre line.\n")
    out.append("| hull | " + " | ".join(f"s({y:g})" for y in OFFSETS_M) + " | s225/s0 | F3(0) [MN] | trim(0) [urad] | "
               "s(0) x V_paper / V | (s/V) rel. mega-jumbo | s(0) / Table 2 | s(0) x V_paper/V / Table 2 |\n|---|"
               + "---|" * 11)
    ref = rows[0][3].displacement_m3, rows[0][4]["results"][0]["sinkage_m"]
    for label, _v0, _hs0, hs, st in rows:
        rs = st["results"]
        s0 = rs[0]["sinkage_m"]
        V = hs.displacement_m3
        scaled = s0 * PAPER["displacement_m3"] / V
        rel = (s0 / V) / (ref[1] / ref[0])
        out.append(f"| {label} | " + " | ".join(_mm(r["sinkage_m"]) for r in rs) + f" | {rs[3]['sinkage_m'] / s0:.3f} "
                                                                                   "| "
                   f"{rs[0]['F3_N'] * 1e-6:.3f} | {rs[0]['trim_rad'] * 1e6:.2f} | {_mm(scaled)} | {rel:.3f} | "
                   f"{s0 * 1e3 / T2_SINKAGE_MM[0]:.3f} | {scaled * 1e3 / T2_SINKAGE_MM[0]:.3f} |")
    out.append("| Table 2 | " + " | ".join(f"{s:.2f}" for s in T2_SINKAGE_MM)
               + f" | {T2_SINKAGE_MM[3] / T2_SINKAGE_MM[0]:.3f} | {T2_F3_MN[0]:.3f} | "
                 f"{T2_TRIM_URAD[0]:.2f} | 13.49 | - | 1 | 1 |\n")
    tuck = 1.46 * PAPER["displacement_m3"] / L**2 * (1.0 / (9.81 * DEPTH_M)) / math.sqrt(1 - 1.0 / (9.81 * DEPTH_M))
    out.append(f"Tuck's open-water slender-body estimate 1.46 V/L^2 F_nh^2 / sqrt(1 - F_nh^2) for the paper's V: "
               f"{tuck * 1e3:.2f} mm (no canal walls).\n")
    return [(label, hs0, hs, study, closure[label]) for label, v0, hs0, hs, study in rows]


def main() -> None:
    import argparse
    import pickle

    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("meshes", nargs="*", default=["coarse", "medium"])
    ap.add_argument("--cache", help="pickle of the computed tables: written after computing, read instead of "
                                    "computing if it exists (to re-render the conclusions)")
    args = ap.parse_args()
    mesh_list = args.meshes
    if args.cache and Path(args.cache).is_file():
        with open(args.cache, "rb") as fh:
            body, res, rows, total, threads = pickle.load(fh)
    else:
        body, res, rows, total = compute(mesh_list)
        threads = os.environ.get("OMP_NUM_THREADS", "unset")
        if args.cache:
            with open(args.cache, "wb") as fh:
                pickle.dump((body, res, rows, total, threads), fh)
    print("# Seed squat case: what Table 2 is consistent with\n")
    print("Generated by `docs/validation/squat_table2_consistency.py` "
          f"(OMP_NUM_THREADS={threads}, meshes {', '.join(mesh_list)}); "
          f"run time {total:.0f} s on the shared 2-core machine. Seed case: mega-jumbo (catalogue parametric hull to "
          "the paper's coefficients), canal 600 m x 19.65 m, offsets 0/75/150/225 m, 1 m/s, GM 5 m. "
          "Table 2 from docs/physics.md part B. Nothing here is fitted to Table 2.\n")
    print("\n".join(body + conclusions(res, rows)))


def compute(mesh_list):
    """All tables (markdown lines), the study results, and the run time (s)."""
    t_start = time.perf_counter()
    body: list[str] = []
    body.append("## 1. Truncated image series\n")
    body.append("The production Green function sums every image exactly (direct images with an analytic "
                "Euler-Maclaurin tail near the column, the modal form farther away, the wall images in closed form; "
                "solvers/squat/green.py). Here the same panels, kernel, surface gradient and force integration are "
                "used with the Green function replaced by a plain finite sum of 1/r over the images listed, "
                "nothing added for the rest. The net source of each double-body copy is zero (to round-off), "
                "so the sum has a limit; a copy at distance r acts on the hull as an x-dipole "
                "whose potential varies across "
                "the hull by ~ L/r^3, and "
                "on a two-dimensional lattice of copies (depth and walls) the part beyond R is ~ 1/R: that is the "
                "canal's return flow (blockage), which a truncated sum misses in proportion. Along the depth "
                "direction alone (an infinitely wide canal) the copies form a line and the missing part falls "
                "like 1/K^2 once 2hK is well beyond the ship's half length.\n")
    res = {}
    for mesh_name in mesh_list:
        if mesh_name == "coarse":
            res[mesh_name] = study_truncated(mesh_name, K_LADDER, M_LADDER, R_LADDER_M, body)
        else:
            res[mesh_name] = study_truncated(mesh_name, K_LADDER_MEDIUM, M_LADDER_MEDIUM, R_LADDER_MEDIUM_M, body)
    body.append("## 2. Real hull lines stretched to the paper's Lpp, B, T\n")
    rows = study_real_lines(body)
    return body, res, rows, time.perf_counter() - t_start


NEAR_TABLE2 = 0.03  # "lands near Table 2": centre-line sinkage within 3 %
CLOSURE_BAD_M2 = 1.0  # a wetted mesh whose x-projected areas fail to cancel by more than this is not a closed body


def near_table2(rect: dict, rad: dict) -> list[tuple[str, list]]:
    """Truncations whose centre-line sinkage is within NEAR_TABLE2 of Table 2."""
    hits = []
    s_t2 = T2_SINKAGE_MM[0] * 1e-3
    keys = sorted({k for y in rect for k in rect[y]}, key=lambda k: (k[0], -1 if k[1] is None else k[1]))
    for K, M in keys:
        rs = [rect[y][(K, M)] for y in OFFSETS_M]
        if abs(rs[0].sinkage_m / s_t2 - 1) <= NEAR_TABLE2:
            hits.append((f"K = {K}, " + ("no walls" if M is None else f"M = {M}"), rs))
    for R in sorted({R for y in rad for R in rad[y]}):
        rs = [rad[y][R] for y in OFFSETS_M]
        if abs(rs[0].sinkage_m / s_t2 - 1) <= NEAR_TABLE2:
            hits.append((f"R = {R:g} m", rs))
    return hits


def conclusions(res, rows) -> list[str]:
    """The closing section, its figures taken from the results above."""
    out = ["## Conclusions\n"]
    c = res["coarse"]
    med = res.get("medium")
    s_c = [r["sinkage_m"] for r in c["conv"]]
    # 1. convergence
    out.append("### What is converged\n")
    rad = c["rad"]
    Rs = sorted(rad[0.0])
    ex = [richardson(rad[y][Rs[-2]].sinkage_m, rad[y][Rs[-1]].sinkage_m, 2.0, 1.0) for y in OFFSETS_M]
    dev = [(e / s - 1) * 100 for e, s in zip(ex, s_c, strict=False)]
    line = (f"* The plainly truncated image sum converges to Fairway's image Green function. On the coarse mesh the "
            f"radius truncation at R = {Rs[-1]:g} m still misses "
            + ", ".join(f"{(1 - rad[y][Rs[-1]].sinkage_m / s) * 100:.1f}" for y, s in zip(OFFSETS_M, s_c, strict=False))
            + " % of the converged sinkage at 0/75/150/225 m, against "
            + ", ".join(f"{(1 - rad[y][Rs[-2]].sinkage_m / s) * 100:.1f}" for y, s in zip(OFFSETS_M, s_c, strict=False))
            + f" % at R = {Rs[-2]:g} m (error ~ 1/R); "
            f"Richardson in 1/R from those two radii gives the converged value to "
            + ", ".join(f"{d:+.2f}" for d in dev) + " %.")
    if med is not None and med["rad"]:
        mr = med["rad"]
        mR = sorted(mr[0.0])
        s_m = [r["sinkage_m"] for r in med["conv"]]
        exm = [richardson(mr[y][mR[-2]].sinkage_m, mr[y][mR[-1]].sinkage_m, 2.0, 1.0) for y in OFFSETS_M]
        line += (f" Medium mesh, R = {mR[-2]:g} and {mR[-1]:g} m: "
                 + ", ".join(f"{(e / s - 1) * 100:+.2f}" for e, s in zip(exm, s_m, strict=False)) + " %.")
    out.append(line)
    rect = c["rect"][0.0]
    Ks = sorted({k[0] for k in rect})
    a, b, cc = (rect[(K, None)].sinkage_m for K in Ks[-3:])
    p = observed_order(a, b, cc, 2.0)
    out.append(f"* Without walls the depth series converges faster (observed order {p:.2f} "
               f"from K = {Ks[-3]}, {Ks[-2]}, "
               f"{Ks[-1]}): K = {Ks[-1]} is {(cc / c['open']['sinkage_m'] - 1) * 100:+.2f} % from the exact "
               f"infinitely-wide-canal value {_mm(c['open']['sinkage_m'])} mm. With walls the order falls to about 1 "
               "(the table above): the slowly converging part is the two-dimensional lattice of depth and wall "
               "copies, i.e. the canal's blockage (return flow), not the depth images on their own.")
    out.append("* So the converged figure is the limit of the very series a truncated calculation sums; "
               "the tail is the rest of that sum, not a modelling choice. With the mesh: 16.48 mm medium, "
               "16.64 mm Richardson over coarse/medium/fine (squat_convergence.md).\n")
    # 2. near Table 2
    out.append(f"### Truncations that land within {NEAR_TABLE2 * 100:.0f} % of Table 2 at the centre line\n")
    out.append("Every rung of the ladders above whose centre-line sinkage is within "
               f"{NEAR_TABLE2 * 100:.0f} % of 13.49 mm; 'worst offset' is the largest |s / Table 2 - 1| over the four "
               "offsets.\n")
    out.append("| mesh | truncation | " + " | ".join(f"s({y:g}) [mm]" for y in OFFSETS_M)
               + " | worst offset | s75/s0 | s150/s0 | s225/s0 | F3(0) / Table 2 | trim(0) [urad] |\n|---|---|"
               + "---|" * 10)
    for mname, r_ in res.items():
        for lab, rs in near_table2(r_["rect"], r_["rad"]):
            worst = max(abs(r.sinkage_m * 1e3 / t - 1) for r, t in zip(rs, T2_SINKAGE_MM, strict=False))
            out.append(f"| {mname} | {lab} | " + " | ".join(_mm(r.sinkage_m) for r in rs) + f" | {worst * 100:.1f} % | "
                       + " | ".join(f"{r.sinkage_m / rs[0].sinkage_m:.3f}" for r in rs[1:])
                       + f" | {rs[0].F3_N * 1e-6 / T2_F3_MN[0]:.3f} | {rs[0].trim_rad * 1e6:.2f} |")
    for mname, r_ in res.items():
        sc_ = [r["sinkage_m"] for r in r_["conv"]]
        worst = max(abs(s_ * 1e3 / t - 1) for s_, t in zip(sc_, T2_SINKAGE_MM, strict=False))
        out.append(f"| {mname} | converged | " + " | ".join(_mm(x) for x in sc_) + f" | {worst * 100:.1f} % | "
                   + " | ".join(f"{x / sc_[0]:.3f}" for x in sc_[1:])
                   + f" | {r_['conv'][0]['F3_N'] * 1e-6 / T2_F3_MN[0]:.3f} | {r_['conv'][0]['trim_rad'] * 1e6:.2f} |")
    out.append("| - | Table 2 | " + " | ".join(f"{x:.2f}" for x in T2_SINKAGE_MM) + " | - | "
               + " | ".join(f"{x / T2_SINKAGE_MM[0]:.3f}" for x in T2_SINKAGE_MM[1:]) + f" | 1 | {T2_TRIM_URAD[0]:.2f} "
                                                                                        "|\n")
    # 3. shape of the difference
    ref = med if med is not None else c
    s_r = [r["sinkage_m"] for r in ref["conv"]]
    name = "medium" if med is not None else "coarse"
    out.append(f"### How Table 2 differs from the converged solution ({name} mesh)\n")
    out.append("| offset [m] | converged [mm] | Table 2 [mm] | converged - Table 2 [mm] | Table 2 / converged "
               "| s(y) - s(0), converged | s(y) - s(0), Table 2 |\n|---|---|---|---|---|---|---|")
    for i, y in enumerate(OFFSETS_M):
        out.append(f"| {y:g} | {_mm(s_r[i])} | {T2_SINKAGE_MM[i]:.2f} | {s_r[i] * 1e3 - T2_SINKAGE_MM[i]:.2f} | "
                   f"{T2_SINKAGE_MM[i] / (s_r[i] * 1e3):.3f} | {(s_r[i] - s_r[0]) * 1e3:.2f} | "
                   f"{T2_SINKAGE_MM[i] - T2_SINKAGE_MM[0]:.2f} |")
    out.append(f"\nThe same hull in an infinitely wide canal of the same depth: {_mm(ref['open']['sinkage_m'])} mm "
               f"(Table 2 / that = {T2_SINKAGE_MM[0] / (ref['open']['sinkage_m'] * 1e3):.3f}).\n")
    # 4. real lines
    out.append("### Real hull lines\n")
    good = [r for r in rows[1:] if r[4][0] <= CLOSURE_BAD_M2]
    bad = [r for r in rows[1:] if r[4][0] > CLOSURE_BAD_M2]
    mj = rows[0]
    s_mj, v_mj = mj[3]["results"][0]["sinkage_m"], mj[2].displacement_m3
    if good:
        s0 = [r[3]["results"][0]["sinkage_m"] for r in good]
        sc = [r[3]["results"][0]["sinkage_m"] * PAPER["displacement_m3"] / r[2].displacement_m3 for r in good]
        rel = [(r[3]["results"][0]["sinkage_m"] / r[2].displacement_m3) / (s_mj / v_mj) for r in good]
        tr = [r[3]["results"][0]["trim_rad"] * 1e6 for r in good]
        out.append(f"* {', '.join(r[0] for r in good)} stretched to 364.9 x 57 x 17 m (C_b "
                   + ", ".join(f"{r[2].displacement_m3 / (PAPER['lpp_m'] * PAPER['beam_m'] * PAPER['draft_m']):.3f}"
                               for r in good)
                   + f"): centre-line sinkage {min(s0) * 1e3:.2f} - {max(s0) * 1e3:.2f} mm as they are, "
                   f"{min(sc) * 1e3:.2f} - {max(sc) * 1e3:.2f} mm scaled to the paper's displacement, i.e. "
                   f"{min(sc) * 1e3 / T2_SINKAGE_MM[0]:.2f} - {max(sc) * 1e3 / T2_SINKAGE_MM[0]:.2f} x Table 2; "
                   f"sinkage per unit displacement {min(rel):.3f} - {max(rel):.3f} x mega-jumbo's. Trim at the centre "
                   f"line {min(tr):.1f} - {max(tr):.1f} urad (mega-jumbo {mj[3]['results'][0]['trim_rad'] * 1e6:.1f}, "
                   f"Table 2 {T2_TRIM_URAD[0]:.2f}).")
    for r in bad:
        out.append(f"* {r[0]}: excluded. Its medium wetted panels leave |sum n_x A| = {r[4][0]:.1f} m^2 uncancelled "
                   f"(the exact clip of the same hull: {r[4][1]:.1g} m^2; the other hulls below "
                   f"{CLOSURE_BAD_M2:g} m^2), "
                   "so the panelled double body is not closed and carries a net source, which the image Green "
                   "function (and any Morino solver) cannot carry; its figures above (a trim of "
                   f"{r[3]['results'][0]['trim_rad'] * 1e6:.0f} urad) are an artefact of that.")
    out.extend(verdict(res, rows))
    return out


def verdict(res, rows) -> list[str]:
    """What Table 2 is and is not consistent with (figures from the results)."""
    c, med = res["coarse"], res.get("medium")
    ref = med if med is not None else c
    s_c = [r["sinkage_m"] * 1e3 for r in c["conv"]]
    s_r = [r["sinkage_m"] * 1e3 for r in ref["conv"]]
    gap = [a - b for a, b in zip(s_r, T2_SINKAGE_MM, strict=False)]
    inc = [(s_r[i] - s_r[0]) for i in range(1, 4)]
    inc_t = [(T2_SINKAGE_MM[i] - T2_SINKAGE_MM[0]) for i in range(1, 4)]
    good = [r for r in rows[1:] if r[4][0] <= CLOSURE_BAD_M2]
    sr = [r[3]["results"][0]["sinkage_m"] * 1e3 / T2_SINKAGE_MM[0] for r in good]
    sv = [r[3]["results"][0]["sinkage_m"] * 1e3 * PAPER["displacement_m3"] / r[2].displacement_m3 / T2_SINKAGE_MM[0]
          for r in good]
    rel = [(r[3]["results"][0]["sinkage_m"] / r[2].displacement_m3)
           / (rows[0][3]["results"][0]["sinkage_m"] / rows[0][2].displacement_m3) for r in good]
    tr = [r[3]["results"][0]["trim_rad"] * 1e6 for r in good]
    trims = [x.trim_rad * 1e6 for r_ in res.values() for part in ("rect", "rad") for y in (0.0,)
             for x in r_[part].get(y, {}).values()]
    k10 = [c["rect"][y].get((10, 0)) for y in OFFSETS_M]
    out = ["### What Table 2 is and is not consistent with\n"]
    out.append("**Not consistent with a converged double-body solution for this hull.** The exact image Green function "
               f"gives {s_c[0]:.2f} / {s_r[0]:.2f} mm at the centre line (coarse / medium, "
               f"{(s_c[0] / T2_SINKAGE_MM[0] - 1) * 100:+.0f} / {(s_r[0] / T2_SINKAGE_MM[0] - 1) * 100:+.0f} %), and "
               "the plainly truncated series converges to exactly that value (Richardson in 1/R above), so the "
               "gap is not a property of the tail or of the modal forms: it is the rest of the same sum.\n")
    if good:
        out.append("**Not consistent with converged solutions for real container-ship lines at the paper's Lpp, B, T "
                   f"either** ({', '.join(r[0] for r in good)}): {min(sr):.2f} - {max(sr):.2f} x Table 2 as they are, "
                   f"{min(sv):.2f} - {max(sv):.2f} x at the paper's displacement. Per unit displacement the real lines "
                   f"lie within {min(rel) - 1:+.1%} .. {max(rel) - 1:+.1%} of the parametric mega-jumbo, an order of "
                   "magnitude less than the gap: the parametric hull is not why Fairway sits above the table. "
                   f"({len(good)} hulls, not a survey"
                   + ("; " + ", ".join(r[0] for r in rows[1:] if r[4][0] > CLOSURE_BAD_M2) + " could not be "
                                                                                             "used, see above"
                      if len(good) < len(rows) - 1 else "") + ".)\n")
    if all(k10):
        w = max(abs(r.sinkage_m * 1e3 / t - 1) for r, t in zip(k10, T2_SINKAGE_MM, strict=False))
        line = ("**Consistent with a calculation that leaves out most of the canal's return flow.** "
                "A plain truncation at the first natural cut - depth copies |k| <= 10 (images to +-393 m, about "
                "one ship length, in depth) and only the first mirror image in each wall (M = 0) - gives "
                + " / ".join(_mm(r.sinkage_m) for r in k10) + " mm against Table 2's "
                + " / ".join(f"{t:.2f}" for t in T2_SINKAGE_MM)
                + f" on the coarse mesh: the whole row within {w * 100:.1f} %, F3 within "
                f"{abs(k10[0].F3_N * 1e-6 / T2_F3_MN[0] - 1) * 100:.1f} %, and the growth with offset "
                + " / ".join(f"{r.sinkage_m / k10[0].sinkage_m:.3f}" for r in k10[1:]) + " against "
                + " / ".join(f"{t / T2_SINKAGE_MM[0]:.3f}" for t in T2_SINKAGE_MM[1:]) + ".")
        if med is not None and (10, 0) in med["rect"].get(0.0, {}):
            line += (f" The same truncation on the medium mesh gives {_mm(med['rect'][0.0][(10, 0)].sinkage_m)} mm "
                     "at the centre line "
                     f"({(med['rect'][0.0][(10, 0)].sinkage_m * 1e3 / T2_SINKAGE_MM[0] - 1) * 100:+.1f} %).")
        out.append(line + "\n")
    out.append(f"* The centre-line value alone is also what the hull gets with no side walls at all: "
               f"{_mm(c['open']['sinkage_m'])} / {_mm(ref['open']['sinkage_m'])} mm (coarse / medium) in an infinitely "
               "wide canal of the same depth, and Tuck's open-water formula gives 13.85 mm. Without walls there is no "
               "growth with offset, which Table 2 has; so the table keeps the near walls' local effect and loses the "
               "global one.")
    out.append(f"* The gap between the converged solution and Table 2 is nearly the same at every offset "
               f"({min(gap):.2f} - {max(gap):.2f} mm, medium), while the increments that the near wall adds "
               f"(s(y) - s(0): {', '.join(f'{a:.2f}' for a in inc)} mm converged, "
               f"{', '.join(f'{a:.2f}' for a in inc_t)} "
               f"mm in Table 2) agree to {min(b / a for a, b in zip(inc, inc_t, strict=False)) * 100:.0f} - "
               f"{max(b / a for a, b in zip(inc, inc_t, strict=False)) * 100:.0f} %. A missing, nearly "
               "uniform return flow looks like "
               "that; the walls' whole blockage in the converged solution, "
               f"{s_r[0] - ref['open']['sinkage_m'] * 1e3:.2f} "
               "mm at the centre line (canal minus infinitely wide), is the size of the gap.")
    out.append("* The paper panels the canal wall and bottom, necessarily over a finite length it does not state. "
               "Fairway's own first panelled canal (source panels, truncated 1.5 - 2 Lpp beyond the ship) lost "
               "13 - 21 % of the seed ship's sinkage by failing to carry the blockage step "
               "(docs/validation/panelled_canal.md): a finite panelled canal can lose the return flow as a truncated "
               "image series does. That is a possible mechanism, not something the paper states.\n")
    out.append("**Caveats.** A ladder of truncations crosses every value between its first rung and its limit, so one "
               "rung matching Table 2 is weak evidence of what the paper did; what does not depend on that choice is "
               "the converged value, the nearly offset-independent shape of the gap, and that real lines at the "
               "paper's particulars do not close it. The trim tells a different story: every truncation gives "
               f"{min(trims):.1f} - {max(trims):.1f} urad at the centre line, close to the converged value, while the "
               f"real lines give {min(tr):.1f} - {max(tr):.1f} urad"
               + (f" and Table 2 {T2_TRIM_URAD[0]:.2f}: the table's trim is consistent with lines other than the "
                  "parametric hull's and says nothing about truncation." if tr else "."))
    out.append("The issue's 'careful calculation' came out about 15 % above the table; the converged value here is "
               f"{(s_r[0] / T2_SINKAGE_MM[0] - 1) * 100:.0f} % above on this hull's medium mesh. Whether the remaining "
               "difference is that calculation's hull or its panels is not established here.")
    return out


if __name__ == "__main__":
    main()

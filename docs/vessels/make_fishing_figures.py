"""Regenerate the fishing-24 figures and tables of docs/vessels/fishing-24.md.

    /work/venv/bin/python docs/vessels/make_fishing_figures.py

Writes fishing-24-lines.png and fishing-24-gz.png next to this script and
rewrites the block between the GENERATED markers in fishing-24.md with the
particulars, GM, the GZ table at KG 2.24 / 2.64 / 3.04 m and the IS Code 2008
fishing-vessel criteria at each KG. Uses the catalogue entry as is (no
tuning here). Takes a few seconds.
"""
from __future__ import annotations

import math
import re
import sys
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt
import numpy as np

HERE = Path(__file__).resolve().parent
sys.path.insert(0, str(HERE.parents[1]))

from solvers.hull.hydrostatics import hydrostatics  # noqa: E402
from solvers.hull.parametric.fishing import FishingForm, FishingHullParams  # noqa: E402
from solvers.hull.stability import gz_curve  # noqa: E402
from solvers.hull.stability_criteria import is_code_2008_fishing, limiting_kg_m  # noqa: E402
from solvers.hull.vessel import load_vessel  # noqa: E402

KGS_M = (2.24, 2.64, 3.04)
HEEL_DEG = np.arange(0.0, 90.0 + 1e-9, 2.5)
TABLE_DEG = np.arange(0.0, 90.0 + 1e-9, 5.0)
DOC = HERE / "fishing-24.md"
DEPTH_SCAN_M = (3.40, 3.45, 3.50, 3.55, 3.60, 3.70)
FORECASTLE_LENGTHS_M = (0.0, 4.0, 6.0, 8.0)


def lines_figure(vessel, path: Path):
    hull = vessel.hull
    p = FishingHullParams(**hull.meta["params"])
    form = FishingForm(p)
    L = p.lpp_m
    fig, axes = plt.subplots(3, 1, figsize=(10, 11), gridspec_kw={"height_ratios": [1.2, 1.0, 1.0]})
    ax = axes[0]
    for _k, x0 in enumerate(np.linspace(-0.5 * L, 0.5 * L, 21)):
        r = form.port_ring(float(x0), 24, 6, 8)
        side = r[: 24 + 6 + 1]
        sign = 1.0 if x0 >= 0 else -1.0  # body plan: fore body right, aft body left
        ax.plot(sign * side[:, 0], side[:, 1], color="C0" if x0 >= 0 else "C1", lw=0.9)
        deck = r[24 + 6:]
        ax.plot(sign * deck[:, 0], deck[:, 1], color="0.6", lw=0.6)
    ax.axhline(p.draft_m, color="C2", lw=0.8, ls="--", label=f"design waterline T = {p.draft_m} m")
    ax.set_aspect("equal")
    ax.set_title("Body plan (stations every L/20; aft body left, fore body right)")
    ax.set_xlabel("y (m)")
    ax.set_ylabel("z above keel (m)")
    ax.legend(loc="lower right", fontsize=8)

    ax = axes[1]
    xs = np.linspace(-0.5 * L, 0.5 * L, 400)
    ax.plot(xs, form.keel_height_m(xs), color="k", lw=1.0, label="keel / stem foot")
    de = hull.deck_edge_m
    ax.plot(de[:, 0], de[:, 2], color="C0", lw=1.2, label="deck at side")
    camber = form.camber_local_m(xs)
    ax.plot(xs + form.rake_shift_m(xs, form.deck_at_side_m(xs)), form.deck_at_side_m(xs) + camber,
            color="C0", lw=0.6, ls=":", label="deck at centreline")
    zstem = np.linspace(float(form.keel_height_m(0.5 * L)), float(form.deck_at_side_m(0.5 * L)), 20)
    ax.plot(0.5 * L + form.rake_shift_m(0.5 * L, zstem), zstem, color="k", lw=1.0)
    ax.plot([-0.5 * L, -0.5 * L], [p.draft_m - p.transom_immersion_m, p.depth_m + p.sheer_aft_m], color="k", lw=1.0)
    b = hull.bulwark
    if b is not None:
        ax.plot(b.top_m[:, 0], b.top_m[:, 2], color="C3", lw=1.2, label=f"bulwark top ({b.height_m} m)")
        for q in hull.freeing_ports:
            if q.side != "port":
                continue
            z0 = float(np.interp(q.x_m, de[:, 0], de[:, 2])) + q.sill_m
            ax.add_patch(plt.Rectangle((q.x_m - 0.5 * q.length_m, z0), q.length_m, q.height_m, color="C3", alpha=0.5))
    ax.axhline(p.draft_m, color="C2", lw=0.8, ls="--")
    ax.set_aspect("equal")
    ax.set_title("Profile (port side; shaded: freeing ports)")
    ax.set_xlabel("x from midship (m)")
    ax.set_ylabel("z (m)")
    ax.legend(loc="lower center", fontsize=8, ncol=3)

    ax = axes[2]
    ax.plot(xs, form.waterline_half_breadth_m(xs), color="C2", label="design waterline")
    ax.plot(de[:, 0], de[:, 1], color="C0", label="deck edge")
    ax.set_aspect("equal")
    ax.set_title("Half breadth plan")
    ax.set_xlabel("x from midship (m)")
    ax.set_ylabel("y (m)")
    ax.legend(loc="lower center", fontsize=8)
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)


def main() -> None:
    vessel = load_vessel("fishing-24-open-well")  # the hull of fishing-24 with its former open well
    mesh, T = vessel.hull.mesh, vessel.draft_m
    L, B = vessel.lpp_m, vessel.beam_m
    h = hydrostatics(mesh, T)
    phi = np.radians(HEEL_DEG)
    curves = {kg: gz_curve(mesh, kg, phi, draft_m=T) for kg in KGS_M}
    reports = {kg: is_code_2008_fishing(c) for kg, c in curves.items()}
    kg_lim, lim_name = limiting_kg_m(mesh, T, 2.24, 3.04)
    # how the one free proportion that the "just meets" condition pins (depth) acts
    scan = []
    for depth in DEPTH_SCAN_M:
        d = dict(vessel.definition, depth_m=depth)
        vs = load_vessel(d)
        r = is_code_2008_fishing(gz_curve(vs.hull.mesh, 2.64, phi, draft_m=T))
        scan.append((depth, r))
    # sensitivity to a closed forecastle (not part of the catalogue entry)
    variants = []
    for fcl in FORECASTLE_LENGTHS_M:
        d = dict(vessel.definition, hull=dict(vessel.definition["hull"], forecastle_length_m=fcl))
        vs = load_vessel(d)
        row = []
        for kg in (2.64, 3.04):
            c = gz_curve(vs.hull.mesh, kg, phi, draft_m=T)
            row.append((c, is_code_2008_fishing(c)))
        variants.append((fcl, row))

    lines_figure(vessel, HERE / "fishing-24-lines.png")
    fig, ax = plt.subplots(figsize=(8, 5))
    for kg, c in curves.items():
        ax.plot(HEEL_DEG, c.gz_m, label=f"KG {kg:.2f} m (GM {c.gm_m:.3f} m)")
    ax.axhline(0.0, color="k", lw=0.6)
    ax.axhline(0.20, color="0.5", lw=0.6, ls="--")
    ax.axvline(30.0, color="0.5", lw=0.6, ls=":")
    ax.axvline(25.0, color="0.5", lw=0.6, ls=":")
    ax.text(31, 0.205, "GZ 0.20 m at >= 30 deg", fontsize=8, color="0.4")
    ax.set_xlabel("heel (deg)")
    ax.set_ylabel("GZ (m)")
    ax.set_title(f"fishing-24: GZ at constant displacement {h.displacement_m3:.1f} m^3, free trim")
    ax.grid(alpha=0.3)
    ax.legend()
    fig.tight_layout()
    fig.savefig(HERE / "fishing-24-gz.png", dpi=110)
    plt.close(fig)

    form = vessel.hull.meta["form"]
    fp = vessel.hull.meta["freeing_ports"]
    ports = [q for q in vessel.hull.freeing_ports if q.side == "port"]
    out = []
    out.append("### Computed particulars (mesh of the catalogue entry)\n")
    out.append("| quantity | value |\n|---|---|")
    rows = [
        ("panels", f"{mesh.n_panels}"),
        ("displacement volume at T (mesh)", f"{h.displacement_m3:.2f} m^3 "
                                            f"({1.025 * h.displacement_m3:.1f} t in sea water)"),
        ("C_b from the mesh / analytic form",
         f"{h.displacement_m3 / (L * B * T):.4f} / {form['block_coefficient']:.4f}"),
        ("C_wp from the mesh", f"{h.waterplane_area_m2 / (L * B):.4f}"),
        ("C_m, C_p (form)", f"{form['midship_coefficient']:.3f}, {form['prismatic_coefficient']:.3f}"),
        ("LCB (mesh)", f"{h.lcb_m:+.3f} m from midship"),
        ("KB, BM, KM (mesh)", f"{h.vcb_m:.3f} m, {h.bm_m:.3f} m, {h.km_m:.3f} m"),
        ("deadrise at keel amidships, half angle of entrance", f"{form['deadrise_midship_deg']:.1f} deg, "
                                                               f"{form['entrance_half_angle_deg']:.1f} deg"),
        ("freeboard amidships", f"{vessel.depth_m - T:.2f} m"),
        ("freeing ports per side", f"{len(ports)} x {ports[0].length_m:.2f} m x {ports[0].height_m:.2f} m = "
                                   f"{fp['fitted_area_m2']['port']:.3f} m^2 (required "
                                   f"{fp['required_area_per_side_m2']:.3f} m^2, rule '{fp['rule']}')"),
        ("freeing-port centres (x, m)", ", ".join(f"{q.x_m:+.2f}" for q in ports)),
        ("highest KG meeting every criterion", f"{kg_lim:.3f} m (limited by {lim_name})"),
    ]
    out += [f"| {a} | {b} |" for a, b in rows]
    out.append("\n### GM and GZ (m), free trim, constant displacement\n")
    out.append("| heel (deg) | " + " | ".join(f"KG {kg:.2f}" for kg in KGS_M) + " |")
    out.append("|---|" + "---|" * len(KGS_M))
    out.append("| GM0 | " + " | ".join(f"{curves[kg].gm_m:.3f}" for kg in KGS_M) + " |")
    for d in TABLE_DEG:
        i = int(np.argmin(np.abs(HEEL_DEG - d)))
        out.append(f"| {d:.0f} | " + " | ".join(f"{curves[kg].gz_m[i]:.3f}" for kg in KGS_M) + " |")
    out.append("| max GZ (deg) | "
               + " | ".join(f"{curves[kg].max_gz_m:.3f} ({math.degrees(curves[kg].heel_at_max_gz_rad):.1f})"
                            for kg in KGS_M) + " |")
    van = [curves[kg].vanishing_angle_rad for kg in KGS_M]
    out.append("| vanishing angle (deg) | " + " | ".join("-" if v is None else f"{math.degrees(v):.1f}" for v in van)
               + " |")
    out.append("\n### Depth scan at KG 2.64 m (all else as the catalogue entry)\n")
    out.append("| depth (m) | freeboard (m) | criteria | governing | margin | GZ>=30 (m) | angle of max GZ (deg) |")
    out.append("|---|---|---|---|---|---|---|")
    for depth, r in scan:
        out.append(f"| {depth:.2f} | {depth - T:.2f} | {'met' if r.passed else 'NOT met'} | {r.governing.name} | "
                   f"{100 * r.governing.margin:+.1f}% | {r['gz_30'].attained:.3f} | {r['phi_max'].attained:.1f} |")
    out.append("\n### Sensitivity: a closed forecastle 1.80 m high (ICLL standard height), not in the entry\n")
    out.append("| forecastle length (m) | KG 2.64: governing, margin | vanishing angle KG 2.64 (deg) | KG 3.04: max GZ "
               "(m) | vanishing angle KG 3.04 (deg) |")
    out.append("|---|---|---|---|---|")
    for fcl, ((c1, r1), (c2, _)) in variants:
        v1, v2 = c1.vanishing_angle_rad, c2.vanishing_angle_rad
        out.append(f"| {fcl:.1f} | {r1.governing.name} {100 * r1.governing.margin:+.1f}% | "
                   f"{'-' if v1 is None else f'{math.degrees(v1):.1f}'} | {c2.max_gz_m:.3f} | "
                   f"{'-' if v2 is None else f'{math.degrees(v2):.1f}'} |")
    for kg in KGS_M:
        r = reports[kg]
        out.append(f"\n### IS Code 2008 fishing-vessel criteria at KG {kg:.2f} m: "
                   f"{'MET' if r.passed else 'NOT MET'}; governing: {r.governing.name} "
                   f"({100 * r.governing.margin:+.1f}%)\n")
        out.append(r.markdown())
    block = "\n".join(out)
    text = DOC.read_text()
    new, n = re.subn(r"(<!-- BEGIN GENERATED[^\n]*-->).*?(<!-- END GENERATED -->)",
                     lambda m: m.group(1) + "\n" + block + "\n" + m.group(2), text, flags=re.S)
    if n != 1:
        raise SystemExit(f"{DOC.name}: GENERATED markers not found")
    DOC.write_text(new)
    print(block)


if __name__ == "__main__":
    main()

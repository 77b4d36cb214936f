"""Regenerate the catalogue hull pictures and the particulars table of docs/hulls.md.

    FAIRWAY_HULL_DATA=/path/to/shared/hulls python docs/hulls/make_figures.py

For every catalogue vessel that loads (mesh hulls need FAIRWAY_HULL_DATA)
it draws the structured whole-hull panels (wetted part shaded) in
``docs/hulls/<name>.png`` and rewrites the table between the
``particulars`` markers in ``docs/hulls.md``: computed hydrostatics at the
design draught next to the published values of the vessel file.
"""
from __future__ import annotations

import os
import sys
import time
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt
import numpy as np
from matplotlib.collections import PolyCollection

ROOT = Path(__file__).resolve().parents[2]
sys.path.insert(0, str(ROOT))

from solvers.errors import InputError  # noqa: E402
from solvers.hull import catalogue_names, hydrostatics, load_vessel, panel_hull, panel_wetted_hull  # noqa: E402
from solvers.hull.clip import clip_below  # noqa: E402
from solvers.hull.panelling import MESH_DENSITIES  # noqa: E402

OUT = Path(__file__).resolve().parent
DOC = ROOT / "docs" / "hulls.md"
ROWS = [  # (label, computed key, published key, format)
    ("Lpp [m]", "lpp_m", "lpp_m", "{:.3f}"),
    ("B [m]", "beam_m", "beam_m", "{:.3f}"),
    ("T [m]", "draft_m", "draft_m", "{:.3f}"),
    ("V [m^3]", "displacement_m3", "displacement_m3", "{:.6g}"),
    ("C_b", "block_coefficient", "block_coefficient", "{:.4f}"),
    ("LCB [m]", "lcb_m", "lcb_m", "{:.3f}"),
    ("A_w [m^2]", "waterplane_area_m2", "waterplane_area_m2", "{:.6g}"),
    ("LCF [m]", "lcf_m", "lcf_m", "{:.3f}"),
    ("S_f [m^3]", "sf_m3", "sf_m3", "{:.6g}"),
    ("I_f [m^4]", "if_m4", "if_m4", "{:.4g}"),
    ("S wetted [m^2]", "wetted_area_m2", "wetted_area_m2", "{:.6g}"),
    ("KM [m]", "km_m", "km_m", "{:.3f}"),
    ("GM [m]", "gm_m", "gm_m", "{:.3f}"),
    ("panels (medium)", "n_panels", None, "{:d}"),
    ("panel V / mesh V - 1", "panel_v_err", None, "{:+.2%}"),
    ("panel S / mesh S - 1", "panel_s_err", None, "{:+.2%}"),
]


def figure(v, path: Path) -> None:
    """Profile of the port-side panels (whole hull grey, wetted panels at the
    design draught blue) and the body plan of the closed hull (section points
    of 21 stations: aft ones left, forward ones right)."""
    m = panel_hull(v.hull.mesh, n_panels=2500)
    lo, hi = v.hull.mesh.vertices.min(axis=0), v.hull.mesh.vertices.max(axis=0)
    fig = plt.figure(figsize=(11, 3.2))
    gs = fig.add_gridspec(1, 2, width_ratios=[3.2, 1.0])
    ax = fig.add_subplot(gs[0])
    port = m.normals[:, 1] > 0.05
    c = m.vertices[m.faces[port]][:, :, [0, 2]]
    ax.add_collection(PolyCollection(c, facecolors=(0.9, 0.9, 0.9), edgecolors=(0, 0, 0, 0.3), linewidths=0.3))
    w = panel_wetted_hull(v.hull.mesh, v.draft_m, n_panels=MESH_DENSITIES["medium"])
    wp = w.normals[:, 1] > 0.05
    cw = w.vertices[w.faces[wp]][:, :, [0, 2]] + np.array([0.0, v.draft_m])
    ax.add_collection(PolyCollection(cw, facecolors=(0.45, 0.65, 0.9), edgecolors=(0, 0, 0.3, 0.5), linewidths=0.3))
    ax.axhline(v.draft_m, color="tab:blue", lw=0.8)
    ax.set_xlim(lo[0] - 0.02 * (hi[0] - lo[0]), hi[0] + 0.02 * (hi[0] - lo[0]))
    ax.set_ylim(lo[2] - 0.05 * (hi[2] - lo[2]), hi[2] + 0.1 * (hi[2] - lo[2]))
    ax.set_aspect("equal" if (hi[0] - lo[0]) / (hi[2] - lo[2]) < 25 else "auto")
    ax.set_xlabel("x [m] (forward from midship)")
    ax.set_ylabel("z [m] (above keel)")
    ax.set_title(f"{v.name}: whole hull {m.n_panels} panels (grey), wetted hull at T = {v.draft_m:g} m "
                 f"{w.n_panels} panels (medium, blue)", fontsize=9)
    bp = fig.add_subplot(gs[1])
    for xi in np.linspace(lo[0], hi[0], 23)[1:-1]:
        cut = clip_below(v.hull.mesh, (1.0, 0.0, 0.0), float(xi))
        side = 1.0 if xi > 0 else -1.0
        for poly in cut.polygons():
            yz = poly[:, 1:]
            half = yz[yz[:, 0] * side >= 0] if len(yz) > 2 else yz
            if len(half) < 2:
                continue
            bp.plot(half[:, 0], half[:, 1], ".", ms=0.6, color="tab:red" if xi > 0 else "tab:green")
    bp.axhline(v.draft_m, color="tab:blue", lw=0.8)
    bp.axvline(0.0, color="k", lw=0.5)
    bp.set_aspect("equal")
    bp.set_xlabel("y [m]")
    bp.set_title("body plan (aft left, fore right)", fontsize=9)
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)


def row_values(v) -> dict:
    h = hydrostatics(v.hull.mesh, v.draft_m, kg_m=v.kg_m)
    d = h.to_dict()
    d.update(lpp_m=v.lpp_m, beam_m=v.beam_m, block_coefficient=h.displacement_m3 / (v.lpp_m * v.beam_m * v.draft_m))
    p = panel_wetted_hull(v.hull.mesh, v.draft_m, n_panels=MESH_DENSITIES["medium"])
    d["n_panels"] = p.n_panels
    d["panel_v_err"] = float(np.sum(p.area_vectors[:, 2] * p.centers[:, 2])) / h.displacement_m3 - 1
    d["panel_s_err"] = p.surface_area / h.wetted_area_m2 - 1
    return d


def table(vessels) -> str:
    head = "| quantity | " + " | ".join(f"{v.name} computed | published" for v in vessels) + " |"
    sep = "|---|" + "---:|---:|" * len(vessels)
    lines = [head, sep]
    vals = [row_values(v) for v in vessels]
    for label, key, pkey, fmt in ROWS:
        cells = []
        for v, d in zip(vessels, vals, strict=False):
            x = d.get(key)
            cells.append(fmt.format(x) if x is not None else "")
            pub = v.definition.get("published", {}).get(pkey) if pkey else None
            cells.append(fmt.format(pub) if isinstance(pub, (int, float)) and "d" not in fmt
                         else (str(pub) if pub is not None else ""))
        lines.append(f"| {label} | " + " | ".join(cells) + " |")
    return "\n".join(lines)


def density_table(vessels) -> str:
    lines = ["| hull | " + " | ".join(f"{k} ({n}) V / S" for k, n in MESH_DENSITIES.items()) + " | time medium [s] |",
             "|---|" + "---|" * (len(MESH_DENSITIES) + 1)]
    for v in vessels:
        h = hydrostatics(v.hull.mesh, v.draft_m)
        cells = []
        for n in MESH_DENSITIES.values():
            t0 = time.perf_counter()
            p = panel_wetted_hull(v.hull.mesh, v.draft_m, n_panels=n)
            dt = time.perf_counter() - t0
            ev = float(np.sum(p.area_vectors[:, 2] * p.centers[:, 2])) / h.displacement_m3 - 1
            es = p.surface_area / h.wetted_area_m2 - 1
            cells.append(f"{p.n_panels}: {ev:+.2%} / {es:+.2%}")
            if n == MESH_DENSITIES["medium"]:
                t_med = dt
        lines.append(f"| {v.name} | " + " | ".join(cells) + f" | {t_med:.2f} |")
    return "\n".join(lines)


def replace_between(text: str, tag: str, body: str) -> str:
    a, b = f"<!-- {tag}:begin -->", f"<!-- {tag}:end -->"
    if a not in text or b not in text:
        return text
    pre, rest = text.split(a, 1)
    _, post = rest.split(b, 1)
    return pre + a + body + b + post


def main() -> int:
    loaded = []
    for name in catalogue_names():
        try:
            v = load_vessel(name)
        except InputError as exc:
            print(f"skip {name}: {exc}")
            continue
        figure(v, OUT / f"{name}.png")
        print(f"wrote {OUT / (name + '.png')}")
        loaded.append(v)
    if not loaded:
        return 1
    text = DOC.read_text()
    env = "with FAIRWAY_HULL_DATA" if os.environ.get("FAIRWAY_HULL_DATA") else "without FAIRWAY_HULL_DATA"
    note = f"\n_Generated by docs/hulls/make_figures.py ({env})._\n\n"
    text = replace_between(text, "particulars", note + table(loaded) + "\n")
    text = replace_between(text, "densities", note + density_table(loaded) + "\n")
    DOC.write_text(text)
    print(f"updated {DOC}")
    return 0


if __name__ == "__main__":
    sys.exit(main())

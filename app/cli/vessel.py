"""``fairway vessel``: inspect catalogue vessels and vessel files.

    fairway vessel list [--json]
    fairway vessel show NAME|FILE [--draft-m T] [--kg-m KG] [--json]
                        [--mesh coarse|medium|fine] [--export-mesh FILE.stl|FILE.gdf]

``show`` prints the particulars, the hydrostatics at the draught (default:
the design draught) and the panelled wetted hull the solvers would use
(``--mesh`` density, default medium); ``--export-mesh`` writes that panel
mesh (water frame, z = 0 at the waterline) as binary STL or WAMIT GDF.
"""
from __future__ import annotations

import json
import sys

from solvers.constants import RHO_SEA_WATER_KG_M3


def register(subparsers) -> None:
    p = subparsers.add_parser("vessel", help="inspect vessels: particulars, hydrostatics, panel meshes")
    sub = p.add_subparsers(dest="vessel_command", metavar="ACTION")
    ls = sub.add_parser("list", help="list the catalogue vessels")
    ls.add_argument("--json", action="store_true", help="print a JSON array")
    ls.set_defaults(func=_list)
    sh = sub.add_parser("show", help="particulars, hydrostatics and panel mesh of a vessel")
    sh.add_argument("vessel", metavar="NAME|FILE", help="catalogue name or vessel JSON file")
    sh.add_argument("--draft-m", type=float, default=None, help="midship draught, m (default: design draught)")
    sh.add_argument("--kg-m", type=float, default=None, help="centre of gravity above keel, m (overrides the file)")
    sh.add_argument("--mesh", choices=("coarse", "medium", "fine"), default="medium",
                    help="panel density (default medium)")
    sh.add_argument("--export-mesh", default=None, metavar="FILE", help="write the wetted panel mesh (.stl or .gdf)")
    sh.add_argument("--json", action="store_true", help="print one JSON object")
    sh.set_defaults(func=_show)
    p.set_defaults(func=lambda args: (p.print_help(), 2)[1])


def _list(args) -> int:
    from solvers.hull.vessel import CATALOGUE_DIR, catalogue_names  # noqa: PLC0415 heavy (numba, numpy, scipy): kept out of `fairway --help`, which imports every command module

    rows = []
    for name in catalogue_names():
        try:
            d = json.loads((CATALOGUE_DIR / f"{name}.json").read_text())
        except ValueError:
            d = {}
        hull = d.get("hull", {}) if isinstance(d.get("hull"), dict) else {}
        kind = f"parametric {hull['parametric']}" if "parametric" in hull else f"mesh {hull.get('mesh', '?')}"
        rows.append({"name": name, "lpp_m": d.get("lpp_m"), "draft_m": d.get("draft_m"), "hull": kind,
                     "description": d.get("description", "")})
    if args.json:
        print(json.dumps(rows))
    else:
        for r in rows:
            print(f"{r['name']:<14} Lpp {r['lpp_m']!s:>7} m  T {r['draft_m']!s:>6} m  {r['hull']}")
    return 0


def vessel_summary(vessel_ref, draft_m=None, kg_m=None, mesh="medium", export_mesh=None) -> dict:
    """The ``vessel show`` answer as a dict (also used by tests)."""
    import numpy as np  # noqa: PLC0415 heavy (numpy): kept out of `fairway --help`, which imports every command module

    from solvers.hull.formats import write_mesh  # noqa: PLC0415 heavy (numba, numpy, scipy): kept out of `fairway --help`, which imports every command module
    from solvers.hull.hydrostatics import hydrostatics  # noqa: PLC0415 heavy (numba, numpy, scipy): kept out of `fairway --help`, which imports every command module
    from solvers.hull.panelling import MESH_DENSITIES, panel_wetted_hull  # noqa: PLC0415 heavy (numba, numpy, scipy): kept out of `fairway --help`, which imports every command module
    from solvers.hull.vessel import load_vessel  # noqa: PLC0415 heavy (numba, numpy, scipy): kept out of `fairway --help`, which imports every command module

    v = load_vessel(vessel_ref)
    t = v.draft_m if draft_m is None else draft_m
    kg = kg_m if kg_m is not None else v.kg_m
    h = hydrostatics(v.hull.mesh, t, kg_m=kg)
    panels = panel_wetted_hull(v.hull.mesh, t, n_panels=MESH_DENSITIES[mesh])
    pv = float(np.sum(panels.area_vectors[:, 2] * panels.centers[:, 2]))
    out = {"name": v.name, "lpp_m": v.lpp_m, "beam_m": v.beam_m, "depth_m": v.depth_m}
    hd = h.to_dict()
    out.update(hd)
    out["displacement_t"] = h.displacement_m3 * RHO_SEA_WATER_KG_M3 / 1000.0
    out["block_coefficient"] = h.displacement_m3 / (v.lpp_m * v.beam_m * t)
    out["mesh_density"] = mesh
    out["n_panels"] = panels.n_panels
    out["panel_displacement_m3"] = pv
    out["panel_wetted_area_m2"] = panels.surface_area
    out["panel_quality"] = panels.meta.get("quality")
    out["panel_warnings"] = panels.meta.get("warnings", [])
    out["mesh_report"] = v.mesh_report.to_dict() if v.mesh_report is not None else None
    if export_mesh:
        out["exported_mesh"] = str(write_mesh(panels, export_mesh))
    return out


def _show(args) -> int:
    out = vessel_summary(args.vessel, args.draft_m, args.kg_m, args.mesh, args.export_mesh)
    if args.json:
        print(json.dumps(out))
        return 0
    w = sys.stdout.write
    for k, val in out.items():
        if isinstance(val, dict):
            w(f"{k}:\n")
            for kk, vv in val.items():
                w(f"  {kk}: {_fmt(vv)}\n")
        else:
            w(f"{k}: {_fmt(val)}\n")
    return 0


def _fmt(x) -> str:
    if isinstance(x, float):
        return f"{x:.6g}"
    return str(x)

"""Squat validation report: the seed case of the squat paper, regenerated.

Writes ``docs/validation/squat.md`` and the figures ``docs/validation/squat/*.png``:

* the paper's Table 2 (MEGA JUMBO, canal 600 m x 19.65 m, offsets 0, 75,
  150, 225 m, 1 m/s, GM 5.0 m; decoded in shared/docs/physics.md part B)
  beside Fairway's panel-method result and the empirical formulas
  (:mod:`solvers.squat.empirical`: Tuck, ICORELS, Huuska/Guliev, ...);
* the paper's Figures 10-16 redrawn from Fairway's result: sinkage amidships
  and at the deepest corner of the L x B x T frame box against speed per
  offset, linear (U^2) and with Tuck's shallow-water factor
  1/sqrt(1 - F_nh^2) (Figs 10-13); the same against the track offset at
  5 m/s (Figs 14-15); the side force against the offset at 5 m/s (Fig 16);
* the service's own figures of the same study (``app.plots.squat``, what
  ``GET /v1/squat-studies/{id}/plots/<figure>.png`` and the dashboard
  show), fed the study as the worker stores it (``workers/squat.py``,
  ``workers/plot_data.py``): allowable speed, sinkage versus speed and
  offset, side force, and the hull pressure coefficient.

The flow is solved once per offset at 1 m/s; every other speed is the U^2
scaling of that solution (times the shallow-water factor where stated), as
in the paper. Run from the repository root:

    OMP_NUM_THREADS=1 /work/venv/bin/python docs/validation/squat.py [--mesh medium]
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
if str(ROOT) not in sys.path:
    sys.path.insert(0, str(ROOT))

import matplotlib  # noqa: E402

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

from solvers.constants import G_M_S2  # noqa: E402
from solvers.squat import run_squat_study  # noqa: E402
from solvers.squat.empirical import SquatCase, all_estimates  # noqa: E402

HERE = Path(__file__).resolve().parent
FIG_DIR = HERE / "squat"
REPORT = HERE / "squat.md"

VESSEL = "mega-jumbo"
CANAL = {"width_m": 600.0, "depth_m": 19.65}
GM_M = 5.0
PAPER_OFFSETS_M = [0.0, 75.0, 150.0, 225.0]
#: offsets for the curves of Figs 14-16 (the paper's four are among them)
CURVE_OFFSETS_M = [0.0, 25.0, 50.0, 75.0, 100.0, 125.0, 150.0, 175.0, 200.0, 225.0, 250.0]
SPEEDS_M_S = np.linspace(0.0, 6.0, 61)
SPEED_FOR_OFFSET_FIGS_M_S = 5.0
#: K_min of the allowable-speed figure: 10 % of the 17 m draught, this report's choice (the paper gives none);
#: it only adds the allowable speed to each offset's result, nothing else changes
REQUIRED_KEEL_CLEARANCE_M = 1.7
#: offsets of the service's pressure figure (the centre line and the paper's largest offset)
PRESSURE_OFFSETS_M = (0.0, 225.0)

# Published particulars (paper Table 1) for the empirical formulas; the
# midship coefficient is the catalogue's assumption (mega-jumbo.json).
SHIP = dict(lpp_m=364.9, beam_m=57.0, draft_m=17.0, block_coefficient=0.6870, displacement_m3=242911.0,
            midship_coefficient=0.984)

# Paper Table 2 at 1 m/s (physics.md part B), in the table's own units.
PAPER = {
    "F2_N": ([0.00, 8.571, 30.82, 135.5], 1e3, "F2 side force [kN]"),
    "F3_N": ([-2.246, -2.280, -2.438, -3.111], 1e6, "F3 vertical [MN]"),
    "F4_Nm": ([0.00, -0.1189, -0.4224, -1.853], 1e6, "F4 heel moment [MN m]"),
    "F5_Nm": ([21.06, 21.39, 22.67, 25.93], 1e6, "F5 trim moment [MN m]"),
    "sinkage_m": ([13.49, 13.69, 14.64, 18.72], 1e-3, "s midship [mm]"),
    "trim_rad": ([11.88, 12.06, 13.04, 18.89], 1e-6, "t trim [1e-6 rad]"),
    "heel_rad": ([-0.02, -9.793, -34.77, -152.6], 1e-6, "phi heel [1e-6 rad]"),
    "sinkage_fore_m": ([15.65, 15.89, 17.02, 22.16], 1e-3, "s_fore [mm]"),
    "sinkage_aft_m": ([11.32, 11.49, 12.26, 15.27], 1e-3, "s_aft [mm]"),
    "sinkage_heel_m": ([0.00, 0.2791, 0.991, 4.348], 1e-3, "s_phi = B/2 abs(phi) [mm]"),
    "sinkage_max_m": ([15.65, 16.17, 18.01, 26.51], 1e-3, "s_max [mm]"),
}


def shallow_factor(u_m_s, depth_m=CANAL["depth_m"]):
    """Tuck's 1/sqrt(1 - F_nh^2) (array in, array out)."""
    f = np.asarray(u_m_s, float) / math.sqrt(G_M_S2 * depth_m)
    return 1.0 / np.sqrt(1.0 - f**2)


def git_revision() -> str:
    import subprocess

    try:
        rev = subprocess.run(["git", "rev-parse", "--short", "HEAD"], cwd=ROOT, capture_output=True, text=True,
                             timeout=10).stdout.strip()
        dirty = subprocess.run(["git", "status", "--porcelain", "--", "solvers/squat", "solvers/hull"], cwd=ROOT,
                               capture_output=True,
                               text=True, timeout=10).stdout.strip()
    except (OSError, subprocess.SubprocessError):
        return "unknown"
    return (rev or "unknown") + (" (solvers/squat or solvers/hull modified in the working tree)" if dirty else "")


def by_offset(study: dict) -> dict[float, dict]:
    return {round(float(r["offset_m"]), 6): r for r in study["results"]}


def fmt(x: float, digits: int = 4) -> str:
    if x == 0 or not math.isfinite(x):
        return f"{x:g}"
    return f"{x:.{digits}g}"


# --------------------------------------------------------------------------------------
# tables
# --------------------------------------------------------------------------------------
def table2(res: dict[float, dict]) -> str:
    head = "| quantity | | " + " | ".join(f"y = {y:g} m" for y in PAPER_OFFSETS_M) + " |"
    lines = [head, "|---|---|" + "---|" * len(PAPER_OFFSETS_M)]
    for key, (vals, unit, label) in PAPER.items():
        ours = [float(res[y][key]) / unit for y in PAPER_OFFSETS_M]
        big = max(abs(v) for v in ours + vals)
        ours = [0.0 if abs(v) < 1e-9 * big else v for v in ours]  # round-off on the centre line
        lines.append(f"| {label} | paper | " + " | ".join(fmt(v) for v in vals) + " |")
        lines.append("| | Fairway | " + " | ".join(fmt(v) for v in ours) + " |")
        small = 0.01 * max(abs(v) for v in vals)  # ratios to a near-zero entry say nothing
        ratio = [fmt(o / p, 3) if abs(p) > small else "-" for o, p in zip(ours, vals, strict=False)]
        lines.append("| | Fairway/paper | " + " | ".join(ratio) + " |")
    return "\n".join(lines)


def ratio_summary(res: dict[float, dict]) -> str:
    """One line per Table 2 quantity: the range of Fairway/paper over the
    offsets where the paper's entry is not near zero."""
    out = []
    for key, (vals, unit, label) in PAPER.items():
        small = 0.01 * max(abs(v) for v in vals)
        r = [float(res[y][key]) / unit / p for y, p in zip(PAPER_OFFSETS_M, vals, strict=False) if abs(p) > small]
        out.append(f"- {label.split(' [')[0]}: {min(r):.3f} to {max(r):.3f}")
    return "\n".join(out)


def empirical_table(res: dict[float, dict], speed_m_s: float) -> str:
    """Formulas at ``speed_m_s`` in the canal and in open water of the same
    depth, beside Fairway (centre line) at the comparable position, all with
    the shallow-water factor applied to Fairway (the formulas carry their own
    speed dependence)."""
    fw = res[0.0]
    k = speed_m_s**2 * float(shallow_factor(speed_m_s))
    fair = {"midship": float(fw["sinkage_m"]) * k, "bow": float(fw["sinkage_fore_m"]) * k,
            "stern": float(fw["sinkage_aft_m"]) * k}
    lines = ["| formula | water | acts at | squat [mm] | Fairway y=0 at same place [mm] | ratio | "
             "inside ranges | broken ranges |",
             "|---|---|---|---|---|---|---|---|"]
    for water, extra in (("canal 600 m (C)", {"channel_width_m": CANAL["width_m"]}), ("open, h = 19.65 m (U)", {})):
        case = SquatCase(speed_m_s=speed_m_s, depth_m=CANAL["depth_m"], **SHIP, **extra)
        for e in all_estimates(case):
            ref = fair[e.where]
            lines.append(
                f"| {e.name} | {water} | {e.where} | {e.sinkage_max_m * 1e3:.2f} | {ref * 1e3:.2f} | "
                f"{e.sinkage_max_m / ref:.2f} | {'yes' if e.valid else 'no'} | {'; '.join(e.violations) or '-'} |"
            )
    return "\n".join(lines)


def discussion(res: dict[float, dict], open_water: dict, mesh: str) -> str:
    """What agrees with Table 2, what does not, and what we know about why;
    every number from this run (or named document)."""
    ys = PAPER_OFFSETS_M
    s = [float(res[y]["sinkage_m"]) for y in ys]
    sp = [v * 1e-3 for v in PAPER["sinkage_m"][0]]
    growth = [abs((s[k] / s[0]) / (sp[k] / sp[0]) - 1) for k in range(len(ys))]
    t = [float(res[y]["trim_rad"]) for y in ys]
    tp = [v * 1e-6 for v in PAPER["trim_rad"][0]]
    f2 = [float(res[y]["F2_N"]) for y in ys]
    f2p = [v * PAPER["F2_N"][1] for v in PAPER["F2_N"][0]]
    phi = [float(res[y]["heel_rad"]) for y in ys]
    phip = PAPER["heel_rad"][0]
    tuck = next(e for e in all_estimates(SquatCase(speed_m_s=1.0, depth_m=CANAL["depth_m"], **SHIP))
                if e.name.startswith("Tuck"))
    f3, f5 = float(res[0.0]["F3_N"]), float(res[0.0]["F5_Nm"])
    return f"""## What agrees, what does not, and why

* **Growth with offset** (what a hull matching the paper's coefficients,
  not its lines, should reproduce): s(y)/s(0) within
  {100 * max(growth):.1f} % of Table 2's at every offset (criterion 5 %);
  F2(150)/F2(75) = {f2[2] / f2[1]:.2f} (paper {f2p[2] / f2p[1]:.2f}),
  F2(225)/F2(150) = {f2[3] / f2[2]:.2f} (paper {f2p[3] / f2p[2]:.2f}),
  phi(225)/phi(150) = {phi[3] / phi[2]:.2f} (paper {phip[3] / phip[2]:.2f})
  (criterion 25 %).
* **Trim by the head** at every offset ({", ".join(f"{v * 1e6:.1f}" for v in t)}
  1e-6 rad; paper {", ".join(f"{v * 1e6:.1f}" for v in tp)}). The trim is a
  small difference of large terms, set by where the suction acts relative
  to the LCF (here F5/F3 = {f5 / f3:.1f} m, paper -9.4 m, LCF -16.44 m), and
  so by the unpublished bow and stern lines: the assumed bulb and transom
  move it between 5e-6 and 19e-6 rad (docs/hulls-container.md). It is
  converged (docs/validation/squat_convergence.md: Richardson order about
  2.9) since the bulb was faired into the stem; before, a right-angled
  notch between bulb top and stem made F5 grow without bound with the
  mesh and the trim change sign on the fine mesh.
* **Absolute sinkage** {s[0] * 1e3:.2f} mm at the centre line on the `{mesh}`
  mesh ({s[0] / sp[0]:.2f} x Table 2; Richardson estimate in
  docs/validation/squat_convergence.md), i.e. beyond the issue's 20 %.
  Fairway in open water of the same depth gives {float(open_water["sinkage_m"]) * 1e3:.2f} mm
  against Tuck's slender-body {tuck.sinkage_max_m * 1e3:.2f} mm
  ({float(open_water["sinkage_m"]) / tuck.sinkage_max_m - 1:+.1%}), and the 600 m canal (blockage)
  can only add to that; Table 2's centre-line {sp[0] * 1e3:.2f} mm is *below*
  the open-water value. Three independent studies say what Table 2 is and
  is not consistent with:
  - *Slender-body theory* (Tuck; docs/validation/squat_slender_body.md)
    also gives the canal an increase over open water (x1.14; the panel
    method x1.18, the difference explained by the far-field added mass and
    the Bernoulli cross term that leading-order theory leaves out): for
    13.49 mm in the canal the paper's hull would need an open-water
    sinkage 18 % below ours.
  - *Real container lines* stretched to the paper's Lpp, B, T (DTC, KCS, FHR;
    docs/validation/squat_table2_consistency.md) give 1.18-1.24 x Table 2
    at the paper's displacement, within -4 to +1 % of our hull per unit
    displacement: our parametric lines are not why we are above the table.
  - *A plainly truncated image series* (no tail) converges to our value
    like 1/R (Richardson recovers it to 0.01 %), and a truncation that
    keeps the depth images to about one ship length and only the first
    mirror in each wall reproduces Table 2 within 2.1 % at every offset
    on the coarse mesh (3.8 % on medium), growth with offset included
    (same document). Table 2 is therefore
    consistent with a calculation that keeps the near walls' local effect
    but loses most of the canal's return flow (our own first source-panel
    canal lost 13-21 % of the sinkage the same way,
    docs/validation/panelled_canal.md); one matching rung of a truncation
    ladder is weak evidence of what the paper did, the robust findings
    are the converged value, the near-constant gap (3.0-3.4 mm at every
    offset) and that real lines do not close it.
  Nothing was tuned to Table 2.
* **Side force and heel** {min(f2[k] / f2p[k] for k in (1, 2, 3)):.2f} to
  {max(f2[k] / f2p[k] for k in (1, 2, 3)):.2f} x the paper's (lower the
  nearer the wall), with the growth above within the criterion; the image
  Green function matches brute-force image sums to 2e-3
  (tests/squat/test_panelled_canal.py), so the difference is hull lines or
  the paper's canal model, not our walls.
"""


# --------------------------------------------------------------------------------------
# figures
# --------------------------------------------------------------------------------------
def _save(fig, name: str) -> str:
    FIG_DIR.mkdir(parents=True, exist_ok=True)
    path = FIG_DIR / name
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)
    return f"squat/{name}"


def fig_vs_speed(res, key, shallow: bool, title: str, name: str, tuck_line: bool = False) -> str:
    fig, ax = plt.subplots(figsize=(6.4, 4.4))
    fac = shallow_factor(SPEEDS_M_S) if shallow else np.ones_like(SPEEDS_M_S)
    for y in PAPER_OFFSETS_M:
        (line,) = ax.plot(SPEEDS_M_S, float(res[y][key]) * SPEEDS_M_S**2 * fac, label=f"Fairway y = {y:g} m")
        paper = PAPER[key][0][PAPER_OFFSETS_M.index(y)] * PAPER[key][1]
        ax.plot(SPEEDS_M_S[::10], paper * SPEEDS_M_S[::10] ** 2 * fac[::10], "o", mfc="none",
                color=line.get_color(), label=f"paper Table 2 scaled, y = {y:g} m")
    if tuck_line:
        tuck = [e for e in all_estimates(SquatCase(speed_m_s=1.0, depth_m=CANAL["depth_m"], **SHIP))
                if e.name.startswith("Tuck")][0]
        f1 = float(shallow_factor(1.0))
        ax.plot(SPEEDS_M_S, tuck.sinkage_max_m / f1 * SPEEDS_M_S**2 * fac, "k--",
                label="Tuck open water (C_z 1.46)")
    ax.invert_yaxis()
    ax.set_xlabel("velocity [m/s]")
    ax.set_ylabel("sinkage [m] (down)")
    ax.set_title(title, fontsize=10)
    ax.grid(True, alpha=0.3)
    ax.legend(fontsize=7, ncol=2)
    return _save(fig, name)


def fig_vs_offset(curve, key, unit, ylabel, title, name, invert=True, paper_res=None) -> str:
    u = SPEED_FOR_OFFSET_FIGS_M_S
    ys = sorted(curve)
    vals = np.array([float(curve[y][key]) for y in ys]) * u**2 / unit
    fig, ax = plt.subplots(figsize=(6.4, 4.4))
    ax.plot(ys, vals, "-", label="Fairway, linear (U^2)")
    ax.plot(ys, vals * float(shallow_factor(u)), "-", label="Fairway, shallow-water factor")
    pv = np.array(PAPER[key][0]) * PAPER[key][1] * u**2 / unit
    ax.plot(PAPER_OFFSETS_M, pv, "ko", mfc="none", label="paper Table 2 scaled, linear")
    ax.plot(PAPER_OFFSETS_M, pv * float(shallow_factor(u)), "ks", mfc="none", label="paper Table 2 scaled, shallow")
    if invert:
        ax.invert_yaxis()
    ax.set_xlabel("offset of the track from the canal centre line [m]")
    ax.set_ylabel(ylabel)
    ax.set_title(title, fontsize=10)
    ax.grid(True, alpha=0.3)
    ax.legend(fontsize=7)
    return _save(fig, name)


# --------------------------------------------------------------------------------------
# the service's figures (app.plots.squat), from the study as the worker stores it
# --------------------------------------------------------------------------------------
def stored_study(study: dict, offsets_m, mesh: str) -> tuple[dict, dict, dict, dict[int, dict]]:
    """(request, result, squat-panels row, {offset index: squat-cp row}) of ``study`` (a
    ``run_squat_study(..., include_panels=True)`` answer) as the API hands them to ``app.plots.squat``:
    the request the API stores, ``workers.squat.run``'s result (the answer without ``results`` and
    ``panels``) with the per-offset rows as ``offsets`` (``app.core.jobs.job_out``), and the plot-data rows of
    ``workers.plot_data.squat_panel_rows`` on the worker's own panelling (``wetted_panels``)."""
    from solvers.hull.vessel import load_vessel
    from workers.plot_data import SQUAT_PANELS, squat_cp_name, squat_panel_rows, wetted_panels

    request = {"vessel": VESSEL, "canal": dict(CANAL), "offsets_m": list(offsets_m), "gm_m": GM_M,
               "required_ukc_m": REQUIRED_KEEL_CLEARANCE_M, "mesh": mesh}
    result = {**{k: v for k, v in study.items() if k not in ("results", "panels")}, "offsets": study["results"]}
    rows = squat_panel_rows(wetted_panels(load_vessel(VESSEL), mesh), offsets_m, study["panels"]["by_offset"])
    return request, result, rows[SQUAT_PANELS], {i: rows[squat_cp_name(i)] for i in range(len(offsets_m))}


def service_figures(study: dict, offsets_m, mesh: str) -> list[tuple[str, str]]:
    """[(caption, path)] of the service's figures of ``study``, drawn by ``app.plots`` and saved as the
    API's PNG (``app.plots.figure.render``) in FIG_DIR."""
    from app.plots.figure import draw, render
    from app.plots.squat import (
        allowable_speed_figure,
        pressure_data,
        side_force_figure,
        sinkage_offset_figure,
        sinkage_speed_figure,
    )

    request, result, panels, cps = stored_study(study, offsets_m, mesh)
    u = SPEED_FOR_OFFSET_FIGS_M_S
    figs = [
        ("allowable speed versus offset (`allowable-speed`)", "service_allowable_speed.png",
         allowable_speed_figure(result, request)),
        ("sinkage amidships versus speed (`sinkage-speed?quantity=midship`)", "service_sinkage_speed_midship.png",
         sinkage_speed_figure(result, request, quantity="midship")),
        ("sinkage of the deepest frame-box corner versus speed (`sinkage-speed?quantity=deepest`)",
         "service_sinkage_speed_deepest.png", sinkage_speed_figure(result, request, quantity="deepest")),
        (f"sinkage versus offset at {u:g} m/s (`sinkage-offset?speed_m_s={u:g}`)", "service_sinkage_offset.png",
         sinkage_offset_figure(result, request, speed_m_s=u)),
        (f"side force and yaw moment versus offset at {u:g} m/s (`side-force?speed_m_s={u:g}`)",
         "service_side_force.png", side_force_figure(result, request, speed_m_s=u)),
    ]
    for y in PRESSURE_OFFSETS_M:
        figs.append((f"hull pressure coefficient at offset {y:g} m (`pressure?offset_m={y:g}`)",
                     f"service_pressure_offset_{y:g}.png",
                     draw(pressure_data(result, request, panels, cps, offset_m=y))))
    FIG_DIR.mkdir(parents=True, exist_ok=True)
    out = []
    for caption, name, fig in figs:
        (FIG_DIR / name).write_bytes(render(fig, "png"))
        out.append((caption, f"squat/{name}"))
    return out


# --------------------------------------------------------------------------------------
def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--mesh", default="medium", choices=["coarse", "medium", "fine"])
    args = ap.parse_args(argv)

    t0 = time.perf_counter()
    offsets = sorted(set(PAPER_OFFSETS_M) | set(CURVE_OFFSETS_M))
    study = run_squat_study(VESSEL, CANAL, offsets, speed_m_s=1.0, gm_m=GM_M,
                            required_ukc_m=REQUIRED_KEEL_CLEARANCE_M, mesh=args.mesh, include_panels=True,
                            progress=lambda d, n: print(f"  offset {d}/{n}", file=sys.stderr))
    wall = time.perf_counter() - t0
    res = by_offset(study)
    open_water = run_squat_study(VESSEL, {"width_m": math.inf, "depth_m": CANAL["depth_m"]}, [0.0], speed_m_s=1.0,
                                 gm_m=GM_M, mesh=args.mesh)["results"][0]

    figs = {
        10: fig_vs_speed(res, "sinkage_m", False, "Fig. 10: sinkage amidships vs velocity, linear (U^2)",
                         "fig10_sinkage_midship_linear.png"),
        11: fig_vs_speed(res, "sinkage_m", True, "Fig. 11: sinkage amidships vs velocity, shallow-water factor",
                         "fig11_sinkage_midship_shallow.png", tuck_line=True),
        12: fig_vs_speed(res, "sinkage_max_m", False, "Fig. 12: deepest frame-box corner vs velocity, linear",
                         "fig12_sinkage_framebox_linear.png"),
        13: fig_vs_speed(res, "sinkage_max_m", True, "Fig. 13: deepest frame-box corner vs "
                                                     "velocity, shallow-water factor",
                         "fig13_sinkage_framebox_shallow.png"),
        14: fig_vs_offset(res, "sinkage_m", 1.0, "sinkage amidships [m] (down)",
                          f"Fig. 14: sinkage amidships vs offset at {SPEED_FOR_OFFSET_FIGS_M_S:g} m/s",
                          "fig14_sinkage_midship_vs_offset.png"),
        15: fig_vs_offset(res, "sinkage_max_m", 1.0, "sinkage of the deepest frame-box corner [m] (down)",
                          f"Fig. 15: deepest frame-box corner vs offset at {SPEED_FOR_OFFSET_FIGS_M_S:g} m/s",
                          "fig15_sinkage_framebox_vs_offset.png"),
        16: fig_vs_offset(res, "F2_N", 1e6, "side force F2 [MN] (+ to port)",
                          f"Fig. 16: side force vs offset at {SPEED_FOR_OFFSET_FIGS_M_S:g} m/s",
                          "fig16_side_force_vs_offset.png", invert=False),
    }

    service = service_figures(study, offsets, args.mesh)
    service_md = "\n".join(f"![{c}]({p})\n\n*{c[0].upper()}{c[1:]}.*\n" for c, p in service)

    ship = study["ship"]
    u5 = SPEED_FOR_OFFSET_FIGS_M_S
    md = f"""# Squat validation: MEGA JUMBO in a 600 m canal (seed case)

Regenerated by `docs/validation/squat.py` (do not edit by hand):

    OMP_NUM_THREADS=1 /work/venv/bin/python docs/validation/squat.py --mesh {args.mesh}

Source: de Koning Gans, *Squat of a ship on an off-centre track in a canal*
(MASHCON 2), Tables 1-2 and Figures 10-16, as decoded in
`shared/docs/physics.md` part B. Vessel `{VESSEL}` from the catalogue (a
parametric hull designed to the paper's coefficients, not the paper's
lines), canal {CANAL['width_m']:g} m x {CANAL['depth_m']:g} m, GM {GM_M:g} m,
rho {study['rho_kg_m3']:g} kg/m^3.

Run: mesh `{study['mesh']}`, {study['n_panels']} panels, method: {study['method']};
{len(offsets)} offsets in {wall:.1f} s wall time (solver total
{study['timings_s']['total']:.1f} s) on {platform.machine()} / Python {platform.python_version()},
repository at {git_revision()}.

Ship particulars used by the solver (from the hull mesh at T = {ship['draft_m']:g} m):
V = {ship['displacement_m3']:.0f} m^3 (paper 242911), A_w = {ship['waterplane_area_m2']:.0f} m^2
(paper 16902), S_f = {ship['sf_m3']:.0f} m^3 (paper -277919), I_f = {ship['if_m4']:.4g} m^4
(paper 1.38e8).

## Table 2 at 1 m/s: paper vs Fairway

Signs as the paper (docs/conventions.md): F3 < 0 suction down, F5 > 0 bow
up, sinkage positive down, trim positive by the head, heel positive to
starboard; offsets positive to port.

{table2(res)}

Fairway/paper over the offsets (entries where the paper's value is near
zero left out):

{ratio_summary(res)}

{discussion(res, open_water, study['mesh'])}
## Empirical formulas beside the panel result

Each formula at the speed given, for the published particulars (C_M 0.984),
in the canal and in open water of the same depth, against Fairway's
centre-line result at the place the formula speaks of (midship sinkage,
bow = s_fore, stern = s_aft), Fairway with the shallow-water factor.
Validity ranges and sources: `solvers/squat/empirical.py`.

### 1 m/s

{empirical_table(res, 1.0)}

### {u5:g} m/s (F_nh = {u5 / math.sqrt(G_M_S2 * CANAL['depth_m']):.3f})

{empirical_table(res, u5)}

## Figures 10-16 redrawn

Fairway's 1 m/s solution scaled by U^2 (linear) and by U^2/sqrt(1 - F_nh^2)
(shallow-water factor; F_nh = {6.0 / math.sqrt(G_M_S2 * CANAL['depth_m']):.3f} and factor
{float(shallow_factor(6.0)):.3f} at 6 m/s). Open markers: the paper's Table 2
values scaled the same way (the paper's figures are these curves).

![Fig. 10]({figs[10]})
![Fig. 11]({figs[11]})
![Fig. 12]({figs[12]})
![Fig. 13]({figs[13]})
![Fig. 14]({figs[14]})
![Fig. 15]({figs[15]})
![Fig. 16]({figs[16]})

## The service's figures for this study

The same study (all {len(offsets)} offsets, run with a required keel clearance
K_min = {REQUIRED_KEEL_CLEARANCE_M:g} m, 10 % of the draught: this report's choice, the
paper gives none) drawn by the service's own plotting code (`app.plots.squat`),
fed the result and the hull-pressure rows exactly as the worker stores them
(`workers/squat.py`, `workers/plot_data.py`): these are the PNGs that
`GET /v1/squat-studies/{{id}}/plots/<figure>.png` returns and the dashboard
shows for this study (figure name and query in brackets). No paper values
here; the redrawn figures above carry them.

{service_md}

## Fairway results per offset at 1 m/s

| offset [m] | F2 [kN] | F3 [MN] | F4 [MN m] | F5 [MN m] | F6 [MN m] | s [mm] | t [1e-6 rad] | \
phi [1e-6 rad] | s_max [mm] | K [m] |
|---|---|---|---|---|---|---|---|---|---|---|
""" + "\n".join(
        f"| {y:g} | {float(r['F2_N']) / 1e3:.2f} | {float(r['F3_N']) / 1e6:.4f} | {float(r['F4_Nm']) / 1e6:.4f} | "
        f"{float(r['F5_Nm']) / 1e6:.3f} | {float(r['F6_Nm']) / 1e6:.3f} | {float(r['sinkage_m']) * 1e3:.3f} | "
        f"{float(r['trim_rad']) * 1e6:.3f} | {float(r['heel_rad']) * 1e6:.3f} | "
        f"{float(r['sinkage_max_m']) * 1e3:.3f} | "
        f"{float(r['keel_clearance_m']):.4f} |"
        for y, r in sorted(res.items())
    ) + "\n"
    REPORT.write_text(md)
    print(f"wrote {REPORT.relative_to(ROOT)} and {len(figs) + len(service)} figures in {FIG_DIR.relative_to(ROOT)} "
          f"({wall:.1f} s)")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())

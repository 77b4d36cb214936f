"""Regenerate docs/validation/seakeeping.md and its figures (seakeeping.fig*.png).

The paper's Figures 1, 2 and 5 (Jankowski & Laskowski, STAB 2006) redrawn
from Fairway records, and Fairway's Table 1 (the seed campaign) beside the
paper's, with the service's own time-history and Weibull figures of the
same records (``app.plots.seakeeping``: what the API and the dashboard show
for those campaign cells). Run from the repository root:

    OMP_NUM_THREADS=1 /work/venv/bin/python docs/validation/seakeeping.py --run        # ~2 x 1000 s records
    /work/venv/bin/python docs/validation/seakeeping.py --from-json                    # seconds

``--run`` simulates the figure cases and saves them in
``docs/validation/seakeeping/`` (``<case>.json``: statistics, water-volume
maxima, engine commit; ``<case>.npz``: time histories every 0.1 s, float32);
``--from-json`` (the default) redraws everything from those files. The
Table 1 comparison reads the seed campaign's saved output
(``docs/validation/campaign/seed-table1.json``, from
``docs/validation/campaign.py --run``) and is skipped if it is missing.

Each case is a cell of ``campaigns/seed-table1.json`` run with that cell's
realisation-0 seed and the campaign's model options, so its statistics are
the campaign cell's (checked below when the campaign's records are saved).
Nothing is tuned to the paper.
"""
from __future__ import annotations

import argparse
import json
import math
import os
import sys
import time
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import numpy as np
from matplotlib.backends.backend_agg import FigureCanvasAgg
from matplotlib.figure import Figure

HERE = Path(__file__).resolve().parent
ROOT = HERE.parents[1]
# FAIRWAY_ENGINE_ROOT: run the engine from a snapshot of a commit (git archive) while the working tree
# changes under other work; FAIRWAY_ENGINE_COMMIT names that commit in the report
ENGINE_ROOT = Path(os.environ.get("FAIRWAY_ENGINE_ROOT", ROOT))
sys.path.insert(0, str(ENGINE_ROOT))
sys.path.insert(0, str(HERE))

import seakeeping_table1 as t1  # noqa: E402

CAMPAIGN_FILE = ROOT / "campaigns" / "seed-table1.json"
CAMPAIGN_JSON = HERE / "campaign" / "seed-table1.json"
CAMPAIGN_RECORDS = HERE / "campaign" / "seed-table1.records.jsonl"
# the same campaign on fishing-24-open-well (campaigns/seed-table1-open-well.json), beside it in section 2
OPEN_WELL_JSON = HERE / "campaign-open-well" / "seed-table1.json"
OPEN_WELL_RECORDS = HERE / "campaign-open-well" / "seed-table1.records.jsonl"
DATA = HERE / "seakeeping"
DECIMATE_DT_S = 0.1

# (name, table, KG m, Hs m, Tz s, heading deg, paper's cell text)
CASES = (
    ("north-sea-5-7-head", "North Sea, KG 2.24 m", 2.24, 5.0, 7.0, 180.0,
     "the paper's Figs 1, 2 and 5 case (head seas)"),
    ("baltic-4-6-head", "Baltic, KG 2.24 m", 2.24, 4.0, 6.0, 180.0,
     "a second head-sea case with much water on deck in the paper (V_m 36.8)"),
)

out = t1.Report()


def engine_commit() -> str:
    return os.environ.get("FAIRWAY_ENGINE_COMMIT") or t1.engine_commit(ROOT)


# ------------------------------------------------------------------ simulation

def run_case(name, table, kg_m, hs_m, tz_s, heading_deg, cache_dir, duration_s=None):
    """Simulate one case as the seed campaign's cell does; save <name>.json/.npz in DATA."""
    from solvers.seakeeping import build_model
    from solvers.seakeeping.campaign import RAMP_S, load_campaign
    from solvers.seakeeping.run import run_realisation
    from solvers.seakeeping.statistics import record_statistics
    from solvers.stats import event_maxima

    c = load_campaign(CAMPAIGN_FILE)
    if duration_s is not None:  # development only: the report flags a record shorter than the campaign's
        c = load_campaign(dict(c.to_dict(), duration_s=duration_s))
    cell = next(x for x in c.cells if x.table == table and x.kg_m == kg_m and x.hs_m == hs_m and x.tz_s == tz_s
                and x.heading_deg == heading_deg)
    seed = c.seed_for(cell.index, 0)
    o = c.options
    t0 = time.perf_counter()
    model = build_model(c.vessel, kg_m=kg_m, speed_m_s=c.speed_m_s, hull_panels=o["hull_panels"],
                        wetted_panels=o["wetted_panels"], hydrodynamics=o["hydrodynamics"],
                        headings_rad=np.radians(c.headings_deg), cache_dir=cache_dir)
    t_model = time.perf_counter() - t0
    extra = {"n_components": o["n_wave_components"]} if "n_wave_components" in o else {}  # as the campaign does
    result, run_stats = run_realisation(model, hs_m=hs_m, tz_s=tz_s, heading_rad=math.radians(heading_deg),
                                        duration_s=c.duration_s, seed=seed, dt_s=o["dt_s"], ramp_s=RAMP_S, **extra)
    stats = record_statistics(result, discard_s=RAMP_S, exposure_s=c.criteria["exposure_s"],
                              risk=c.criteria["risk"])
    info = {"name": name, "table": table, "cell_index": cell.index, "seed": seed, "kg_m": kg_m, "hs_m": hs_m,
            "tz_s": tz_s, "heading_deg": heading_deg, "duration_s": c.duration_s, "dt_s": o["dt_s"],
            "speed_kn": c.speed_kn, "options": o, "model_build_s": t_model,
            "realtime_factor": run_stats["realtime_factor"], "n_wave_components": run_stats["n_wave_components"],
            "hs_record_m": run_stats["hs_record_m"], "engine_commit": engine_commit(),
            "run_at_utc": time.strftime("%Y-%m-%d %H:%M", time.gmtime()), "stats": stats,
            "chosen_from": dict(EXTRA_CHOICE) if name == EXTRA_NAME else None}
    keep = result.t_s >= RAMP_S
    vol = result.deck_water_m3[keep]
    info["definitions"] = {
        "occurrences": water_fits(np.asarray(stats["water_maxima_m3"], float), stats["record_s"],
                                  c.criteria["exposure_s"]),
        "mean_excursions": water_fits(event_maxima(vol, float(vol.mean())) if vol.size and np.ptp(vol) > 0
                                      else np.empty(0), stats["record_s"], c.criteria["exposure_s"]),
    }
    info["definitions"]["mean_excursions"]["threshold_m3"] = float(vol.mean()) if vol.size else None
    from solvers.stats.campaign import json_safe

    DATA.mkdir(exist_ok=True)
    (DATA / f"{name}.json").write_text(json.dumps(json_safe(info), indent=1) + "\n")
    step = max(1, int(round(DECIMATE_DT_S / result.dt_s)))
    sl = slice(None, None, step)
    np.savez_compressed(DATA / f"{name}.npz", t_s=result.t_s[sl].astype(np.float32),
                        heave_m=result.motions[sl, 2].astype(np.float32),
                        roll_deg=np.degrees(result.motions[sl, 3]).astype(np.float32),
                        pitch_deg=np.degrees(result.motions[sl, 4]).astype(np.float32),
                        wave_elevation_m=result.wave_elevation_m[sl].astype(np.float32),
                        deck_water_m3=result.deck_water_m3[sl].astype(np.float32))
    print(f"{name}: {result.t_s[-1]:.0f} s simulated, rt factor {run_stats['realtime_factor']:.1f}, "
          f"capsized {result.capsized}", flush=True)


def water_fits(maxima, record_s, exposure_s) -> dict:
    """LS (paper) and ML Weibull fits of water-volume ``maxima`` [m^3] and their V_m for the exposure."""
    from solvers.errors import InputError
    from solvers.stats.weibull import fit_weibull_least_squares, fit_weibull_ml, weibull_extreme

    d = {"maxima_m3": [float(x) for x in maxima], "n": int(len(maxima))}
    try:
        ls = weibull_extreme(maxima, record_s, exposure_s, "least_squares")
        ml = fit_weibull_ml(maxima)
        d.update(ls_eta_m3=ls.fit.eta, ls_xi=ls.fit.xi, ls_vm_m3=ls.value, n_o=ls.n_occurrences,
                 bin_edges_m3=[float(e) for e in fit_weibull_least_squares(maxima).bin_edges],
                 ml_eta_m3=ml.eta, ml_xi=ml.xi, ml_vm_m3=ml.value_for_occurrences(ls.n_occurrences))
    except InputError as exc:  # too few maxima for two parameters
        d["error"] = exc.rule
    return d


def load_case(name):
    p = DATA / f"{name}.json"
    if not p.is_file():
        return None, None
    return json.loads(p.read_text()), dict(np.load(DATA / f"{name}.npz"))


# ------------------------------------------------------------------ figures

def save(fig: Figure, name: str) -> str:
    FigureCanvasAgg(fig)
    fig.tight_layout()
    fig.savefig(HERE / f"seakeeping.{name}.png", dpi=100)
    return f"seakeeping.{name}.png"


def mark_events(ax, info):
    s = info["stats"]
    if s.get("stability_failure_time_s") is not None:
        ax.axvline(s["stability_failure_time_s"], color="tab:orange", lw=0.8, ls="--")
    if s.get("capsize_time_s") is not None:
        ax.axvline(s["capsize_time_s"], color="tab:red", lw=1.0)


def title(info):
    s = info["stats"]
    ev = (f"; capsized at {s['capsize_time_s']:.0f} s" if s.get("capsized") else "; no capsize")
    return (f"{info['table']}, Hs {info['hs_m']:g} m, Tz {info['tz_s']:g} s, beta {info['heading_deg']:g} deg, "
            f"{info['speed_kn']:g} kn{ev}")


def fig1(info, ts):
    fig = Figure(figsize=(10, 5))
    ax = fig.subplots(2, 1, sharex=True)
    ax[0].plot(ts["t_s"], ts["deck_water_m3"], lw=0.7, color="tab:blue")
    ax[0].set_ylabel("water on deck [m^3]")
    ax[1].plot(ts["t_s"], ts["wave_elevation_m"], lw=0.5, color="tab:gray")
    ax[1].set_ylabel("wave elevation\nat midship [m]")
    ax[1].set_xlabel("t [s]")
    for a in ax:
        mark_events(a, info)
        a.grid(alpha=0.3)
    ax[0].set_title("Fig. 1 (Fairway): " + title(info), fontsize=9)
    return fig


def fig2(info, ts):
    fig = Figure(figsize=(10, 7.5))
    ax = fig.subplots(4, 1, sharex=True)
    for a, (key, lab, col) in zip(ax, (("heave_m", "heave [m]", "tab:green"),
                                       ("pitch_deg", "pitch [deg]\n(bow down +)", "tab:purple"),
                                       ("roll_deg", "roll [deg]\n(stbd down +)", "tab:red"),
                                       ("wave_elevation_m", "wave elevation\nat midship [m]", "tab:gray")),
                                       strict=False):
        a.plot(ts["t_s"], ts[key], lw=0.5, color=col)
        a.set_ylabel(lab)
        mark_events(a, info)
        a.grid(alpha=0.3)
    ax[-1].set_xlabel("t [s]")
    ax[0].set_title("Fig. 2 (Fairway): " + title(info), fontsize=9)
    return fig


def weibull_pdf(v, eta, xi):
    v = np.asarray(v, float)
    u = np.maximum(v, 1e-300) / eta
    return xi / eta * u ** (xi - 1) * np.exp(-(u ** xi))


DEFINITIONS = (("occurrences", "maxima of separate occurrences (engine, Table 1)"),
               ("mean_excursions", "one maximum per excursion above the mean volume"))


def fig5(cases):
    fig = Figure(figsize=(11, 4 * len(cases)))
    axes = np.asarray(fig.subplots(len(cases), 2)).reshape(len(cases), 2)
    for row, (info, _) in zip(axes, cases, strict=False):
        for ax, (key, label) in zip(row, DEFINITIONS, strict=False):
            d = info["definitions"][key]
            x = np.asarray(d["maxima_m3"], float)
            if "ls_eta_m3" in d:
                edges = np.asarray(d["bin_edges_m3"])
                dens = np.histogram(x, bins=edges)[0] / (x.size * np.diff(edges))
                ax.bar(edges[:-1], dens, width=np.diff(edges), align="edge", alpha=0.45, edgecolor="k", lw=0.5,
                       label=f"grouped relative frequency density, {x.size} maxima")
                v = np.linspace(0, edges[-1] * 1.05, 400)[1:]
                ax.plot(v, weibull_pdf(v, d["ls_eta_m3"], d["ls_xi"]), "C3",
                        label=f"least squares: eta {d['ls_eta_m3']:.2f} m^3, xi {d['ls_xi']:.2f}, "
                              f"V_m {d['ls_vm_m3']:.1f} m^3")
                ax.plot(v, weibull_pdf(v, d["ml_eta_m3"], d["ml_xi"]), "C0--",
                        label=f"max. likelihood: eta {d['ml_eta_m3']:.2f} m^3, xi {d['ml_xi']:.2f}, "
                              f"V_m {d['ml_vm_m3']:.1f} m^3")
                ax.set_ylim(0, max(dens.max(), 1e-9) * 1.35)
                ax.legend(fontsize=7)
            else:
                ax.text(0.5, 0.5, f"{x.size} maxima: no Weibull fit\n({d.get('error', '')})", ha="center",
                        va="center", transform=ax.transAxes, fontsize=8)
                ax.set_xticks([])
                ax.set_yticks([])
            ax.set_xlabel("water-volume maximum on deck V [m^3]")
            ax.set_ylabel("probability density [1/m^3]")
            ax.set_title(f"{info['table']} ({info['hs_m']:g}, {info['tz_s']:g}) {info['heading_deg']:g} deg"
                         f"{', capsized' if info['stats'].get('capsized') else ''}:\n{label}", fontsize=8)
            ax.grid(alpha=0.3)
    fig.suptitle("Fig. 5 (Fairway): Weibull pdf fitted to grouped relative frequency densities of "
                 "water-volume maxima", fontsize=9)
    return fig


# ------------------------------------------------------------------ report

def fmt(x, d=2, unit=""):
    return "-" if x is None else f"{x:.{d}f}{unit}"


def peak_period_s(t, x):
    """Period of the largest peak of the periodogram of x (uniform t)."""
    x = np.asarray(x, float) - np.mean(x)
    f = np.fft.rfftfreq(x.size, float(t[1] - t[0]))
    p = np.abs(np.fft.rfft(x)) ** 2
    return float(1.0 / f[1 + int(np.argmax(p[1:]))])


def narrative(info, ts, paper_cell) -> str:
    """What the first case's record shows, in numbers from its saved history."""
    s = info["stats"]
    t = ts["t_s"]
    end = s["capsize_time_s"] or t[-1]
    keep = (t >= 50.0) & (t <= end - 30.0)  # after the ramp and the first shipping, before the capsize
    vol = ts["deck_water_m3"][keep]
    txt = (f"In the paper this case {'capsizes' if paper_cell.capsized else 'does not capsize'}"
           + ("" if paper_cell.capsized else f" (phi_e {paper_cell.roll_deg:g} deg, V_m {paper_cell.vm_m3:g})")
           + ". In Fairway's record ")
    if s.get("capsized"):
        txt += (f"it capsizes at {s['capsize_time_s']:.0f} s"
                + (f", after a stability failure at {s['stability_failure_time_s']:.0f} s" if s.get("stability_failure")
                   else "") + ". ")
    else:
        txt += "it does not capsize. "
    txt += (f"Between 50 s and {end - 30:.0f} s the well holds {np.median(vol):.1f} m^3 (median; "
            f"{np.percentile(vol, 5):.1f}-{np.percentile(vol, 95):.1f} m^3 from the 5th to the 95th percentile, "
            f"spikes to {vol.max():.0f} m^3 as water comes over the well's bulwark)"
            + (", so it never drains" if vol.min() > 1e-3 else ", draining only at times")
            + "; roll, which "
            "has no linear excitation in head seas on a symmetric hull, builds up in bursts to "
            f"{np.max(np.abs(ts['roll_deg'][keep])):.0f} deg at a period of "
            f"{peak_period_s(t[keep], ts['roll_deg'][keep]):.1f} s (periodogram peak; pitch "
            f"{peak_period_s(t[keep], ts['pitch_deg'][keep]):.1f} s, encountered wave "
            f"{peak_period_s(t[keep], ts['wave_elevation_m'][keep]):.1f} s), near the ship's natural roll period. "
            "The water's free surface takes GM away, but the head-sea records capsize with and without the "
            "forecastle, with bilge keels and with 5 % damping alike (section 5), so water on deck is not the "
            "whole story: the roll growth itself is the open question of section 3.")
    return txt


def case_section(cases):
    out("## 1. The paper's case: Figures 1, 2 and 5")
    out()
    out("Fishing-24 (`docs/vessels/fishing-24.md`) at KG 2.24 m, 6 kn, ITTC sea Hs 5 m, Tz 7 s, beta 180 deg "
        "(head seas), 1000 s (20 s ramp discarded), default engine settings (hydrodynamics on, 1200 hull "
        "panels, 500 Capytaine panels, RK4 at 0.125 s). The record is the seed campaign's cell (realisation 0, "
        "its seed, the same model options): the same simulation as that cell of the Table 1 comparison, up "
        "to round-off (cross-check below).")
    out()
    out("| case | record [s] | seed | wave components | Hs of the record [m] | capsize | stability failure | "
        "Z_re [m] | phi_e [deg] | V_m [m^3] | water events | max water [m^3] | max abs roll [deg] | "
        "real-time factor | engine commit |")
    out("|---" * 15 + "|")
    for info, _ in cases:
        s = info["stats"]
        cap = f"at {s['capsize_time_s']:.0f} s" if s.get("capsized") else "no"
        sf = f"at {s['stability_failure_time_s']:.0f} s" if s.get("stability_failure") else "no"
        out(f"| {info['table']} ({info['hs_m']:g}, {info['tz_s']:g}) {info['heading_deg']:g} deg | "
            f"{info['duration_s']:g} | {info['seed']} | {info['n_wave_components']} | "
            f"{info['hs_record_m']:.2f} | {cap} | {sf} | "
            f"{fmt(s.get('zr_extreme_m'))} | {fmt(s.get('roll_extreme_deg'), 1)} | {fmt(s.get('vm_m3'), 1)} | "
            f"{s['n_water_events']} | {s['water_max_m3']:.1f} | {s['roll_max_abs_deg']:.1f} | "
            f"{info['realtime_factor']:.1f} | {info['engine_commit'].split(' ')[0]} |")
    out()
    for info, _ in cases:
        if info["name"] == EXTRA_NAME:
            ch = info.get("chosen_from") or {}
            out(f"The last case is Fig. 5's non-capsizing case: {EXTRA_RULE}, among the "
                f"{ch.get('n_records', '?')} campaign records finished when it was chosen (cell "
                f"{ch.get('cell_index', '?')}).")
            out()
    paper = {p.name: p for p in t1.parse_table1()}
    out("Paper's cells: " + "; ".join(
        f"{info['table']} ({info['hs_m']:g}, {info['tz_s']:g}) {info['heading_deg']:g} deg: "
        f"{paper[info['table']].cell(info['heading_deg'], info['hs_m'], info['tz_s']).text}" for info, _ in cases)
        + " (Z_re / phi_e / V_m).")
    out()
    a_info, a_ts = cases[0]
    out(narrative(a_info, a_ts, paper[a_info["table"]].cell(a_info["heading_deg"], a_info["hs_m"], a_info["tz_s"])))
    out()
    out(f"![Fig 1]({save(fig1(a_info, a_ts), 'fig1')})")
    out()
    out("Fig. 1: water on deck (the volume inside the bulwark) and the wave elevation at the mean position "
        "of midship; red line: capsize (the run stops), orange dashed: stability failure "
        "(|roll| > min(40 deg, vanishing angle)).")
    out()
    out(f"![Fig 2]({save(fig2(a_info, a_ts), 'fig2')})")
    out()
    out("Fig. 2: heave of G (m, up +), pitch (bow down +), roll (starboard down +) and the wave elevation, same "
        "record.")
    out()
    out(f"![Fig 5]({save(fig5(cases), 'fig5')})")
    out()
    out("Fig. 5: bars are the grouped relative frequency densities n_j / (n Delta) of water-volume maxima "
        "(Rice's rule bins on [0, max]); red the least-squares Weibull fit to them (the paper's method, "
        "`solvers.stats.weibull`), blue dashed the maximum-likelihood fit beside it; V_m = eta (ln n_o)^(1/xi), "
        "n_o the maxima scaled to 3 h. Left: the engine's maxima (one per separate occurrence of water on deck, "
        "i.e. per run of more than 1e-3 m^3: what Table 1's V_m uses). Right: one maximum per excursion of "
        "V(t) above its record mean, an alternative reading of the paper's \"water volume maxima occurring "
        "during the simulation\" shown because on this hull the water often never drains between shipping "
        "events (Fig. 1), so the first definition yields very few maxima. A capsized record ends at the capsize.")
    out()
    out("| case | definition | maxima | eta LS [m^3] | xi LS | V_m LS [m^3] | eta ML [m^3] | xi ML | V_m ML [m^3] |")
    out("|---|---|---|---|---|---|---|---|---|")
    for info, _ in cases:
        for key, label in DEFINITIONS:
            d = info["definitions"][key]
            out(f"| {info['table']} ({info['hs_m']:g}, {info['tz_s']:g}) {info['heading_deg']:g} deg | {label} | "
                f"{d['n']} | {fmt(d.get('ls_eta_m3'))} | {fmt(d.get('ls_xi'))} | {fmt(d.get('ls_vm_m3'), 1)} | "
                f"{fmt(d.get('ml_eta_m3'))} | {fmt(d.get('ml_xi'))} | {fmt(d.get('ml_vm_m3'), 1)} |")
    out()
    if CAMPAIGN_RECORDS.is_file():
        recs = {r["cell_index"]: r for r in map(json.loads, CAMPAIGN_RECORDS.read_text().splitlines())
                if r.get("realisation_index") == 0}
        rows = []
        for info, _ in cases:
            r = recs.get(info["cell_index"])
            if r is None:
                rows.append(f"{info['name']}: not in the campaign's records")
                continue
            st = info["stats"]
            rel = max(abs(st[k] - r[k]) / abs(r[k]) for k in ("zr_m0_m2", "roll_m0_rad2", "water_max_m3")
                      if st.get(k) is not None and r.get(k))
            def when(x):
                return "no capsize" if x is None else f"capsize at {x:.1f} s"

            cap = f"{when(st['capsize_time_s'])} here, {when(r['capsize_time_s'])} in the campaign"
            rows.append(f"{info['name']} (cell {info['cell_index']}): " +
                        ("identical" if rel == 0 and st["capsize_time_s"] == r["capsize_time_s"] else
                         f"largest relative difference of m0(Z_r), m0(roll), max water {rel:.0e}; {cap}"))
        same = all(row.endswith(": identical") for row in rows)
        out("Cross-check with the campaign's record of the same cell and seed: " + "; ".join(rows) + ". "
            + ("Each figure record equals the campaign's bit for bit (model builds are deterministic: "
               "docs/seakeeping.md, Reproducibility)." if same else
               "Where they differ, the two were run by different engine commits (named in the tables above); "
               "a record that ends near a capsize amplifies such round-off until the outcome itself can "
               "change.")
            + " A capsize in a single 1000-s record is one draw, which is what the Clopper-Pearson intervals "
            "of docs/validation/campaign.md say.")
        out()
    service_figures_section(cases)


def service_figure_markdown(make, path: Path, caption: str) -> list[str]:
    """Markdown lines showing one service figure: ``make()`` (an ``app.plots`` data function call)
    drawn by ``app.plots.figure.draw`` and saved at ``path`` as the API's PNG (``render``), linked
    relative to this directory with ``caption``; or, when the data cannot give the figure, the
    API's plot-unavailable message (409) instead. Also used by campaign.py."""
    from app.plots.figure import PlotUnavailable, draw, render

    try:
        data = make()
    except PlotUnavailable as exc:
        return [f"{caption}: not available, as the API answers (409 plot-unavailable): {exc}.", ""]
    path.write_bytes(render(draw(data), "png"))
    return [f"![{data.title}]({path.relative_to(HERE).as_posix()})", "", f"*{caption}: {data.title}.*", ""]


def stored_cell(info, ts) -> tuple[dict, list, dict]:
    """(cell summary, water-volume maxima, time-history row) of a saved case as the service stores
    them for its campaign cell: ``solvers.stats.campaign.summarise_cell`` of the case's record (the
    campaign record is ``cell_index`` + the statistics block, ``run_campaign_realisation``) with the
    coordinates first (``app.core.campaigns.cell_out``), the record's ``water_maxima_m3``, and
    ``workers.plot_data.time_history_payload`` of the saved 0.1-s history (the worker subsamples the
    full-rate record to the same 0.5-s instants)."""
    from types import SimpleNamespace

    from solvers.seakeeping.campaign import RAMP_S, load_campaign
    from solvers.stats.campaign import summarise_cell
    from workers.plot_data import time_history_payload

    c = load_campaign(CAMPAIGN_FILE)
    record = {"cell_index": info["cell_index"], **info["stats"]}
    summary = summarise_cell(c, c.cells[info["cell_index"]], [record])
    cell = {"index": info["cell_index"], **summary}
    n = len(ts["t_s"])
    motions = np.zeros((n, 6))
    motions[:, 2] = ts["heave_m"]
    motions[:, 3] = np.radians(ts["roll_deg"])
    motions[:, 4] = np.radians(ts["pitch_deg"])
    sim = SimpleNamespace(t_s=ts["t_s"], motions=motions, wave_elevation_m=ts["wave_elevation_m"],
                          deck_water_m3=ts["deck_water_m3"], capsize_time_s=info["stats"].get("capsize_time_s"),
                          stability_failure_time_s=info["stats"].get("stability_failure_time_s"))
    return cell, list(record.get("water_maxima_m3") or []), time_history_payload(sim, RAMP_S)


def service_figures_section(cases):
    """The figures ``GET /v1/seakeeping-campaigns/{id}/cells/{i}/plots/time-history.png`` and
    ``.../weibull.png`` (and the dashboard) show for the figure cases' cells, drawn by
    ``app.plots.seakeeping`` as ``app.api.campaign_plots`` calls it."""
    from app.plots.seakeeping import time_history_data, weibull_data

    out("### The service's figures for these cases")
    out()
    out("The same records drawn by the service's own plotting code (`app.plots.seakeeping`), fed what the "
        "service stores for the campaign cell (the cell summary of `summarise_cell`, the record's water-volume "
        "maxima, the worker's 0.5-s time history of realisation 0, `workers/plot_data.py`): the PNGs that "
        "`GET /v1/seakeeping-campaigns/{id}/cells/{cell_index}/plots/time-history.png` and `.../weibull.png` "
        "return and the dashboard shows for that cell. No paper values here.")
    out()
    for info, ts in cases:
        cell, maxima, history = stored_cell(info, ts)
        for kind, make in (("time-history", lambda history=history, cell=cell: time_history_data(history, cell)),
                           ("weibull", lambda cell=cell, maxima=maxima: weibull_data(cell, maxima))):
            for line in service_figure_markdown(make, HERE / f"seakeeping.service-{info['name']}-{kind}.png",
                                                f"{info['name']} (cell {info['cell_index']}), `{kind}`"):
                out(line)


def _saved_run(run_json: Path, records_path: Path):
    if not run_json.is_file():
        return None
    records = [json.loads(x) for x in records_path.read_text().splitlines()] if records_path.is_file() else None
    return json.loads(run_json.read_text()), records


def table_section():
    out("## 2. Table 1: Fairway beside the paper")
    out()
    arranged = _saved_run(CAMPAIGN_JSON, CAMPAIGN_RECORDS)
    open_well = _saved_run(OPEN_WELL_JSON, OPEN_WELL_RECORDS)
    if arranged is None:
        out(f"The seed campaign's output `{CAMPAIGN_JSON.relative_to(ROOT)}` is not there yet "
            "(`docs/validation/campaign.py --run`).")
        out()
        return
    runs = [("fishing-24", *arranged)] + ([("fishing-24-open-well", *open_well)] if open_well else [])
    run = arranged[0]
    n_run = sum(1 for c in run["cells"] if c.get("n_realisations", 0) > 0)
    out(f"From the seed campaign `campaigns/seed-table1.json` on the arranged `fishing-24` ({n_run} of "
        f"{run['n_cells']} cells run, {run['campaign']['realisations_per_cell']} realisation(s) per cell of "
        f"{run['campaign']['duration_s']:g} s, pooled per cell)"
        + (", and the same campaign on `fishing-24-open-well` (`campaigns/seed-table1-open-well.json`: one open "
           "well to the stem, no forecastle, no bilge keels)" if open_well else
           "; the same campaign on `fishing-24-open-well` is not saved yet")
        + "; details, intervals, limits and timing in `docs/validation/campaign.md` and "
        "`docs/validation/campaign-open-well.md`. Cells Z_re [m] / "
        "phi_e [deg] / V_m [m^3]; **cap** = capsized (Fairway: **cap** k/n when k of the cell's n realisations "
        "capsized, with the capsize time when there is one realisation; the statistics of a cell with a capsize "
        "are not shown, as the paper shades those cells); (sf) = a stability failure (roll beyond min(40 deg, "
        "vanishing angle)) without capsize, (sf k/n) in k of n realisations; cap? = no numbers in the paper's "
        "OCR (probably shaded); "
        "`-` = statistic not defined (e.g. fewer than 5 water events: no Weibull fit, no V_m).")
    out()
    paper = t1.parse_table1()
    for line in t1.side_by_side_vessels_markdown(paper, [(lab, r["tables"], recs) for lab, r, recs in runs]):
        out(line)
    for lab, r, _ in runs:
        out(f"`{lab}`: " + summary_paragraph(paper, r["tables"]))
        out()
    out("### Capsized cells beside the paper's 15")
    out()
    out("Issue 17's goal: within 1.5 times the paper's 15 capsized cells (10 shaded, 5 probable) on the arranged "
        "`fishing-24`. The paper ran one record a cell; three readings of ours:")
    out()
    for line in t1.capsize_count_markdown(paper, [(lab, r["tables"], recs) for lab, r, recs in runs]):
        out(line)
    out()
    out("### Where neither capsized: Fairway's statistics against the paper's")
    out()
    out("Ratios Fairway / paper over the cells where neither capsized (Z_re in both readings, "
        "docs/campaigns.md; the criterion uses the relative motion):")
    out()
    for line in t1.ratio_markdown(paper, [(lab, r["tables"]) for lab, r, _ in runs]):
        out(line)
    out()
    out("### By heading, over the three tables")
    out()
    for lab, r, recs in runs:
        out(f"`{lab}`:")
        out()
        for line in t1.heading_summary_markdown(paper, r["tables"], recs):
            out(line)
        out()
    out("### The paper's findings, checked on both vessels")
    out()
    out("Checks defined before the comparison (`seakeeping_table1.pattern_checks`); a capsize counts as an "
        "infinite roll; the last row is the fourth on the KG 2.24 m tables alone (the issue's target names "
        "KG 2.24 m; the paper's one exception is an inferred capsize at KG 3.04 m).")
    out()
    rows = [(lab, t1.findings_rows(r["tables"])) for lab, r, _ in runs]
    for line in t1.findings_markdown(t1.findings_rows(t1.paper_as_matrices(paper)), rows):
        out(line)
    out()
    for lab, r in rows:
        out(f"- `{lab}`: " + t1.pattern_summary(r).replace("The paper's findings on Fairway's table. ", ""))
    out()


def encounter_periods(campaign, roll_period_s: float) -> list[tuple]:
    """(Tz, heading, Tp, encounter period at the spectrum's peak T_e, T_e / T_roll) of the campaign's
    sea states at 30 and 180 deg (deep water: omega_e = omega - omega^2 U cos(beta) / g, beta 0
    following; Tp of the ITTC spectrum depends on Tz alone); T_roll the records' natural roll period."""
    from solvers.waves.spectra import ITTCSpectrum

    rows, seen = [], set()
    for c in campaign.cells:
        if c.heading_deg not in (30.0, 180.0) or (c.tz_s, c.heading_deg) in seen:
            continue
        seen.add((c.tz_s, c.heading_deg))
        tp = ITTCSpectrum(c.hs_m, c.tz_s).tp_s
        w = 2 * math.pi / tp
        we = w - w * w * campaign.speed_m_s * math.cos(math.radians(c.heading_deg)) / 9.80665
        te = 2 * math.pi / we
        rows.append((c.tz_s, c.heading_deg, tp, te, te / roll_period_s))
    return sorted(rows)


def principal_head_sea_wave_length_m(speed_m_s: float, roll_period_s: float) -> float:
    """Length [m] of the regular head-sea wave met at T_e = T_roll / 2 (deep water): omega + omega^2 U / g
    = 2 omega_roll solved for omega, lambda = 2 pi g / omega^2."""
    g = 9.80665
    a = speed_m_s / g
    w = (-1.0 + math.sqrt(1.0 + 4.0 * a * 2.0 * (2 * math.pi / roll_period_s))) / (2.0 * a)
    return 2 * math.pi * g / (w * w)


def _count_at(matrices, heading_deg, kg_m=None):
    """(capsized cells, cells run) at ``heading_deg`` over the matrices (at ``kg_m`` if given)."""
    k = n = 0
    for m in matrices:
        if kg_m is not None and abs(float(m["kg_m"]) - kg_m) > 1e-9:
            continue
        i = [float(h) for h in m["rows_heading_deg"]].index(float(heading_deg))
        for c in m["cells"][i]:
            if c.get("capsized") is not None:
                n += 1
                k += bool(c["capsized"])
    return k, n


DIFFERENCES_REASONS = """\
Nothing was tuned to Table 1: hulls, deck arrangement, damping and criteria were set before the comparison
(`docs/vessels/fishing-24.md`, `docs/seakeeping.md`, `docs/campaigns.md`), and the checks of section 2
were written before the campaigns ran. The reasons, largest first:

1. **Roll that grows in head seas and at 30 deg, whatever the deck and the damping.** Section 5's sensitivity
   already showed the head-sea records capsizing with the forecastle, with bilge keels and with 5 % damping;
   the campaign confirms it over 10 realisations (the counts above, and the capsized records per heading
   in docs/validation/campaign.md section 6: the arrangement cuts them at 30-150 deg but not at 180 deg,
   where they rise): the arranged deck holds less water (its well {cap_a:.0f} m^3 against the open well's
   {cap_o:.0f} m^3) and with bilge keels the damping of
   the head-sea records that capsize at KG 2.24 m is {zeta_lo:.0%}-{zeta_hi:.0%} of critical at their own roll
   rates ({zeta_open}), yet head-sea roll still runs to a capsize. A long-crested head sea does not excite
   roll on a symmetric hull; the roll grows from a small
   asymmetry of the computed loads at about the natural roll period ({t_roll:.1f} s from the damping's natural
   frequency) while the ship heaves and pitches, and with it the yaw (section 5's growth table): an
   instability of the upright motion, not a forced response. Candidates, none settled here: **parametric
   roll** through the non-linear Froude-Krylov restoring, modulated by heave and pitch at the encounter
   period (the table below: the peak's encounter period is {te_head_lo:.1f}-{te_head_hi:.1f} s in head seas,
   {r_head_lo:.1f} (Baltic) to {r_head_hi:.1f} (North Sea, Tz 9 s) times the roll period, the Baltic peak near
   the second instability region T_e = T_roll; waves of {lam_over_l:.1f} times the ship's length meet it at
   T_e = T_roll / 2, the principal region, where a wave crest amidships changes the restoring most); a **yaw-roll
   coupling**, where the autopilot's heading errors turn the head sea oblique and give it a direct roll
   excitation near resonance; the **damping at large roll** (Ikeda's equivalent linear damping is fitted for
   the record's own roll rate, and the simplified method is outside its range for this hull: the records'
   warnings on B/d 2.49 and C_m 0.86). The paper's vessel rolls 17-21 deg in the same head seas, so its
   model has head-sea roll too, bounded where ours is not; its hull form (flare, sheer, the bow and stern
   sections that set the restoring's variation in a wave) is unknown, and ours is a parametric stand-in.
   At 30 deg (stern quartering) the North Sea seas are steep for a 24 m vessel (Hs 5-7 m) and the encounter
   period is long; the paper's phi_e there is 17-19 deg. Until the growth is explained (issue 17's open
   question), the head-sea and 30-deg columns of the North Sea table will not reproduce the paper's.
2. **The hull is not the paper's.** The paper gives L, B, T, speed and the KGs only. `fishing-24` is a
   parametric round-bilge stern trawler with those dimensions; its depth (3.50 m, freeboard 0.86 m) is pinned
   by "the designer's maximum KG 2.64 m just meets the IS Code criteria", everything else from rules and
   practice. At KG 3.04 m its GM is 0.13 m and the range of stability of the hull 32 deg (the forecastle adds
   little there, docs/vessels/fishing-24.md); the paper's vessel reaches 3-h extremes of 33-42 deg at KG
   3.04 m without capsizing, so its range there is larger, and our KG 3.04 m table is bound to fail or
   capsize more.
3. **Z_re is probably not the same quantity.** Both readings are in the records (docs/campaigns.md): the
   relative motion of the deck edge at side midship (the table's, the criterion's) and the apparent one (the
   height of water above the deck edge while the deck is wet). The ratios above show which is nearer the
   paper's numbers; only the ordering by heading is comparable for the relative one.
4. **V_m and the deck's capacity.** Where the least-squares Weibull fit has xi < 1 its V_m (a quantile at
   p = 1/n_o, n_o ~ 10^2-10^3 in 3 h) runs beyond what the well holds; such a V_m is reported as bound by
   the capacity (the table's `*`), never as a volume on deck. The paper's V_m is not bounded by a deck.
5. **Ten realisations of 1000 s per cell; the paper ran one.** A single record's capsize is one Bernoulli
   outcome (Clopper-Pearson interval for 0 of 1: [0, 0.975]), so the paper's cap / no cap per cell is weak
   evidence either way. Our cells pool ten records: a cell is **cap** when any of them capsized, with the
   count; the readings "at least half" and "realisation 0" of the count table above bracket the paper's
   one-record procedure (docs/validation/campaign.md has the intervals).
6. **Unknowns of the paper's model**: roll damping, radii of gyration (ours 0.40 B, 0.25 L, 0.25 L), the wave
   synthesis (ours ITTC, 200 components at random frequencies in their bands), the discharge coefficients
   (ours 0.6), the capsize criterion (ours: roll beyond 90 deg stops the run), the course keeping (ours: a yaw
   autopilot).
"""


def differences_section():
    """Section 3: what matches, what does not (counts from the saved campaigns) and the reasons."""
    from solvers.seakeeping.campaign import load_campaign

    out("## 3. What matches, what does not, and why")
    out()
    arranged = _saved_run(CAMPAIGN_JSON, CAMPAIGN_RECORDS)
    open_well = _saved_run(OPEN_WELL_JSON, OPEN_WELL_RECORDS)
    if arranged is None:
        out("(the seed campaign is not saved yet)")
        out()
        return
    paper = t1.parse_table1()
    runs = [("fishing-24", *arranged)] + ([("fishing-24-open-well", *open_well)] if open_well else [])
    for lab, run, recs in runs:
        n = t1.capsize_counts(paper, run["tables"], recs)
        rows = t1.findings_rows(run["tables"])
        ok = [r["check"] for r in rows[:6] if r["passed"]]
        h180, n180 = _count_at(run["tables"], 180.0)
        h30, n30 = _count_at(run["tables"], 30.0)
        h0, n0 = _count_at(run["tables"], 0.0)
        agree = (f"all {n['both']} of the paper's capsized cells capsize here too" if n["paper_only"] == 0 else
                 f"{n['both']} of the paper's capsized cells capsize here too, {n['paper_only']} do not")
        out(f"**`{lab}`**: {n['any']} of {n['n_cells']} cells capsize in at least one realisation ({n['first']} in "
            f"realisation 0 alone) against the paper's {n['paper'] + n['paper_inferred']}; {agree}; "
            f"{n['run_only']} capsize here where the paper has numbers. By heading: 0 deg {h0} of {n0}, "
            f"30 deg {h30} of {n30}, 180 deg {h180} of {n180}. Of the paper's six findings, {len(ok)} hold "
            f"({'; '.join(c.split(':')[0] for c in ok) or 'none'}).")
        out()
    run, recs = arranged
    caps = {lab: max((c.get("deck_capacity_m3") or 0.0) for c in r["cells"]) for lab, r, _ in runs}
    zetas = sorted(r["roll_damping"]["equivalent_ratio"] for r in recs or []
                   if isinstance(r.get("roll_damping"), dict) and r["roll_damping"].get("equivalent_ratio")
                   and r["heading_deg"] == 180.0 and r["kg_m"] == 2.24 and r.get("capsized"))
    wn = [r["roll_damping"]["natural_frequency_rad_s"] for r in recs or []
          if isinstance(r.get("roll_damping"), dict) and r["kg_m"] == 2.24 and
          r["roll_damping"].get("natural_frequency_rad_s")]
    zo = sorted(r["roll_damping"]["equivalent_ratio"] for r in (open_well[1] if open_well else None) or []
                if isinstance(r.get("roll_damping"), dict) and r["roll_damping"].get("equivalent_ratio")
                and r["heading_deg"] == 180.0 and r["kg_m"] == 2.24 and r.get("capsized"))
    zeta_open = (f"on the open well's bare hull {zo[0]:.1%}-{zo[-1]:.1%}" if zo else
                 "the open well's bare hull: about 1.5 %, section 4")
    t_roll = 2 * math.pi / (sum(wn) / len(wn)) if wn else float("nan")
    lpp_m = next((r["roll_damping"]["hull"]["lpp_m"] for r in recs or [] if isinstance(r.get("roll_damping"), dict)
                  and (r["roll_damping"].get("hull") or {}).get("lpp_m")), float("nan"))
    camp = load_campaign(CAMPAIGN_FILE)
    enc = encounter_periods(camp, t_roll)
    head = [e for e in enc if e[1] == 180.0]
    out(DIFFERENCES_REASONS.format(
        cap_a=caps.get("fishing-24", 0.0), cap_o=caps.get("fishing-24-open-well", well_capacity()[0]),
        zeta_lo=zetas[0] if zetas else float("nan"), zeta_hi=zetas[-1] if zetas else float("nan"), t_roll=t_roll,
        zeta_open=zeta_open,
        te_head_lo=min(e[3] for e in head), te_head_hi=max(e[3] for e in head),
        r_head_lo=min(e[4] for e in head), r_head_hi=max(e[4] for e in head),
        lam_over_l=principal_head_sea_wave_length_m(camp.speed_m_s, t_roll) / lpp_m).rstrip())
    out()
    out(f"Encounter periods at the spectrum's peak (ITTC, Tp from Tz; {camp.speed_kn:g} kn; natural roll period "
        f"{t_roll:.2f} s at KG 2.24 m, from the records' Ikeda damping):")
    out()
    out("| Tz [s] | beta [deg] | Tp [s] | T_e [s] | T_e / T_roll |")
    out("|---|---|---|---|---|")
    for tz, h, tp, te, ratio in enc:
        out(f"| {tz:g} | {h:g} | {tp:.2f} | {te:.2f} | {ratio:.2f} |")
    out()


def well_capacity():
    """(volume m^3, horizontal deck area m^2) the well of the campaign's vessel holds on even keel: the
    water plane at the lowest bulwark top over the engine's deck panels (translation-invariant in z)."""
    from solvers.seakeeping import build_model
    from solvers.seakeeping.campaign import load_campaign

    c = load_campaign(CAMPAIGN_FILE)
    # the saved campaign run (sections 1-4) is of the one-well vessel, now fishing-24-open-well
    m = build_model("fishing-24-open-well", kg_m=c.tables[0]["loadings_kg_m"][0], speed_m_s=c.speed_m_s,
                    hull_panels=c.options["hull_panels"], hydrodynamics=False)
    pos, rot = np.zeros(3), np.eye(3)
    centres, areas = m.deck.deck_state(pos, rot)
    spill = m.deck.spill_level(pos, rot)
    return float(np.sum(areas[:, 2] * np.maximum(spill - centres[:, 2], 0.0))), float(areas[:, 2].sum())


def summary_paragraph(paper, matrices) -> str:
    """Capsize counts per table (paper vs Fairway) and the beam-sea KG comparison, as one paragraph."""
    by = {(m["table"], float(m["kg_m"])): m for m in matrices}
    parts = []
    for p in paper:
        m = by.get((p.name, p.kg_m))
        cells = [c for row in (m["cells"] if m else []) for c in row if c.get("capsized") is not None]
        pc = [c for h in p.rows for c in p.rows[h]]
        parts.append(f"{p.name}: paper {sum(c.capsized and not c.inferred for c in pc)}"
                     + (f" (+{sum(c.inferred for c in pc)} probable)" if any(c.inferred for c in pc) else "")
                     + f", Fairway {sum(c['capsized'] for c in cells)} of {len(cells)}")
    beam = []
    lo = {p.name: p for p in paper}.get("Baltic, KG 2.24 m")
    for (hs, tz) in (lo.columns if lo else ()):
        a = _cell(by.get(("Baltic, KG 2.24 m", 2.24)), 90.0, hs, tz)
        b = _cell(by.get(("Baltic, KG 3.04 m", 3.04)), 90.0, hs, tz)
        if a is not None and b is not None:
            fa = "capsize" if a["capsized"] else f"{a['roll_extreme_deg']:.1f} deg"
            fb = "capsize" if b["capsized"] else f"{b['roll_extreme_deg']:.1f} deg"
            beam.append(f"({hs:g}, {tz:g}): {fb} at KG 3.04 m against {fa} at KG 2.24 m")
    return ("Cells with a capsize per table (Fairway: in any of the cell's realisations) - " + "; ".join(parts)
            + ". Beam seas (90 deg), Fairway's phi_e: " + "; ".join(beam) + ".")


def _cell(m, h, hs, tz):
    if m is None:
        return None
    c = t1._matrix_cell(m, h, hs, tz)
    return None if c is None or c.get("capsized") is None else c


EXTRA_NAME = "fig5-extra"
EXTRA_RULE = ("the campaign's non-capsized cell with the most separate water-on-deck occurrences "
              "(ties: the first cell)")


def extra_case(records_path=None):
    """A non-capsizing case for Fig. 5 when the figure cases capsize: the saved one, or (with
    ``records_path``, when running it) chosen from campaign records by :data:`EXTRA_RULE` (a fixed
    rule on Fairway's own results, not on the paper)."""
    saved = DATA / f"{EXTRA_NAME}.json"
    if records_path is None:
        if not saved.is_file():
            return None
        i = json.loads(saved.read_text())
        return (EXTRA_NAME, i["table"], i["kg_m"], i["hs_m"], i["tz_s"], i["heading_deg"], EXTRA_RULE)
    recs = [json.loads(x) for x in Path(records_path).read_text().splitlines() if x.strip()]
    ok = [r for r in recs if r.get("realisation_index") == 0 and not r.get("capsized")]
    if not ok:
        return None
    r = sorted(ok, key=lambda r: (-(r.get("n_water_events") or 0), r["cell_index"]))[0]
    from solvers.seakeeping.campaign import load_campaign

    table = load_campaign(CAMPAIGN_FILE).cells[r["cell_index"]].table
    EXTRA_CHOICE.update(n_records=len(recs), cell_index=r["cell_index"])
    return (EXTRA_NAME, table, r["kg_m"], r["hs_m"], r["tz_s"], r["heading_deg"], EXTRA_RULE)


EXTRA_CHOICE: dict = {}



def roll_damping_section():
    """Section 4: the roll-damping sensitivity table of docs/validation/roll_damping.md (its section 3,
    regenerated by docs/validation/roll_damping.py --sensitivity), with what it shows."""
    src = HERE / "roll_damping.md"
    text = src.read_text() if src.is_file() else ""
    if "## 3. " not in text:
        return
    body = text.split("## 3. ", 1)[1].split("\n", 1)[1]
    body = body.split("\nRun time", 1)[0].strip()
    out("## 4. Roll damping: Ikeda's method against the former 5 % of critical")
    out()
    out("The engine's roll damping is now Ikeda's (simplified) method from the hull (docs/seakeeping.md, 'Roll "
        "damping'; checked against the authors' example in docs/validation/roll_damping.md); the Table-1 campaigns "
        "of section 2 use it. Against the former default, 5 % of critical for every hull, on a handful of cells, "
        "short records, from `docs/validation/roll_damping.py --sensitivity`:")
    out()
    out(body)
    out()
    out("What it shows: the hull of these rows (now `fishing-24-open-well`, the former `fishing-24`) has no "
        "bilge keels, and for its bare hull at 6 kn Ikeda's method gives a "
        "viscous damping of about 1.5 % of critical at the records' roll rates (the eddy component, the largest "
        "at zero speed, falls by about 90 % at 6 kn; lift and friction remain), a third of the former 5 %: roll "
        "is larger and the Baltic cells fail stability more often. A pair of bilge keels (8 m x 0.3 m, the pair "
        "the present `fishing-24` carries) brings it to 7-10 %, and with it the Baltic beam-sea roll below "
        "the former default's. The North Sea head-sea capsizes persist with every damping; they were read "
        "as the water held in the open well (section 3, item 2), but section 5 shows them persisting with a "
        "forecastle and a short aft well too, so that reading is not borne out. Every record now states "
        "the damping it used (`roll_damping`, with `equivalent_ratio` at its own roll rate).")
    out()


def arrangement_section():
    """Section 5: the deck-arrangement sensitivity of docs/validation/arrangement_sensitivity.md
    (regenerated by docs/validation/arrangement_sensitivity.py), and what the full rerun needs."""
    src = HERE / "arrangement_sensitivity.md"
    text = src.read_text() if src.is_file() else ""
    out("## 5. Deck arrangement: forecastle, wheelhouse, bilge keels, damping")
    out()
    out("`fishing-24-open-well` is the hull with one open "
        "well from the transom to the stem, no forecastle, no bilge keels. `fishing-24` has the arrangement of "
        "a typical 24-25 m stern trawler (docs/vessels/fishing-24.md, 'Deck arrangement': closed forecastle "
        "forward with the wheelhouse on it, a 14.8 m aft working well, bilge keels 8 x 0.3 m), every value from a "
        "rule or stated practice, nothing from Table 1. A handful of Table-1 cells, short records, each variant "
        "adding one item, from `docs/validation/arrangement_sensitivity.py`:")
    out()
    if "| cell |" in text:
        body = text.split("\n", 2)[2].split("\nRun time", 1)[0].strip()
        out(body)
    else:
        out("(not run yet: `docs/validation/arrangement_sensitivity.py`)")
    out()
    out("What it shows (2 records a cell: indications, not rates). The forecastle and the shorter well cut what "
        "the deck holds from 104 to 73 m^3 and the largest volume shipped in head seas from 56 to 18 m^3 (North Sea) "
        "and from 26 to 13 m^3 (Baltic); the wheelhouse, above the freeboard deck and clear of the well, changes "
        "nothing in the engine (checked: the same model); bilge keels raise the viscous damping from about 1.5 % to "
        "7-10 % of critical and take the Baltic beam-sea roll from 61 to 34 deg (no stability failure left there). "
        "But **the head-sea records still capsize**: 3 or 4 of the 4 in every arranged variant (North Sea "
        "and Baltic), and all 4 fail stability, with the forecastle, with bilge keels and with 5 % damping: the "
        "head-sea capsizes do not come from green water over the bow "
        "into an open well, nor from too little roll damping. The head-sea growth table above shows how they "
        "start: the roll grows from a fraction of a degree (a long-crested head sea on a symmetric hull "
        "does not excite roll; the "
        "seed can only be a small asymmetry of the computed loads) to tens of degrees within a few minutes, at about "
        "the natural roll period, while the ship heaves and pitches strongly: an instability of the upright "
        "motion, parametric roll through the non-linear Froude-Krylov restoring being the candidate, not a "
        "forced response. Why it grows so far beyond the paper's 17-21 deg (the restoring's variation in the "
        "wave, the damping at large roll, the yaw coupling) is not settled here; until it is, the arranged "
        "vessel will not reproduce the paper's head-sea columns.")
    out()
    out("The full Table-1 campaigns on both vessels (10 realisations of 1000 s a cell) are section 2; their "
        "reading is section 3.")
    out()


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    g = ap.add_mutually_exclusive_group()
    g.add_argument("--run", action="store_true", help="simulate the figure cases, then write the report")
    g.add_argument("--from-json", action="store_true", help="redraw from the saved cases (default)")
    ap.add_argument("--duration-s", type=float, help="shorter records for a smoke run (not the campaign's)")
    ap.add_argument("--cases", default=",".join(c[0] for c in CASES), help="cases to --run (comma separated)")
    ap.add_argument("--extra-from", type=Path, metavar="RECORDS.jsonl",
                    help="with --run: choose (and run) Fig. 5's non-capsizing case from these campaign records")
    args = ap.parse_args(argv)
    extra = extra_case(args.extra_from if args.run else None)
    if args.run:
        from app.cli.seakeeping import _cache_dir

        wanted = set(args.cases.split(",")) | ({EXTRA_NAME} if args.extra_from and extra else set())
        for name, table, kg, hs, tz, h, _ in CASES + ((extra,) if extra else ()):
            if name in wanted:
                run_case(name, table, kg, hs, tz, h, str(_cache_dir()), args.duration_s)
    cases = []
    for name, *_ in CASES + ((extra,) if extra else ()):
        info, ts = load_case(name)
        if info is not None:
            cases.append((info, ts))
    out("# Seakeeping validation: the paper's Figures 1, 2, 5 and Table 1")
    out()
    out("<!-- generated by docs/validation/seakeeping.py; edit the script, not this file -->")
    out()
    out("Source: Jankowski & Laskowski, STAB 2006 (`shared/seeds/capsize-water-on-deck.txt`, restated in "
        "`shared/docs/physics.md` part A). Regenerate: `docs/validation/seakeeping.py --from-json` (from the "
        "saved records in `docs/validation/seakeeping/` and `docs/validation/campaign/`) or `--run` (simulates "
        "the figure cases again, ~2 records of 1000 s). Engine: the commit named with each result.")
    out()
    if cases:
        case_section(cases)
    else:
        out("No saved case yet: run with `--run`.")
        out()
    table_section()
    differences_section()
    roll_damping_section()
    arrangement_section()
    (HERE / "seakeeping.md").write_text("\n".join(out.lines) + "\n")


if __name__ == "__main__":
    main()

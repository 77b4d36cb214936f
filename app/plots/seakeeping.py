"""Figures of a seakeeping campaign: time histories, the Weibull fit of water on deck, the
Table-1 heat map and the polar diagram of safe headings.

Inputs are what the service stores (``app.core.models``): a cell's summary
(``campaign_cells.summary``, :func:`solvers.stats.campaign.summarise_cell`),
the water-volume maxima of its realisations (``campaign_realisations.record
["water_maxima_m3"]``), realisation 0's downsampled time history
(``plot_data`` row ``time-history/<cell>``, ``workers/plot_data.py``) and the
campaign result's ``matrices`` and ``limits`` (``jobs.result``).

* :func:`time_history_data`: wave elevation at G, heave, pitch, roll and
  water volume on deck versus time (the paper's Figs 1-2), capsize and
  stability failure marked;
* :func:`weibull_data`: grouped relative frequency densities of the pooled
  water-volume maxima (the bins of the least-squares fit:
  :func:`solvers.stats.weibull.rice_bin_count` equal bins on [0, max V]),
  the least-squares Weibull pdf (the paper's fit, Fig 5) and the
  maximum-likelihood pdf beside it;
* :func:`table1_data`: one heat map per (table, loading): rows headings,
  columns sea states, colour one quantity, capsized cells "cap";
* :func:`polar_data`: per loading, headings around and sea states as rings,
  safe sectors green, unsafe ones coloured by their limiting criterion.

Headings: 0 following seas, 90 beam seas from starboard, 180 head seas
(:class:`solvers.seakeeping.campaign.Cell`). Roll and pitch are drawn in
degrees, everything else SI.
"""
from __future__ import annotations

import numpy as np

from solvers.errors import InputError
from solvers.stats.weibull import rice_bin_count

from .figure import SAFE_COLOR, Grid, Panel, PlotData, PlotUnavailable, Sectors, Series

ENGINE = "Fairway seakeeping engine (nonlinear time domain)"
LEAST_SQUARES = "least squares on grouped densities (paper)"
MAXIMUM_LIKELIHOOD = "maximum likelihood (check)"
STATISTICS = "solvers.stats.campaign (pooled over realisations)"
N_PDF_POINTS = 200

#: quantity of the Table-1 heat map -> (label, unit, digits)
TABLE1_QUANTITIES = {
    "roll_extreme_deg": ("Ochi 3-h roll extreme phi_e", "deg", 1),
    "zr_extreme_m": ("Ochi 3-h relative deck motion extreme Z_re", "m", 2),
    "vm_m3": ("design water volume on deck V_m", "m^3", 1),
}

#: limiting criterion (solvers.stats.campaign.CRITERIA) -> legend text and colour
CRITERION_LABELS = {
    "zr": ("Z_r extreme over its limit", "tab:orange"),
    "roll": ("roll extreme over its limit", "tab:red"),
    "vm": ("V_m over its limit", "tab:blue"),
    "capsize": ("capsize", "black"),
    "stability_failure": ("stability failure", "tab:purple"),
}
SAFE = "safe: every criterion met"
_LIMIT_TEXT = {"zr": ("zr_limit_m", "m"), "roll": ("roll_limit_deg", "deg"), "vm": ("vm_limit_m3", "m^3"),
               "capsize": ("capsize_probability_limit", ""),
               "stability_failure": ("stability_failure_probability_limit", "")}


def cell_title(cell: dict) -> str:
    return (f"KG {cell['kg_m']:g} m, Hs {cell['hs_m']:g} m, Tz {cell['tz_s']:g} s, "
            f"heading {cell['heading_deg']:g} deg")


def _sea_state(col: dict) -> str:
    return f"Hs {col['hs_m']:g} m\nTz {col['tz_s']:g} s"


# ------------------------------------------------------------------ time history

#: (stored key, y axis, legend detail, unit)
HISTORY_CHANNELS = (
    ("wave_elevation_m", "wave", "wave elevation at the mean position of G", "m"),
    ("heave_m", "heave", "heave of G (+ up)", "m"),
    ("pitch_deg", "pitch", "pitch (+ bow down)", "deg"),
    ("roll_deg", "roll", "roll (+ starboard down)", "deg"),
    ("deck_water_m3", "water on deck", "water volume on deck", "m^3"),
)


def time_history_data(history: dict, cell: dict) -> PlotData:
    """Realisation 0 of ``cell`` (a cell summary or its coordinates) from its stored ``history``
    (``workers.plot_data.time_history_payload``): one panel per channel, time in s, capsize and
    stability failure as vertical lines. PlotUnavailable without samples."""
    t = history.get("t_s") or []
    if len(t) < 2:
        raise PlotUnavailable("the stored time history has no samples")
    marks = []
    if history.get("stability_failure_time_s") is not None:
        marks.append((float(history["stability_failure_time_s"]),
                      f"stability failure at {history['stability_failure_time_s']:.1f} s"))
    if history.get("capsize_time_s") is not None:
        marks.append((float(history["capsize_time_s"]), f"capsize at {history['capsize_time_s']:.1f} s"))
    panels = []
    for i, (key, axis, what, unit) in enumerate(HISTORY_CHANNELS):
        y = history.get(key)
        if y is None or len(y) != len(t):
            raise PlotUnavailable(f"the stored time history has no {key}")
        s = Series(f"{what}: {ENGINE}", tuple(t), tuple(y), ENGINE, color=f"C{i}")
        panels.append(Panel("", "time", "s", axis, unit, (s,), x_marks=tuple(marks)))
    step = float(history.get("step_s", 0.0))
    notes = (f"Realisation 0, one sample every {step:.2f} s (peaks between samples not shown; the statistics "
             "use the full-rate record).",
             f"The first {float(history.get('ramp_s', 0.0)):g} s are the wave ramp-in, discarded by the "
             "statistics. Ship frame: x forward, y port, z up.")
    return PlotData(f"Time histories: {cell_title(cell)}", tuple(panels), notes, n_cols=1, share_x=True)


# ------------------------------------------------------------------ Weibull fit

def grouped_densities(maxima) -> tuple[np.ndarray, np.ndarray]:
    """(bin edges in m^3, relative frequency densities in 1/m^3) of ``maxima``: the grouping of
    :func:`solvers.stats.weibull.fit_weibull_least_squares` (density n_j / (n Delta))."""
    x = np.asarray(maxima, dtype=float)
    edges = np.linspace(0.0, float(x.max()), rice_bin_count(x.size) + 1)
    counts = np.histogram(x, bins=edges)[0]
    return edges, counts / (x.size * (edges[1] - edges[0]))


def weibull_pdf(v, eta: float, xi: float) -> np.ndarray:
    """f(V) = xi / eta (V / eta)^(xi - 1) exp(-(V / eta)^xi), 1/m^3 for V in m^3 (0 at V <= 0)."""
    v = np.asarray(v, dtype=float)
    out = np.zeros_like(v)
    pos = v > 0
    u = v[pos] / eta
    out[pos] = xi / eta * u ** (xi - 1.0) * np.exp(-(u ** xi))
    return out


def weibull_data(cell: dict, maxima) -> PlotData:
    """The Weibull fit to the cell's water-volume maxima (m^3) pooled over its realisations:
    bars of the grouped densities, the least-squares pdf (``weibull_eta_m3``, ``weibull_xi`` of the
    summary: the paper's fit, V_m from it) and the maximum-likelihood pdf. PlotUnavailable when the
    summary holds no fit (fewer than five occurrences)."""
    x = np.asarray([m for m in maxima if m is not None], dtype=float)
    if cell.get("weibull_eta_m3") is None or cell.get("weibull_xi") is None or x.size == 0:
        n = int(cell.get("n_water_events") or x.size)
        raise PlotUnavailable(f"no Weibull fit for this cell ({n} water-on-deck occurrence(s); the fit needs 5)")
    if x.size != int(cell.get("n_water_events", x.size)):
        raise PlotUnavailable(f"{x.size} stored maxima but the summary pooled {cell['n_water_events']}")
    edges, dens = grouped_densities(x)
    centres = 0.5 * (edges[1:] + edges[:-1])
    width = float(edges[1] - edges[0])
    v = np.linspace(0.0, float(edges[-1]) * 1.15, N_PDF_POINTS)
    series = [Series(f"grouped relative frequency density ({len(centres)} bins, n = {x.size})",
                     tuple(centres.tolist()), tuple(dens.tolist()), STATISTICS, "bars", "0.6",
                     widths=(width,) * len(centres))]
    eta, xi = float(cell["weibull_eta_m3"]), float(cell["weibull_xi"])
    series.append(Series(f"Weibull, {LEAST_SQUARES}: eta {eta:.3g} m^3, xi {xi:.3g}", tuple(v.tolist()),
                         tuple(weibull_pdf(v, eta, xi).tolist()), LEAST_SQUARES, "solid", "tab:blue"))
    if cell.get("weibull_ml_eta_m3") is not None and cell.get("weibull_ml_xi") is not None:
        e2, x2 = float(cell["weibull_ml_eta_m3"]), float(cell["weibull_ml_xi"])
        series.append(Series(f"Weibull, {MAXIMUM_LIKELIHOOD}: eta {e2:.3g} m^3, xi {x2:.3g}", tuple(v.tolist()),
                             tuple(weibull_pdf(v, e2, x2).tolist()), MAXIMUM_LIKELIHOOD, "dashed", "tab:red"))
    # a shape xi < 1 makes the pdf infinite at V = 0: keep the axis to the bars (and curves past the first bin)
    # (the pdf curves have no gaps: the None test only narrows Series.y)
    tallest = max(float(dens.max()),
                  *(max(y for v_, y in zip(s.x, s.y, strict=False) if v_ >= width and y is not None)
                    for s in series[1:]))
    top = 1.25 * tallest
    clipped = any(max(y for y in s.y if y is not None) > top for s in series[1:])
    panel = Panel(f"{x.size} maxima of separate water-on-deck occurrences, {cell.get('n_realisations', '?')} "
                  "realisation(s)", "water volume on deck V", "m^3", "probability density", "1/m^3", tuple(series),
                  y_max=top if clipped else None)
    notes = []
    if clipped:
        notes.append("Curves cut at the top of the axes: a Weibull shape xi < 1 has an infinite density at V = 0.")
    if cell.get("vm_m3") is not None:
        vm = f"V_m (exposure {float(cell.get('exposure_s', 10800)) / 3600:g} h) = {cell['vm_m3']:.2f} m^3 " \
             "(least squares)"
        if cell.get("vm_ml_m3") is not None:
            vm += f", {cell['vm_ml_m3']:.2f} m^3 (maximum likelihood)"
        notes.append(vm + ".")
        if cell.get("vm_exceeds_deck_capacity"):
            fitted = cell.get("vm_fitted_m3")
            notes.append(f"V_m exceeds the deck's capacity of {cell['deck_capacity_m3']:.1f} m^3 (at rest, to the "
                         "lowest bulwark top): an extrapolation of the fit, not a volume the deck can hold"
                         + (f" (fitted {fitted:.1f} m^3); V_m is reported as the capacity." if fitted else "."))
    notes.append("The least-squares fit matches the bin averages of the pdf to the bar heights; the curves are "
                 "the pdf itself.")
    return PlotData(f"Weibull fit of water-volume maxima: {cell_title(cell)}", (panel,), tuple(notes))


# ------------------------------------------------------------------ Table 1 heat map

def _check_quantity(quantity: str) -> tuple[str, str, int]:
    if quantity not in TABLE1_QUANTITIES:
        raise InputError("quantity", f"must be one of {', '.join(TABLE1_QUANTITIES)}, got {quantity!r}")
    return TABLE1_QUANTITIES[quantity]


def table1_data(matrices: list[dict], quantity: str = "roll_extreme_deg") -> PlotData:
    """One heat map per matrix of :func:`solvers.stats.campaign.table1_matrices`: rows headings
    (deg), columns sea states, colour ``quantity`` (a key of :data:`TABLE1_QUANTITIES`), the value
    written in each cell, "cap" for a cell where any realisation capsized (no colour: its
    statistics are of a capsized record), blank where not run."""
    label, unit, digits = _check_quantity(quantity)
    if not matrices:
        raise PlotUnavailable("the campaign result holds no Table-1 matrices")
    panels = []
    for m in matrices:
        values, texts = [], []
        for row in m["cells"]:
            vals: list[float | None] = []
            txt: list[str] = []
            for c in row:
                v = c.get(quantity)
                if c.get("capsized"):
                    vals.append(None)
                    txt.append("cap")
                else:
                    vals.append(None if v is None else float(v))
                    txt.append("" if v is None else f"{v:.{digits}f}")
            values.append(tuple(vals))
            texts.append(tuple(txt))
        grid = Grid(tuple(f"{h:g}" for h in m["rows_heading_deg"]), tuple(_sea_state(c) for c in m["columns"]),
                    tuple(values), tuple(texts), label, unit, STATISTICS)
        panels.append(Panel(f"{m['table']} (KG {m['kg_m']:g} m)" if m.get("table") else f"KG {m['kg_m']:g} m",
                            "sea state", "Hs m, Tz s", "wave heading", "deg", (), grid=grid))
    notes = (f"Source: {ENGINE}, cell statistics by {STATISTICS}.",
             "Headings: 0 following, 90 beam seas from starboard, 180 head seas. "
             "'cap': a realisation capsized; blank: no value (not run or no statistic).")
    return PlotData(f"Table 1: {label} [{unit}]", tuple(panels), notes, n_cols=min(3, len(panels)))


# ------------------------------------------------------------------ polar diagram of safe headings

def _criterion_label(name: str, criteria: dict) -> str:
    text, _ = CRITERION_LABELS.get(name, (name, "0.5"))
    key, unit = _LIMIT_TEXT.get(name, (None, ""))
    if key and criteria.get(key) is not None:
        text += f" ({criteria[key]:g}{' ' + unit if unit else ''})"
    elif name == "capsize":
        text += " (any capsize)"
    return text


def polar_data(limits: dict, criteria: dict | None = None) -> PlotData:
    """Per loading (KG) a polar diagram of the campaign's ``limits["polar"]``
    (:func:`solvers.stats.campaign.campaign_limits`): headings (deg) around, sea states as rings
    from the mildest (Hs, then Tz) out, each sector green when every criterion is met, else in the
    colour of its limiting criterion (named with its limit from ``criteria``, the campaign's)."""
    criteria = criteria or {}
    rows = limits.get("polar") or []
    if not rows:
        raise PlotUnavailable("the campaign result holds no polar table")
    colors = {SAFE: SAFE_COLOR}
    for name, (_, color) in CRITERION_LABELS.items():
        colors[_criterion_label(name, criteria)] = color
    panels = []
    for kg in sorted({float(r["kg_m"]) for r in rows}):
        states = sorted((r for r in rows if float(r["kg_m"]) == kg), key=lambda r: (r["hs_m"], r["tz_s"]))
        headings = sorted({float(h) for r in states for h in r["safe_headings_deg"]} |
                          {float(u["heading_deg"]) for r in states for u in r["unsafe_headings"]})
        if not headings:
            continue
        cats = []
        for r in states:
            unsafe = {float(u["heading_deg"]): u.get("criterion") for u in r["unsafe_headings"]}
            safe = {float(h) for h in r["safe_headings_deg"]}
            line: list[str | None] = []
            for h in headings:
                if h in safe:
                    line.append(SAFE)
                elif h in unsafe:
                    name = unsafe[h] or "not evaluated"
                    label = _criterion_label(name, criteria)
                    colors.setdefault(label, "0.6")
                    line.append(label)
                else:
                    line.append(None)
            cats.append(tuple(line))
        steps = np.diff(headings)
        width = float(np.min(steps)) if steps.size else 30.0
        sectors = Sectors(tuple(headings), width, tuple(f"Hs {r['hs_m']:g} m, Tz {r['tz_s']:g} s" for r in states),
                          tuple(cats), colors, "wave heading [deg] (0 following, 90 from starboard, 180 head seas)",
                          STATISTICS)
        panels.append(Panel(f"KG {kg:g} m", "wave heading", "deg", "sea state", "Hs m, Tz s", (), sectors=sectors))
    if not panels:
        raise PlotUnavailable("the polar table names no heading")
    notes = (f"Source: {ENGINE}, verdicts by {STATISTICS} against the campaign's criteria.",
             "Sea states from the centre out: increasing Hs (then Tz). Port-side headings mirror these.",
             "Verdict per cell pooled over its realisations; the limiting criterion is the one exceeded most "
             "(largest value / limit).")
    return PlotData("Safe headings per sea state", tuple(panels), notes, n_cols=min(3, len(panels)))


DATA = {"time-history": time_history_data, "weibull": weibull_data, "table1": table1_data, "polar": polar_data}

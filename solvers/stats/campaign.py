"""Statistics of a seakeeping campaign: cells pooled over realisations, and
the operational limits they give (docs/campaigns.md).

* :func:`summarise_cell` - one cell from its realisation records
  (:func:`solvers.seakeeping.campaign.run_campaign_realisation`): pooled
  Ochi 3-hour extremes of Z_r and roll with a bootstrap interval over
  realisations (Z_r in both readings, relative and apparent:
  solvers.seakeeping.statistics), V_m of the pooled water-volume maxima by
  least squares (paper) and maximum likelihood, each with its goodness of
  fit, capacity-bound by the deck's capacity ``deck_capacity_m3`` (m^3, from
  the records; the fitted values kept as ``vm_fitted_m3``), capsize and
  stability-failure counts with Clopper-Pearson intervals, the mean time to
  failure and the probability of failure in the exposure, and each
  criterion's verdict.
* :func:`line_limit` - the largest Hs meeting every criterion on one line of
  the grid (fixed loading, Tz and heading), linearly interpolated, marked
  ``interpolated`` / ``extrapolated`` / ``bounded_above`` / ``bounded_below``.
* :func:`campaign_limits` - every line's limit and the polar table of safe
  headings per sea state.
* :func:`table1_matrices` - the paper's Table 1 layout: rows headings,
  columns sea states, cells Z_re / phi_e / V_m, capsized cells "cap".
* :func:`to_csv` - flat rows to CSV text.

The campaign argument is duck-typed (``criteria``, ``cells``, ``tables``,
``headings_deg``, ``seed``), so this module needs nothing from the engine.
"""
from __future__ import annotations

import csv
import io
import math

import numpy as np
from scipy import stats

from solvers.errors import InputError

from .extremes import HOURS_3_S
from .intervals import clopper_pearson, mttf_exponential, ochi_extreme_interval, pooled_ochi_extreme
from .weibull import VM_KEYS, capacity_note, fit_weibull_least_squares, vm_block, vm_exceeds_capacity, weibull_extreme

VM_BOOTSTRAP_RESAMPLES = 200  # each refits the LS Weibull (~4 ms): ~1 s a cell
MIN_WEIBULL_EVENTS = 5  # fewest maxima solvers.stats.weibull fits two parameters to
BOOTSTRAP_RESAMPLES = 2000
CRITERIA = ("zr", "roll", "vm", "capsize", "stability_failure")
VM_BEYOND_CAPACITY_MARK = "*"  # after V_m in the Table-1 text: capacity-bound (the fit put V_m beyond the deck)


def _finite(x):
    if x is None:
        return None
    f = float(x)
    return f if math.isfinite(f) else None


def _pooled_extreme(records, m0_key, n_key, exposure_s, risk, confidence, seed, scale=1.0):
    """(estimate, lower, upper, n_records_used, note) of the pooled Ochi extreme, times ``scale``."""
    rows = [r for r in records if r.get(m0_key) is not None and r.get(n_key) is not None and r.get("record_s")]
    if not rows:
        return None, None, None, 0, "no record has the statistic"
    m0 = [r[m0_key] for r in rows]
    n = [r[n_key] for r in rows]
    ts = [r["record_s"] for r in rows]
    if sum(n) < 1:
        return None, None, None, len(rows), "no cycle in any record: no extreme (n = 0)"
    try:
        est = pooled_ochi_extreme(m0, n, ts, exposure_s, risk) * scale
    except InputError as exc:
        return None, None, None, len(rows), f"no extreme ({exc.rule})"
    lo = hi = None
    if len(rows) >= 2:
        iv = ochi_extreme_interval(m0, n, ts, exposure_s=exposure_s, risk=risk, confidence=confidence,
                                   n_resamples=BOOTSTRAP_RESAMPLES, seed=seed)
        lo, hi = iv.lower * scale, iv.upper * scale
    return est, lo, hi, len(rows), None


def _vm_delta_interval(fit, n_o, confidence):
    """Delta-method interval of V_m = eta (ln n_o)^(1/xi) from the fit's
    asymptotic covariance (lower clipped at 0)."""
    ln_n = math.log(n_o)
    vm = fit.eta * ln_n ** (1.0 / fit.xi)
    grad = np.array([ln_n ** (1.0 / fit.xi), -vm * math.log(ln_n) / fit.xi ** 2])
    var = float(grad @ np.asarray(fit.covariance) @ grad)
    if not (math.isfinite(var) and var >= 0):
        return None, None
    z = float(stats.norm.ppf(0.5 + confidence / 2))
    return max(vm - z * math.sqrt(var), 0.0), vm + z * math.sqrt(var)


def _vm_bootstrap_interval(records, exposure_s, confidence, seed):
    """Percentile bootstrap of the LS V_m over realisations (records resampled
    whole, :data:`VM_BOOTSTRAP_RESAMPLES` times); None if under 80 % of the
    resamples hold enough maxima for a fit."""
    per = [np.asarray(r.get("water_maxima_m3") or [], dtype=float) for r in records]
    ts = np.array([float(r["record_s"]) for r in records])
    rng = np.random.default_rng(seed)
    values = []
    for _ in range(VM_BOOTSTRAP_RESAMPLES):
        idx = rng.integers(0, len(records), len(records))
        x = np.concatenate([per[i] for i in idx])
        if x.size < MIN_WEIBULL_EVENTS:
            continue
        try:
            values.append(weibull_extreme(x, float(ts[idx].sum()), exposure_s, "least_squares").value)
        except InputError:
            continue
    if len(values) < 0.8 * VM_BOOTSTRAP_RESAMPLES:
        return None, None
    a = 1.0 - confidence
    lo, hi = np.quantile(values, [a / 2, 1 - a / 2])
    return float(lo), float(hi)


def _deck_capacity(records):
    """(capacity m^3 or None, note or None) of a cell from its records'
    ``deck_capacity_m3`` (all equal for one model; if they differ, the
    smallest, with a note; None if no record has one, e.g. records stored
    before the capacity was reported)."""
    caps = sorted({float(r["deck_capacity_m3"]) for r in records if r.get("deck_capacity_m3") is not None})
    if not caps:
        return None, None
    note = None
    if len(caps) > 1:
        note = (f"deck capacity: the records give {len(caps)} values ({caps[0]:.4g} to {caps[-1]:.4g} m^3); "
                "the smallest is used")
    return caps[0], note


def _failure_block(prefix, records, flag_key, time_key, exposure_s, confidence):
    """Counts, Clopper-Pearson interval of the per-realisation fraction,
    exponential MTTF and P(failure within the exposure) = 1 - exp(-exposure / MTTF)."""
    n = len(records)
    flags = [bool(r.get(flag_key)) for r in records]
    k = sum(flags)
    cp = clopper_pearson(k, n, confidence)
    durations = []
    for r, f in zip(records, flags, strict=True):
        discard = (r["simulated_s"] - r["record_s"]) if r.get("simulated_s") is not None else 0.0
        t_fail = r.get(time_key)
        if f and t_fail is not None:
            durations.append(max(float(t_fail) - discard, 0.0))
        else:
            durations.append(float(r["record_s"]))
    out = {f"n_{prefix}": k, f"{prefix}_fraction": cp.estimate, f"{prefix}_fraction_lower": cp.lower,
           f"{prefix}_fraction_upper": cp.upper}
    try:
        m = mttf_exponential(durations, flags, confidence)
    except InputError:
        m = None
    if m is None:
        out.update({f"{prefix}_mttf_s": None, f"{prefix}_mttf_lower_s": None, f"{prefix}_mttf_upper_s": None,
                    f"{prefix}_probability": None, f"{prefix}_probability_lower": None,
                    f"{prefix}_probability_upper": None})
        return out

    def p(mttf):
        return 0.0 if math.isinf(mttf) else -math.expm1(-exposure_s / mttf)

    out.update({f"{prefix}_mttf_s": _finite(m.estimate), f"{prefix}_mttf_lower_s": _finite(m.lower),
                f"{prefix}_mttf_upper_s": _finite(m.upper), f"{prefix}_probability": p(m.estimate),
                f"{prefix}_probability_lower": p(m.upper), f"{prefix}_probability_upper": p(m.lower)})
    return out


def _criteria_verdicts(s, criteria):
    """{criterion: {value, limit, ratio, passed}}; ratio = value / limit (<= 1 passes).

    Without a capsize probability limit any capsize fails the cell (ratio
    None, passed False: read as an infinite ratio).
    A statistic the records cannot give is resolved as documented: no deck
    wetting -> Z_re 0; fewer than three water events -> V_m is the largest
    volume seen; no roll cycle -> the criterion is not evaluated (None).

    The Z_r verdict judges the reading ``criteria["zr_reading"]``:
    ``relative`` (default; the deck edge's motion relative to the wave) or
    ``apparent`` (the height of water above the deck edge); it names it as
    ``reading``. The V_m verdict carries a ``reason`` (text): the value
    against the limit, and, when the fit puts V_m beyond the deck's capacity
    (``vm_capacity_bound``), that V_m is judged on the capacity.
    """
    out = {}

    def add(name, value, limit):
        if limit is None:
            return
        if value is None:
            out[name] = {"value": None, "limit": limit, "ratio": None, "passed": None}
            return
        r = value / limit
        out[name] = {"value": value, "limit": limit, "ratio": r, "passed": bool(r <= 1.0)}

    reading = criteria.get("zr_reading") or "relative"
    zr = s["zr_apparent_extreme_m" if reading == "apparent" else "zr_extreme_m"]
    if zr is None and s["n_deck_wetting"] == 0 and s["zr_records"] > 0:
        zr = 0.0
    add("zr", zr, criteria.get("zr_limit_m"))
    if "zr" in out:
        out["zr"]["reading"] = reading
    add("roll", s["roll_extreme_deg"], criteria.get("roll_limit_deg"))
    vm = s["vm_m3"] if s["vm_m3"] is not None else s["water_max_m3"]
    add("vm", vm, criteria.get("vm_limit_m3"))
    if "vm" in out and vm is not None:
        v = out["vm"]
        what = "V_m" if s["vm_m3"] is not None else "largest volume seen (too few occurrences for V_m)"
        reason = f"{what} {vm:.4g} m^3 {'<=' if v['passed'] else '>'} limit {v['limit']:.4g} m^3"
        if s.get("vm_capacity_bound"):
            reason = (f"V_m capacity-bound: the least-squares fit gives {s['vm_fitted_m3']:.4g} m^3, beyond the deck's "
                      f"capacity; judged on the capacity {vm:.4g} m^3 {'<=' if v['passed'] else '>'} limit "
                      f"{v['limit']:.4g} m^3; {capacity_note(s['vm_fitted_m3'], s['deck_capacity_m3'])}")
        v["reason"] = reason
    if criteria.get("capsize_probability_limit") is not None:
        add("capsize", s["capsize_probability"], criteria["capsize_probability_limit"])
    else:
        k = s["n_capsize"]
        # ratio None with passed False: JSON has no infinity; campaign_limits reads it as inf
        out["capsize"] = {"value": s["capsize_fraction"], "limit": None, "ratio": None if k else 0.0,
                          "passed": k == 0}
    add("stability_failure", s["stability_failure_probability"], criteria.get("stability_failure_probability_limit"))
    return out


def summarise_cell(campaign, cell, records: list[dict]) -> dict:
    """Pool the realisation ``records`` of ``cell`` (SI inside, degrees for
    roll; intervals at ``campaign.criteria["confidence"]``, bootstrap seeded
    from the campaign seed and the cell index so the summary is reproducible).

    With one record the extremes are exactly the single-record formulas and
    the bootstrap bounds are None (a bootstrap needs two realisations).
    Records of two ``engine_version`` values are refused (InputError on
    ``records``), the summary carries the one version. With
    no record the summary holds the cell's coordinates, ``n_realisations`` 0
    and ``passed`` None; :func:`campaign_limits` and :func:`table1_matrices`
    treat it as missing.
    """
    if not records:  # not run (yet, or cancelled): no statistics, no verdict; limits treat it as missing
        return {"cell_index": cell.index, "table": getattr(cell, "table", ""), "kg_m": cell.kg_m, "hs_m": cell.hs_m,
                "tz_s": cell.tz_s, "heading_deg": cell.heading_deg, "n_realisations": 0, "capsized": None,
                "deck_capacity_m3": None, "vm_exceeds_deck_capacity": None, "criteria": {}, "passed": None,
                "limiting_criterion": None, "notes": ["not run"]}
    crit = campaign.criteria
    exposure_s = float(crit.get("exposure_s", HOURS_3_S))
    risk = float(crit.get("risk", 0.01))
    conf = float(crit.get("confidence", 0.95))
    for i, r in enumerate(records):
        if r.get("cell_index", cell.index) != cell.index:
            raise InputError(f"records[{i}].cell_index", f"belongs to cell {r.get('cell_index')}, not {cell.index}")
        if not r.get("record_s") or r["record_s"] <= 0:
            raise InputError(f"records[{i}].record_s", "must be > 0")
    engines = {r.get("engine_version") for r in records}
    if len(engines) > 1:  # one engine's records only: an upgrade between realisations must not blend in
        raise InputError("records", f"cell {cell.index} mixes records of the engine versions "
                                    f"{', '.join(sorted(map(str, engines)))}: recompute them with one, never pool")
    seed = np.random.SeedSequence(entropy=int(getattr(campaign, "seed", 0)), spawn_key=(int(cell.index), 2 ** 31))
    notes = []
    s = {"cell_index": cell.index, "table": getattr(cell, "table", ""), "kg_m": cell.kg_m, "hs_m": cell.hs_m,
         "tz_s": cell.tz_s, "heading_deg": cell.heading_deg, "engine_version": engines.pop(),
         "n_realisations": len(records),
         "record_s": float(sum(r["record_s"] for r in records)), "exposure_s": exposure_s, "risk": risk,
         "confidence": conf}

    zr, zlo, zhi, zn, note = _pooled_extreme(records, "zr_m0_m2", "n_deck_wetting", exposure_s, risk, conf, seed)
    s.update(zr_extreme_m=zr, zr_extreme_lower_m=zlo, zr_extreme_upper_m=zhi, zr_records=zn,
             n_deck_wetting=int(sum(r.get("n_deck_wetting") or 0 for r in records)))
    if note:
        notes.append(f"Z_r: {note}")
    za, zalo, zahi, _, note = _pooled_extreme(records, "zr_apparent_m0_m2", "n_deck_wetting", exposure_s, risk,
                                              conf, seed)
    s.update(zr_apparent_extreme_m=za, zr_apparent_extreme_lower_m=zalo, zr_apparent_extreme_upper_m=zahi,
             zr_apparent_max_m=max((r.get("zr_apparent_max_m") or 0.0) for r in records))
    if note:
        notes.append(f"Z_r (apparent): {note}")
    ro, rlo, rhi, rn, note = _pooled_extreme(records, "roll_m0_rad2", "n_roll_periods", exposure_s, risk, conf,
                                             seed, scale=180.0 / math.pi)
    s.update(roll_extreme_deg=ro, roll_extreme_lower_deg=rlo, roll_extreme_upper_deg=rhi,
             n_roll_periods=int(sum(r.get("n_roll_periods") or 0 for r in records)),
             roll_max_abs_deg=max((r.get("roll_max_abs_deg") or 0.0) for r in records))
    if note:
        notes.append(f"roll: {note}")

    maxima = np.array([m for r in records for m in (r.get("water_maxima_m3") or [])], dtype=float)
    cap, cap_note = _deck_capacity(records)
    s.update(n_water_events=int(maxima.size), water_max_m3=max(float(r.get("water_max_m3") or 0.0) for r in records),
             vm_lower_m3=None, vm_upper_m3=None, vm_interval_method=None)
    s.update(dict.fromkeys(VM_KEYS))
    if maxima.size >= MIN_WEIBULL_EVENTS:
        block, vm_notes = vm_block(maxima, s["record_s"], exposure_s, cap)
        s.update(block)
        notes.extend(vm_notes)
        if block["vm_fitted_m3"] is not None:
            if len(records) >= 2:
                lo, hi = _vm_bootstrap_interval(records, exposure_s, conf, seed)
                method = "bootstrap-percentile"
            else:
                lo, hi = _vm_delta_interval(fit_weibull_least_squares(maxima), block["vm_n_occurrences"], conf)
                method = "delta-method"
            if cap is not None:  # the interval of a capacity-bound V_m is bounded by the capacity too
                lo, hi = (None if lo is None else min(lo, cap)), (None if hi is None else min(hi, cap))
            s.update(vm_lower_m3=lo, vm_upper_m3=hi, vm_interval_method=method if lo is not None else None)
    else:
        notes.append(f"water volume: {maxima.size} occurrence(s), fewer than {MIN_WEIBULL_EVENTS} for a Weibull "
                     "fit; the V_m criterion uses the largest volume seen")
    s["deck_capacity_m3"] = cap
    s["vm_exceeds_deck_capacity"] = vm_exceeds_capacity(s["vm_fitted_m3"], cap)
    if cap_note:
        notes.append(cap_note)

    s.update(_failure_block("capsize", records, "capsized", "capsize_time_s", exposure_s, conf))
    s.update(_failure_block("stability_failure", records, "stability_failure", "stability_failure_time_s",
                            exposure_s, conf))
    # the names the issue gives the per-realisation fractions
    s["capsized_fraction"] = s["capsize_fraction"]
    s["capsized_fraction_lower"] = s["capsize_fraction_lower"]
    s["capsized_fraction_upper"] = s["capsize_fraction_upper"]
    s["capsized"] = s["n_capsize"] > 0

    verdicts = _criteria_verdicts(s, crit)
    s["criteria"] = verdicts
    failing = [(math.inf if v["ratio"] is None else v["ratio"], k) for k, v in verdicts.items()
               if v["passed"] is False]
    s["passed"] = not failing
    s["limiting_criterion"] = max(failing)[1] if failing else None
    if any(v["passed"] is None for v in verdicts.values()):
        notes.append("not evaluated (no statistic; ignored in the verdict): " +
                     ", ".join(k for k, v in verdicts.items() if v["passed"] is None))
    s["notes"] = notes
    return json_safe(s)


def json_safe(x):
    """Plain Python (JSON-able, no numpy scalars, no NaN/inf) copy of ``x``."""
    if isinstance(x, dict):
        return {k: json_safe(v) for k, v in x.items()}
    if isinstance(x, (list, tuple)):
        return [json_safe(v) for v in x]
    if isinstance(x, (bool, np.bool_)):
        return bool(x)
    if isinstance(x, (int, np.integer)):
        return int(x)
    if isinstance(x, (float, np.floating)):
        return _finite(x)
    return x


# ---------------------------------------------------------------- limits

def line_limit(hs_m, ratios: dict) -> dict:
    """Largest Hs meeting every criterion along one grid line.

    ``hs_m`` the line's significant heights (any order, distinct);
    ``ratios`` {criterion: [value / limit at each Hs, or None if not
    evaluated]} (<= 1 passes). Rules (docs/campaigns.md):

    * a crossing between grid points a < b (a passes, b the lowest failing
      point): each criterion failing at b is interpolated linearly,
      Hs_c = a + (1 - r_a) / (r_b - r_a) (b - a) (an infinite r_b gives a);
      the limit is the smallest, ``status="interpolated"``;
    * every point passes: the top segment's criteria are extrapolated the
      same way; a crossing within one grid step above the top gives
      ``"extrapolated"``, else ``"bounded_above"`` with the top Hs (a lower
      bound of the limit); one point alone is ``bounded_above``;
    * the lowest point fails: extrapolated down within one grid step (and
      above 0) as ``"extrapolated"``, else ``"bounded_below"`` with
      ``hs_limit_m`` None (the limit lies below the grid).

    Points passing above the first failure are ignored (``non_monotone``);
    a criterion not evaluated at a point (None) is ignored there and
    interpolated from its last evaluated point below.
    """
    hs = np.asarray(hs_m, dtype=float)
    if hs.ndim != 1 or hs.size == 0 or not np.all(np.isfinite(hs)):
        raise InputError("hs_m", "must be a non-empty 1-D list of finite heights")
    if np.unique(hs).size != hs.size:
        raise InputError("hs_m", "must be distinct")
    order = np.argsort(hs)
    hs = hs[order]
    rat = {}
    for name, vals in ratios.items():
        v = list(vals)
        if len(v) != hs.size:
            raise InputError(f"ratios.{name}", "must have one entry per Hs")
        rat[name] = [None if v[i] is None else float(v[i]) for i in order]
    n = hs.size
    passed = [all(r[i] is None or r[i] <= 1.0 for r in rat.values()) for i in range(n)]
    out = {"hs_grid_m": hs.tolist(), "passed": passed, "non_monotone": False}

    def crossing(name, ia, ib):
        ra, rb = rat[name][ia], rat[name][ib]
        if ra is None or rb is None or rb == ra:
            return None
        if math.isinf(rb):
            return float(hs[ia]) if ra <= 1.0 else None
        if math.isinf(ra):
            return None
        return float(hs[ia] + (1.0 - ra) / (rb - ra) * (hs[ib] - hs[ia]))

    def worst(i):
        vals = [(r[i], k) for k, r in rat.items() if r[i] is not None]
        return max(vals)[1] if vals else None

    first_fail = next((i for i in range(n) if not passed[i]), None)
    if first_fail is not None:
        out["non_monotone"] = any(passed[first_fail + 1:])
    if first_fail is None:
        out.update(hs_limit_m=float(hs[-1]), status="bounded_above", limiting_criterion=worst(n - 1))
        if n >= 2:
            step = hs[-1] - hs[-2]
            cands = []
            for k, r in rat.items():
                if r[-1] is not None and r[-2] is not None and r[-1] > r[-2]:
                    x = crossing(k, n - 2, n - 1)
                    if x is not None:
                        cands.append((x, k))
            if cands:
                x, k = min(cands)
                if hs[-1] <= x <= hs[-1] + step:
                    out.update(hs_limit_m=x, status="extrapolated", limiting_criterion=k)
        return out
    if first_fail == 0:
        out.update(hs_limit_m=None, status="bounded_below", limiting_criterion=worst(0))
        if n >= 2:
            step = hs[1] - hs[0]
            xs = []
            for k, r in rat.items():
                if r[0] is not None and r[0] > 1.0:
                    x = crossing(k, 0, 1) if (r[1] is not None and r[1] > r[0] and math.isfinite(r[0])) else None
                    xs.append((x, k))
            if xs and all(x is not None for x, _ in xs):
                x, k = min(xs)
                if max(hs[0] - step, 0.0) <= x <= hs[0] and x > 0:
                    out.update(hs_limit_m=x, status="extrapolated", limiting_criterion=k)
        return out
    a, b = first_fail - 1, first_fail
    cands = []
    for k, r in rat.items():
        if r[b] is not None and r[b] > 1.0:
            # from the criterion's last evaluated point below b; never below a (which passed)
            ia = next((i for i in range(b - 1, -1, -1) if r[i] is not None), None)
            x = None if ia is None else crossing(k, ia, b)
            cands.append((float(hs[a]) if x is None else max(x, float(hs[a])), k))
    x, k = min(cands)
    out.update(hs_limit_m=x, status="interpolated", limiting_criterion=k)
    return out


def _by_index(cell_summaries):
    return {int(s["cell_index"]): s for s in cell_summaries if s.get("n_realisations", 1) > 0}


def _ratio(verdict):
    """A verdict's ratio for :func:`line_limit`: None (not evaluated) stays
    None, a failure without a ratio (capsize with no probability limit) is inf."""
    if not verdict:
        return None
    if verdict.get("ratio") is None:
        return math.inf if verdict.get("passed") is False else None
    return float(verdict["ratio"])


def campaign_limits(campaign, cell_summaries) -> dict:
    """Operational limits of a campaign from its cell summaries (any subset).

    ``limits``: per (KG, Tz, heading) the :func:`line_limit` of its cells
    (with ``kg_m``, ``tz_s``, ``heading_deg``, ``n_cells``); ``polar``: per
    (KG, Hs, Tz) the safe headings (every criterion met) and the unsafe
    ones with their limiting criterion; ``missing_cells`` the indices
    without a summary.
    """
    summ = _by_index(cell_summaries)
    lines: dict = {}
    polar: dict = {}
    for c in campaign.cells:
        s = summ.get(c.index)
        if s is None:
            continue
        lines.setdefault((c.kg_m, c.tz_s, c.heading_deg), []).append(s)
        polar.setdefault((c.kg_m, c.hs_m, c.tz_s), []).append(s)
    limits = []
    for (kg, tz, head), ss in lines.items():
        names = sorted({k for s in ss for k in s["criteria"]}, key=CRITERIA.index)
        ratios = {k: [_ratio(s["criteria"].get(k)) for s in ss] for k in names}
        lim = line_limit([s["hs_m"] for s in ss], ratios)
        limits.append({"kg_m": kg, "tz_s": tz, "heading_deg": head, "n_cells": len(ss), **lim})
    table = []
    for (kg, hs, tz), ss in polar.items():
        ss = sorted(ss, key=lambda s: s["heading_deg"])
        table.append({"kg_m": kg, "hs_m": hs, "tz_s": tz,
                      "safe_headings_deg": [s["heading_deg"] for s in ss if s["passed"]],
                      "unsafe_headings": [{"heading_deg": s["heading_deg"],
                                           "criterion": s["limiting_criterion"]} for s in ss if not s["passed"]]})
    return {"limits": limits, "polar": table,
            "missing_cells": [c.index for c in campaign.cells if c.index not in summ]}


def _fmt(x, digits):
    return "-" if x is None else f"{x:.{digits}f}"


def table1_matrices(campaign, cell_summaries) -> list[dict]:
    """The paper's Table 1 layout, one matrix per (table, KG): ``rows`` the
    headings (deg), ``columns`` the sea states ({hs_m, tz_s}), ``cells``
    [row][column] with ``zr_extreme_m``, ``roll_extreme_deg``, ``vm_m3``,
    ``capsized``, ``passed``, ``deck_capacity_m3``,
    ``vm_exceeds_deck_capacity``, ``zr_apparent_extreme_m``,
    ``vm_fitted_m3``, ``vm_capacity_bound``, ``text`` ("Z_re / phi_e / V_m"
    as the paper prints them, Z_re the relative reading, V_m capacity-bound
    and followed by :data:`VM_BEYOND_CAPACITY_MARK` when the fit put it
    beyond the deck's capacity, "cap" when any realisation capsized, "" when
    not run) and ``text_apparent`` (the same with Z_re's apparent reading)."""
    summ = _by_index(cell_summaries)
    where = {(c.table, c.kg_m, c.hs_m, c.tz_s, c.heading_deg): c.index for c in campaign.cells}
    out = []
    for t in campaign.tables:
        for kg in t["loadings_kg_m"]:
            cols = [{"hs_m": s["hs_m"], "tz_s": s["tz_s"]} for s in t["sea_states"]]
            rows = list(campaign.headings_deg)
            grid = []
            for h in rows:
                line = []
                for col in cols:
                    s = summ.get(where[(t["name"], kg, col["hs_m"], col["tz_s"], h)])
                    if s is None:
                        line.append({"text": "", "text_apparent": "", "zr_extreme_m": None,
                                     "zr_apparent_extreme_m": None, "vm_fitted_m3": None, "vm_capacity_bound": None,
                                     "roll_extreme_deg": None, "vm_m3": None,
                                     "capsized": None, "n_capsize": None, "n_realisations": 0, "passed": None,
                                     "deck_capacity_m3": None,
                                     "vm_exceeds_deck_capacity": None})
                        continue
                    beyond = s.get("vm_exceeds_deck_capacity")
                    n_r = s.get("n_realisations", 1)
                    cap = "cap" if n_r <= 1 else f"cap {s['n_capsize']}/{n_r}"  # how many of the realisations
                    rest = (f"{_fmt(s['roll_extreme_deg'], 1)} / {_fmt(s['vm_m3'], 1)}"
                            f"{VM_BEYOND_CAPACITY_MARK if beyond else ''}")
                    za = s.get("zr_apparent_extreme_m")
                    text = cap if s["capsized"] else f"{_fmt(s['zr_extreme_m'], 2)} / {rest}"
                    text_apparent = cap if s["capsized"] else f"{_fmt(za, 2)} / {rest}"
                    line.append({"text": text, "text_apparent": text_apparent, "zr_extreme_m": s["zr_extreme_m"],
                                 "zr_apparent_extreme_m": za, "vm_fitted_m3": s.get("vm_fitted_m3"),
                                 "vm_capacity_bound": s.get("vm_capacity_bound"),
                                 "roll_extreme_deg": s["roll_extreme_deg"], "vm_m3": s["vm_m3"],
                                 "capsized": s["capsized"], "n_capsize": s.get("n_capsize"), "n_realisations": n_r,
                                 "passed": s["passed"],
                                 "deck_capacity_m3": s.get("deck_capacity_m3"), "vm_exceeds_deck_capacity": beyond})
                grid.append(line)
            out.append({"table": t["name"], "kg_m": kg, "rows_heading_deg": rows, "columns": cols, "cells": grid})
    return out


def to_csv(rows: list[dict], columns: list[str] | None = None) -> str:
    """CSV text of flat dicts (default columns: the keys of the first row
    whose values are not dicts; lists joined with ";"; None empty; booleans
    true/false everywhere)."""
    rows = list(rows)
    if columns is None:
        columns = [k for k, v in rows[0].items() if not isinstance(v, dict)] if rows else []
    buf = io.StringIO()
    w = csv.writer(buf, lineterminator="\n")
    w.writerow(columns)
    for r in rows:
        line = []
        for k in columns:
            v = r.get(k)
            if isinstance(v, (list, tuple)):
                line.append(";".join(_csv_text(x.get("heading_deg", x) if isinstance(x, dict) else x) for x in v))
            else:
                line.append(_csv_text(v))
        w.writerow(line)
    return buf.getvalue()


def _csv_text(v) -> str:
    """One CSV value: booleans ``true``/``false`` (in a list too), None empty, floats round-tripping."""
    if v is None:
        return ""
    if isinstance(v, (bool, np.bool_)):
        return str(bool(v)).lower()
    if isinstance(v, (float, np.floating)):
        return repr(float(v))
    return str(v)

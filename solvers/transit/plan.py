"""The transit plan: per departure, the probability of touching the bottom and the net clearance.

For a departure at t_d the ship enters leg i at t_d + sum of the earlier
legs' times (length / speed) and spends length_i / speed_i in it. At each
keel point k (bow and stern on the centre line, both bilge corners at the
deepest frame: the end of the flat bottom towards the deeper end under
static and squat trim) and time t in the leg the static net clearance is

    c_k(t) = d_i + z_i(t) - T_k - a_i - s_k(z_i(t)),

d_i the charted depth under the hull (m below chart datum), z_i(t) the tide
at the leg (route tide lagged by the leg's lag), T_k the draught at the
point (fore and aft draughts, linear between the perpendiculars), a_i the
leg's allowance and s_k the squat sinkage at the point,
s + t x_k - phi y_k (sinkage + down, trim + by the head, heel + to
starboard; :mod:`solvers.transit.squat_grid`). With waves the keel point's
vertical motion has spectral moments m0_k, m2_k (:mod:`solvers.transit.hydro`,
interpolated linearly in T/h between the solved depth ratios) and touches
follow Rice's rate (:mod:`solvers.transit.rice`); the expected count is the
time integral over each leg (trapezoid, samples at most
:data:`SUB_STEP_S` apart), summed over keel points and legs (conservative:
the points' crossings are counted as if they never coincided), and
p_touch = 1 - exp(-N). A departure goes when p_touch <= max_p_touch and the
minimum static net clearance over the route (exact over a tide series: the
clearance rises with the tide, so its minimum over a leg is at the lowest
tide there) is at least min_net_ukc_m. Tidal windows are the runs of
departures that go (open and close at the first and last such departure).

The maximum draught for a chosen departure: a bisection over a common
increase of both draughts with this plan's squat and wave response held
fixed predicts it; the plan is solved again at the predicted draught (a
deeper ship squats more) and bisected again, until the draught passes in
its own plan and the prediction from it moves less than 1 mm
(:meth:`TransitPlan.max_draught`).

Squat and wave response are solved at the mean draught, even keel; the
wave response in open water of the depth under the hull (the section's
banks are not in the Capytaine problem).
"""
from __future__ import annotations

import math
import time
from dataclasses import replace

import numpy as np

from ..constants import G_M_S2
from ..errors import InputError
from ..hull.panelling import panel_wetted_hull
from ..hull.vessel import load_vessel
from ..waves import JonswapSpectrum
from . import hydro, squat_grid
from .definition import Transit, format_utc, load_transit
from .hydro import heading_weights, hydro_coefficients, keel_transfer, motion_rao, response_moments, rigid_body
from .rice import crossing_rate_per_s, touch_probability
from .squat_grid import DRY_MARGIN_M, LegSquat, canal_at_level, lattice, solve_level, vessel_fingerprint

SUB_STEP_S = 60.0
#: Lowest k h solved at finite depth (see _omega_grid).
MIN_KH = 0.25
KEEL_POINTS = ("bow", "stern", "bilge_port", "bilge_starboard")
#: Margin of the squat lattice over the tide range the leg sees (m).
LEVEL_MARGIN_M = 0.005
#: Max-draught bisection tolerance (m).
DRAUGHT_TOL_M = 1e-3
#: Most re-plans at a predicted maximum draught before the answer is given up as not settled.
MAX_RESOLVES = 4


def _flat_bottom_x_m(v, draught_m: float) -> tuple[float, float]:
    """x range (m, from midship) of the full-breadth flat bottom: hull vertices
    within 0.25 T of the keel at 0.97 of the half-beam or more; the middle half
    of Lpp when the hull has none."""
    vert = v.hull.mesh.vertices
    sel = (vert[:, 2] <= 0.25 * draught_m) & (np.abs(vert[:, 1]) >= 0.97 * 0.5 * v.beam_m)
    if np.count_nonzero(sel) < 2:
        return -0.25 * v.lpp_m, 0.25 * v.lpp_m
    return float(vert[sel, 0].min()), float(vert[sel, 0].max())


class LegModel:
    """What one leg needs at plan time: its squat against level, keel points, wave moments against depth."""

    def __init__(self, index, leg, squat: LegSquat, points_xy_m, draughts_m, ratios=None, m0=None, m2=None,
                 energy_fraction=None):
        self.index, self.leg, self.squat = index, leg, squat
        self.points_xy_m = np.asarray(points_xy_m, float)
        self.draughts_m = np.asarray(draughts_m, float)
        self.ratios = None if ratios is None else np.asarray(ratios, float)
        self.m0, self.m2, self.energy_fraction = m0, m2, energy_fraction
        if self.ratios is not None:
            q = 1.0 / self.ratios  # T/h, 0 for deep water
            order = np.argsort(q)
            self.q, self.m0q, self.m2q = q[order], m0[order], m2[order]

    def moments(self, q: np.ndarray):
        """m0, m2 (..., n_points) at T/h = q, linear in q, held beyond the solved ratios."""
        m0 = np.stack([np.interp(q, self.q, self.m0q[:, k]) for k in range(self.m0q.shape[1])], axis=-1)
        m2 = np.stack([np.interp(q, self.q, self.m2q[:, k]) for k in range(self.m2q.shape[1])], axis=-1)
        return m0, m2


class TransitPlan:
    """Solve (or read from the cache) every leg of a transit, then evaluate departures."""

    def __init__(self, transit: Transit | dict | str, cache_dir=None, progress=None, n_threads: int | None = None,
                 legs_progress=None):
        """``progress(what)`` is told of each solve (text); ``legs_progress(done, total)`` of the
        legs fully solved (squat, and the wave response of a leg with waves), once at the start
        and after each leg completes."""
        self.transit = tr = transit if isinstance(transit, Transit) else load_transit(transit)
        self.cache_dir = cache_dir
        t0 = time.perf_counter()
        self.vessel = load_vessel(tr.vessel)
        self.fingerprint = vessel_fingerprint(self.vessel)
        self.timings_s = {}
        self.counts = {"squat_levels": 0, "hydro_depths": 0}  # used (solved or read from the cache)

        n0 = (squat_grid.SOLVE_COUNT["squat"], hydro.SOLVE_COUNT["hydro"])
        self._progress = progress
        self._legs_progress = legs_progress
        self._n_threads = n_threads
        self._legs_done = 0
        self._legs_report()
        squats = self._solve_squat()
        self.timings_s["squat"] = time.perf_counter() - t0
        t1 = time.perf_counter()
        self.legs = self._solve_waves(squats, n_threads)
        self.timings_s["hydrodynamics"] = time.perf_counter() - t1
        self.counts["squat_levels_solved"] = squat_grid.SOLVE_COUNT["squat"] - n0[0]  # not from the cache
        self.counts["hydro_depths_solved"] = hydro.SOLVE_COUNT["hydro"] - n0[1]

    # -- solving ---------------------------------------------------------
    def _report(self, what: str):
        if self._progress is not None:
            self._progress(what)

    def _legs_report(self, more: int = 0):
        self._legs_done += more
        if self._legs_progress is not None:
            self._legs_progress(self._legs_done, len(self.transit.legs))

    def _solve_squat(self) -> list[LegSquat]:
        tr = self.transit
        T, tmax = tr.draught_mean_m, max(tr.draught_fore_m, tr.draught_aft_m)
        out = []
        for i, leg in enumerate(tr.legs):
            lo, hi = tr.tide_range_m(i)
            # a margin over the range: a harmonic tide's extremes are sampled (module tide)
            levels = lattice(lo - LEVEL_MARGIN_M, hi + LEVEL_MARGIN_M, tr.squat.tide_step_m)
            results = []
            for z in levels:
                if leg.charted_depth_m + z - tmax <= DRY_MARGIN_M:
                    results.append({"refused": f"water {leg.charted_depth_m + z:.3f} m deep is not deeper than the "
                                               f"draught {tmax:g} m plus {DRY_MARGIN_M:g} m"})
                    continue
                try:
                    canal = canal_at_level(leg.canal, float(z))
                except InputError as exc:
                    results.append({"refused": f"{exc.field}: {exc.rule}"})
                    continue
                results.append(solve_level(self.vessel, self.fingerprint, T, tr.gm_m, canal, leg.offset_m,
                                           leg.speed_m_s, tr.squat, tr.rho_kg_m3, self.cache_dir))
                self.counts["squat_levels"] += 1
                self._report(f"squat: leg {i + 1}/{len(tr.legs)} level {z:+.2f} m")
            ls = LegSquat(levels, results)
            if not ls.solved:
                raise InputError(f"route[{i}].speed_m_s", "the squat solver refuses leg "
                                                          f"{leg.name!r} at every tide level "
                                                          f"of the window: {ls.refusal}")
            out.append(ls)
            if leg.waves is None:  # nothing more to solve for this leg
                self._legs_report(1)
        return out

    def _keel_points(self, leg_squat: LegSquat):
        tr, v = self.transit, self.vessel
        L, B = v.lpp_m, v.beam_m
        xa, xf = _flat_bottom_x_m(v, tr.draught_mean_m)
        mid = leg_squat.solved[len(leg_squat.solved) // 2]
        trim = leg_squat.results[mid]["trim_rad"]
        by_head = (tr.draught_fore_m - tr.draught_aft_m) / L + trim > 0
        xd = xf if by_head else xa
        pts = np.array([[0.5 * L, 0.0], [-0.5 * L, 0.0], [xd, 0.5 * B], [xd, -0.5 * B]])
        draughts = tr.draught_mean_m + (tr.draught_fore_m - tr.draught_aft_m) * pts[:, 0] / L
        return pts, draughts

    def _solve_waves(self, squats, n_threads) -> list[LegModel]:
        tr, v = self.transit, self.vessel
        T = tr.draught_mean_m
        legs_needing = [i for i, leg in enumerate(tr.legs) if leg.waves is not None]
        models = []
        if legs_needing:
            h = tr.hydro
            wet = panel_wetted_hull(v.hull.mesh, T, n_panels=h.panels)
            body = rigid_body(wet, tr.gm_m, tr.rho_kg_m3, v.lpp_m, v.beam_m, h.roll_radius_m, h.pitch_radius_m)
            nb = int(round(360.0 / h.heading_step_deg))
            heads = np.arange(nb) * (2 * math.pi / nb)
            grid = np.array(h.depth_ratios)
            tables = {}
        for i, leg in enumerate(tr.legs):
            pts, draughts = self._keel_points(squats[i])
            if leg.waves is None:
                models.append(LegModel(i, leg, squats[i], pts, draughts))
                continue
            lo, hi = tr.tide_range_m(i)
            r_lo, r_hi = (leg.charted_depth_m + lo) / T, (leg.charted_depth_m + hi) / T
            i0 = int(np.searchsorted(grid, r_lo, side="right")) - 1
            i1 = int(np.searchsorted(grid, r_hi, side="left"))
            sel = grid[max(i0, 0):min(i1, len(grid) - 1) + 1]
            m0s, m2s, fracs = [], [], []
            w = leg.waves
            spec = JonswapSpectrum(w.hs_m, w.tp_s, w.gamma)
            wts = heading_weights(heads, w.heading_rad, w.spreading_s)
            for r in sel:
                depth = math.inf if math.isinf(r) else float(r * T)
                if r not in tables:
                    omega = _omega_grid(h, depth)
                    self._report(f"hydrodynamics: h/T = {r:g}")
                    tables[r] = hydro_coefficients(wet, depth, omega, heads, body.cog_m, tr.rho_kg_m3,
                                                   self.cache_dir, n_threads)
                    self.counts["hydro_depths"] += 1
                tab = tables[r]
                wf = np.linspace(tab["omega_rad_s"][0], tab["omega_rad_s"][-1], 400)
                xi, we = motion_rao(tab, body, wf, heads, leg.speed_m_s, depth, h.roll_damping_ratio)
                hk = keel_transfer(xi, pts, body.cog_m)
                sw = spec.density_m2_s(wf)
                m0, m2 = response_moments(hk, we, wf, sw, wts)
                m0s.append(m0)
                m2s.append(m2)
                fracs.append(float(np.trapezoid(sw, wf) / spec.m0_m2))
            models.append(LegModel(i, leg, squats[i], pts, draughts, sel, np.array(m0s), np.array(m2s),
                                   np.array(fracs)))
            self._legs_report(1)
        return models

    # -- evaluation --------------------------------------------------------
    def evaluate(self, departures_s=None, draught_increase_m: float = 0.0) -> dict:
        """Arrays over departures: expected_touches, p_touch, min_net_ukc_m (static,
        -inf where the squat is not solvable), limiting_leg (index),
        limiting_keel_point (index), limiting_time_s (of the minimum net clearance),
        touch_leg (index of the leg with the most expected touches, -1 if none), go; and per
        leg (n_departures, n_legs): leg_min_net_ukc_m (the leg's minimum static net clearance,
        -inf where not solvable), leg_expected_touches."""
        tr = self.transit
        dep = tr.departures_s if departures_s is None else np.atleast_1d(np.asarray(departures_s, float))
        n = len(dep)
        total = np.zeros(n)
        top_count = np.zeros(n)
        top_leg = np.full(n, -1)
        best = np.full(n, np.inf)
        best_leg = np.zeros(n, dtype=int)
        best_pt = np.zeros(n, dtype=int)
        best_t = np.zeros(n)
        leg_net = np.empty((n, len(self.legs)))
        leg_count = np.empty((n, len(self.legs)))
        entry = tr.leg_entry_s
        for lm in self.legs:
            leg = lm.leg
            dur = leg.duration_s
            ns = max(3, int(math.ceil(dur / SUB_STEP_S)) + 1)
            u = np.linspace(0.0, 1.0, ns)
            t = dep[:, None] + entry[lm.index] + dur * u[None, :]
            level = tr.tide.level_m(t - leg.tide_lag_s)
            c = self._clearance(lm, level, draught_increase_m)  # (n, ns, k)
            # the lowest tide of the leg (exact for a series): the minimum clearance
            zmin = tr.tide.interval_min_m(t[:, 0] - leg.tide_lag_s, t[:, -1] - leg.tide_lag_s)
            cmin = self._clearance(lm, zmin[:, None], draught_increase_m)[:, 0, :]  # (n, k)
            flat = c.reshape(n, -1)
            j = np.argmin(flat, axis=1)
            cm_s = flat[np.arange(n), j]
            kmin = np.argmin(cmin, axis=1)
            cm_z = cmin[np.arange(n), kmin]
            use_z = cm_z < cm_s
            cm = np.where(use_z, cm_z, cm_s)
            pt = np.where(use_z, kmin, j % c.shape[2])
            tt = t[np.arange(n), j // c.shape[2]]  # the sample time of the minimum (the lowest tide lies near it)
            better = cm < best
            best = np.where(better, cm, best)
            best_leg = np.where(better, lm.index, best_leg)
            best_pt = np.where(better, pt, best_pt)
            best_t = np.where(better, tt, best_t)
            if lm.ratios is None:
                count = np.where(np.any(c.reshape(n, -1) <= 0, axis=1) | (cm <= 0), np.inf, 0.0)
            else:
                q = tr.draught_mean_m / (leg.charted_depth_m + level)
                m0, m2 = lm.moments(q)
                rate = crossing_rate_per_s(c, m0, m2).sum(axis=2)  # (n, ns)
                wq = np.full(ns, 1.0 / (ns - 1))
                wq[0] = wq[-1] = 0.5 / (ns - 1)
                count = dur * (rate * wq).sum(axis=1)
                count = np.where(cm <= 0, np.inf, count)
            leg_net[:, lm.index] = cm
            leg_count[:, lm.index] = count
            total = total + count
            more = count > top_count
            top_count = np.where(more, count, top_count)
            top_leg = np.where(more, lm.index, top_leg)
        p = touch_probability(total)
        go = (p <= tr.max_p_touch) & (best >= tr.min_net_ukc_m)
        return {"departures_s": dep, "expected_touches": total, "p_touch": p, "min_net_ukc_m": best,
                "limiting_leg": best_leg, "limiting_keel_point": best_pt, "limiting_time_s": best_t, "go": go,
                "touch_leg": top_leg, "leg_min_net_ukc_m": leg_net, "leg_expected_touches": leg_count}

    def _clearance(self, lm: LegModel, level: np.ndarray, increase_m: float) -> np.ndarray:
        s, t, phi = lm.squat.at(level)
        x, y = lm.points_xy_m[:, 0], lm.points_xy_m[:, 1]
        sink = s[..., None] + t[..., None] * x - phi[..., None] * y
        c = (lm.leg.charted_depth_m + level)[..., None] - (lm.draughts_m + increase_m) - lm.leg.allowance_m - sink
        return np.where(np.isnan(c), -np.inf, c)

    def _frozen_increase(self, departure_s: float) -> tuple[float | None, dict | None]:
        """Largest common increase of both draughts (m, may be negative, within
        :data:`DRAUGHT_TOL_M` below the boundary) with which ``departure_s`` still goes
        with this plan's squat and wave response (solved at its own draught) held
        fixed, and the evaluation there; (None, None) when none down to half the
        mean draught does."""
        tr = self.transit

        def ok(delta):
            r = self.evaluate([departure_s], delta)
            return bool(r["go"][0]), r

        base = self.evaluate([departure_s], 0.0)
        hi = float(base["min_net_ukc_m"][0]) - tr.min_net_ukc_m
        lo = -0.5 * tr.draught_mean_m
        if not math.isfinite(hi) or not ok(lo)[0]:
            return None, None
        good, r = ok(hi)
        if good:
            return hi, r
        a, b = lo, hi
        while b - a > DRAUGHT_TOL_M:
            mid = 0.5 * (a + b)
            if ok(mid)[0]:
                a = mid
            else:
                b = mid
        return a, ok(a)[1]

    def _replan(self, draught_increase_m: float, n: int):
        """This plan with both draughts raised by ``draught_increase_m`` (m), every leg solved
        again at that draught (through the same cache, the same progress callbacks); the
        same as planning the definition with those draughts. None when the definition
        or the solvers refuse it (a draught not below the vessel's depth, a leg refused at
        every level): such a draught does not pass."""
        tr = self.transit
        t2 = replace(tr, draught_fore_m=tr.draught_fore_m + draught_increase_m,
                     draught_aft_m=tr.draught_aft_m + draught_increase_m)
        if max(t2.draught_fore_m, t2.draught_aft_m) >= self.vessel.depth_m:  # as load_transit refuses it
            return None

        def progress(what):  # the worker's lease check runs on every solve of the re-plan too
            self._report(f"max draught, re-solve {n} at {draught_increase_m:+.3f} m: {what}")

        def legs_progress(done, total):  # this plan's legs stay done: a beat, not a reset of the count
            self._legs_report()

        try:
            return TransitPlan(t2, cache_dir=self.cache_dir, progress=None if self._progress is None else progress,
                               n_threads=self._n_threads,
                               legs_progress=None if self._legs_progress is None else legs_progress)
        except InputError:
            return None

    def max_draught(self, departure_s: float) -> dict:
        """Largest common increase of both draughts (m, may be negative) with which
        ``departure_s`` goes in a plan whose squat and wave response are solved at that
        draught. Predictor: the bisection with this plan's hydrodynamics held fixed
        (:meth:`_frozen_increase`); each prediction is re-planned at its draught
        (:meth:`_replan`) and bisected again, with the draughts found to pass or fail
        there kept as a bracket, until a draught passes in its own plan with the
        prediction from it moving less than :data:`DRAUGHT_TOL_M` (or the bracket is that
        narrow), at most :data:`MAX_RESOLVES` re-plans; else ``settled`` is false and no
        draught is given. The answer passes in its own plan and lies below every
        draught found to fail in its own."""
        tr = self.transit
        out = {"departure_utc": format_utc(departure_s), "hydrodynamics": "re-solved at the found draught",
               "tolerance_m": DRAUGHT_TOL_M, "settled": False, "resolves": 0, "tried": []}
        none = {"max_draught_fore_m": None, "max_draught_aft_m": None, "draught_increase_m": None}
        n0 = (self._squat_solves(), self._hydro_solves())
        e, _ = self._frozen_increase(departure_s)
        if e is None:  # not even half the draught passes with the planned draught's squat
            out.update(none, settled=True, solves={"squat_levels_solved": 0, "hydro_depths_solved": 0},
                       hydrodynamics="none passes down to half the draught with the planned draught's hydrodynamics")
            return out
        base = self.evaluate([departure_s], 0.0)
        passed = {0.0: (self, base)} if base["go"][0] else {}
        failed = set() if base["go"][0] else {0.0}
        delta = e
        best = None
        if base["go"][0] and e < DRAUGHT_TOL_M:  # the planned draught passes and is the largest
            best = 0.0
        n_max = 0 if best is not None else MAX_RESOLVES
        for n in range(1, n_max + 1):
            plan = self._replan(delta, n)
            out["resolves"] = n
            if plan is None:
                go, e, r = False, None, None
            else:
                r = plan.evaluate([departure_s], 0.0)
                go = bool(r["go"][0])
                e, _ = plan._frozen_increase(departure_s)
            out["tried"].append({"draught_increase_m": delta, "go": go,
                                 "p_touch": None if r is None else float(r["p_touch"][0]),
                                 "min_net_ukc_m": None if r is None or not math.isfinite(r["min_net_ukc_m"][0])
                                 else float(r["min_net_ukc_m"][0])})
            if go:
                passed[delta] = (plan, r)
            else:
                failed.add(delta)
            lo_ok = max(passed) if passed else -math.inf
            hi_bad = min(failed) if failed else math.inf
            if go and e is not None and e < DRAUGHT_TOL_M:
                best = delta
                break
            if hi_bad - lo_ok <= DRAUGHT_TOL_M:
                best = lo_ok
                break
            nxt = None if e is None else delta + e
            if nxt is None or not lo_ok < nxt < hi_bad:  # the prediction left the bracket: halve it
                if not (math.isfinite(lo_ok) and math.isfinite(hi_bad)):
                    break
                nxt = 0.5 * (lo_ok + hi_bad)
            delta = nxt
        out["solves"] = {"squat_levels_solved": self._squat_solves() - n0[0],
                         "hydro_depths_solved": self._hydro_solves() - n0[1]}
        if best is None:
            out.update(none)
            return out
        plan, r = passed[best]
        out.update(settled=True, draught_increase_m=best, max_draught_fore_m=tr.draught_fore_m + best,
                   max_draught_aft_m=tr.draught_aft_m + best, p_touch=float(r["p_touch"][0]),
                   min_net_ukc_m=float(r["min_net_ukc_m"][0]),
                   margin_m=float(r["min_net_ukc_m"][0]) - tr.min_net_ukc_m)
        return out

    @staticmethod
    def _squat_solves():
        return squat_grid.SOLVE_COUNT["squat"]

    @staticmethod
    def _hydro_solves():
        return hydro.SOLVE_COUNT["hydro"]

    # -- the answer --------------------------------------------------------
    def result(self) -> dict:
        """The JSON-able answer (docs/transits.md)."""
        tr = self.transit
        t0 = time.perf_counter()
        ev = self.evaluate()
        self.timings_s["evaluate"] = time.perf_counter() - t0
        names = [leg.name for leg in tr.legs]
        deps = []
        for k, d in enumerate(ev["departures_s"]):
            net = float(ev["min_net_ukc_m"][k])
            deps.append({
                "departure_utc": format_utc(d),
                "p_touch": float(ev["p_touch"][k]),
                "expected_touches": (float(ev["expected_touches"][k]) if math.isfinite(ev["expected_touches"][k])
                                     else None),
                "min_net_ukc_m": net if math.isfinite(net) else None,
                "limiting_leg": names[int(ev["limiting_leg"][k])],
                "limiting_keel_point": KEEL_POINTS[int(ev["limiting_keel_point"][k])],
                "limiting_time_utc": format_utc(ev["limiting_time_s"][k]),
                "touch_leg": None if ev["touch_leg"][k] < 0 else names[int(ev["touch_leg"][k])],
                "go": bool(ev["go"][k]),
            })
        out = {
            "transit": tr.name, "vessel": self.vessel.name,
            "draught_fore_m": tr.draught_fore_m, "draught_aft_m": tr.draught_aft_m, "gm_m": tr.gm_m,
            "criterion": {"max_p_touch": tr.max_p_touch, "min_net_ukc_m": tr.min_net_ukc_m},
            "transit_time_s": tr.transit_time_s,
            "legs": [self._leg_json(lm, ev) for lm in self.legs],
            "departures": deps,
            "windows": windows(ev["departures_s"], ev["go"]),
            "max_draught": None if tr.max_draught_departure_s is None else self.max_draught(tr.max_draught_departure_s),
            "solves": dict(self.counts),
            "timings_s": dict(self.timings_s),
        }
        return out

    def _leg_json(self, lm: LegModel, ev) -> dict:
        leg, sq = lm.leg, lm.squat
        d = {
            "name": leg.name, "length_m": leg.length_m, "speed_m_s": leg.speed_m_s, "duration_s": leg.duration_s,
            "entry_s": float(self.transit.leg_entry_s[lm.index]), "offset_m": leg.offset_m,
            "charted_depth_m": leg.charted_depth_m, "allowance_m": leg.allowance_m, "tide_lag_s": leg.tide_lag_s,
            "keel_points": [{"name": n, "x_m": float(p[0]), "y_m": float(p[1]), "draught_m": float(t)}
                            for n, p, t in zip(KEEL_POINTS, lm.points_xy_m, lm.draughts_m, strict=True)],
            "squat": {
                "method": self.transit.squat.method, "mesh": self.transit.squat.mesh,
                "levels_m": [float(z) for z in sq.levels_m],
                "results": sq.results,
            },
            "waves": None, "wave_response": None,
        }
        if leg.waves is not None:
            w = leg.waves
            d["waves"] = {"hs_m": w.hs_m, "tp_s": w.tp_s, "heading_deg": math.degrees(w.heading_rad),
                          "gamma": w.gamma, "spreading_s": w.spreading_s}
            d["wave_response"] = {
                "depth_ratios": [None if math.isinf(r) else float(r) for r in lm.ratios],
                "sigma_m": {n: [float(math.sqrt(m)) for m in lm.m0[:, k]] for k, n in enumerate(KEEL_POINTS)},
                "tz_s": {n: [float(2 * math.pi * math.sqrt(a / b)) if b > 0 else None
                             for a, b in zip(lm.m0[:, k], lm.m2[:, k], strict=True)] for k,
                             n in enumerate(KEEL_POINTS)},
                "energy_fraction": [float(f) for f in lm.energy_fraction],
            }
        return d


def _omega_grid(h, depth_m: float) -> np.ndarray:
    """The solved wave frequencies at a depth: Capytaine's finite-depth Green function
    fails at small k h (refused below 0.1, its Prony fit failing at 0.11), so the grid
    starts no lower than where k h = :data:`MIN_KH`."""
    wmin = h.omega_min_rad_s
    if math.isfinite(depth_m):
        k = MIN_KH / depth_m
        wmin = max(wmin, math.sqrt(G_M_S2 * k * math.tanh(k * depth_m)))
    if wmin >= h.omega_max_rad_s:
        raise InputError("hydrodynamics.omega_max_rad_s", f"at {depth_m:g} m depth the lowest solvable frequency "
                                                          f"{wmin:.3f} rad/s is not below it")
    return np.linspace(wmin, h.omega_max_rad_s, h.n_omega)


def windows(departures_s, go) -> list[dict]:
    """Runs of consecutive departures that go: open and close at the first and last of each."""
    out = []
    start = None
    for k, g in enumerate(go):
        if g and start is None:
            start = k
        if start is not None and (not g or k == len(go) - 1):
            end = k if g else k - 1
            out.append({"open_utc": format_utc(departures_s[start]), "close_utc": format_utc(departures_s[end])})
            start = None
    return out


def plan_transit(transit, cache_dir=None, progress=None, n_threads: int | None = None, legs_progress=None) -> dict:
    """Solve and evaluate a transit (a :class:`Transit`, dict, JSON string or file path);
    the answer of :meth:`TransitPlan.result`."""
    t0 = time.perf_counter()
    plan = TransitPlan(transit, cache_dir=cache_dir, progress=progress, n_threads=n_threads,
                       legs_progress=legs_progress)
    out = plan.result()
    out["timings_s"]["total"] = time.perf_counter() - t0
    return out

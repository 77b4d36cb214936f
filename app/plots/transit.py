"""Figures of a transit plan: the net clearance along the route against departure time (a heat
map), and the probability of touch against departure time with the criterion and the tidal
windows shaded.

Inputs are what the service stores: the ``transit-clearance`` ``plot_data`` row
(``workers/plot_data.py``: per leg and departure the leg's minimum static net clearance), the
departures (``transit_departures`` payloads, :func:`solvers.transit.plan_transit`'s
``departures``), the result's ``windows`` and the request's ``criterion``.

* :func:`clearance_data`: rows the legs in route order (distance from the start of the route
  downwards, km), columns the departures (hours from the first), colour the leg's minimum
  static net clearance d + z - T - a - s at its worst keel point; the colour map diverges at
  the criterion's ``min_net_ukc_m`` (red below, green above); dark cells: the squat is not
  solvable at that tide (the plan counts them as touches);
* :func:`p_touch_data`: p_touch per departure on a log axis with ``max_p_touch``, and below it
  the minimum net clearance over the route with ``min_net_ukc_m``; the tidal windows shaded,
  each from half a departure step before its first departure to half a step after its last
  (the departures it stands for).
"""
from __future__ import annotations

from typing import Any

from solvers.transit import parse_utc

from .figure import Mesh, Panel, PlotData, PlotUnavailable, Series

PLAN = "Fairway transit plan (squat per leg, Rice + Poisson)"
STATIC = "Fairway transit plan (static net clearance with squat)"
#: p_touch below this is drawn at it (a log axis has no zero; a route without waves gives 0 or 1)
P_FLOOR = 1e-12


def _hours(times_utc: list[str]) -> tuple[float, list[float]]:
    t = [parse_utc("departure_utc", s) for s in times_utc]
    return t[0], [(x - t[0]) / 3600.0 for x in t]


def _edges(x: list[float]) -> list[float]:
    """Cell edges around sample points: midway between them, half a step beyond the ends."""
    if len(x) == 1:
        return [x[0] - 0.5 / 6, x[0] + 0.5 / 6]  # one departure: a 10-minute cell
    mids = [0.5 * (a + b) for a, b in zip(x, x[1:], strict=False)]
    return [x[0] - (mids[0] - x[0])] + mids + [x[-1] + (x[-1] - mids[-1])]


def _time_axis(first_utc: str) -> tuple[str, str]:
    return f"departure, hours from {first_utc}", "h"


def clearance_data(payload: dict[str, Any], name: str = "") -> PlotData:
    """The heat map from a ``transit-clearance`` row; PlotUnavailable without departures or legs."""
    deps, legs, net = payload.get("departures_utc") or [], payload.get("legs") or [], payload.get("min_net_ukc_m")
    if not deps or not legs or not net or len(net) != len(legs) or any(len(r) != len(deps) for r in net):
        raise PlotUnavailable("the stored clearance of this plan has no departures or legs")
    _, x = _hours(deps)
    y_edges = [leg["start_m"] / 1000.0 for leg in legs] + [(legs[-1]["start_m"] + legs[-1]["length_m"]) / 1000.0]
    ticks = tuple((0.5 * (a + b), f"{leg['name'][:24]}\n{a:.4g}-{b:.4g} km")
                  for a, b, leg in zip(y_edges, y_edges[1:], legs, strict=False))
    crit = payload.get("criterion_min_net_ukc_m")
    mesh = Mesh(tuple(_edges(x)), tuple(y_edges), tuple(tuple(r) for r in net), "leg's minimum net clearance", "m",
                STATIC, cmap="RdYlGn", center=crit, y_ticks=ticks)
    x_label, x_unit = _time_axis(deps[0])
    panel = Panel("", x_label, x_unit, "leg, distance along the route", "km", (), invert_y=True, mesh=mesh)
    notes = ["Colour: the leg's lowest static net clearance for each departure (bed + tide - draught - allowance "
             "- squat, worst keel point).",
             (f"Yellow at min_net_ukc_m = {crit:g} m, red below; " if crit is not None else "") +
             "dark: the squat is not solvable at that tide (counted as a touch)."]
    if payload.get("stride", 1) > 1:
        notes.append(f"Every {payload['stride']}th departure shown.")
    title = f"Net clearance along the route against departure time{': ' + name if name else ''}"
    return PlotData(title, (panel,), tuple(notes))


def _spans(windows: list[dict], first_s: float, step_h: float) -> tuple[tuple[float, float], ...]:
    return tuple(((parse_utc("open_utc", w["open_utc"]) - first_s) / 3600.0 - 0.5 * step_h,
                  (parse_utc("close_utc", w["close_utc"]) - first_s) / 3600.0 + 0.5 * step_h) for w in windows)


def p_touch_data(departures: list[dict], windows: list[dict], criterion: dict, name: str = "") -> PlotData:
    """p_touch and the minimum net clearance against departure time, criteria and windows marked;
    PlotUnavailable without departures."""
    if not departures:
        raise PlotUnavailable("the plan has no departures")
    first_s, x = _hours([d["departure_utc"] for d in departures])
    step_h = x[1] - x[0] if len(x) > 1 else 1.0 / 6
    spans = _spans(windows, first_s, step_h)
    x_label, x_unit = _time_axis(departures[0]["departure_utc"])
    label = "tidal windows (departures that go)"
    p = tuple(max(float(d["p_touch"]), P_FLOOR) for d in departures)
    pmax = criterion.get("max_p_touch")
    top = Panel("", x_label, x_unit, "p_touch per transit", "-",
                (Series(f"p_touch: {PLAN}", tuple(x), p, PLAN, style="markers" if len(x) <= 60 else "solid"),),
                y_log=True, x_spans=spans, x_spans_label=label,
                y_marks=((float(pmax), f"criterion: max_p_touch = {pmax:g}"),) if pmax is not None else ())
    net = tuple(d.get("min_net_ukc_m") for d in departures)
    nmin = criterion.get("min_net_ukc_m", 0.0)
    bottom = Panel("", x_label, x_unit, "min net clearance", "m",
                   (Series(f"min_net_ukc_m: {STATIC}", tuple(x), net, STATIC,
                           style="markers" if len(x) <= 60 else "solid", color="tab:blue"),),
                   x_spans=spans, x_spans_label=label,
                   y_marks=((float(nmin), f"criterion: min_net_ukc_m = {nmin:g} m"),))
    notes = (f"Go: p_touch <= max_p_touch and the route's net clearance >= min_net_ukc_m. p_touch below {P_FLOOR:g} "
             f"drawn at {P_FLOOR:g}.",
             "Windows: half a step before their first departure to half a step after their last. A gap in the "
             "clearance: squat not solvable (a touch).")
    title = f"Probability of touch against departure time{': ' + name if name else ''}"
    return PlotData(title, (top, bottom), notes, n_cols=1, share_x=True)

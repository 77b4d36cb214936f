"""What the figures need beyond the results, written by the workers into ``plot_data``
(:class:`app.core.models.PlotDatum`, one row per (job, name), upserted: a re-run replaces it).

Rows (each bounded; JSON numbers rounded to what a figure can show):

``squat-panels``
    the wetted hull's panels the solver used (water frame, m; z = 0 at the
    still waterline, negative below): ``vertices_m`` (n_v, 3) rounded to 1 mm
    and ``faces`` (n, 4) vertex indices (triangles as [a, b, c, c]), as
    :func:`solvers.squat.double_body.check_wetted_mesh` leaves them.
    ``solvers.squat.double_body.MAX_PANELS`` bounds n.
``squat-cp/<offset_index>``
    ``offset_m`` and ``cp`` (n,), the pressure coefficient
    Cp = 1 - |v|^2 / U^2 of each panel in the same order (4 decimals).
``time-history/<cell_index>``
    realisation :data:`HISTORY_REALISATION` of a campaign cell sampled every
    :data:`HISTORY_STEP_S` (coarser if the record would exceed
    :data:`MAX_HISTORY_SAMPLES` samples): ``t_s``, ``wave_elevation_m`` (at
    the mean position of G), ``heave_m``, ``pitch_deg``, ``roll_deg``,
    ``deck_water_m3``, plus ``step_s``, ``ramp_s``, ``capsize_time_s``,
    ``stability_failure_time_s``. Plain subsampling (no filtering): a peak
    between two kept samples is not shown; the statistics are computed from
    the full-rate record, never from this.

``transit-clearance``
    a transit plan's minimum static net clearance per leg and departure
    (m, 3 decimals; null where the squat is not solvable, a touch):
    ``departures_utc`` (every :data:`clearance_stride`-th departure, so that
    legs x departures stays within :data:`MAX_CLEARANCE_CELLS`), ``stride``,
    ``legs`` (``name``, ``length_m``, ``start_m`` its distance along the route
    from the start), ``min_net_ukc_m`` [leg][departure] and the criterion's
    ``criterion_min_net_ukc_m``.

The campaign worker keeps the
:class:`~solvers.seakeeping.simulation.SimulationResult` of realisation 0
through ``run_campaign_realisation(..., on_result=...)``, so the record stays
the engine's own (bit for bit) and nothing is simulated twice.
"""
from __future__ import annotations

import math
from typing import Any

import numpy as np

from app.core.db import upsert
from app.core.models import PlotDatum, utcnow
from solvers.hull.panelling import MESH_DENSITIES, panel_wetted_hull
from solvers.squat.double_body import check_wetted_mesh
from solvers.transit import format_utc

from .jobstate import jsonable

HISTORY_REALISATION = 0
HISTORY_STEP_S = 0.5
MAX_HISTORY_SAMPLES = 4000
MAX_NAME_CHARS = 64
SQUAT_PANELS = PlotDatum.SQUAT_PANELS


def squat_cp_name(offset_index: int) -> str:
    return f"{PlotDatum.SQUAT_CP_PREFIX}{int(offset_index)}"


def time_history_name(cell_index: int) -> str:
    return f"{PlotDatum.TIME_HISTORY_PREFIX}{int(cell_index)}"


def _rounded(a, digits: int) -> list:
    a = np.round(np.asarray(a, dtype=float), digits)
    return [None if not math.isfinite(v) else v for v in a.tolist()] if a.ndim == 1 else a.tolist()


# ------------------------------------------------------------------ squat

def wetted_panels(vessel, mesh: str):
    """The solver's wetted panels of ``vessel`` at its draught (``run_squat_study``'s own
    panelling and clean-up, repeated: deterministic, ~0.1 s)."""
    return check_wetted_mesh(panel_wetted_hull(vessel.hull.mesh, vessel.draft_m, n_panels=MESH_DENSITIES[mesh]))


def squat_panel_rows(wet, offsets_m, by_offset: list[dict]) -> dict[str, dict]:
    """{name: payload} of a study's panels and per-offset Cp (``run_squat_study(include_panels=True)``
    ``["panels"]["by_offset"]``). ValueError if a Cp list does not match the panels."""
    rows = {SQUAT_PANELS: {"frame": "water", "vertices_m": _rounded(wet.vertices, 3),
                           "faces": np.asarray(wet.faces, dtype=int).tolist()}}
    for i, (y, p) in enumerate(zip(offsets_m, by_offset, strict=False)):
        cp = np.asarray(p["cp"], dtype=float)
        if cp.shape != (wet.n_panels,):
            raise ValueError(f"offset {i}: {cp.size} Cp values for {wet.n_panels} panels")
        rows[squat_cp_name(i)] = {"offset_m": float(y), "cp": _rounded(cp, 4)}
    return rows


# ------------------------------------------------------------------ campaign time histories

def time_history_payload(result, ramp_s: float, step_s: float = HISTORY_STEP_S,
                         max_samples: int = MAX_HISTORY_SAMPLES) -> dict[str, Any]:
    """The channels of a SimulationResult every ``step_s`` (at least the output step; coarser so
    that at most ``max_samples`` samples are kept)."""
    t = np.asarray(result.t_s, dtype=float)
    dt = float(np.median(np.diff(t))) if t.size > 1 else step_s
    k = max(1, int(round(step_s / dt)), math.ceil(t.size / max_samples))
    idx = np.arange(0, t.size, k)
    m = np.asarray(result.motions, dtype=float)[idx]
    return {
        "step_s": k * dt, "ramp_s": float(ramp_s), "t_s": _rounded(t[idx], 3),
        "wave_elevation_m": _rounded(np.asarray(result.wave_elevation_m)[idx], 4),
        "heave_m": _rounded(m[:, 2], 4), "pitch_deg": _rounded(np.degrees(m[:, 4]), 3),
        "roll_deg": _rounded(np.degrees(m[:, 3]), 3),
        "deck_water_m3": _rounded(np.asarray(result.deck_water_m3)[idx], 4),
        "capsize_time_s": result.capsize_time_s, "stability_failure_time_s": result.stability_failure_time_s,
    }


# ------------------------------------------------------------------ transit plans

MAX_CLEARANCE_CELLS = 200_000


def clearance_stride(n_departures: int, n_legs: int, max_cells: int = MAX_CLEARANCE_CELLS) -> int:
    """Keep every k-th departure so that legs x kept departures <= ``max_cells``."""
    return max(1, math.ceil(n_departures * n_legs / max_cells))


def transit_clearance_payload(transit, evaluation: dict, max_cells: int = MAX_CLEARANCE_CELLS) -> dict[str, Any]:
    """The ``transit-clearance`` row from a :class:`solvers.transit.Transit` and its
    ``TransitPlan.evaluate()`` answer (``leg_min_net_ukc_m``: departures x legs)."""
    net = np.asarray(evaluation["leg_min_net_ukc_m"], dtype=float)
    deps = np.asarray(evaluation["departures_s"], dtype=float)
    k = clearance_stride(len(deps), net.shape[1], max_cells)
    idx = np.arange(0, len(deps), k)
    starts = np.concatenate([[0.0], np.cumsum([leg.length_m for leg in transit.legs])[:-1]])
    return {
        "stride": k,
        "departures_utc": [format_utc(deps[i]) for i in idx],
        "legs": [{"name": leg.name, "length_m": leg.length_m, "start_m": float(s0)}
                 for leg, s0 in zip(transit.legs, starts, strict=False)],
        "min_net_ukc_m": [_rounded(net[idx, j], 3) for j in range(net.shape[1])],
        "criterion_min_net_ukc_m": transit.min_net_ukc_m,
    }


# ------------------------------------------------------------------ storage

def write_row(conn, job_id: str, name: str, payload: dict) -> None:
    """Upsert the row (job_id, name) with ``payload`` (``conn`` in a transaction the caller fences)."""
    if len(name) > MAX_NAME_CHARS:
        raise ValueError(f"plot data name longer than {MAX_NAME_CHARS} characters: {name!r}")
    upsert(conn, PlotDatum.__table__, {"job_id": job_id, "name": name, "payload": jsonable(payload),
                                       "created_at": utcnow()}, ["job_id", "name"])


def save_rows(lease, rows: dict[str, dict]) -> None:
    """Upsert ``rows`` ({name: payload}) in one transaction fenced by the job's lease."""
    with lease.db.engine.begin() as conn:
        lease._fenced_update(conn, heartbeat_at=utcnow())
        for name, payload in rows.items():
            write_row(conn, lease.job_id, name, payload)

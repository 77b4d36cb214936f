"""Squat per leg on a lattice of tide levels, cached, and interpolated in level.

Each leg's squat (sinkage, trim, heel at the leg's offset and speed) is the
answer of :func:`solvers.squat.run_squat_study` for the leg's section with
the water at a tide level: levels on a lattice ``k * tide_step_m`` covering
the tide the leg sees over the window. Each (leg, level) solve is stored on
disk keyed by everything it depends on (:func:`squat_key`), so another
window or another tide within the solved levels needs no new solve. Between
levels the squat is interpolated by PCHIP (monotone where the data are).

A section at water level w above chart datum: a rectangular canal gets depth
``depth_m + w``; a polyline bed (z to chart datum, ends at z = 0) is shifted
down by w with its two end segments extended up to the new waterline (w > 0)
or the bed cut at the new waterline (w < 0).
"""
from __future__ import annotations

import hashlib
import json
import math
import os
import tempfile
from dataclasses import replace
from pathlib import Path

import numpy as np
from scipy.interpolate import PchipInterpolator

from .. import squat  # looked up at call time: the tests replace squat.run_squat_study
from ..errors import InputError

SQUAT_CACHE_VERSION = 1
#: Lattice levels leaving less water than this under the deepest draught are not solved (m).
DRY_MARGIN_M = 0.05
#: The fields of a squat result kept per level.
FIELDS = ("sinkage_m", "trim_rad", "heel_rad", "sinkage_fore_m", "sinkage_aft_m", "sinkage_max_m",
          "shallow_water_factor", "depth_froude", "keel_clearance_m")

SOLVE_COUNT = {"squat": 0}


def canal_at_level(canal: dict, level_m: float) -> dict:
    """The section (water frame) with the water ``level_m`` above chart datum."""
    if "points_y_z_m" not in canal:
        return {"width_m": canal["width_m"], "depth_m": float(canal["depth_m"]) + level_m}
    p = np.asarray(canal["points_y_z_m"], dtype=float)
    w = float(level_m)
    if w >= 0:
        q = p.copy()
        for end, nxt in ((0, 1), (-1, -2)):
            z0, z1 = p[end, 1], p[nxt, 1]
            if z0 - z1 > 1e-9:  # extend the end segment up to z = w
                s = (w - z1) / (z0 - z1)
                q[end] = p[nxt] + s * (p[end] - p[nxt])
            else:  # a flat end: a vertical wall up to the new waterline
                q[end, 1] = w
        q[:, 1] -= w
        q[0, 1] = q[-1, 1] = 0.0
        return {"points_y_z_m": q.tolist()}
    # cut at z = w: from the first crossing to the last
    z = p[:, 1] - w
    below = np.flatnonzero(z < 0)
    if len(below) == 0:
        raise InputError("canal.points_y_z_m", f"the section holds no water at level {w:g} m")
    i0, i1 = below[0], below[-1]
    if np.any(z[i0:i1 + 1] > 0):
        raise InputError("canal.points_y_z_m", f"the bed rises above the water at level {w:g} m between the banks")

    def cross(a, b):
        f = z[a] / (z[a] - z[b])
        return p[a] + f * (p[b] - p[a])

    pts = [cross(i0 - 1, i0)] + [p[k] for k in range(i0, i1 + 1)] + [cross(i1 + 1, i1)]
    q = np.array(pts)
    q[:, 1] -= w
    q[0, 1] = q[-1, 1] = 0.0
    return {"points_y_z_m": q.tolist()}


def vessel_fingerprint(v) -> str:
    """Hash of a vessel's definition and hull mesh (what its squat depends on besides the case)."""
    h = hashlib.sha256()
    h.update(json.dumps(v.definition, sort_keys=True, default=str).encode())
    mesh = v.hull.mesh
    h.update(np.ascontiguousarray(mesh.vertices, dtype=np.float64).tobytes())
    h.update(np.ascontiguousarray(mesh.faces, dtype=np.int64).tobytes())
    return h.hexdigest()


def squat_key(vessel_fp: str, draught_m: float, gm_m: float, canal: dict, offset_m: float, speed_m_s: float,
              method: str, mesh: str, free_surface, rho_kg_m3: float) -> str:
    params = {"vessel": vessel_fp, "draught_m": float(draught_m), "gm_m": float(gm_m), "canal": canal,
              "offset_m": float(offset_m), "speed_m_s": float(speed_m_s), "method": method, "mesh": mesh,
              "free_surface": free_surface, "rho": float(rho_kg_m3), "version": SQUAT_CACHE_VERSION}
    return hashlib.sha256(json.dumps(params, sort_keys=True).encode()).hexdigest()


def _read(path: Path, key: str):
    try:
        d = json.loads(path.read_text())
    except (OSError, ValueError):
        return None
    return d if isinstance(d, dict) and d.get("key") == key and d.get("version") == SQUAT_CACHE_VERSION else None


def _publish(path: Path, record: dict) -> None:
    """Atomic, first writer wins (as solvers.seakeeping.hydrodb.publish_npz)."""
    path.parent.mkdir(parents=True, exist_ok=True)
    fd, tmp = tempfile.mkstemp(dir=path.parent, prefix=path.name + ".", suffix=".tmp")
    try:
        with os.fdopen(fd, "w") as f:
            json.dump(record, f)
        os.chmod(tmp, 0o644)
        try:
            os.link(tmp, path)
        except FileExistsError:
            if _read(path, record["key"]) is None:
                os.replace(tmp, path)
        except OSError:
            os.replace(tmp, path)
    finally:
        if os.path.exists(tmp):
            os.unlink(tmp)


def solve_level(vessel, vessel_fp: str, draught_m: float, gm_m: float, canal: dict, offset_m: float,
                speed_m_s: float, options, rho_kg_m3: float, cache_dir=None) -> dict:
    """Squat at one level: the fields of :data:`FIELDS` from the squat study, or
    ``{"refused": rule}`` when the squat solver refuses the case (too shallow, too fast)."""
    key = squat_key(vessel_fp, draught_m, gm_m, canal, offset_m, speed_m_s, options.method, options.mesh,
                    options.free_surface, rho_kg_m3)
    path = None if cache_dir is None else Path(cache_dir) / f"transit-squat-{key[:32]}.json"
    if path is not None:
        got = _read(path, key)
        if got is not None:
            return got["result"]
    v = replace(vessel, draft_m=draught_m, gm_m=gm_m, kg_m=None)
    try:
        study = squat.run_squat_study(v, canal, [offset_m], speed_m_s=speed_m_s, gm_m=gm_m, mesh=options.mesh,
                                      method=options.method, free_surface=options.free_surface, rho_kg_m3=rho_kg_m3)
        r = study["results"][0]
        result = {k: (None if r.get(k) is None else float(r[k])) for k in FIELDS}
    except InputError as exc:
        result = {"refused": f"{exc.field}: {exc.rule}"}
    SOLVE_COUNT["squat"] += 1
    if path is not None:
        _publish(path, {"key": key, "version": SQUAT_CACHE_VERSION, "result": result})
    return result


def lattice(lo_m: float, hi_m: float, step_m: float) -> np.ndarray:
    """Levels k * step covering [lo, hi] (at least two)."""
    k0 = math.floor(lo_m / step_m + 1e-9)
    k1 = math.ceil(hi_m / step_m - 1e-9)
    if k1 <= k0:
        k1 = k0 + 1
    return np.round(np.arange(k0, k1 + 1) * step_m, 9)


class LegSquat:
    """Squat of one leg against tide level: solved levels and a PCHIP through them.

    :meth:`at` returns (sinkage_m, trim_rad, heel_rad) arrays; NaN below the
    lowest solved level (the squat solver refused, or the water too shallow):
    the plan treats such times as a touch."""

    def __init__(self, levels_m: np.ndarray, results: list[dict]):
        self.levels_m = np.asarray(levels_m, dtype=float)
        self.results = results
        ok = [i for i, r in enumerate(results) if "refused" not in r]
        # the usable levels: the contiguous run of solved levels ending at the top
        run = []
        for i in reversed(range(len(results))):
            if i in ok:
                run.append(i)
            else:
                break
        run = run[::-1]
        self.solved = run
        self.lowest_solved_m = float(self.levels_m[run[0]]) if run else math.inf
        self.refusal = next((results[i]["refused"] for i in reversed(range(len(results)))
                             if "refused" in results[i]), None)
        self._fits = None
        if len(run) >= 2:
            x = self.levels_m[run]
            self._fits = {k: PchipInterpolator(x, [results[i][k] for i in run], extrapolate=False)
                          for k in ("sinkage_m", "trim_rad", "heel_rad")}

    def at(self, level_m) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        z = np.asarray(level_m, dtype=float)
        if not self.solved:
            nan = np.full(z.shape, np.nan)
            return nan, nan, nan
        if self._fits is None:  # one usable level: exact there only
            i = self.solved[0]
            on = np.isclose(z, self.levels_m[i], atol=1e-9)
            return tuple(np.where(on, self.results[i][k], np.nan) for k in ("sinkage_m", "trim_rad", "heel_rad"))
        top = self.levels_m[self.solved[-1]]
        zc = np.where(z > top, top, z)  # the lattice covers the tide; only round-off lies above
        return tuple(self._fits[k](zc) for k in ("sinkage_m", "trim_rad", "heel_rad"))

"""Cross-flow drag of a hull at a drift angle: the viscous term beside the lifting potential.

Strip form (Hooft 1994, "The cross flow drag on a manoeuvring ship", Ocean
Eng. 21(3)): each section of lateral draught T(x) meets the cross-flow
v = -U sin(beta) (ship axes; beta > 0 bow to port, so the ship slides to
starboard) and feels

    dY = -0.5 rho C_D(x) T(x) v |v| dx,   dN = x dY   (x from midship, forward),

so at a drift to port both point to port (Y > 0) and the moment follows
where the draught is. C_D(x) is Hoerner's two-dimensional coefficient of a
ship-like section as a function of B(x) / (2 T(x)) (Hoerner 1965, Fluid-Dynamic
Drag, as digitised by Leite, Aranha, Umeda & de Conti 1998, Appl. Ocean Res.
20), raised in shallow water by the interpolation of the US DoD mooring
criteria (UFC 4-159-03, 2005, eq. 4-11, from NCEL's ship and barge tests)

    C_D(h) = C_D + (C_1 - C_D) (T / h)^K,   C_1 = 3.2 at T / h = 1, K = 2.

Every term scales with U^2 sin^2(beta): at zero drift it is zero. The
coefficient is not fitted to anything in this project; it stays a separate
term in the results so that the potential part remains checkable.
"""
from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from ..constants import RHO_SEA_WATER_KG_M3
from ..errors import InputError, require_finite, require_positive_finite
from ..hull.clip import plane_section
from ..hull.mesh import Mesh

#: Hoerner's 2-D cross-flow drag coefficient of ship sections against B / (2 T).
HOERNER_B_OVER_2T = np.array([0.0109, 0.1766, 0.3530, 0.4519, 0.4728, 0.4929, 0.4933, 0.5585, 0.6464, 0.8336,
                              0.9880, 1.3081, 1.6392, 1.8600, 2.3129, 2.6000, 3.0088, 3.4508, 3.7379, 4.0031])
HOERNER_CD = np.array([1.966, 1.966, 1.898, 1.787, 1.584, 1.279, 1.211, 1.084, 0.999, 0.880,
                       0.828, 0.760, 0.691, 0.657, 0.631, 0.596, 0.587, 0.586, 0.560, 0.559])
#: Shallow-water limit of the coefficient (T / h = 1) and the exponent of T / h (UFC 4-159-03).
SHALLOW_CD = 3.2
SHALLOW_EXPONENT = 2.0
#: Stations along the hull for the strip sum.
N_STATIONS = 80


def hoerner_cd(beam_over_2draft) -> np.ndarray:
    """Hoerner's sectional coefficient, held at the table's ends outside it."""
    return np.interp(np.asarray(beam_over_2draft, float), HOERNER_B_OVER_2T, HOERNER_CD)


def shallow_water_cd(cd_deep, draft_m, depth_m: float) -> np.ndarray:
    """C_D raised towards :data:`SHALLOW_CD` as T / h -> 1 (deep water: unchanged)."""
    cd = np.asarray(cd_deep, float)
    if not math.isfinite(depth_m):
        return cd
    ratio = np.clip(np.asarray(draft_m, float) / depth_m, 0.0, 1.0)
    return cd + (SHALLOW_CD - cd) * ratio**SHALLOW_EXPONENT


@dataclass(frozen=True)
class LateralProfile:
    """Stations x_m (m from midship, forward), lateral draught draft_m and
    breadth beam_m (m) of the wetted hull at each, spacing dx_m (m)."""

    x_m: np.ndarray
    draft_m: np.ndarray
    beam_m: np.ndarray
    dx_m: float

    @classmethod
    def of(cls, wetted: Mesh, n_stations: int = N_STATIONS) -> LateralProfile:
        """From a wetted mesh in the water frame (z = 0 at the waterline, at
        zero drift): midpoint stations, each section's depth and breadth."""
        v, f = wetted.vertices, wetted.faces
        if len(f) == 0:
            raise InputError("hull", "no wetted panels")
        x0, x1 = float(v[:, 0].min()), float(v[:, 0].max())
        dx = (x1 - x0) / n_stations
        x = x0 + dx * (np.arange(n_stations) + 0.5)
        depth = np.zeros(n_stations)
        breadth = np.zeros(n_stations)
        for i, xi in enumerate(x):
            pts, seg = plane_section(v, f, v[:, 0] - xi)
            if len(seg):
                used = pts[np.unique(seg)]
                depth[i] = max(0.0, -float(used[:, 2].min()))
                breadth[i] = float(np.ptp(used[:, 1]))
        return cls(x, depth, breadth, dx)


def cross_flow_forces(profile: LateralProfile, speed_m_s: float, drift_deg: float, depth_m: float,
                      rho_kg_m3: float = RHO_SEA_WATER_KG_M3) -> tuple[float, float]:
    """(Y_N, N_Nm): cross-flow drag side force (to port) and yaw moment (bow
    to port) about midship at ``speed_m_s`` and ``drift_deg`` in water of
    ``depth_m`` (inf for deep water)."""
    speed = require_finite("speed_m_s", speed_m_s)
    beta = math.radians(require_finite("drift_deg", drift_deg))
    depth = math.inf if depth_m == math.inf else require_positive_finite("canal.depth_m", depth_m)
    t = profile.draft_m
    with np.errstate(divide="ignore", invalid="ignore"):
        ratio = np.where(t > 0, profile.beam_m / (2.0 * t), HOERNER_B_OVER_2T[-1])
    cd = shallow_water_cd(hoerner_cd(ratio), t, depth)
    v = -speed * math.sin(beta)
    dy = -0.5 * rho_kg_m3 * cd * t * v * abs(v) * profile.dx_m
    return float(np.sum(dy)), float(np.sum(profile.x_m * dy))

"""Water trapped on deck (Jankowski & Laskowski 2006, eqs. 2-6; physics.md part A).

State: the volume of water on deck V (m^3). Its surface is a horizontal
plane in the seakeeping frame at the level l for which the water over the
deck panels holds V; it is clipped at the lowest point of the bulwark top
(the excess spills at once: the engine clips V to the capacity after each
step, and within a step the weirs and the pressures see the clipped plane).
Sloshing (water moving relative to the deck) is neglected, as in the paper.

The rate dh/dt in Buchner's pressure comes from the volume balance
dl/dt = (dV/dt + sum S_z w) / sum S_z over the wetted panels, also while
the plane is clipped (why not pinned to the bulwark top: docs/performance.md).

Flow (positive into the deck), per bulwark segment of length b and per
freeing port, driven by the outside wave level zeta at the opening and the
inside level l:

* over the bulwark top z_t (broad weir): free flow
  Q = C_w (2/3) sqrt(2 g) b H_u^{3/2}, H_u the upstream head over z_t;
  submerged (the downstream level also above z_t, head H_d) it is reduced
  by Villemonte's factor (1 - (H_d/H_u)^{3/2})^{0.385};
* through a freeing port (opening from its sill z_s to z_s + h): the weir
  law for the part of the opening below the upstream level,
  Q = C_p (2/3) sqrt(2 g) l [(u - z_s)^{3/2} - (u - z_s - h)_+^{3/2}],
  with the same submergence factor; ``non_return`` ports pass outflow only.

When the wave stands above the bulwark top the weir law over the top is the
paper's inflow "through the cross-section of the wave with the extended
bulwark surface". Discharge coefficients are inputs (defaults 0.6 for the
bulwark top, 0.6 for the ports: sharp-edged openings; Chow 1959, Henderson
1966 give 0.58-0.62).

Pressure on a deck panel (Buchner's control-volume relation):
p = rho w dh/dt + rho (g + a_v) h, with h the water depth over the panel,
w and a_v the panel's vertical velocity and acceleration in the seakeeping
frame; F = -sum p S_z e_z, M = sum (c - G) x F (generalised normals, the
vertical component only: the horizontal pressure on a tilted deck is
balanced by the unpanelled inner bulwark faces). The
term rho a_v h is linear in the body's acceleration: the engine moves it to
the left-hand side as the deck water's vertical inertia M_d = sum rho h S_z
e e^T (e = (0, 0, 1, y, -x, 0) for a panel at (x, y) from G), added to the
mass matrix, so it is implicit (docs/seakeeping.md, docs/performance.md).

A hull with no bulwark is the limit of zero bulwark height: the deck edge
is the weir, so water drains over it.
"""
from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np
from numba import njit

from ..constants import G_M_S2, RHO_SEA_WATER_KG_M3
from ..errors import InputError

VILLEMONTE_EXPONENT = 0.385


@dataclass(frozen=True)
class Opening:
    """An opening in the bulwark line, body frame relative to G.

    ``point_m`` the centre of its bottom edge (3,), ``width_m`` along the
    ship, ``sill_m`` and ``height_m`` measured from that point upward along
    body z (a bulwark top segment has ``height_m`` = inf: an open weir).
    """

    point_m: np.ndarray
    width_m: float
    height_m: float
    discharge_coefficient: float
    non_return: bool = False


@dataclass
class DeckModel:
    """Deck panels and openings of one hull (body frame, relative to G).

    ``deck_corners_m`` (n, 4, 3) the deck panels, normals up (out of the
    hull); ``bulwark_top`` openings along the bulwark tops (one per segment,
    both sides); ``ports`` the freeing ports.
    """

    deck_corners_m: np.ndarray
    deck_is_triangle: np.ndarray
    bulwark_top: list[Opening]
    ports: list[Opening] = field(default_factory=list)
    rho_kg_m3: float = RHO_SEA_WATER_KG_M3
    g_m_s2: float = G_M_S2

    def __post_init__(self):
        c = np.asarray(self.deck_corners_m, dtype=float)
        self.deck_corners_m = c
        self.deck_is_triangle = np.asarray(self.deck_is_triangle, dtype=bool)
        if len(c) == 0:
            raise InputError("hull.deck", "no deck panels: water on deck needs a deck")
        if not self.bulwark_top:
            raise InputError("hull.bulwark", "no bulwark or deck-edge line to retain or spill water")
        tri = self.deck_is_triangle
        self._centers = np.where(tri[:, None], c[:, :3].mean(axis=1), c.mean(axis=1))
        self._area_vec = 0.5 * np.cross(c[:, 2] - c[:, 0], c[:, 3] - c[:, 1])
        self._top_pts = np.array([o.point_m for o in self.bulwark_top])
        self._top_w = np.array([o.width_m for o in self.bulwark_top])
        self._top_cd = np.array([o.discharge_coefficient for o in self.bulwark_top])
        self._ports = self.ports
        openings = list(self.bulwark_top) + list(self.ports)
        self._open_body = np.array([o.point_m for o in openings], dtype=float)
        self._open_w = np.array([o.width_m for o in openings], dtype=float)
        self._open_h = np.array([o.height_m for o in openings], dtype=float)
        self._open_cd = np.array([o.discharge_coefficient for o in openings], dtype=float)
        self._open_nr = np.array([o.non_return for o in openings], dtype=np.bool_)

    # ------------------------------------------------------------------ geometry
    def deck_state(self, position_m, rotation):
        """Deck panel centres (n, 3) and vector areas (n, 3) in the seakeeping frame."""
        centers = self._centers @ rotation.T + position_m
        areas = self._area_vec @ rotation.T
        return centers, areas

    def spill_level(self, position_m, rotation) -> float:
        """Lowest bulwark-top point in the seakeeping frame (m)."""
        return float(np.min((self._top_pts @ rotation.T + position_m)[:, 2]))

    @staticmethod
    def level_for_volume(z_deck: np.ndarray, area_h: np.ndarray, volume_m3: float) -> float:
        """The horizontal level l holding ``volume_m3`` over deck cells at
        heights ``z_deck`` with horizontal areas ``area_h`` (exact for the
        piecewise-linear volume function)."""
        if volume_m3 <= 0.0:
            return float(np.min(z_deck))
        order = np.argsort(z_deck)
        z = z_deck[order]
        cum_a = np.cumsum(area_h[order])
        cum_az = np.cumsum(area_h[order] * z)
        # for a level l in [z_k, z_k+1]: V(l) = cum_a[k] l - cum_az[k]
        vol_at = cum_a * z - cum_az
        k = int(np.searchsorted(vol_at, volume_m3, side="right")) - 1
        k = min(max(k, 0), len(z) - 1)
        return float((volume_m3 + cum_az[k]) / cum_a[k])

    # ------------------------------------------------------------------ flows
    def _weir(self, upstream, downstream, crest, width, cd, height=math.inf):
        """Signed-magnitude weir/orifice discharge (m^3/s) from the upstream to the downstream side."""
        return _weir_flow(float(upstream), float(downstream), float(crest), float(width), float(cd), float(height),
                          self.g_m_s2)

    def inflow(self, level: float, volume_m3: float, position_m, rotation, outside_level) -> float:
        """dV/dt (m^3/s) for the inside level ``level`` and the callable
        ``outside_level(points (n, 3)) -> zeta (n,)`` of the sea."""
        tops = self._top_pts @ rotation.T + position_m
        zeta = outside_level(tops)
        inside = level if volume_m3 > 0.0 else -math.inf
        total = 0.0
        for k in range(len(tops)):
            zt = tops[k, 2]
            if zeta[k] >= inside:
                total += self._weir(zeta[k], inside, zt, self._top_w[k], self._top_cd[k])
            else:
                total -= self._weir(inside, zeta[k], zt, self._top_w[k], self._top_cd[k])
        if self._ports:
            pts = np.array([p.point_m for p in self._ports]) @ rotation.T + position_m
            zp = outside_level(pts)
            for k, port in enumerate(self._ports):
                sill = pts[k, 2]
                if zp[k] >= inside:
                    if not port.non_return:
                        total += self._weir(zp[k], inside, sill, port.width_m, port.discharge_coefficient,
                                            port.height_m)
                else:
                    total -= self._weir(inside, zp[k], sill, port.width_m, port.discharge_coefficient, port.height_m)
        return total

    # ------------------------------------------------------------------ both, compiled
    def rate_and_loads(self, volume_m3: float, position_m, rotation, velocity, outside_level):
        """dV/dt (m^3/s), the (6,) load of :meth:`loads` without its acceleration term, and
        the deck water's (6, 6) vertical inertia M_d (kg, kg m, kg m^2), as the engine needs
        them per evaluation: the load at a body acceleration a is ``load - M_d @ a``, so the
        engine adds M_d to its mass matrix (the acceleration term is implicit, not lagged).

        The same as ``inflow`` at the level of ``volume_m3`` clipped at the
        spill level (zero outflow from an empty deck) followed by ``loads``,
        in one compiled call; ``outside_level`` is called once for all
        openings (bulwark-top segments, then ports)."""
        pos = np.ascontiguousarray(position_m, dtype=float)
        rot = np.ascontiguousarray(rotation, dtype=float)
        pts = _place(self._open_body, pos, rot)
        zeta = np.ascontiguousarray(outside_level(pts), dtype=float)
        out = np.empty(6)
        mass = np.empty((6, 6))
        dvol = _deck_rate_and_loads(float(volume_m3), pos, rot, np.ascontiguousarray(velocity, dtype=float),
                                    self._centers, self._area_vec,
                                    np.ascontiguousarray(pts[:, 2]), zeta, self._open_w, self._open_h, self._open_cd,
                                    self._open_nr, len(self.bulwark_top), self.rho_kg_m3, self.g_m_s2, out, mass)
        return dvol, out, mass

    # ------------------------------------------------------------------ loads
    def loads(self, volume_m3: float, dvolume_dt: float, position_m, rotation, velocity, acceleration):
        """(6,) force and moment about G of the water on deck, and the level and wetted area.

        ``velocity`` (6,) and ``acceleration`` (6,): translational and angular
        (Euler-rate) velocity and acceleration of G in the seakeeping frame.
        (The engine does not call this: it takes the acceleration term as an
        inertia, :meth:`rate_and_loads`.)"""
        centers, areas = self.deck_state(position_m, rotation)
        area_h = np.abs(areas[:, 2])
        level = self.level_for_volume(centers[:, 2], area_h, volume_m3)
        tops = self._top_pts @ rotation.T + position_m
        level = min(level, float(np.min(tops[:, 2])))  # the plane is clipped at the lowest bulwark top
        depth = np.maximum(level - centers[:, 2], 0.0)
        out = np.zeros(6)
        wet = depth > 0.0
        if volume_m3 <= 0.0 or not np.any(wet):
            return out, level, 0.0
        r = centers[wet] - position_m
        omega = velocity[3:]
        w = velocity[2] + np.cross(omega, r)[:, 2]
        a_v = acceleration[2] + np.cross(acceleration[3:], r)[:, 2]
        a_wet = area_h[wet]
        dlevel = (dvolume_dt + np.sum(a_wet * w)) / np.sum(a_wet)  # the volume balance, clipped or not
        dh = dlevel - w
        rho = self.rho_kg_m3
        p = rho * w * dh + rho * (self.g_m_s2 + a_v) * depth[wet]
        # Only the vertical part of -p S: on a heeled or trimmed deck the
        # pressure also pushes sideways on the deck panels, which the inner
        # faces of the bulwark (not panelled) would balance; kept, it would
        # be a spurious heeling couple (the static check against
        # hydrostatics shows it).
        f = np.zeros((int(wet.sum()), 3))
        f[:, 2] = -p * areas[wet, 2]
        out[:3] = f.sum(axis=0)
        out[3:] = np.cross(r, f).sum(axis=0)
        return out, level, float(a_wet.sum())


# ---------------------------------------------------------------------------- compiled evaluation
# The same formulae as the methods above (and in the same order of operations),
# in one compiled call per force evaluation: the engine's per-step path.


@njit(cache=True)
def _level_for_volume(z_deck, area_h, volume_m3):
    """:meth:`DeckModel.level_for_volume`, compiled, without sorting: Newton's method on the
    convex, piecewise-linear V(l) = sum a_j (l - z_j)_+ from above (l_0 = max z + V / sum a,
    where V(l_0) >= V), whose iterates decrease monotonically to the exact piece; each is
    l = (V + sum a_j z_j) / sum a_j over the cells below the previous iterate, the formula
    of the sorted version (the sums in index order). Stops when an iterate does not
    decrease; every iterate is O(n), and a few suffice (bounded by the cell count)."""
    n = z_deck.shape[0]
    if volume_m3 <= 0.0:
        return np.min(z_deck)
    a_tot = 0.0
    z_hi = -np.inf
    for j in range(n):
        a_tot += area_h[j]
        z_hi = max(z_hi, z_deck[j])
    level = z_hi + volume_m3 / a_tot
    for _ in range(n + 1):
        a = 0.0
        az = 0.0
        for j in range(n):
            if z_deck[j] < level:
                a += area_h[j]
                az += area_h[j] * z_deck[j]
        new = (volume_m3 + az) / a
        if not new < level:
            break
        level = new
    return level


@njit(cache=True)
def _weir_flow(upstream, downstream, crest, width, cd, height, g):
    """:meth:`DeckModel._weir`, compiled (``height`` inf for an open weir)."""
    hu = upstream - crest
    if hu <= 0.0:
        return 0.0
    q = hu ** 1.5
    if np.isfinite(height) and hu > height:
        q -= (hu - height) ** 1.5
    q *= cd * (2.0 / 3.0) * math.sqrt(2.0 * g) * width
    hd = downstream - crest
    if hd > 0.0:
        q *= max(0.0, 1.0 - (hd / hu) ** 1.5) ** VILLEMONTE_EXPONENT
    return q


@njit(cache=True)
def _place(points_body, position_m, rotation):
    out = np.empty(points_body.shape)
    for j in range(points_body.shape[0]):
        for a in range(3):
            out[j, a] = (position_m[a] + rotation[a, 0] * points_body[j, 0] + rotation[a, 1] * points_body[j, 1]
                         + rotation[a, 2] * points_body[j, 2])
    return out


@njit(cache=True)
def _deck_rate_and_loads(volume_m3, position_m, rotation, velocity, centres_body, area_body,
                         openings_z, zeta, width, height, cd, non_return, n_top, rho, g, out, out_mass):
    """dV/dt, the (6,) deck-water load without its acceleration term (into ``out``) and the
    deck water's (6, 6) vertical inertia (into ``out_mass``), as the engine's derivative
    evaluates them: the full load at a body acceleration a is ``out - out_mass @ a``.

    ``openings_z`` (n,) sill/crest heights of the bulwark-top segments (first
    ``n_top``) and ports in the seakeeping frame, ``zeta`` the sea level there.
    The water plane is clipped at the lowest bulwark-top point (physics.md):
    the depths are measured from the clipped plane."""
    n = centres_body.shape[0]
    zc = np.empty(n)
    ah = np.empty(n)
    az = np.empty(n)
    for j in range(n):
        zc[j] = (position_m[2] + rotation[2, 0] * centres_body[j, 0] + rotation[2, 1] * centres_body[j, 1]
                 + rotation[2, 2] * centres_body[j, 2])
        az[j] = rotation[2, 0] * area_body[j, 0] + rotation[2, 1] * area_body[j, 1] + rotation[2, 2] * area_body[j, 2]
        ah[j] = abs(az[j])
    vol = max(volume_m3, 0.0)
    level_free = _level_for_volume(zc, ah, vol)
    spill = np.inf
    for q in range(n_top):
        spill = min(spill, openings_z[q])
    level = min(level_free, spill)
    inside = level if vol > 0.0 else -np.inf
    total = 0.0
    for q in range(openings_z.shape[0]):
        if zeta[q] >= inside:
            if not non_return[q]:
                total += _weir_flow(zeta[q], inside, openings_z[q], width[q], cd[q], height[q], g)
        else:
            total -= _weir_flow(inside, zeta[q], openings_z[q], width[q], cd[q], height[q], g)
    if vol <= 0.0 and total < 0.0:
        total = 0.0
    for i in range(6):
        out[i] = 0.0
        for k in range(6):
            out_mass[i, k] = 0.0
    if vol <= 0.0:
        return total
    # Buchner's pressure on the wetted deck panels (vertical component only; see loads)
    sum_a = 0.0
    sum_aw = 0.0
    for j in range(n):
        if level - zc[j] > 0.0:
            rx = (rotation[0, 0] * centres_body[j, 0] + rotation[0, 1] * centres_body[j, 1]
                  + rotation[0, 2] * centres_body[j, 2])
            ry = (rotation[1, 0] * centres_body[j, 0] + rotation[1, 1] * centres_body[j, 1]
                  + rotation[1, 2] * centres_body[j, 2])
            w = velocity[2] + velocity[3] * ry - velocity[4] * rx
            sum_a += ah[j]
            sum_aw += ah[j] * w
    if sum_a <= 0.0:
        return total
    # dh/dt from the volume balance, also while the plane is clipped (see the module docstring)
    dlevel = (total + sum_aw) / sum_a
    for j in range(n):
        depth = level - zc[j]
        if depth > 0.0:
            rx = (rotation[0, 0] * centres_body[j, 0] + rotation[0, 1] * centres_body[j, 1]
                  + rotation[0, 2] * centres_body[j, 2])
            ry = (rotation[1, 0] * centres_body[j, 0] + rotation[1, 1] * centres_body[j, 1]
                  + rotation[1, 2] * centres_body[j, 2])
            w = velocity[2] + velocity[3] * ry - velocity[4] * rx
            p = rho * w * (dlevel - w) + rho * g * depth
            fz = -p * az[j]
            out[2] += fz
            out[3] += ry * fz
            out[4] -= rx * fz
            # rho a_v h, a_v = a_z + a_roll ry - a_pitch rx: -m_j e e^T a, e = (0, 0, 1, ry, -rx, 0)
            m_j = rho * depth * az[j]
            e3 = ry
            e4 = -rx
            out_mass[2, 2] += m_j
            out_mass[2, 3] += m_j * e3
            out_mass[2, 4] += m_j * e4
            out_mass[3, 3] += m_j * e3 * e3
            out_mass[3, 4] += m_j * e3 * e4
            out_mass[4, 4] += m_j * e4 * e4
    out_mass[3, 2] = out_mass[2, 3]
    out_mass[4, 2] = out_mass[2, 4]
    out_mass[4, 3] = out_mass[3, 4]
    return total


def bulwark_openings(deck_edge_m: np.ndarray, bulwark, freeing_ports, cog_ship_m, segment_length_m: float,
                     cd_top: float = 0.6, cd_port: float = 0.6, non_return: bool = False):
    """Bulwark-top segments and freeing ports of a hull, body frame relative to G.

    ``deck_edge_m``: port deck edge (x, y, z) aft to fore, ship frame (the
    starboard one is its mirror). ``bulwark`` a :class:`~solvers.hull.geometry.Bulwark`
    or None (then the deck edge itself is the weir). ``freeing_ports`` a list
    of :class:`~solvers.hull.geometry.FreeingPort`.
    """
    edge = np.asarray(deck_edge_m, dtype=float)
    g = np.asarray(cog_ship_m, dtype=float)
    x0, x1 = edge[0, 0], edge[-1, 0]
    height = 0.0
    if bulwark is not None:
        x0, x1 = max(x0, bulwark.x_aft_m), min(x1, bulwark.x_fore_m)
        height = bulwark.height_m
    n = max(2, int(math.ceil((x1 - x0) / segment_length_m)))
    xs = x0 + (np.arange(n) + 0.5) * (x1 - x0) / n
    width = (x1 - x0) / n
    y = np.interp(xs, edge[:, 0], edge[:, 1])
    z = np.interp(xs, edge[:, 0], edge[:, 2])
    if bulwark is not None and bulwark.top_m is not None:
        top = np.interp(xs, bulwark.top_m[:, 0], bulwark.top_m[:, 2])
    else:
        top = z + height
    tops = []
    for side in (1.0, -1.0):
        for k in range(n):
            tops.append(Opening(np.array([xs[k], side * y[k], top[k]]) - g, width, math.inf, cd_top))
    ports = []
    for fp in freeing_ports or []:
        side = 1.0 if fp.side == "port" else -1.0
        ye = float(np.interp(fp.x_m, edge[:, 0], edge[:, 1]))
        ze = float(np.interp(fp.x_m, edge[:, 0], edge[:, 2]))
        ports.append(Opening(np.array([fp.x_m, side * ye, ze + fp.sill_m]) - g, fp.length_m, fp.height_m, cd_port,
                             non_return))
    return tops, ports


# ---------------------------------------------------------------------------- capacity


def deck_capacity_m3(deck: DeckModel, rotation=None) -> float:
    """Volume of water (m^3) the deck well holds before it spills: the water
    over the deck panels up to the lowest bulwark-top point, the deck at rest
    in calm water (``rotation`` None: upright, even keel; or a (3, 3)
    body-to-seakeeping rotation for a heeled or trimmed deck).

    The same quadrature as the engine's clipping of the volume at the spill
    level: each panel holds its horizontal area times the depth of the spill
    level over its centre (zero where the centre lies above it). It is exact
    for plane panels wholly below the spill level (a flat well) and converges
    with the deck panel size otherwise (a panel cut by the spill level counts
    all or nothing about its centre). Independent of where G is: only the
    deck relative to its own bulwark top matters.

    This is what the deck can physically hold at rest; the Weibull V_m of
    the water-volume maxima is an extrapolation and may exceed it
    (:func:`solvers.seakeeping.statistics.record_statistics` flags that).
    """
    rot = np.eye(3) if rotation is None else np.asarray(rotation, dtype=float)
    if rot.shape != (3, 3) or not np.all(np.isfinite(rot)):
        raise InputError("rotation", "must be a finite (3, 3) rotation matrix")
    origin = np.zeros(3)
    centers, areas = deck.deck_state(origin, rot)
    spill = deck.spill_level(origin, rot)
    return float(np.sum(np.abs(areas[:, 2]) * np.maximum(spill - centers[:, 2], 0.0)))

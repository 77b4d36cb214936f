"""Lifting double-body flow: a dipole wake from the stern, Morino Kutta condition, drift.

The double-body solver (:mod:`solvers.squat.double_body`) has no
circulation, so a hull at a drift angle or beside a bank feels no lift,
only the Munk moment. Here a wake sheet of dipoles is shed from the stern's
trailing edge (:func:`find_trailing_edge`) and Green's identity gains its
term; the unknowns stay the hull potentials phi:

    sum_j D_ij phi_j + sum_k W_ik dphi_k = sum_j S_ij sigma_j,
    dphi_k = phi(port Kutta panel of strip k) - phi(starboard one),

W_ik the dipole influence (same canal Green function as the hull: mirrored
in z = 0, bed and banks) of wake strip k with normal +y of the ship
(port), i.e. the jump phi(port side) - phi(starboard side) across it.
The explicit Morino Kutta condition (Morino & Kuo 1974) sets the wake's
jump at the trailing edge equal to the jump of the body potential there:
the dipole sheet then continues from the hull into the wake without a
step, and a step is a concentrated vortex along the edge with infinite
velocity round it; so the condition is the discrete form of "finite
velocity at the trailing edge". It is linear, so the system keeps the
double body's LU: the wake adds a rank-m term W K (m strips), solved by
the Woodbury identity and, with banks, by GMRES preconditioned with it.

Drift ``drift_deg`` (positive bow to port): the ship sails along the canal
(+x) at U with its heading turned by beta about the vertical through
midship, so in the ship's axes its velocity is U (cos beta, -sin beta, 0)
and the water meets the starboard bow (cross-flow to port: the lift pushes
the ship to port, Y > 0). The wetted mesh is rotated by beta in
the canal frame; the wake leaves each trailing-edge segment straight
downstream (-x of the canal, the inflow direction) for ``wake_length_m``.
Forces are the pressure integral over the hull with the wake in place,
turned back into the ship's axes (signs as :mod:`solvers.squat.squat`:
F2 to port, F6 bow to port, F5 bow up) with Y' = F2 / (0.5 rho U^2 L T),
N' = F6 / (0.5 rho U^2 L^2 T).
"""
from __future__ import annotations

import math
import time
from collections import defaultdict
from dataclasses import dataclass

import numpy as np
from scipy.spatial import cKDTree

from ..constants import RHO_SEA_WATER_KG_M3
from ..errors import InputError, require_finite, require_positive_finite
from ..hull.mesh import Mesh
from ..hull.panelling import MESH_DENSITIES, panel_wetted_hull
from .canal import RectangularCanal
from .cross_flow import LateralProfile, cross_flow_forces
from .double_body import DoubleBodySolver, EdgeGradient, FlowSolution, _assemble, check_wetted_mesh, panel_set
from .green import GreenKind, near_image_maps
from .kernels import panel_arrays
from .speeds import at_speeds, check_below_limit
from .squat import squat_from_forces

#: Largest |drift| the lifting potential model is used for: linear Kutta
#: condition, wake along the inflow and no cross-flow separation.
MAX_DRIFT_DEG = 12.0
#: Default wake length, in Lpp (docs/validation/lifting.md: the side force
#: and yaw moment change by less than 0.5 % from 2 to 4 Lpp).
WAKE_LENGTH_LPP = 3.0
#: Longest wake accepted, in Lpp (bounds the wake panels).
MAX_WAKE_LENGTH_LPP = 20.0
#: Wake panels grow downstream by this ratio from the hull's panel size.
WAKE_GROWTH = 1.25
#: A thin (trailing) edge: the two panels meeting there have n . n' at most this.
THIN_EDGE_COS = 0.0
#: A sternpost covered by hull no longer than this behind it (a propeller
#: boss, in Lpp) sheds its wake from the boss's aft end.
BOSS_LENGTH_LPP = 0.02


@dataclass(frozen=True)
class TrailingEdge:
    """Trailing edge of a wetted hull (water frame, unrotated): segments
    ``a_m``, ``b_m`` (m, (m, 3), on y = 0) and per segment the port and
    starboard Kutta panels (indices into the mesh the edge was found on)."""

    a_m: np.ndarray
    b_m: np.ndarray
    port: np.ndarray
    starboard: np.ndarray

    @property
    def n_strips(self) -> int:
        return len(self.a_m)

    @property
    def strip_height_m(self) -> np.ndarray:
        return np.abs(self.b_m[:, 2] - self.a_m[:, 2])


def _centreplane_edges(mesh: Mesh, tol: float):
    """Edges with both ends on y = 0 shared by exactly two panels: (a, b)
    vertex pairs and the two panels (p, q)."""
    V, F = mesh.vertices, mesh.faces
    on = np.abs(V[:, 1]) <= tol
    owners: dict = defaultdict(list)
    for j, f in enumerate(F):
        ids = list(dict.fromkeys(int(i) for i in f))
        for a, b in zip(ids, ids[1:] + ids[:1], strict=True):
            if on[a] and on[b]:
                owners[(min(a, b), max(a, b))].append(j)
    pairs = [(e, o) for e, o in owners.items() if len(o) == 2]
    edges = np.array([e for e, _ in pairs], dtype=np.int64).reshape(-1, 2)
    panels = np.array([o for _, o in pairs], dtype=np.int64).reshape(-1, 2)
    return edges, panels


def find_trailing_edge(mesh: Mesh, hull_name: str | None = None, boss_length_m: float = 0.0) -> TrailingEdge:
    """The stern's trailing edge of a wetted hull (water frame, x forward,
    centre plane y = 0, port and starboard panels meeting there).

    Rule (every hull family): the *thin* centre-plane edges, where the port
    and the starboard panel that meet face more than 90 degrees apart
    (n_port . n_starboard <= :data:`THIN_EDGE_COS`: a skeg, a sternpost, a
    thin keel) with both panels ahead of the edge (not the leading edge of
    a boss or horn behind it), aft of the mesh's mid-length; of those the
    *aft envelope*,
    the edges with no other centre-plane edge aft of them at the same height,
    less those with no height (a horizontal keel edge sheds a strip of no
    area). An edge with hull behind it at its height over no more than
    ``boss_length_m`` (a propeller boss behind the sternpost) is kept, its
    strip starting at the aft end of that hull (the wake does not cross the
    boss), its Kutta panels still those of the thin edge; 0 keeps only the
    uncovered edges. On a Wigley hull the trailing edge is the sternpost; on
    the KCS and DTC models the skeg's rising lower edge and the sternpost,
    shed behind the boss (their meshes carry it; with ``boss_length_m = 0``
    only the skeg below the boss, 0.2-0.3 T); a hull whose stern has no thin
    centre-plane edge (the parametric ``container`` family, e.g. mega-jumbo:
    a flat transom stern without skeg) has none, and is refused rather
    than given an invented one. Kutta panels: the port and starboard
    panels meeting at each edge (Morino's condition on the panels adjacent
    to the trailing edge).

    InputError on ``vessel`` naming the hull when no such edge exists."""
    name = hull_name or mesh.name
    V = mesh.vertices
    scale = float(np.ptp(V, axis=0).max())
    tol = 1e-7 * scale
    edges, panels = _centreplane_edges(mesh, tol)
    n, c = mesh.normals, mesh.centers
    why = (f"hull {name!r}: no trailing edge (no thin centre-plane edge, skeg or sternpost, aft of mid-length where "
           "port and starboard panels meet with nothing of the hull behind it); the lifting solver needs one to shed "
           "its wake from")
    if len(edges) == 0:
        raise InputError("vessel", why)
    thin = np.einsum("ij,ij->i", n[panels[:, 0]], n[panels[:, 1]]) <= THIN_EDGE_COS
    # a trailing edge has the hull ahead of it, not an appendage's leading edge behind it
    xe = V[edges, 0]
    ahead = np.all(c[panels, 0] >= xe.mean(axis=1)[:, None] - 0.25 * np.ptp(xe, axis=1)[:, None] - tol, axis=1)
    xa, za = V[edges[:, 0], 0], V[edges[:, 0], 2]
    xb, zb = V[edges[:, 1], 0], V[edges[:, 1], 2]
    xm, zm = 0.5 * (xa + xb), 0.5 * (za + zb)
    lo, hi = np.minimum(za, zb), np.maximum(za, zb)
    dz = zb - za
    flat = np.abs(dz) <= tol
    x_mid = 0.5 * (V[:, 0].min() + V[:, 0].max())
    def aft_x(z):
        span = (lo <= z + tol) & (hi >= z - tol)
        t = np.where(flat, 0.5, (z - za) / np.where(flat, 1.0, dz))
        x_at = np.where(flat, np.minimum(xa, xb), xa + t * (xb - xa))
        return float(x_at[span].min())

    keep, shift = [], []
    # the envelope is taken over the whole profile: a thin edge with any of the hull behind it (a boss) sheds nothing
    for k in np.nonzero((xm < x_mid) & thin & ahead)[0]:
        if abs(dz[k]) <= 1e-3 * math.hypot(xb[k] - xa[k], dz[k]):
            continue
        behind = xm[k] - aft_x(zm[k])
        if behind <= 1e-5 * scale:
            keep.append(k)
            shift.append(False)
        elif behind <= boss_length_m:
            keep.append(k)
            shift.append(True)
    if not keep:
        raise InputError("vessel", why)
    keep = np.array(keep)
    p0, p1 = panels[keep, 0], panels[keep, 1]
    port = np.where(c[p0, 1] > c[p1, 1], p0, p1)
    stbd = np.where(c[p0, 1] > c[p1, 1], p1, p0)
    a_m, b_m = V[edges[keep, 0]].copy(), V[edges[keep, 1]].copy()
    for i, sh in enumerate(shift):
        if sh:
            a_m[i, 0] = min(a_m[i, 0], aft_x(a_m[i, 2]))
            b_m[i, 0] = min(b_m[i, 0], aft_x(b_m[i, 2]))
    order = np.argsort(np.minimum(a_m[:, 2], b_m[:, 2]))
    return TrailingEdge(a_m[order], b_m[order], port[order], stbd[order])


def rotation_z(angle_rad: float) -> np.ndarray:
    """Rotation by ``angle_rad`` about +z (positive turns +x towards +y)."""
    c, s = math.cos(angle_rad), math.sin(angle_rad)
    return np.array([[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]])


def wake_mesh(te: TrailingEdge, length_m: float, first_panel_m: float, drift_rad: float = 0.0,
              growth: float = WAKE_GROWTH) -> tuple[Mesh, np.ndarray]:
    """Wake panels (canal frame: the hull turned by ``drift_rad``) and the
    strip of each panel. Strip k leaves trailing-edge segment k along -x
    for ``length_m``, panel lengths from ``first_panel_m`` growing by
    ``growth``; normals the ship's +y (port) turned by the drift."""
    R = rotation_z(drift_rad)
    a, b = te.a_m @ R.T, te.b_m @ R.T
    steps = [0.0]
    step = float(first_panel_m)
    while steps[-1] < length_m:
        steps.append(min(length_m, steps[-1] + step))
        step *= growth
    if length_m - steps[-2] < 0.3 * (steps[-2] - steps[-3] if len(steps) > 2 else length_m):
        steps.pop(-2)  # no sliver at the end
    s = np.array(steps)
    ns = len(s) - 1
    verts, faces, strip = [], [], []
    ny = R @ np.array([0.0, 1.0, 0.0])
    for k in range(te.n_strips):
        base = len(verts)
        for d in s:
            verts.append(a[k] - np.array([d, 0.0, 0.0]))
            verts.append(b[k] - np.array([d, 0.0, 0.0]))
        q = [base + 2 * i for i in range(ns)]
        f = np.column_stack([q, np.add(q, 1), np.add(q, 3), np.add(q, 2)])
        # orient so that the right-hand normal is the port side's
        e1 = b[k] - a[k]
        e2 = np.array([-1.0, 0.0, 0.0])
        if np.cross(e1, e2) @ ny < 0:
            f = f[:, ::-1]
        faces.append(f)
        strip.append(np.full(ns, k))
    return Mesh(np.array(verts), np.vstack(faces), "wake"), np.concatenate(strip)


def _mirror_map(mesh: Mesh) -> np.ndarray | None:
    """Index of each panel's port/starboard mirror (y -> -y) of an unturned
    mesh, or None if it is not symmetric (as
    :attr:`~solvers.squat.double_body.DoubleBodySolver.mirror_map`)."""
    P, tri, C, N, A, SZ = panel_arrays(mesh)
    flip = np.array([1.0, -1.0, 1.0])
    d, j = cKDTree(C).query(C * flip)
    ok = (np.all(d <= 1e-9 * float(SZ.max())) and np.all(np.abs(N[j] - N * flip) <= 1e-9)
          and np.all(np.abs(A[j] - A) <= 1e-9 * A) and np.array_equal(j[j], np.arange(len(j))))
    return j if ok else None


class _KuttaOwn:
    """The own block with the Kutta wake: (S0, D0 + W0 K), solved by the
    Woodbury identity on D0's LU (``solve`` = (D0 + W0 K)^-1 v), the
    interface of :mod:`solvers.squat.mirror`'s blocks for GMRES."""

    def __init__(self, own, W0: np.ndarray, port: np.ndarray, stbd: np.ndarray):
        self.own, self.W0, self.port, self.stbd = own, W0, port, stbd
        self.Z = own.solve(W0)  # D0^-1 W0, (n, m)
        m = W0.shape[1]
        self.cap = np.eye(m) + self.Z[port] - self.Z[stbd]  # I + K Z

    factorised = True

    def K(self, x: np.ndarray) -> np.ndarray:
        return x[self.port] - x[self.stbd]

    def rhs(self, sigma: np.ndarray) -> np.ndarray:
        return self.own.rhs(sigma)

    def solve(self, v: np.ndarray) -> np.ndarray:
        y = self.own.solve(v)
        return y - self.Z @ np.linalg.solve(self.cap, self.K(y))

    def full(self):
        S0, D0 = self.own.full()
        D = D0.copy()
        np.add.at(D.T, self.port, self.W0.T)
        np.subtract.at(D.T, self.stbd, self.W0.T)
        return S0, D


class _WallsWithWake:
    """Offset-dependent part of the lifting system: Dw + Ww K."""

    def __init__(self, Dw, Ww: np.ndarray, kutta: _KuttaOwn):
        self.Dw, self.Ww, self.kutta = Dw, Ww, kutta

    def __matmul__(self, z):
        return self.Dw @ z + self.Ww @ self.kutta.K(z)

    def dense(self) -> np.ndarray:
        D = (self.Dw.dense() if hasattr(self.Dw, "dense") else np.array(self.Dw)).copy()
        np.add.at(D.T, self.kutta.port, self.Ww.T)
        np.subtract.at(D.T, self.kutta.stbd, self.Ww.T)
        return D


class LiftingSolution(FlowSolution):
    """A :class:`~solvers.squat.double_body.FlowSolution` in the canal frame
    plus the wake strengths ``wake_jump_m2_s`` (phi port - phi starboard
    per strip) and the drift; :meth:`ship_forces` turns the forces into the
    ship's axes."""

    def __init__(self, mesh, speed_m_s, phi, velocity, centers, wake_jump, drift_rad):
        super().__init__(mesh, speed_m_s, phi, velocity, centers)
        self.wake_jump_m2_s = wake_jump
        self.drift_rad = float(drift_rad)

    def trefftz_side_force_n(self, strip_height_m: np.ndarray, rho_kg_m3: float = RHO_SEA_WATER_KG_M3) -> float:
        """Side force of the wake's circulation, rho U sum_k dphi_k dz_k over
        the real (below z = 0) wake (Kutta-Joukowski / Trefftz plane; normal
        to the canal axis, N): a check of the pressure integral, which must
        carry the same lift."""
        return float(rho_kg_m3 * self.speed_m_s * self.wake_jump_m2_s @ strip_height_m)

    def ship_forces(self, rho_kg_m3: float = RHO_SEA_WATER_KG_M3) -> np.ndarray:
        """F1..F6 in the ship's axes (signs as :meth:`FlowSolution.forces`:
        F5 bow up, the others right-handed), about midship on the waterline."""
        f = self.forces(rho_kg_m3)
        Rt = rotation_z(-self.drift_rad)
        force = Rt @ f[:3]
        mom = Rt @ np.array([f[3], -f[4], f[5]])
        return np.array([force[0], force[1], force[2], mom[0], -mom[1], mom[2]])


class LiftingSolver:
    """Double-body Morino solver with a Kutta wake at a drift angle.

    ``mesh``: wetted hull, water frame, unrotated (x forward, centre plane
    y = 0). ``canal``: as :class:`DoubleBodySolver`. ``drift_deg``:
    positive bow to port, |drift| <= :data:`MAX_DRIFT_DEG`.
    ``wake_length_m``: default :data:`WAKE_LENGTH_LPP` times the hull's
    length. ``wake=False`` drops the wake (the double body at drift).
    The wrapped :class:`DoubleBodySolver` (``self.double_body``) is
    unchanged: at zero drift it is the one of the plain study."""

    def __init__(self, mesh: Mesh, canal=None, drift_deg: float = 0.0, wake_length_m: float | None = None,
                 wake: bool = True, hull_name: str | None = None):
        drift = require_finite("drift_deg", drift_deg)
        if abs(drift) > MAX_DRIFT_DEG:
            raise InputError("drift_deg", f"must be within +-{MAX_DRIFT_DEG:g} deg (the lifting "
                                          "potential model's range), "
                                          f"got {drift:g}")
        self.drift_rad = math.radians(drift)
        wet = check_wetted_mesh(mesh)
        self.hull_length_m = float(np.ptp(wet.vertices[:, 0]))
        self.wake_length_m = (WAKE_LENGTH_LPP * self.hull_length_m if wake_length_m is None
                              else require_positive_finite("wake_length_m", wake_length_m))
        if self.wake_length_m > MAX_WAKE_LENGTH_LPP * self.hull_length_m:
            raise InputError("wake_length_m", f"must be at most {MAX_WAKE_LENGTH_LPP:g} hull lengths")
        self.trailing_edge = (find_trailing_edge(wet, hull_name, BOSS_LENGTH_LPP * self.hull_length_m)
                              if wake else None)
        R = rotation_z(self.drift_rad)
        turned = wet if drift == 0.0 else Mesh(wet.vertices @ R.T, wet.faces, wet.name, dict(wet.meta))
        self.double_body = DoubleBodySolver(turned, canal)
        self.mesh = self.double_body.mesh
        self.timings_s = self.double_body.timings_s
        self._kutta = None
        self._mirror = _mirror_map(wet)  # panels keep their order when turned
        self._edge_gradient = None
        if wake:
            te = self.trailing_edge
            first = float(np.mean(self.mesh.sizes[np.concatenate([te.port, te.starboard])]))
            self.wake, self.wake_strip = wake_mesh(te, self.wake_length_m, 0.5 * first, self.drift_rad)
            self._wake_arrays = panel_arrays(self.wake)
            self._strip_sum = np.zeros((self.wake.n_panels, te.n_strips))  # panel -> its strip
            self._strip_sum[np.arange(self.wake.n_panels), self.wake_strip] = 1.0
        else:
            self.wake = None

    @property
    def n_panels(self) -> int:
        return self.double_body.n_panels

    @property
    def n_unknowns(self) -> int:
        return self.double_body.n_unknowns

    @property
    def n_wake_panels(self) -> int:
        return 0 if self.wake is None else self.wake.n_panels

    def gradient(self, phi: np.ndarray) -> np.ndarray:
        """Surface gradient (n, 3) of the hull potential ``phi``. With a
        port/starboard symmetric hull the symmetric part of phi (the double
        body's flow along the ship) takes the double body's least-squares
        gradient, so that the lifting flow at zero drift on a symmetric
        canal's centre line is the double body's to round-off; the
        antisymmetric part (cross-flow, circulation, bank asymmetry: the
        part that goes round the centre-plane edges and jumps across the
        wake) takes :class:`EdgeGradient`, with the wake's cut. Without the
        symmetry, :class:`EdgeGradient` for all of it."""
        if self._edge_gradient is None:
            te = self.trailing_edge
            cut = () if te is None else list(zip(te.port, te.starboard, strict=True))
            self._edge_gradient = EdgeGradient(self.mesh, cut)
        if self._mirror is None:
            return self._edge_gradient.apply(phi)
        sym = 0.5 * (phi + phi[self._mirror])
        return self.double_body.gradient().apply(sym) + self._edge_gradient.apply(phi - sym)

    def _wake_columns(self, maps: np.ndarray, part: int, offset_m: float, wall_near: bool) -> np.ndarray:
        """(n, m): dipole influence of every wake strip on the hull
        centroids for one share of the images (as the hull's own blocks)."""
        db = self.double_body
        fx = np.ascontiguousarray(db._arrays[2])
        n, nw = len(fx), len(self._wake_arrays[2])
        S = np.empty((n, nw))
        D = np.empty((n, nw))
        share = db.green_share(part, offset_m, wall_near)._replace(skip_far_images=True)
        maps = np.ascontiguousarray(maps, dtype=float).reshape(-1, 4)
        _assemble(fx, np.full(n, -1), panel_set(*self._wake_arrays), maps, False, db.far_ratio, share, S, D)
        return D @ self._strip_sum

    def kutta_block(self) -> _KuttaOwn:
        """The own block with the wake's offset-independent images, cached."""
        if self._kutta is None:
            db = self.double_body
            own = db.own_block()
            t = time.perf_counter()
            if not own.factorised:
                own.factorise()
                self.timings_s["lu"] = time.perf_counter() - t
            t = time.perf_counter()
            maps, _ = near_image_maps(db.canal.depth_m, db.canal.width_m, 0.0, db.unbounded)
            kind = db._gp[0]
            W0 = self._wake_columns(maps, 1 if kind in (GreenKind.DEPTH, GreenKind.CANAL) else 0, 0.0, True)
            te = self.trailing_edge
            self._kutta = _KuttaOwn(own, W0, te.port, te.starboard)
            self.timings_s["assemble_wake"] = time.perf_counter() - t
        return self._kutta

    def _wake_walls(self, offset_m: float) -> np.ndarray | None:
        db = self.double_body
        if not math.isfinite(db.canal.width_m):
            return None
        t = time.perf_counter()
        _, walls = near_image_maps(db.canal.depth_m, db.canal.width_m, offset_m, db.unbounded)
        near = db.walls_are_near(offset_m)
        out = self._wake_columns(walls if near else walls[:0], 2, offset_m, near)
        self.timings_s["assemble_wake_walls"] = self.timings_s.get("assemble_wake_walls", 0.0) + time.perf_counter() - t
        return out

    def solve(self, offset_m: float = 0.0, speed_m_s: float = 1.0) -> LiftingSolution:
        """Flow at ship speed U (m/s) along the canal at lateral ``offset_m``."""
        db = self.double_body
        U = float(speed_m_s)
        onset = np.array([-U, 0.0, 0.0])
        n = self.mesh.normals
        sigma = -(n @ onset)
        if self.wake is None:
            phi = db.solve_potential(sigma, offset_m)
            jump = np.zeros(0)
        else:
            kutta = self.kutta_block()
            wall = db.wall_matrices(offset_m)
            t = time.perf_counter()
            if wall is None:
                phi = kutta.solve(kutta.rhs(sigma))
            else:
                Sw, Dw = wall
                Ww = self._wake_walls(offset_m)
                t = time.perf_counter()
                phi = db._gmres(kutta, _WallsWithWake(Dw, Ww, kutta), kutta.rhs(sigma) + Sw @ sigma)
            self.timings_s["solve"] = self.timings_s.get("solve", 0.0) + time.perf_counter() - t
            jump = kutta.K(phi)
        g = self.gradient(phi)
        vt = onset - (n @ onset)[:, None] * n
        return LiftingSolution(self.mesh, U, phi, vt + g, db._arrays[2], jump, self.drift_rad)


def nondimensional(forces: np.ndarray, speed_m_s: float, lpp_m: float, draft_m: float,
                   rho_kg_m3: float = RHO_SEA_WATER_KG_M3) -> tuple[float, float]:
    """(Y', N') = (F2 / (0.5 rho U^2 L T), F6 / (0.5 rho U^2 L^2 T))."""
    q = 0.5 * rho_kg_m3 * speed_m_s**2 * lpp_m * draft_m
    return float(forces[1] / q), float(forces[5] / (q * lpp_m))


def check_drift(drift_deg, wake_length_lpp) -> tuple[float, float]:
    """Validated (drift_deg, wake_length_lpp)."""
    drift = require_finite("drift_deg", drift_deg)
    if abs(drift) > MAX_DRIFT_DEG:
        raise InputError("drift_deg", f"must be within +-{MAX_DRIFT_DEG:g} deg (the lifting potential model's range), "
                                      f"got {drift:g}")
    wl = require_positive_finite("wake_length_lpp", wake_length_lpp)
    if wl > MAX_WAKE_LENGTH_LPP:
        raise InputError("wake_length_lpp", f"must be at most {MAX_WAKE_LENGTH_LPP:g}, got {wl:g}")
    return drift, wl


def check_lifting_canal(canal, offsets, ship, drift_deg: float) -> None:
    """The lifting method's refusals of the canal before any panelling: a rectangular canal
    (:class:`~solvers.squat.canal.RectangularCanal`), and at every offset the drifted hull's
    half-width (L |sin b| + B cos b)/2 clear of the walls. InputError on ``canal`` or ``offsets_m[i]``."""
    if not isinstance(canal, RectangularCanal):
        raise InputError("canal", "the lifting method needs a rectangular canal (width_m, depth_m)")
    beta = math.radians(drift_deg)
    half_width = 0.5 * (ship.lpp_m * abs(math.sin(beta)) + ship.beam_m * math.cos(beta))
    for i, y in enumerate(offsets):
        if abs(y) + half_width >= 0.5 * canal.width_m:
            raise InputError(f"offsets_m[{i}]", f"at drift {drift_deg:g} deg the hull (half-width {half_width:.4g} m) "
                                                f"reaches the wall at {0.5 * canal.width_m:g} m")


def check_lifting_hull(v, mesh: str) -> TrailingEdge:
    """The trailing edge of vessel ``v``'s wetted hull panelled at ``mesh`` as the lifting study
    finds it (:func:`find_trailing_edge`), without solving: the study's refusal of a hull
    that has none, before any solve (tens of ms). InputError on ``vessel``."""
    wet = check_wetted_mesh(panel_wetted_hull(v.hull.mesh, v.draft_m, n_panels=MESH_DENSITIES[mesh]))
    return find_trailing_edge(wet, v.name, BOSS_LENGTH_LPP * float(np.ptp(wet.vertices[:, 0])))


def lifting_study(v, canal, offsets, ship, speed: float, speeds: list[float], drift_deg: float,
                  wake_length_lpp: float, required_ukc_m, mesh: str, progress, limits: tuple[float, float],
                  rho_kg_m3: float, g_m_s2: float) -> dict:
    """The method's part of a lifting study (inputs validated by
    :func:`solvers.squat.study.prepare` and :func:`check_drift`).

    Each result: as the double body's (F1_N..F6_Nm the potential part with
    the wake, in the ship's axes) plus ``drift_deg``, ``Y_prime`` and
    ``N_prime`` (Y/(0.5 rho U^2 L T), N/(0.5 rho U^2 L^2 T)),
    ``wake_jump_max_m2_s`` (the largest potential jump across the wake at
    1 m/s), the cross-flow drag (:mod:`solvers.squat.cross_flow`) apart as
    ``F2_cross_flow_N``, ``F6_cross_flow_Nm``, ``Y_prime_cross_flow``,
    ``N_prime_cross_flow``, and the sums ``F2_total_N``, ``F6_total_Nm``,
    ``Y_prime_total``, ``N_prime_total``; with ``speeds`` each result's
    ``at_speeds`` scaled by U^2 as the double body's
    (:func:`solvers.squat.speeds.at_speeds`)."""
    check_lifting_canal(canal, offsets, ship, drift_deg)
    critical, limit = limits
    if not speed < limit:
        raise InputError("speed_m_s", f"{speed:g} m/s is at or above {limit:.4g} m/s, "
                                      f"0.9 x the section's critical (Schijf) speed {critical:.4g} m/s")
    check_below_limit(speeds, critical, limit)
    t = time.perf_counter()
    wet = panel_wetted_hull(v.hull.mesh, v.draft_m, n_panels=MESH_DENSITIES[mesh])
    timings = {"panelling": time.perf_counter() - t}
    solver = LiftingSolver(wet, canal, drift_deg, wake_length_m=wake_length_lpp * ship.lpp_m, hull_name=v.name)
    y_cf, n_cf = cross_flow_forces(LateralProfile.of(wet), speed, drift_deg, canal.depth_m, rho_kg_m3)
    q = 0.5 * rho_kg_m3 * speed**2 * ship.lpp_m * ship.draft_m
    results = []
    for k, y in enumerate(offsets):
        sol = solver.solve(offset_m=y, speed_m_s=1.0)
        f = sol.ship_forces(rho_kg_m3)
        res = squat_from_forces(f, ship, canal.depth_m, y, speed, rho_kg_m3, g_m_s2, required_ukc_m, canal.depth_m,
                                speed_cap_m_s=limit)
        res.method = "lifting"
        res.critical_speed_m_s, res.speed_limit_m_s = critical, limit
        r = res.to_dict()
        r["drift_deg"] = drift_deg
        r["Y_prime"], r["N_prime"] = nondimensional(f, 1.0, ship.lpp_m, ship.draft_m, rho_kg_m3)
        r["wake_jump_max_m2_s"] = float(np.max(np.abs(sol.wake_jump_m2_s)))
        r["F2_cross_flow_N"], r["F6_cross_flow_Nm"] = y_cf, n_cf
        r["Y_prime_cross_flow"], r["N_prime_cross_flow"] = y_cf / q, n_cf / (q * ship.lpp_m)
        r["F2_total_N"], r["F6_total_Nm"] = r["F2_N"] + y_cf, r["F6_Nm"] + n_cf
        r["Y_prime_total"] = r["Y_prime"] + r["Y_prime_cross_flow"]
        r["N_prime_total"] = r["N_prime"] + r["N_prime_cross_flow"]
        if speeds:
            r["at_speeds"] = at_speeds(f, ship, canal.depth_m, y, speeds, rho_kg_m3, g_m_s2, canal.depth_m)
        results.append(r)
        if progress is not None:
            progress(k + 1, len(offsets))
    stats = {}
    for key, val in solver.timings_s.items():
        if key in ("gmres_iterations", "wall_rank"):
            stats[key] = int(val)
        else:
            timings[key] = float(val)
    return {
        "method": "lifting", "drift_deg": drift_deg,
        "method_description": "double-body Morino with a Kutta dipole wake from the stern, canal by image Green "
                              "function; cross-flow drag (Hoerner, shallow water by UFC 4-159-03) apart",
        "n_panels": int(solver.n_panels), "n_unknowns": int(solver.n_unknowns),
        "n_wake_panels": int(solver.n_wake_panels), "n_wake_strips": int(solver.trailing_edge.n_strips),
        "wake_length_m": solver.wake_length_m,
        "critical_speed_m_s": critical if math.isfinite(critical) else None,
        "speed_limit_m_s": limit if math.isfinite(limit) else None,
        "timings_s": timings, "solver_stats": stats, "results": results,
    }

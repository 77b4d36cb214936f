"""The engine's time loop compiled: derivative, RK4 steps, events and records in numba.

:func:`solvers.seakeeping.simulation.simulate` runs long-crested (and calm)
seas without an external load here; the Python derivative
(``simulation._Dynamics``) stays as the reference this module is tested
against (``tests/seakeeping/test_stepper.py``) and runs spread seas and
external loads.

What is the same as the Python path: every formula, the Froude-Krylov
kernel (:func:`~solvers.seakeeping.froude_krylov._fk_kernel_expansion`), the
deck-water kernel and the wave elevations at the openings and record points
(the same compiled functions, called with the same arguments), the RK4
combination and the order of the events and records.

What differs, in the order of floating-point operations only (so results
agree to round-off, about 1e-13 relative per derivative, not bit for bit):

* diffraction Re sum_i c_i e^{-i w_e,i t} summed component by component
  (a c + b s with c, s = cos, sin(w_e t)) instead of a complex exponential
  and a BLAS matrix-vector product, once per distinct instant (RK4's two
  mid-step stages share it; a step's t + dt is reused as the next step's t
  when the floats are equal);
* the recorded sea levels (at G's mean position and the deck at side) from
  the row-0 coefficients of the step's last stage, at t + dt of the step
  (equal to the record's t to round-off), when they cover the points;
* radiation states: only the non-zero diagonal blocks of the block-diagonal
  state matrix are multiplied (the Python path multiplies the full matrix,
  zeros included, in BLAS);
* the rotated inertia R I R^T and the spill level by explicit sums instead
  of numpy matrix products; the 6x6 mass matrix solved by numba's LAPACK
  (gesv) rather than numpy's.

Also computed once and reused, the same numbers: the Froude-Krylov column
phasors, row-0 coefficients and crest bounds of an instant and set of
columns (``froude_krylov.row_cache``: RK4's two mid-step stages, and a
step's last stage with the next step's first, share them).

Runs are deterministic bit for bit from one process to another (no
``fastmath``), like the Python path.
"""
from __future__ import annotations

import math
from typing import NamedTuple

import numpy as np
from numba import njit

from .froude_krylov import (
    FKHull,
    FKSea,
    FKWork,
    RowCache,
    _elevation_expansion,
    _elevation_from_row,
    _fk_kernel_expansion,
    row_cache,
)
from .water_on_deck import _deck_rate_and_loads, _place

STATUS_RUNNING, STATUS_CAPSIZED, STATUS_DIVERGED = 0, 1, 2
CAPSIZE_ROLL_RAD = math.pi / 2  # |roll| beyond which the run is a capsize (simulation re-exports it)


class SeaArrays(NamedTuple):
    """A long-crested (or calm) :class:`~solvers.seakeeping.froude_krylov.WaveField` as arrays."""

    amp: np.ndarray  # full (unramped) amplitudes (N,)
    k: np.ndarray
    omega_e: np.ndarray
    phase: np.ndarray
    cos_b: float
    sin_b: float
    step_re: np.ndarray
    step_im: np.ndarray
    decay: np.ndarray
    taylor: np.ndarray  # (N, L)
    h: float
    ramp_s: float
    dc_re: np.ndarray  # diffraction coefficients (N, 6) or (0, 6)
    dc_im: np.ndarray


class ShipArrays(NamedTuple):
    """A :class:`~solvers.seakeeping.simulation.SeakeepingModel` as arrays (see ``ship_arrays``)."""

    corners_body: np.ndarray
    is_tri: np.ndarray
    centre_body: np.ndarray  # (n, 3) panel centres, body frame
    radius: np.ndarray  # (n,) largest corner distance from the centre
    wet_table: np.ndarray  # (n, 28) body-frame integrals of the whole panels
    rho: float
    g: float
    weight_z: float
    mass_fixed: np.ndarray  # (6, 6) M_rb translational block + A_inf
    inertia: np.ndarray  # (3, 3) body inertia about G
    roll_b1: float
    roll_b2: float
    k_yaw: float
    c_yaw: float
    k_track: np.ndarray  # (2,)
    c_track: np.ndarray
    rest: np.ndarray  # (3,)
    rad_a: np.ndarray  # (n, n)
    rad_b: np.ndarray  # (n, 6)
    rad_c: np.ndarray  # (6, n)
    blk_start: np.ndarray  # (n_blocks + 1,) state offsets of the diagonal blocks
    blk_i: np.ndarray  # force dof of each block
    blk_j: np.ndarray  # velocity dof of each block
    has_deck: bool
    deck_centres: np.ndarray  # (n, 3)
    deck_area: np.ndarray  # (n, 3)
    open_body: np.ndarray  # (n_open, 3) bulwark-top segments first, then ports
    open_w: np.ndarray
    open_h: np.ndarray
    open_cd: np.ndarray
    open_nr: np.ndarray
    n_top: int  # bulwark-top openings of the first well (the only one of a one-well deck)
    deck_rho: float
    deck_g: float
    n_wells: int  # wells (0 without a deck); the state carries one volume per well (at least one)
    well_deck: np.ndarray  # (n_wells + 1,) offsets of each well's panels in deck_centres
    well_open: np.ndarray  # (n_wells + 1,) offsets of each well's openings in open_body
    well_n_top: np.ndarray  # (n_wells,) bulwark-top openings of each well (its first ones)
    has_side: bool
    side_body: np.ndarray  # (2, 3) deck at side midship, port and starboard
    failure_roll: float
    capsize_roll: float


class WorkArrays(NamedTuple):
    world: np.ndarray  # (n, 4, 3)
    buf: np.ndarray  # (n, 2, 10)
    wet_area: np.ndarray
    elevation: np.ndarray
    force: np.ndarray  # (3,)
    moment: np.ndarray
    cache_key: np.ndarray  # row-0 cache of the Froude-Krylov kernel (froude_krylov.row_cache)
    cache_er: np.ndarray
    cache_ei: np.ndarray
    cache_coef0: np.ndarray
    cache_crest: np.ndarray


def sea_arrays(waves, dc, ramp_s: float) -> SeaArrays:
    if dc is None:
        dc = np.zeros((0, 6), dtype=complex)
    c = np.ascontiguousarray
    return SeaArrays(c(waves.amp, dtype=float), c(waves.k, dtype=float), c(waves.omega_e, dtype=float),
                     c(waves.phase, dtype=float), float(waves.cos_b), float(waves.sin_b), c(waves.step_re),
                     c(waves.step_im), c(waves.decay), c(waves.taylor), float(waves.expansion_step_m), float(ramp_s),
                     c(dc.real, dtype=float), c(dc.imag, dtype=float))


def ship_arrays(model, mass_fixed, weight_z: float) -> ShipArrays:
    c = np.ascontiguousarray
    rad = model.radiation
    if rad is not None and rad.n_states:
        starts = [0]
        bi, bj = [], []
        for p in rad.pairs:
            starts.append(starts[-1] + p.model.order)
            bi.append(p.i)
            bj.append(p.j)
        rad_a, rad_b, rad_c = c(rad.a, dtype=float), c(rad.b, dtype=float), c(rad.c, dtype=float)
    else:
        starts, bi, bj = [0], [], []
        rad_a, rad_b, rad_c = np.zeros((0, 0)), np.zeros((0, 6)), np.zeros((6, 0))
    wells = model.wells
    if wells:
        d = wells[0]
        cat = np.concatenate
        deck = (True, c(cat([w._centers for w in wells]), dtype=float),
                c(cat([w._area_vec for w in wells]), dtype=float),
                c(cat([w._open_body for w in wells]), dtype=float), c(cat([w._open_w for w in wells]), dtype=float),
                c(cat([w._open_h for w in wells]), dtype=float), c(cat([w._open_cd for w in wells]), dtype=float),
                c(cat([w._open_nr for w in wells]), dtype=np.bool_), len(d.bulwark_top), float(d.rho_kg_m3),
                float(d.g_m_s2), len(wells),
                np.cumsum([0] + [len(w._centers) for w in wells]).astype(np.int64),
                np.cumsum([0] + [len(w._open_body) for w in wells]).astype(np.int64),
                np.array([len(w.bulwark_top) for w in wells], dtype=np.int64))
    else:
        z3 = np.zeros((0, 3))
        z1 = np.zeros(0)
        zi = np.zeros(1, dtype=np.int64)
        deck = (False, z3, z3, z3, z1, z1, z1, np.zeros(0, dtype=np.bool_), 0, 1.0, 1.0, 0, zi, zi,
                np.zeros(0, dtype=np.int64))
    side = model.deck_side_points_body_m
    hull = model.hull
    return ShipArrays(
        hull.corners_body, hull.is_triangle, hull.centre_body, hull.radius_m, hull.wet_table, float(hull.rho),
        float(hull.g), float(weight_z),
        c(mass_fixed, dtype=float), c(model.mass.inertia_kg_m2, dtype=float),
        float(model.roll_damping_linear_n_m_s), float(model.roll_damping_quadratic_n_m_s2),
        float(model._k_yaw), float(model._c_yaw), c(model._k_track, dtype=float), c(model._c_track, dtype=float),
        c(model.rest_position_m, dtype=float), rad_a, rad_b, rad_c, np.array(starts, dtype=np.int64),
        np.array(bi, dtype=np.int64), np.array(bj, dtype=np.int64), *deck,
        side is not None, c(side if side is not None else np.zeros((2, 3)), dtype=float),
        float(model.stability_failure_roll_rad), float(CAPSIZE_ROLL_RAD))


def work_arrays(model, waves) -> WorkArrays:
    """Work arrays of one run; a fresh row-0 cache (its key NaN)."""
    n = model.hull.corners_body.shape[0]
    span = float(np.max(np.linalg.norm(model.hull.centre_body, axis=1))) if n else 0.0
    return WorkArrays(np.empty((n, 4, 3)), np.empty((n, 2, 10)), np.zeros(n), np.zeros(n), np.zeros(3), np.zeros(3),
                      *row_cache(span, waves))


@njit(cache=True)
def _rotation(phi, theta, psi):
    """:func:`solvers.seakeeping.rigid_body.rotation_matrix`, compiled (same expressions)."""
    cf, sf = math.cos(phi), math.sin(phi)
    ct, st = math.cos(theta), math.sin(theta)
    cp, sp = math.cos(psi), math.sin(psi)
    r = np.empty((3, 3))
    r[0, 0] = cp * ct
    r[0, 1] = cp * st * sf - sp * cf
    r[0, 2] = cp * st * cf + sp * sf
    r[1, 0] = sp * ct
    r[1, 1] = sp * st * sf + cp * cf
    r[1, 2] = sp * st * cf - cp * sf
    r[2, 0] = -st
    r[2, 1] = ct * sf
    r[2, 2] = ct * cf
    return r


@njit(cache=True)
def _ramp(t, ramp_s):
    if ramp_s <= 0 or t >= ramp_s:
        return 1.0
    return 0.5 * (1.0 - math.cos(math.pi * t / ramp_s))


@njit(cache=True)
def _sea_level(x, y, t, amp, sea):
    """Incident elevation at points (x, y) for amplitudes ``amp`` (as ``WaveField.elevation``
    with no cached row)."""
    if amp.shape[0] == 0:
        return np.zeros(x.shape[0])
    return _elevation_expansion(x, y, t, amp, sea.k, sea.omega_e, sea.phase, sea.cos_b, sea.sin_b, sea.step_re,
                                sea.step_im, sea.decay, sea.taylor, sea.h)


@njit(cache=True)
def froude_krylov(t, pos, rot, amp, sea, ship, work):
    """Froude-Krylov and hydrostatic force and moment into ``work.force``, ``work.moment``
    (:func:`~solvers.seakeeping.froude_krylov._fk_kernel_expansion`); returns its (m0, row-0
    coefficients) for the sea level at the deck openings."""
    return _fk_kernel_expansion(
        FKHull(ship.corners_body, ship.is_tri, ship.centre_body, ship.radius, ship.wet_table, ship.rho, ship.g),
        rot, pos, t, amp,
        FKSea(sea.k, sea.omega_e, sea.phase, sea.cos_b, sea.sin_b, sea.step_re, sea.step_im, sea.decay, sea.taylor,
              sea.h),
        FKWork(work.force, work.moment, work.wet_area, work.elevation, work.world, work.buf),
        RowCache(work.cache_key, work.cache_er, work.cache_ei, work.cache_coef0, work.cache_crest))


@njit(cache=True)
def diffraction(t, r, sea, f):
    """Add the ramped diffraction force r Re sum_i c_i e^{-i w_e,i t} to ``f`` (6,)."""
    n_dc = sea.dc_re.shape[0]
    if n_dc == 0:
        return
    acc_d = np.zeros(6)
    for i in range(n_dc):
        ph = sea.omega_e[i] * t
        cw = math.cos(ph)
        sw = math.sin(ph)
        for d in range(6):
            acc_d[d] += sea.dc_re[i, d] * cw + sea.dc_im[i, d] * sw
    for d in range(6):
        f[d] += r * acc_d[d]


@njit(cache=True)
def radiation(y, ship, f, dz):
    """Memory force -C z added to ``f``, dz/dt = A z + B nu into ``dz``, block by block."""
    for b in range(ship.blk_i.shape[0]):
        lo = ship.blk_start[b]
        hi = ship.blk_start[b + 1]
        i_f = ship.blk_i[b]
        j_v = ship.blk_j[b]
        mem = 0.0
        for p in range(lo, hi):
            mem += ship.rad_c[i_f, p] * y[12 + p]
            s = 0.0
            for q in range(lo, hi):
                s += ship.rad_a[p, q] * y[12 + q]
            dz[p] = s + ship.rad_b[p, j_v] * y[6 + j_v]
        f[i_f] -= mem


@njit(cache=True)
def water_on_deck(t, y, vol, pos, rot, amp, m0, coef0, sea, ship, f, m_deck, dvols):
    """Add the deck water's load to ``f``, its vertical inertia into ``m_deck`` (6, 6), and
    each well's dV/dt into ``dvols`` (the first one also returned; ``vol`` the first well's
    volume, the others' from ``y``): the sea level at the openings
    from the row-0 coefficients ``coef0`` of the hull evaluation at the same instant when
    they cover the openings (as ``WaveField.elevation``), else afresh."""
    pts = _place(ship.open_body, pos, rot)
    x = np.ascontiguousarray(pts[:, 0])
    yy = np.ascontiguousarray(pts[:, 1])
    zeta = np.empty(x.shape[0])
    ok = False
    if coef0.shape[0] > 0:
        ok = _elevation_from_row(x, yy, sea.cos_b, sea.sin_b, sea.h, m0, coef0, zeta)
    if not ok:
        zeta = _sea_level(x, yy, t, amp, sea)
    nu = np.empty(6)
    for a in range(6):
        nu[a] = y[6 + a]
    fd = np.empty(6)
    oz = np.ascontiguousarray(pts[:, 2])
    if ship.n_wells == 1:
        dvol = _deck_rate_and_loads(vol, pos, rot, nu, ship.deck_centres, ship.deck_area,
                                    oz, zeta, ship.open_w, ship.open_h, ship.open_cd,
                                    ship.open_nr, ship.n_top, ship.deck_rho, ship.deck_g, fd, m_deck)
        for d in range(6):
            f[d] += fd[d]
        dvols[0] = dvol
        return dvol
    # several wells: each with its own panels, openings and level; loads and inertias add up
    n = y.shape[0]
    m_w = np.empty((6, 6))
    for a in range(6):
        for b in range(6):
            m_deck[a, b] = 0.0
    for w in range(ship.n_wells):
        p0, p1 = ship.well_deck[w], ship.well_deck[w + 1]
        o0, o1 = ship.well_open[w], ship.well_open[w + 1]
        v_w = max(y[n - ship.n_wells + w], 0.0)
        dvols[w] = _deck_rate_and_loads(v_w, pos, rot, nu, ship.deck_centres[p0:p1], ship.deck_area[p0:p1],
                                        oz[o0:o1], zeta[o0:o1], ship.open_w[o0:o1], ship.open_h[o0:o1],
                                        ship.open_cd[o0:o1], ship.open_nr[o0:o1], ship.well_n_top[w],
                                        ship.deck_rho, ship.deck_g, fd, m_w)
        for d in range(6):
            f[d] += fd[d]
        for a in range(6):
            for b in range(6):
                m_deck[a, b] += m_w[a, b]
    return dvols[0]


@njit(cache=True, inline='always')
def _rir(rot, inertia, a, b):
    """(R I R^T)[a, b] as numpy evaluates ``rot @ I @ rot.T``: (R I) first, then times R^T."""
    s = 0.0
    for q in range(3):
        ri = rot[a, 0] * inertia[0, q] + rot[a, 1] * inertia[1, q] + rot[a, 2] * inertia[2, q]
        s += ri * rot[b, q]
    return s


@njit(cache=True)
def derivative(t, y, sea, ship, work, out):
    """dy/dt into ``out`` and the acceleration nu' (6,) returned; the compiled
    ``simulation._Dynamics.derivative`` (same terms in the same order).

    y = [eta (6), nu (6), radiation states (n), deck water volume of each well (at least one)]."""
    f_diff = np.zeros(6)
    diffraction(t, _ramp(t, sea.ramp_s), sea, f_diff)
    return _derivative(t, y, f_diff, sea, ship, work, out)[0]


@njit(cache=True)
def _derivative(t, y, f_diff, sea, ship, work, out):
    """:func:`derivative` with the ramped diffraction force ``f_diff`` (6,) at t given (it
    depends on t only, so RK4's two mid-step stages share it); returns (acc, m0, row-0
    coefficients of the hull evaluation)."""
    n_rad = ship.rad_a.shape[0]
    vol = max(y[y.shape[0] - max(ship.n_wells, 1)], 0.0) if ship.has_deck else 0.0
    rot = _rotation(y[3], y[4], y[5])
    pos = np.empty(3)
    for a in range(3):
        pos[a] = y[a]
    r = _ramp(t, sea.ramp_s)
    amp = sea.amp * r
    m0, coef0 = froude_krylov(t, pos, rot, amp, sea, ship, work)
    f = np.empty(6)
    for a in range(3):
        f[a] = work.force[a]
        f[3 + a] = work.moment[a]
    f[2] += ship.weight_z
    for d in range(6):
        f[d] += f_diff[d]
    dz = np.zeros(n_rad)
    radiation(y, ship, f, dz)
    dvol = 0.0
    m_deck = np.empty((6, 6))
    dvols = np.zeros(max(ship.n_wells, 1))
    if ship.has_deck:
        dvol = water_on_deck(t, y, vol, pos, rot, amp, m0, coef0, sea, ship, f, m_deck, dvols)
    # viscous roll damping, course keeping
    f[3] -= ship.roll_b1 * y[9] + ship.roll_b2 * abs(y[9]) * y[9]
    f[5] -= ship.k_yaw * y[5] + ship.c_yaw * y[11]
    for a in range(2):
        f[a] -= ship.k_track[a] * (y[a] - ship.rest[a]) + ship.c_track[a] * y[6 + a]
    mass = ship.mass_fixed.copy()  # M_rb translational block + A_inf; the rotated inertia added here
    for a in range(3):
        for b in range(3):
            mass[3 + a, 3 + b] += _rir(rot, ship.inertia, a, b)
    if ship.has_deck:  # the deck water's vertical inertia (Buchner's rho a_v h, implicit)
        for a in range(6):
            for b in range(6):
                mass[a, b] += m_deck[a, b]
    acc = np.linalg.solve(mass, f)
    for a in range(6):
        out[a] = y[6 + a]
        out[6 + a] = acc[a]
    for p in range(n_rad):
        out[12 + p] = dz[p]
    if ship.n_wells > 1:
        for w in range(ship.n_wells):
            out[out.shape[0] - ship.n_wells + w] = dvols[w]
    else:
        out[out.shape[0] - 1] = dvol
    return acc, m0, coef0


@njit(cache=True)
def _spill(y, ship):
    """``simulation._spill``: the volume kept on deck (never negative, never above the spill level);
    of the one well, or of each well into ``y`` in place (the last well's returned)."""
    n = y.shape[0]
    if ship.n_wells <= 1:
        return _spill_well(y, y[n - 1], ship, 0, ship.deck_centres.shape[0], 0, ship.n_top)
    v = 0.0
    for w in range(ship.n_wells):
        o0 = ship.well_open[w]
        v = _spill_well(y, y[n - ship.n_wells + w], ship, ship.well_deck[w], ship.well_deck[w + 1], o0,
                        o0 + ship.well_n_top[w])
        y[n - ship.n_wells + w] = v
    return v


@njit(cache=True)
def _spill_well(y, vol, ship, p0, p1, o0, o1):
    vol = max(vol, 0.0)
    if vol == 0.0:
        return 0.0
    rot = _rotation(y[3], y[4], y[5])
    spill = np.inf
    for q in range(o0, o1):
        z = (y[2] + rot[2, 0] * ship.open_body[q, 0] + rot[2, 1] * ship.open_body[q, 1]
             + rot[2, 2] * ship.open_body[q, 2])
        spill = min(spill, z)
    cap = 0.0
    for j in range(p0, p1):
        cz = (y[2] + rot[2, 0] * ship.deck_centres[j, 0] + rot[2, 1] * ship.deck_centres[j, 1]
              + rot[2, 2] * ship.deck_centres[j, 2])
        az = (rot[2, 0] * ship.deck_area[j, 0] + rot[2, 1] * ship.deck_area[j, 1]
              + rot[2, 2] * ship.deck_area[j, 2])
        cap += abs(az) * max(spill - cz, 0.0)
    return min(vol, cap)


@njit(cache=True)
def _record_level(x, y, t, amp, sea, m0, coef0):
    """Sea level at record points: from the row-0 coefficients of the last stage (same
    instant) when they cover the points, else afresh."""
    if coef0.shape[0] > 0:
        out = np.empty(x.shape[0])
        if _elevation_from_row(x, y, sea.cos_b, sea.sin_b, sea.h, m0, coef0, out):
            return out
    return _sea_level(x, y, t, amp, sea)


@njit(cache=True)
def _record(k, t, y, sea, ship, has_sea, t_out, mot, zeta, vol, rel, m0, coef0, wvol):
    """One output sample at t; ``m0``, ``coef0``: row-0 coefficients of the last RK4 stage
    (at t + dt of the step, equal to this t to round-off) to reuse for the sea levels
    (``coef0`` with no rows: none to reuse)."""
    amp = sea.amp * _ramp(t, sea.ramp_s)  # the recorded sea is the ramped one the ship feels
    t_out[k] = t
    for a in range(6):
        mot[k, a] = y[a]
    for a in range(3):
        mot[k, a] -= ship.rest[a]
    if has_sea:
        zeta[k] = _record_level(np.array([ship.rest[0]]), np.array([0.0]), t, amp, sea, m0, coef0)[0]
    else:
        zeta[k] = 0.0
    n = y.shape[0]
    if ship.n_wells > 1:
        total = 0.0
        for w in range(ship.n_wells):
            wvol[k, w] = y[n - ship.n_wells + w]
            total += y[n - ship.n_wells + w]
        vol[k] = total
    else:
        vol[k] = y[n - 1] if ship.has_deck else 0.0
        wvol[k, 0] = vol[k]
    if ship.has_side:
        rot = _rotation(y[3], y[4], y[5])
        px = np.empty(2)
        py = np.empty(2)
        pz = np.empty(2)
        for j in range(2):
            px[j] = (ship.side_body[j, 0] * rot[0, 0] + ship.side_body[j, 1] * rot[0, 1]
                     + ship.side_body[j, 2] * rot[0, 2] + y[0])
            py[j] = (ship.side_body[j, 0] * rot[1, 0] + ship.side_body[j, 1] * rot[1, 1]
                     + ship.side_body[j, 2] * rot[1, 2] + y[1])
            pz[j] = (ship.side_body[j, 0] * rot[2, 0] + ship.side_body[j, 1] * rot[2, 1]
                     + ship.side_body[j, 2] * rot[2, 2] + y[2])
        if has_sea:
            s = _record_level(px, py, t, amp, sea, m0, coef0)
        else:
            s = np.zeros(2)
        for j in range(2):
            rel[k, j] = pz[j] - s[j]


@njit(cache=True)
def run_steps(y, first_step, last_step, dt, output_every, stop_at_capsize, has_sea, sea, ship, work,
              k_out, fail_t, cap_t, t_out, mot, zeta, vol, rel, wvol):
    """RK4 steps ``first_step``..``last_step`` (inclusive) from state ``y`` (updated in place,
), as the loop of ``simulate``: spill, finiteness, events, records.

    Returns (status, last step done, k_out, fail_t, cap_t); events not yet
    seen are NaN. Status 1: capsized and stopped; 2: the state is not finite."""
    n = y.shape[0]
    k1 = np.empty(n)
    k2 = np.empty(n)
    k3 = np.empty(n)
    k4 = np.empty(n)
    n_out = t_out.shape[0]
    step = first_step
    fd1 = np.zeros(6)
    fd2 = np.zeros(6)
    fd4 = np.zeros(6)
    t_fd4 = np.nan
    for step in range(first_step, last_step + 1):
        t = (step - 1) * dt
        # diffraction depends on t only: once per distinct instant (t + dt of a step is
        # reused as the next step's t when the two floats are equal)
        if t == t_fd4:
            fd1[:] = fd4
        else:
            fd1[:] = 0.0
            diffraction(t, _ramp(t, sea.ramp_s), sea, fd1)
        fd2[:] = 0.0
        diffraction(t + dt / 2, _ramp(t + dt / 2, sea.ramp_s), sea, fd2)
        fd4[:] = 0.0
        t_fd4 = t + dt
        diffraction(t_fd4, _ramp(t_fd4, sea.ramp_s), sea, fd4)
        _derivative(t, y, fd1, sea, ship, work, k1)
        _derivative(t + dt / 2, y + dt / 2 * k1, fd2, sea, ship, work, k2)
        _derivative(t + dt / 2, y + dt / 2 * k2, fd2, sea, ship, work, k3)
        _, m0, coef0 = _derivative(t_fd4, y + dt * k3, fd4, sea, ship, work, k4)
        y[:] = y + dt / 6 * (k1 + 2 * k2 + 2 * k3 + k4)
        t = step * dt
        if ship.has_deck:
            y[n - 1] = _spill(y, ship)
        finite = True
        for q in range(n):
            if not np.isfinite(y[q]):
                finite = False
        if not finite:
            return STATUS_DIVERGED, step, k_out, fail_t, cap_t
        roll = abs(y[3])
        if math.isnan(fail_t) and roll > ship.failure_roll:
            fail_t = t
        if math.isnan(cap_t) and roll > ship.capsize_roll:
            cap_t = t
        if step % output_every == 0 and k_out < n_out:
            _record(k_out, t, y, sea, ship, has_sea, t_out, mot, zeta, vol, rel, m0, coef0, wvol)
            k_out += 1
        if not math.isnan(cap_t) and stop_at_capsize:
            if step % output_every != 0 and k_out < n_out:
                _record(k_out, t, y, sea, ship, has_sea, t_out, mot, zeta, vol, rel, m0, coef0, wvol)
                k_out += 1
            return STATUS_CAPSIZED, step, k_out, fail_t, cap_t
    return STATUS_RUNNING, step, k_out, fail_t, cap_t

"""Wave-induced vertical motion of keel points at finite depth (linear, frequency domain).

Per water depth (one depth-to-draught ratio, shared by all legs): Capytaine's
added mass A(w), radiation damping B(w) and excitation (Froude-Krylov plus
diffraction) X(w, beta) on the wetted hull at that depth, zero speed, with a
lid against irregular frequencies; cached on disk keyed by the mesh and
every parameter (:func:`hydro_coefficients`). Then per leg

    [-w_e^2 (M + A(w_e)) - i w_e (B(w_e) + B_v) + C] xi = X(w, beta),
    w_e = |w - k(w, h) U cos(beta)|,

(the encounter-frequency approximation: zero-speed coefficients at the
encounter frequency, the excitation at the wave frequency), Capytaine's
e^{-i w t} convention, degrees of freedom about the centre of gravity.
M: mass rho V, radii of gyration (roll 0.40 B, pitch and yaw 0.25 Lpp by
default). C: hydrostatics of the same panels (A_w, S_f, I_L by the
centroid rule Capytaine integrates the pressure with) with the given GM for
roll (the centre of gravity at KB + BM - GM). B_v: linear viscous roll damping, a fraction of critical.
A keel point's vertical displacement is xi_3 + (y - y_G) xi_4 - (x - x_G) xi_5
(roll + to starboard, pitch + bow down). Its response spectrum
S_k(w, beta) = |H_k|^2 S(w) D(beta - beta_mean) gives

    m0 = sum |H_k|^2 S D dw dbeta,   m2 = sum w_e^2 |H_k|^2 S D dw dbeta

(moments in encounter frequency, what a keel point on the moving ship
experiences), on a fine frequency grid between the table's ends: wave energy
outside [omega_min, omega_max] is not counted (reported as
``energy_fraction``). A, B are clamped at the table's ends for encounter
frequencies outside it.
"""
from __future__ import annotations

import hashlib
import json
import math
import zipfile
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from ..constants import G_M_S2
from ..seakeeping.hydrodb import import_capytaine, publish_npz, to_capytaine_mesh
from ..waves import CosineSpreading, wavenumber_rad_m

HYDRO_CACHE_VERSION = 1
DOFS = ("Surge", "Sway", "Heave", "Roll", "Pitch", "Yaw")
#: Deep water is solved at this many draughts' depth (Capytaine's infinite-depth Green function otherwise).
DEEP = math.inf


@dataclass(frozen=True)
class RigidBody:
    """Mass and hydrostatic restoring (6 x 6, about the centre of gravity ``cog_m``, water frame)."""

    mass: np.ndarray
    stiffness: np.ndarray
    cog_m: np.ndarray
    displacement_m3: float
    waterplane_area_m2: float


def rigid_body(mesh, gm_m: float, rho_kg_m3: float, lpp_m: float, beam_m: float,
               roll_radius_m: float | None = None, pitch_radius_m: float | None = None,
               g_m_s2: float = G_M_S2) -> RigidBody:
    """Mass and restoring of the wetted panels (normals out of the body, open at z = 0)."""
    c, n, a = mesh.centers, mesh.normals, mesh.areas
    nz_a = n[:, 2] * a
    vol = float(np.sum(c[:, 2] * nz_a))
    z_b = float(np.sum(0.5 * c[:, 2] ** 2 * nz_a)) / vol
    x_b = float(np.sum(0.5 * c[:, 0] ** 2 * n[:, 0] * a)) / vol  # int x n_x dS = V (closed by the lid at z=0)
    # the waterplane by the panels' centroids: the rule Capytaine integrates the Froude-Krylov
    # pressure with, so that the discrete model keeps its long-wave limits (heave 1, pitch and
    # roll the wave slope); on a coarse mesh BM is that rule's (4 panels across a box: 6 % low)
    aw = float(-np.sum(nz_a))
    sf = float(-np.sum(c[:, 0] * nz_a))
    i_t = float(-np.sum(c[:, 1] ** 2 * nz_a))
    z_g = z_b + i_t / vol - gm_m
    x_g = x_b
    i_l = float(-np.sum((c[:, 0] - x_g) ** 2 * nz_a))
    m = rho_kg_m3 * vol
    kxx = 0.40 * beam_m if roll_radius_m is None else roll_radius_m
    kyy = 0.25 * lpp_m if pitch_radius_m is None else pitch_radius_m
    mass = np.diag([m, m, m, m * kxx**2, m * kyy**2, m * kyy**2])
    rg = rho_kg_m3 * g_m_s2
    k = np.zeros((6, 6))
    k[2, 2] = rg * aw
    k[2, 4] = k[4, 2] = -rg * (sf - x_g * aw)
    k[3, 3] = rg * vol * gm_m
    k[4, 4] = rg * i_l + rg * vol * (z_b - z_g)
    return RigidBody(mass, k, np.array([x_g, 0.0, z_g]), vol, aw)


def hydro_key(mesh, depth_m, omega_rad_s, headings_rad, cog_m, rho_kg_m3) -> str:
    h = hashlib.sha256()
    h.update(np.ascontiguousarray(mesh.vertices, dtype=np.float64).tobytes())
    h.update(np.ascontiguousarray(mesh.faces, dtype=np.int64).tobytes())
    params = {"depth": "inf" if math.isinf(depth_m) else float(depth_m),
              "omega": [float(x) for x in omega_rad_s], "headings": [float(x) for x in headings_rad],
              "cog": [float(x) for x in cog_m], "rho": float(rho_kg_m3), "g": G_M_S2,
              "version": HYDRO_CACHE_VERSION}
    h.update(json.dumps(params, sort_keys=True).encode())
    return h.hexdigest()


def _load(path: Path, key: str) -> dict | None:
    try:
        with np.load(path, allow_pickle=False) as d:
            if int(d["version"]) != HYDRO_CACHE_VERSION or str(d["key"]) != key:
                return None
            return {k: d[k] for k in ("omega_rad_s", "headings_rad", "added_mass", "damping", "excitation")}
    except FileNotFoundError:
        return None
    except (OSError, EOFError, ValueError, KeyError, zipfile.BadZipFile):
        return None


#: Solves done by this process (the cache test counts them).
SOLVE_COUNT = {"hydro": 0}


def hydro_coefficients(mesh, depth_m: float, omega_rad_s, headings_rad, cog_m, rho_kg_m3: float,
                       cache_dir=None, n_threads: int | None = None) -> dict:
    """Capytaine's A (nw, 6, 6), B (nw, 6, 6) and excitation (nw, nb, 6) complex
    (Froude-Krylov + diffraction, per unit wave amplitude) at ``depth_m`` (inf: deep),
    read from ``cache_dir`` (``transit-hydro-<key>.npz``) when solved before."""
    omega = np.asarray(omega_rad_s, dtype=float)
    heads = np.asarray(headings_rad, dtype=float)
    key = hydro_key(mesh, depth_m, omega, heads, cog_m, rho_kg_m3)
    path = None
    if cache_dir is not None:
        path = Path(cache_dir) / f"transit-hydro-{key[:32]}.npz"
        got = _load(path, key)
        if got is not None:
            return got
    out = _solve(mesh, depth_m, omega, heads, np.asarray(cog_m, float), rho_kg_m3, n_threads)
    SOLVE_COUNT["hydro"] += 1
    if path is not None:
        arrays = dict(out, key=np.array(key), version=np.array(HYDRO_CACHE_VERSION))
        publish_npz(path, arrays, lambda p: _load(p, key) is not None)
        out = _load(path, key) or out
    return out


def _solve(mesh, depth, omega, heads, cog, rho, n_threads) -> dict:
    import xarray as xr  # noqa: PLC0415 heavy (pandas); only a capytaine solve needs it

    cpt = import_capytaine()
    hull = to_capytaine_mesh(mesh)
    with np.errstate(invalid="ignore"):  # NaN (then 0: no lid offset) when no irregular frequency is below omega_max
        lid = hull.generate_lid(z=0.5 * hull.lowest_lid_position(omega_max=float(np.max(omega))))
    body = cpt.FloatingBody(mesh=hull, lid_mesh=lid, dofs=cpt.rigid_body_dofs(rotation_center=tuple(cog)),
                            center_of_mass=tuple(cog))
    solver = cpt.BEMSolver()
    threads = {} if n_threads is None else {"n_threads": n_threads}
    common = {"omega": omega, "water_depth": [depth], "rho": [rho], "g": [G_M_S2]}
    ds = solver.fill_dataset(xr.Dataset(coords={"radiating_dof": list(DOFS), "wave_direction": heads, **common}),
                             body, progress_bar=False, hydrostatics=False, **threads)
    sel = {k: ds[k].values[0] for k in ("water_depth", "rho", "g") if k in ds.added_mass.dims}
    am = ds.added_mass.sel(**sel).transpose("omega", "influenced_dof", "radiating_dof")
    bd = ds.radiation_damping.sel(**sel).transpose("omega", "influenced_dof", "radiating_dof")
    am = am.sel(influenced_dof=list(DOFS), radiating_dof=list(DOFS)).values
    bd = bd.sel(influenced_dof=list(DOFS), radiating_dof=list(DOFS)).values
    sel = {k: ds[k].values[0] for k in ("water_depth", "rho", "g") if k in ds.excitation_force.dims}
    ex = ds.excitation_force.sel(**sel).transpose("omega", "wave_direction", "influenced_dof")
    ex = ex.sel(influenced_dof=list(DOFS)).values
    # Capytaine skips a problem it cannot solve (its finite-depth Green function fails at small k h)
    # and leaves NaN: such frequencies are dropped from the table, never passed on
    good = (np.isfinite(am).all(axis=(1, 2)) & np.isfinite(bd).all(axis=(1, 2))
            & np.isfinite(ex.real).all(axis=(1, 2)) & np.isfinite(ex.imag).all(axis=(1, 2)))
    if np.count_nonzero(good) < 3:
        raise RuntimeError(f"Capytaine solved only {np.count_nonzero(good)} of {len(omega)} frequencies at "
                           f"{depth:g} m depth; see its log")
    return {"omega_rad_s": omega[good], "headings_rad": heads, "added_mass": np.ascontiguousarray(am[good]),
            "damping": np.ascontiguousarray(bd[good]), "excitation": np.ascontiguousarray(ex[good])}


def _interp_table(w_table, table, w):
    """Linear interpolation of table (nw, ...) at w (any shape), clamped at the ends."""
    wc = np.clip(w, w_table[0], w_table[-1])
    i = np.clip(np.searchsorted(w_table, wc) - 1, 0, len(w_table) - 2)
    f = (wc - w_table[i]) / (w_table[i + 1] - w_table[i])
    f = f.reshape(f.shape + (1,) * (table.ndim - 1))
    return table[i] * (1 - f) + table[i + 1] * f


def motion_rao(coeffs: dict, body: RigidBody, omega_rad_s, headings_rad, speed_m_s: float, depth_m: float,
               roll_damping_ratio: float = 0.0, g_m_s2: float = G_M_S2):
    """Complex motions xi (nw, nb, 6) per unit wave amplitude at wave frequencies
    ``omega_rad_s`` (inside the table) and the table's headings, with the encounter
    frequencies w_e (nw, nb)."""
    w = np.asarray(omega_rad_s, dtype=float)
    wt, heads = coeffs["omega_rad_s"], coeffs["headings_rad"]
    k = wavenumber_rad_m(w, depth_m, g_m_s2)
    we = np.abs(w[:, None] - (k * speed_m_s)[:, None] * np.cos(heads)[None, :])
    we = np.maximum(we, 1e-3)
    a = _interp_table(wt, coeffs["added_mass"], we)  # (nw, nb, 6, 6)
    b = _interp_table(wt, coeffs["damping"], we)
    ex = coeffs["excitation"]
    f = np.empty((len(w), len(heads), 6), dtype=complex)
    for j in range(len(heads)):
        f[:, j, :] = _interp_table(wt, ex[:, j, :].real, w) + 1j * _interp_table(wt, ex[:, j, :].imag, w)
    bv = np.zeros((6, 6))
    if roll_damping_ratio > 0:
        c44, m44 = body.stiffness[3, 3], body.mass[3, 3]
        wn = math.sqrt(c44 / m44)
        for _ in range(3):  # the roll natural frequency with its added inertia
            a44 = float(_interp_table(wt, coeffs["added_mass"][:, 3, 3], np.array(wn)))
            wn = math.sqrt(c44 / (m44 + a44))
        bv[3, 3] = 2.0 * roll_damping_ratio * math.sqrt(c44 * (m44 + a44))
    we4 = we[..., None, None]
    lhs = -we4**2 * (body.mass + a) - 1j * we4 * (b + bv) + body.stiffness
    xi = np.linalg.solve(lhs, f[..., None])[..., 0]
    return xi, we


def keel_transfer(xi: np.ndarray, points_xy_m: np.ndarray, cog_m: np.ndarray) -> np.ndarray:
    """Vertical displacement (+ up) of keel points (n, 2) per unit wave amplitude: (nw, nb, n)."""
    dx = points_xy_m[:, 0] - cog_m[0]
    dy = points_xy_m[:, 1] - cog_m[1]
    return xi[..., 2, None] + xi[..., 3, None] * dy - xi[..., 4, None] * dx


def heading_weights(headings_rad: np.ndarray, mean_rad: float, spreading_s: float | None) -> np.ndarray:
    """Weights (nb,) summing to 1 over the table's (uniform, full-circle) headings:
    cos-2s spreading about the mean, or for a long-crested sea the linear split
    between the two headings either side of the mean."""
    nb = len(headings_rad)
    step = 2 * math.pi / nb
    if spreading_s is None:
        u = (mean_rad % (2 * math.pi)) / step
        i0 = int(math.floor(u)) % nb
        f = u - math.floor(u)
        wts = np.zeros(nb)
        wts[i0] += 1 - f
        wts[(i0 + 1) % nb] += f
        return wts

    d = CosineSpreading(spreading_s).density_per_rad(headings_rad - mean_rad)
    if d.sum() <= 0:
        raise ValueError("spreading too narrow for the heading grid")
    return d / d.sum()


def response_moments(transfer: np.ndarray, omega_e: np.ndarray, omega_rad_s: np.ndarray, spectrum_m2_s: np.ndarray,
                     weights: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """(m0 (n,) m^2, m2 (n,) m^2/s^2) of the keel points' vertical motion (trapezoid in w)."""
    dw = np.diff(omega_rad_s)
    wq = np.zeros_like(omega_rad_s)
    wq[:-1] += 0.5 * dw
    wq[1:] += 0.5 * dw
    h2 = np.abs(transfer) ** 2  # (nw, nb, n)
    base = (spectrum_m2_s * wq)[:, None] * weights[None, :]  # (nw, nb)
    m0 = np.einsum("wb,wbn->n", base, h2)
    m2 = np.einsum("wb,wbn->n", base * omega_e**2, h2)
    return m0, m2

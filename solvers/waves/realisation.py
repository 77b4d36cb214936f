"""Random-phase realisation of an irregular sea and its linear kinematics.

Frames and signs
----------------
*Inertial (earth-fixed) frame* X, Y, Z: X along the ship's mean course (the
direction of the ship's velocity), Y to port, Z up from the still-water
plane; origin at the ship's mean position (midship on the waterline) at
t = 0. It coincides at t = 0 with the water frame of ``docs/conventions.md``.

*Frame moving with the ship's mean speed U* (the paper's system U):
x = X - U t, y = Y, z = Z. Methods take ``frame_speed_m_s=U`` and then read
``x_m`` as this moving coordinate.

*Heading* beta [rad] is the angle from the ship's velocity (+X) to the wave
propagation direction, counter-clockwise seen from above (towards +Y, port):
the wave vector is k (cos beta, sin beta). beta = 0 following seas (waves
travel the same way as the ship), pi head seas, pi/2 beam seas travelling
from starboard to port. This is Capytaine's ``wave_direction``.

Elevation and potential (linear, component i, theta_i its phase)::

    zeta = sum_i a_i cos(theta_i),
    theta_i = omega_i t - k_i (X cos b_i + Y sin b_i) + phi_i
            = omega_e,i t - k_i (x cos b_i + y sin b_i) + phi_i   (moving frame)
    omega_e,i = omega_i - k_i U cos b_i       (encounter frequency)

In Capytaine's e^{-i omega t} convention component i has complex amplitude
a_i e^{-i phi_i} at the origin at t = 0.

Kinematics (finite depth h; deep water is the limit with every cosh/sinh
ratio replaced by e^{kz})::

    p_dyn = rho g sum a Zc cos(theta),                 Zc = cosh k(z+h) / cosh kh
    u_h   = sum (g a k / omega) Zc cos(theta) (cos b, sin b)
    w     = -sum (g a k / omega) Zs sin(theta),        Zs = sinh k(z+h) / cosh kh
    du_h/dt = -sum g a k Zc sin(theta) (cos b, sin b),  dw/dt = -sum g a k Zs cos(theta)

The total pressure is p = -rho g z + p_dyn (Pa, gauge; the paper's
p = -rho g z + rho g zeta e^{kz}). Velocities are earth-fixed fluid
velocities (add -U along x for the velocity relative to the moving frame);
accelerations are the local derivative d/dt at a fixed earth point, equal to
the particle acceleration to first order.

Stretching above the mean level (``stretching=``), z > 0 only unless noted:

* ``"linear"`` (default) - linear (first-order Taylor) extrapolation from
  z = 0: Zc -> 1 + k tanh(kh) z, Zs -> tanh(kh) + k z. Identical to linear
  theory below z = 0, so consistent with the linear diffraction/radiation
  computed at the mean position; p vanishes at the surface to first order.
* ``"vertical"`` - constant extrapolation: the z = 0 value is used for z > 0,
  so p = rho g (zeta - z) above the mean level (hydrostatic from the crest).
* ``"wheeler"`` - Wheeler (1970): the formulae are evaluated at
  z' = h (z - zeta) / (h + zeta) (deep water z' = z - zeta) for every z,
  zeta the local total elevation; p = 0 exactly at the surface, but the
  whole column is stretched (second-order change below z = 0 as well).
* ``"none"`` - the formulae at the true z, i.e. exponential extrapolation
  e^{kz} above z = 0: over-predicts short components in crests; kept for
  comparison only.

Points above the local surface get values anyway (the caller decides what is
wetted); points below the sea bed (z < -h) are rejected.

Components: the band [omega_min, omega_max] is split into N equal bands, each
component at a random frequency inside its band (``"band_centre"`` for comparison
only: that record repeats), with the band's energy, a random phase and (spread) a
random direction; the discarded tails' energy is redistributed so sum a^2/2 = m0.
N defaults to :data:`DEFAULT_COMPONENTS` (200). Why 200, repetition and what
fewer components cost: docs/derivations/wave-components.md.
"""
from __future__ import annotations

import math
from typing import NamedTuple

import numpy as np

from solvers.constants import G_M_S2, RHO_SEA_WATER_KG_M3
from solvers.errors import InputError, LimitError, require_finite, require_positive_finite

from .dispersion import check_depth_m, group_speed_m_s, wavenumber_rad_m
from .spectra import WaveSpectrum
from .spreading import CosineSpreading

MAX_COMPONENTS = 200_000
"""Upper bound on the number of harmonic components of one realisation."""
DEFAULT_COMPONENTS = 200
"""Default N of a random-in-band realisation (why: docs/derivations/wave-components.md)."""
MIN_COMPONENTS = 16
"""Fewest components :func:`realise` accepts (fewer do not make an irregular sea)."""
FREQUENCY_SAMPLINGS = ("random_in_band", "band_centre")

STRETCHINGS = ("linear", "vertical", "wheeler", "none")
_CHUNK_ELEMENTS = 1 << 21  # points x components per evaluation chunk (~16 MB per float array)
_GL_NODES, _GL_WEIGHTS = np.polynomial.legendre.leggauss(8)


class Kinematics(NamedTuple):
    """Incident-wave quantities at the requested points (arrays of the broadcast shape).

    ``elevation_m`` zeta at (x, y, t); ``dynamic_pressure_pa`` p_dyn;
    ``pressure_pa`` -rho g z + p_dyn; ``velocity_m_s`` (..., 3) earth-fixed
    fluid velocity (X, Y, Z components); ``acceleration_m_s2`` (..., 3).
    """

    elevation_m: np.ndarray
    dynamic_pressure_pa: np.ndarray
    pressure_pa: np.ndarray
    velocity_m_s: np.ndarray
    acceleration_m_s2: np.ndarray


def _rng(seed) -> np.random.Generator:
    if isinstance(seed, np.random.Generator):
        return seed
    if isinstance(seed, (bool, float)) or seed is None:
        raise InputError("seed", "must be an int, a numpy SeedSequence or Generator (None is not reproducible)")
    try:
        return np.random.default_rng(seed)
    except (TypeError, ValueError) as exc:
        raise InputError("seed", f"not usable as a numpy seed: {exc}") from None


class WaveRealisation:
    """A fixed sum of harmonic wave components (see the module docstring).

    Arrays (length N): ``amplitude_m`` a_i, ``omega_rad_s`` omega_i (absolute),
    ``direction_rad`` b_i (propagation direction from +X, towards +Y),
    ``phase_rad`` phi_i; ``depth_m`` water depth (inf = deep);
    ``band_width_rad_s`` the band width d omega (None if not built on bands);
    ``band_energy_m2`` the expected a_i^2/2 (differs from a_i^2/2 when
    ``random_amplitudes``, i.e. Rayleigh-distributed amplitudes);
    ``frequency_sampling`` how the frequencies sit in their bands
    ("random_in_band", "band_centre", or None: not known, e.g. components
    given by hand, taken as possibly band-centred).
    """

    def __init__(self, amplitude_m, omega_rad_s, direction_rad, phase_rad, *, depth_m: float = math.inf,
                 g_m_s2: float = G_M_S2, band_width_rad_s: float | None = None, spectrum: WaveSpectrum | None = None,
                 band_energy_m2=None, random_amplitudes: bool = False, frequency_sampling: str | None = None):
        a = np.asarray(amplitude_m, dtype=float).ravel()
        w = np.asarray(omega_rad_s, dtype=float).ravel()
        b = np.broadcast_to(np.asarray(direction_rad, dtype=float), a.shape).ravel().copy()
        p = np.asarray(phase_rad, dtype=float).ravel()
        if a.size == 0:
            raise InputError("amplitude_m", "must not be empty")
        if not (a.shape == w.shape == p.shape):
            raise InputError("omega_rad_s", "amplitude, omega and phase arrays must have the same length")
        if a.size > MAX_COMPONENTS:
            raise LimitError("n_components", f"must be <= {MAX_COMPONENTS}")
        for name, arr in (("amplitude_m", a), ("omega_rad_s", w), ("direction_rad", b), ("phase_rad", p)):
            if not np.all(np.isfinite(arr)):
                raise InputError(name, "must be finite")
        if np.any(a < 0):
            raise InputError("amplitude_m", "must be >= 0")
        if np.any(w <= 0):
            raise InputError("omega_rad_s", "must be > 0")
        self.depth_m = check_depth_m(depth_m)
        self.g_m_s2 = require_positive_finite("g_m_s2", g_m_s2)
        self.amplitude_m = a
        self.omega_rad_s = w
        self.direction_rad = b
        self.phase_rad = p
        self.wavenumber_rad_m = wavenumber_rad_m(w, self.depth_m, self.g_m_s2)
        self.band_width_rad_s = band_width_rad_s
        if frequency_sampling is not None and frequency_sampling not in FREQUENCY_SAMPLINGS:
            raise InputError("frequency_sampling", f"must be one of {FREQUENCY_SAMPLINGS} or None")
        self.frequency_sampling = frequency_sampling
        self.spectrum = spectrum
        self.random_amplitudes = bool(random_amplitudes)
        self.band_energy_m2 = (0.5 * a ** 2 if band_energy_m2 is None
                               else np.asarray(band_energy_m2, dtype=float).ravel())
        if self.band_energy_m2.shape != a.shape:
            raise InputError("band_energy_m2", "must have one value per component")
        for arr in (a, w, b, p, self.wavenumber_rad_m):
            arr.setflags(write=False)
        self._kx = self.wavenumber_rad_m * np.cos(b)
        self._ky = self.wavenumber_rad_m * np.sin(b)
        kh = self.wavenumber_rad_m * self.depth_m
        self._tanh_kh = np.ones_like(w) if math.isinf(self.depth_m) else np.tanh(kh)

    # ------------------------------------------------------------------ summary
    @property
    def n_components(self) -> int:
        return int(self.amplitude_m.size)

    @property
    def variance_m2(self) -> float:
        """sum a_i^2 / 2 [m^2], the realisation's m0."""
        return float(0.5 * np.sum(self.amplitude_m ** 2))

    @property
    def hs_m(self) -> float:
        """4 sqrt(m0) of the realisation [m]."""
        return 4.0 * math.sqrt(self.variance_m2)

    def moment(self, order: int, frame_speed_m_s: float = 0.0) -> float:
        """Discrete moment sum (a^2/2) |omega_e|^n [m^2 (rad/s)^n] (omega_e = omega at U = 0)."""
        we = np.abs(self.encounter_frequency_rad_s(frame_speed_m_s))
        return float(0.5 * np.sum(self.amplitude_m ** 2 * we ** int(order)))

    @property
    def tz_s(self) -> float:
        """Mean zero up-crossing period 2 pi sqrt(m0/m2) of the realisation at a fixed point [s]."""
        return 2.0 * math.pi * math.sqrt(self.variance_m2 / self.moment(2))

    @property
    def band_period_s(self) -> float:
        """2 pi / d omega [s]: the period of a band-centred record on these bands (inf if not banded).

        Also the record length beyond which the line spectrum no longer
        resolves the record's spectral detail (c = 2 pi / (d omega T) < 1)."""
        if not self.band_width_rad_s:
            return math.inf
        return 2.0 * math.pi / self.band_width_rad_s

    @property
    def repetition_period_s(self) -> float:
        """Period [s] after which the record repeats (its envelope): 2 pi / d omega when
        band-centred (or of unknown sampling), inf with random frequencies in the bands."""
        if self.frequency_sampling == "random_in_band":
            return math.inf
        return self.band_period_s

    def band_period_in_frame_s(self, frame_speed_m_s: float) -> float:
        """2 pi / max(d omega_e) [s]: the band period as seen in a frame moving at U along +X.

        d omega_e = d omega |1 - U cos b / c_g(omega)| per component; in head
        seas the encounter bands are wider than d omega."""
        u = require_finite("frame_speed_m_s", frame_speed_m_s)
        if not self.band_width_rad_s:
            return math.inf
        cg = group_speed_m_s(self.omega_rad_s, self.depth_m, self.g_m_s2)
        factor = float(np.max(np.abs(1.0 - u * np.cos(self.direction_rad) / cg)))
        return math.inf if factor == 0 else 2.0 * math.pi / (self.band_width_rad_s * factor)

    def repetition_period_in_frame_s(self, frame_speed_m_s: float) -> float:
        """:attr:`repetition_period_s` in a frame moving at U along +X [s]: inf with random
        frequencies in the bands, else :meth:`band_period_in_frame_s` (a band-centred record
        used in the ship frame needs more components, ``realise(frame_speed_m_s=U)``)."""
        u = require_finite("frame_speed_m_s", frame_speed_m_s)
        if self.frequency_sampling == "random_in_band":
            return math.inf
        return self.band_period_in_frame_s(u)

    def m0_estimate_std_m2(self, duration_s: float) -> float:
        """Std [m^2] of m0_hat = (1/T) int_0^T zeta^2 dt over the ensemble of random phases.

        Exact for this set of frequencies and band energies E_i = a_i^2/2::

            Var = sum_{i<j} 2 E_i E_j [sinc^2((w_i - w_j) T/2) + sinc^2((w_i + w_j) T/2)]
                  + sum_i (E_i^2 / 2) sinc^2(w_i T)   (+ sum_i E_i^2 for Rayleigh amplitudes)

        with sinc x = sin(x)/x and E_i the expected band energies (the ensemble
        is then over phases and amplitudes). With deterministic amplitudes and
        d omega ~ 2 pi / T this is only ~35 % of the Gaussian-process value
        (2 pi / T) int S^2 (:func:`solvers.waves.sampling.m0_estimate_std_m2`):
        such records are more regular than a Gaussian sea; Rayleigh amplitudes
        (``realise(..., amplitudes="rayleigh")``) restore the Gaussian value.
        O(N^2) work, N <= 20000.
        """
        t = require_positive_finite("duration_s", duration_s)
        n = self.n_components
        if n > 20_000:
            raise LimitError("n_components", "m0_estimate_std_m2 needs N <= 20000")
        e = self.band_energy_m2
        w = self.omega_rad_s
        var = 0.0
        step = max(1, _CHUNK_ELEMENTS // n)
        for s in range(0, n, step):
            sl = slice(s, s + step)
            d = np.subtract.outer(w[sl], w)
            p = np.add.outer(w[sl], w)
            m = np.sinc(d * t / (2 * math.pi)) ** 2 + np.sinc(p * t / (2 * math.pi)) ** 2
            idx = np.arange(s, min(s + step, n))
            m[np.arange(idx.size), idx] = 0.0
            var += float(e[sl] @ m @ e)  # = sum_{i != j} E_i E_j (...) = 2 sum_{i<j}
        var += float(np.sum(0.5 * e ** 2 * np.sinc(w * t / math.pi) ** 2))
        if self.random_amplitudes:
            var += float(np.sum(e ** 2))
        return math.sqrt(var)

    def encounter_frequency_rad_s(self, speed_m_s: float) -> np.ndarray:
        """omega_e,i = omega_i - k_i U cos b_i [rad/s] for a frame moving at U along +X."""
        u = require_finite("frame_speed_m_s", speed_m_s)
        return self.omega_rad_s - self._kx * u

    def autocorrelation_m2(self, lag_s, frame_speed_m_s: float = 0.0) -> np.ndarray:
        """R(tau) = sum (a^2/2) cos(omega_e tau) [m^2] of the record at a fixed point of the frame."""
        tau = np.asarray(lag_s, dtype=float)
        we = self.encounter_frequency_rad_s(frame_speed_m_s)
        half_a2 = 0.5 * self.amplitude_m ** 2
        flat = tau.ravel()
        out = np.empty(flat.size)
        step = max(1, _CHUNK_ELEMENTS // self.n_components)
        for s in range(0, flat.size, step):
            out[s:s + step] = np.cos(np.outer(flat[s:s + step], we)) @ half_a2
        return out.reshape(tau.shape)

    # ------------------------------------------------------------------ evaluation
    def _phase(self, x, y, t, u):
        # theta = omega t - kx (x + U t) - ky y + phi, shapes (P, N)
        return (np.outer(t, self.omega_rad_s - self._kx * u) - np.outer(x, self._kx)
                - np.outer(y, self._ky) + self.phase_rad)

    def elevation_m(self, x_m, y_m, t_s, frame_speed_m_s: float = 0.0) -> np.ndarray:
        """Surface elevation zeta [m] at points (x, y) [m] and times t [s] (broadcast together)."""
        u = require_finite("frame_speed_m_s", frame_speed_m_s)
        x, y, _, t, shape = _broadcast_points(x_m, y_m, 0.0, t_s)
        out = np.empty(x.size)
        step = max(1, _CHUNK_ELEMENTS // self.n_components)
        for s in range(0, x.size, step):
            sl = slice(s, s + step)
            out[sl] = np.cos(self._phase(x[sl], y[sl], t[sl], u)) @ self.amplitude_m
        return out.reshape(shape)

    def elevation_series_m(self, x_m: float, y_m: float, t0_s: float, dt_s: float, n_samples: int,
                           frame_speed_m_s: float = 0.0) -> np.ndarray:
        """zeta at one point of the frame at t = t0 + j dt, j = 0..n_samples-1 [m].

        Same values as :meth:`elevation_m` but O(N n) multiply-adds in BLAS
        instead of O(N n) cosines: times are split into blocks of L samples
        and zeta[b, j] = Re sum_i C[b, i] E[i, j] with C = a e^{i(theta at
        block start)}, E = e^{i omega_e j dt}.
        """
        x = require_finite("x_m", x_m)
        y = require_finite("y_m", y_m)
        t0 = require_finite("t0_s", t0_s)
        dt = require_positive_finite("dt_s", dt_s)
        u = require_finite("frame_speed_m_s", frame_speed_m_s)
        n = int(n_samples)
        if n != n_samples or n < 1:
            raise InputError("n_samples", "must be a positive integer")
        if n > 50_000_000:
            raise LimitError("n_samples", "must be <= 5e7")
        we = self.omega_rad_s - self._kx * u
        psi = self.phase_rad - self._kx * x - self._ky * y + we * t0
        block = max(16, int(math.sqrt(n)))
        n_blocks = -(-n // block)
        out = np.zeros(n_blocks * block)
        starts = np.arange(n_blocks) * (block * dt)
        lag = np.arange(block) * dt
        comp_chunk = max(1, _CHUNK_ELEMENTS // max(block, n_blocks))
        for s in range(0, self.n_components, comp_chunk):
            sl = slice(s, s + comp_chunk)
            c = self.amplitude_m[sl] * np.exp(1j * (psi[sl] + np.outer(starts, we[sl])))  # (B, n)
            e = np.exp(1j * np.outer(we[sl], lag))  # (n, L)
            out += (c @ e).real.ravel()
        return out[:n]

    def pressure_pa(self, x_m, y_m, z_m, t_s, frame_speed_m_s: float = 0.0, stretching: str = "linear",
                    rho_kg_m3: float = RHO_SEA_WATER_KG_M3) -> np.ndarray:
        """Total incident-wave pressure -rho g z + p_dyn [Pa] only (the Froude-Krylov integrand).

        Same arguments and values as :meth:`kinematics` ``.pressure_pa``, at
        about a third of its cost.
        """
        u = require_finite("frame_speed_m_s", frame_speed_m_s)
        rho = require_positive_finite("rho_kg_m3", rho_kg_m3)
        if stretching not in STRETCHINGS:
            raise InputError("stretching", f"must be one of {STRETCHINGS}")
        x, y, z, t, shape = _broadcast_points(x_m, y_m, z_m, t_s)
        self._check_above_bed(z)
        g, a, k = self.g_m_s2, self.amplitude_m, self.wavenumber_rad_m
        pd = np.empty(x.size)
        step = max(1, _CHUNK_ELEMENTS // (4 * self.n_components))
        for s in range(0, x.size, step):
            sl = slice(s, s + step)
            cos_t = np.cos(self._phase(x[sl], y[sl], t[sl], u))
            zeta = cos_t @ a if stretching == "wheeler" else None
            zc, _ = _depth_factors(z[sl], zeta, k, self._tanh_kh, self.depth_m, stretching, need_zs=False)
            pd[s:s + step] = (zc * cos_t) @ a
        return (rho * g * (pd - z)).reshape(shape)

    def _check_above_bed(self, z):
        h = self.depth_m
        if math.isfinite(h) and np.any(z < -h * (1.0 + 1e-12)):
            raise InputError("z_m", f"must be >= -depth_m = {-h:g} (below the sea bed)")

    def kinematics(self, x_m, y_m, z_m, t_s, frame_speed_m_s: float = 0.0, stretching: str = "linear",
                   rho_kg_m3: float = RHO_SEA_WATER_KG_M3) -> Kinematics:
        """Incident-wave elevation, pressure, velocity and acceleration at (x, y, z, t).

        Coordinates [m] in the inertial frame (or the moving frame when
        ``frame_speed_m_s`` U != 0), z up from still water; times [s].
        Inputs broadcast together. See the module docstring for formulae
        and the ``stretching`` options.
        """
        u = require_finite("frame_speed_m_s", frame_speed_m_s)
        rho = require_positive_finite("rho_kg_m3", rho_kg_m3)
        if stretching not in STRETCHINGS:
            raise InputError("stretching", f"must be one of {STRETCHINGS}")
        x, y, z, t, shape = _broadcast_points(x_m, y_m, z_m, t_s)
        h = self.depth_m
        self._check_above_bed(z)
        g = self.g_m_s2
        a, k, w = self.amplitude_m, self.wavenumber_rad_m, self.omega_rad_s
        th = self._tanh_kh
        ca, sb = np.cos(self.direction_rad), np.sin(self.direction_rad)
        vel_coef = g * a * k / w  # (g a k / omega) [m/s]
        acc_coef = g * a * k  # [m/s^2]
        P = x.size
        zeta = np.empty(P)
        pd = np.empty(P)
        vel = np.empty((P, 3))
        acc = np.empty((P, 3))
        step = max(1, _CHUNK_ELEMENTS // (4 * self.n_components))  # ~10 (P, N) temporaries per chunk
        for s in range(0, P, step):
            sl = slice(s, s + step)
            theta = self._phase(x[sl], y[sl], t[sl], u)
            cos_t, sin_t = np.cos(theta), np.sin(theta)
            zeta[sl] = cos_t @ a
            zc, zs = _depth_factors(z[sl], zeta[sl], k, th, h, stretching)
            pd[sl] = rho * g * ((zc * cos_t) @ a)
            vel[sl, 0] = (zc * cos_t) @ (vel_coef * ca)
            vel[sl, 1] = (zc * cos_t) @ (vel_coef * sb)
            vel[sl, 2] = -((zs * sin_t) @ vel_coef)
            acc[sl, 0] = -((zc * sin_t) @ (acc_coef * ca))
            acc[sl, 1] = -((zc * sin_t) @ (acc_coef * sb))
            acc[sl, 2] = -((zs * cos_t) @ acc_coef)
        p_tot = -rho * g * z + pd
        return Kinematics(zeta.reshape(shape), pd.reshape(shape), p_tot.reshape(shape),
                          vel.reshape(shape + (3,)), acc.reshape(shape + (3,)))


def record_maximum_m(realisation: WaveRealisation, duration_s: float, x_m: float = 0.0, y_m: float = 0.0,
                     frame_speed_m_s: float = 0.0) -> float:
    """Maximum of zeta [m] at one point of the frame over t in [0, duration_s].

    Coarse samples at 8 per shortest component period (encounter periods
    when the frame moves), then the 5 highest samples are refined on a
    41-point grid over +- one coarse step: the crest is then resolved to
    1/160 of the shortest period (relative error < 1e-3 of the crest).
    """
    dur = require_positive_finite("duration_s", duration_s)
    we = np.abs(realisation.encounter_frequency_rad_s(frame_speed_m_s))
    dt = 2.0 * math.pi / float(we.max()) / 8.0
    n = max(2, int(dur / dt) + 1)
    z = realisation.elevation_series_m(x_m, y_m, 0.0, dt, n, frame_speed_m_s)
    best = float(z.max())
    for j in np.argsort(z)[-5:]:
        t = np.linspace(max(0.0, (j - 1) * dt), min(dur, (j + 1) * dt), 41)
        best = max(best, float(realisation.elevation_m(x_m, y_m, t, frame_speed_m_s).max()))
    return best


def _broadcast_points(x_m, y_m, z_m, t_s):
    arrs = []
    for name, v in (("x_m", x_m), ("y_m", y_m), ("z_m", z_m), ("t_s", t_s)):
        arr = np.asarray(v, dtype=float)
        if not np.all(np.isfinite(arr)):
            raise InputError(name, "must be finite")
        arrs.append(arr)
    try:
        b = np.broadcast_arrays(*arrs)
    except ValueError:
        raise InputError("x_m", "x, y, z and t must broadcast to a common shape") from None
    shape = b[0].shape
    return tuple(np.ascontiguousarray(v).ravel() for v in b) + (shape,)


def _depth_factors(z, zeta, k, tanh_kh, h, stretching, need_zs=True):
    """Zc, Zs factors (P, N) for the points z (P,) with the chosen stretching (Zs None if not needed)."""
    if stretching == "wheeler":
        ze = (z - zeta) if math.isinf(h) else h * (z - zeta) / (h + zeta)
    elif stretching == "none":
        ze = z
    else:  # "vertical" and "linear" use the z = 0 values above the mean level (linear then adds the slope)
        ze = np.minimum(z, 0.0)
    kz = np.outer(ze, k)
    if math.isinf(h):
        zc = np.exp(np.minimum(kz, 700.0))
        zs = zc.copy() if need_zs else None
    else:
        e = np.exp(np.minimum(kz, 700.0))
        r = np.exp(-2.0 * np.outer(np.maximum(ze + h, 0.0), k))
        den = 1.0 + np.exp(-2.0 * k * h)
        zc = e * (1.0 + r) / den
        zs = e * (1.0 - r) / den if need_zs else None
    if stretching == "linear":
        above = z > 0
        if np.any(above):
            zp = z[above][:, None] * k
            zc[above] = 1.0 + zp * tanh_kh
            if need_zs:
                zs[above] = tanh_kh + zp
    return zc, zs


def _frequency_band(spectrum, omega_min_rad_s, omega_max_rad_s, tail_fraction_low, tail_fraction_high):
    """(omega_min, omega_max) [rad/s]: given, or where the tails hold the given fractions of m0."""
    if not isinstance(spectrum, WaveSpectrum):
        raise InputError("spectrum", "must be a WaveSpectrum")
    for name, q in (("tail_fraction_low", tail_fraction_low), ("tail_fraction_high", tail_fraction_high)):
        qq = require_positive_finite(name, q)
        if qq >= 0.5:
            raise InputError(name, "must lie in (0, 0.5)")
    lo = (spectrum.omega_at_fraction(tail_fraction_low) if omega_min_rad_s is None
          else require_positive_finite("omega_min_rad_s", omega_min_rad_s))
    hi = (spectrum.omega_at_fraction(1.0 - tail_fraction_high) if omega_max_rad_s is None
          else require_positive_finite("omega_max_rad_s", omega_max_rad_s))
    if hi <= lo:
        raise InputError("omega_max_rad_s", f"must exceed omega_min_rad_s ({lo:g} rad/s)")
    return lo, hi


def _resolved_n(lo, hi, beta, dur, u, spreading, depth_m, g_m_s2) -> int:
    # encounter band widths: d omega_e = d omega |1 - U cos b / c_g|; spread seas take the worst cos b
    grid = np.linspace(lo, hi, 257)
    cg = group_speed_m_s(grid, check_depth_m(depth_m), g_m_s2)
    if spreading is None:
        factor = float(np.max(np.abs(1.0 - u * math.cos(beta) / cg)))
    else:
        factor = float(np.max(1.0 + abs(u) / cg))
    factor = max(factor, 1.0)
    return max(64, math.ceil(factor * (hi - lo) * dur / (2.0 * math.pi)))


def band_resolved_components(spectrum: WaveSpectrum, *, heading_rad: float, duration_s: float,
                             spreading: CosineSpreading | None = None, depth_m: float = math.inf,
                             omega_min_rad_s: float | None = None, omega_max_rad_s: float | None = None,
                             tail_fraction_low: float = 1e-6, tail_fraction_high: float = 3e-4,
                             frame_speed_m_s: float = 0.0, g_m_s2: float = G_M_S2) -> int:
    """Smallest N (at least 64) with 2 pi / d omega_e >= ``duration_s`` on the band of :func:`realise`.

    d omega_e = d omega max|1 - U cos b / c_g| is the widest encounter band in
    the frame moving at ``frame_speed_m_s`` U (about 4 d omega in head seas
    at 6 kn for omega up to 5 rad/s; spread seas take the worst direction).
    The default and minimum N of a band-centred record (which would repeat
    sooner); with random frequencies in the bands, the N at which the line
    spectrum resolves the record (c >= 1, docs/derivations/wave-components.md).
    """
    beta = require_finite("heading_rad", heading_rad)
    dur = require_positive_finite("duration_s", duration_s)
    u = require_finite("frame_speed_m_s", frame_speed_m_s)
    lo, hi = _frequency_band(spectrum, omega_min_rad_s, omega_max_rad_s, tail_fraction_low, tail_fraction_high)
    return _resolved_n(lo, hi, beta, dur, u, spreading, depth_m, g_m_s2)


def realise(spectrum: WaveSpectrum, *, heading_rad: float, duration_s: float, seed,
            spreading: CosineSpreading | None = None, depth_m: float = math.inf,
            n_components: int | None = None, omega_min_rad_s: float | None = None,
            omega_max_rad_s: float | None = None, tail_fraction_low: float = 1e-6,
            tail_fraction_high: float = 3e-4, frequency_sampling: str = "random_in_band",
            amplitudes: str = "deterministic", frame_speed_m_s: float = 0.0,
            g_m_s2: float = G_M_S2) -> WaveRealisation:
    """Random-phase realisation of ``spectrum`` for a record of ``duration_s`` [s].

    ``heading_rad`` beta: mean propagation direction relative to the ship's
    course (0 following, pi head, pi/2 travelling to port).
    ``seed``: int / SeedSequence / numpy Generator; the same seed gives the
    same realisation (draw order: frequency jitters, phases, directions).
    ``spreading``: None for long-crested, else a :class:`CosineSpreading`.
    Frequency band: [omega_min, omega_max] given, or where the energy below /
    above is ``tail_fraction_low`` / ``tail_fraction_high`` of m0.
    ``frequency_sampling``: "random_in_band" (default: the record does not
    repeat for any N) or "band_centre" (its envelope repeats after
    2 pi / d omega; for comparison only).
    ``n_components`` N: with "random_in_band" default
    :data:`DEFAULT_COMPONENTS` (200; docs/derivations/wave-components.md says why), any N in
    [:data:`MIN_COMPONENTS`, :data:`MAX_COMPONENTS`] accepted; with
    "band_centre" default and minimum :func:`band_resolved_components` (with
    ``frame_speed_m_s`` U, the ship's speed for records used in the frame
    moving with the ship, the encounter bands count), since a smaller N would
    repeat within the duration.
    ``amplitudes``: "deterministic" a_i = sqrt(2 E_i), so every record has
    m0 = Hs^2/16 exactly (smaller record-to-record scatter than a Gaussian
    sea, see :meth:`WaveRealisation.m0_estimate_std_m2`), or "rayleigh"
    a_i = sqrt(2 E_i) sqrt(-ln U_i), a Gaussian process with E[m0] = Hs^2/16.
    """
    if not isinstance(spectrum, WaveSpectrum):
        raise InputError("spectrum", "must be a WaveSpectrum")
    beta = require_finite("heading_rad", heading_rad)
    dur = require_positive_finite("duration_s", duration_s)
    if frequency_sampling not in FREQUENCY_SAMPLINGS:
        raise InputError("frequency_sampling", "must be 'random_in_band' or 'band_centre'")
    if amplitudes not in ("deterministic", "rayleigh"):
        raise InputError("amplitudes", "must be 'deterministic' or 'rayleigh'")
    lo, hi = _frequency_band(spectrum, omega_min_rad_s, omega_max_rad_s, tail_fraction_low, tail_fraction_high)
    u = require_finite("frame_speed_m_s", frame_speed_m_s)
    if n_components is not None:
        if isinstance(n_components, bool) or not isinstance(n_components, (int, np.integer, float)):
            raise InputError("n_components", "must be a positive integer")
        if not (math.isfinite(n_components) and n_components == int(n_components) and n_components >= 1):
            raise InputError("n_components", "must be a positive integer")
        n_components = int(n_components)
        if n_components > MAX_COMPONENTS:
            raise LimitError("n_components", f"must be <= {MAX_COMPONENTS}")
    if frequency_sampling == "band_centre":
        n_min = _resolved_n(lo, hi, beta, dur, u, spreading, depth_m, g_m_s2)
        if n_components is None:
            n = n_min
        elif n_components < n_min:
            raise InputError("n_components", f"must be >= {n_min} so that 2 pi/d omega >= duration_s "
                             "(in the frame moving at frame_speed_m_s): a band-centred record repeats sooner")
        else:
            n = n_components
    else:
        n = DEFAULT_COMPONENTS if n_components is None else n_components
        if n < MIN_COMPONENTS:
            raise InputError("n_components", f"must be >= {MIN_COMPONENTS} (fewer do not make an irregular sea)")
    if n > MAX_COMPONENTS:
        raise LimitError("n_components", f"{n} components needed, limit {MAX_COMPONENTS} "
                         "(shorten duration_s or narrow the frequency band)")
    rng = _rng(seed)
    dw = (hi - lo) / n
    edges = lo + dw * np.arange(n + 1)
    jitter = rng.random(n)
    if frequency_sampling == "random_in_band":
        omega = edges[:-1] + jitter * dw
    else:
        omega = edges[:-1] + 0.5 * dw
    phase = rng.uniform(0.0, 2.0 * math.pi, n)
    u_amp = 1.0 - rng.random(n)  # in (0, 1]; drawn always so the phases do not depend on the option
    # band energies by 8-point Gauss-Legendre per band, tails redistributed
    mid = 0.5 * (edges[:-1] + edges[1:])
    nodes = mid[:, None] + 0.5 * dw * _GL_NODES[None, :]
    energy = 0.5 * dw * (spectrum.density_m2_s(nodes) @ _GL_WEIGHTS)
    total = float(np.sum(energy))
    if not total > 0:
        raise InputError("omega_max_rad_s", "the band holds no energy of the spectrum")
    energy *= spectrum.m0_m2 / total
    amplitude = np.sqrt(2.0 * energy)
    if amplitudes == "rayleigh":
        amplitude = amplitude * np.sqrt(-np.log(u_amp))
    if spreading is None:
        direction = np.full(n, beta)
    else:
        if not isinstance(spreading, CosineSpreading):
            raise InputError("spreading", "must be None or a CosineSpreading")
        direction = beta + spreading.sample_offsets_rad(n, rng)
    return WaveRealisation(amplitude, omega, direction, phase, depth_m=depth_m, g_m_s2=g_m_s2,
                           band_width_rad_s=dw, spectrum=spectrum, band_energy_m2=energy,
                           random_amplitudes=amplitudes == "rayleigh", frequency_sampling=frequency_sampling)

"""Response amplitude operators: the engine's linear limit, two ways.

* :func:`frequency_domain_rao` solves
  [-w_e^2 (M + A(w_e)) - i w_e (B(w_e) + B_v) + C] X = F_FK + F_D
  with the engine's own linearisation: C is the derivative of its calm-water
  Froude-Krylov/hydrostatic loads (central differences) plus the
  course-keeping springs, F_FK the first harmonic of its Froude-Krylov loads
  in a tiny regular wave, F_D the diffraction transfer function, B_v the
  linear viscous roll damping and the course-keeping dampers. Capytaine's
  A and B at the encounter frequency (zero-speed coefficients).
* :func:`time_domain_rao` runs the non-linear engine in a small regular wave
  and takes the first harmonic of the last ``n_periods`` encounter periods.

Agreement between the two checks the time-domain machinery (Cummins
convolution by state space, diffraction superposition, integration); it
cannot check the potential-flow model itself. Amplitudes per unit wave
amplitude: m/m for translations, rad/m for rotations.
"""
from __future__ import annotations

import math

import numpy as np

from ..errors import InputError, require_positive_finite
from ..waves import WaveRealisation
from .froude_krylov import WaveField
from .rigid_body import rotation_matrix
from .simulation import SeakeepingModel, simulate

DOF_NAMES = ("surge", "sway", "heave", "roll", "pitch", "yaw")


def _static_loads(model: SeakeepingModel, eta: np.ndarray) -> np.ndarray:
    rot = rotation_matrix(eta[3], eta[4], eta[5])
    f = model.hull.loads(eta[:3], rot, 0.0, WaveField())
    f[2] -= model.mass.mass_kg * model.g_m_s2
    return f


def restoring_matrix(model: SeakeepingModel, step_m: float = 1e-3, step_rad: float = 1e-4) -> np.ndarray:
    """C = -dF/d(eta) of the engine's calm-water loads at rest, plus the course-keeping springs."""
    c = np.zeros((6, 6))
    rest = np.concatenate([model.rest_position_m, np.zeros(3)])
    for j in range(6):
        h = step_m if j < 3 else step_rad
        e = np.zeros(6)
        e[j] = h
        c[:, j] = -(_static_loads(model, rest + e) - _static_loads(model, rest - e)) / (2 * h)
    c[0, 0] += model._k_track[0]
    c[1, 1] += model._k_track[1]
    c[5, 5] += model._k_yaw
    return c


def _regular_wave(omega: float, heading: float, amplitude: float):
    return WaveRealisation([amplitude], [omega], [heading], [0.0])


def froude_krylov_transfer(model: SeakeepingModel, omega: float, heading: float, amplitude: float = 1e-3) -> np.ndarray:
    """First harmonic (complex, per unit amplitude, e^{-i w_e t}) of the engine's FK loads at rest."""
    waves = WaveField(_regular_wave(omega, heading, amplitude), speed_m_s=model.speed_m_s)
    we = float(waves.omega_e[0])
    rot = np.eye(3)
    pos = model.rest_position_m
    f_static = model.hull.loads(pos, rot, 0.0, WaveField())
    if abs(we) < 1e-9:
        raise InputError("period_s", "the encounter frequency is zero at this speed and heading")
    f0 = model.hull.loads(pos, rot, 0.0, waves) - f_static
    fq = model.hull.loads(pos, rot, 0.5 * math.pi / we, waves) - f_static
    return (f0 + 1j * fq) / amplitude


def frequency_domain_rao(model: SeakeepingModel, omega_rad_s: float, heading_rad: float) -> np.ndarray:
    """Complex motion amplitudes (6,) per unit wave amplitude."""
    db = model.hydrodb
    if db is None:
        raise InputError("hydrodynamics", "a frequency-domain RAO needs the hydrodynamic database")
    k = omega_rad_s**2 / model.g_m_s2
    we = omega_rad_s - k * model.speed_m_s * math.cos(heading_rad)
    a, b = db.at_frequency(abs(we))
    m = model.mass.matrix.copy()
    bv = np.zeros((6, 6))
    bv[3, 3] = model.roll_damping_linear_n_m_s
    bv[5, 5] = model._c_yaw
    bv[0, 0], bv[1, 1] = model._c_track
    c = restoring_matrix(model)
    f = froude_krylov_transfer(model, omega_rad_s, heading_rad)
    f = f + db.diffraction_at(np.array([omega_rad_s]), heading_rad)[0]
    lhs = -we**2 * (m + a) - 1j * we * (b + bv) + c
    return np.linalg.solve(lhs, f)


def time_domain_rao(model: SeakeepingModel, omega_rad_s: float, heading_rad: float, *, steepness: float = 1 / 300,
                    n_periods: int = 6, settle_periods: int = 14, steps_per_period: int = 80) -> np.ndarray:
    """First-harmonic motion amplitudes (6,) per unit wave amplitude from the
    engine in a regular wave of wave steepness H/lambda = 2 a k / (2 pi) * ..."""
    omega = require_positive_finite("omega_rad_s", omega_rad_s)
    k = omega**2 / model.g_m_s2
    amplitude = steepness * math.pi / k  # H / lambda = steepness
    sea = _regular_wave(omega, heading_rad, amplitude)
    we = abs(float(WaveField(sea, speed_m_s=model.speed_m_s).omega_e[0]))
    period = 2 * math.pi / we
    dt = period / steps_per_period
    dur = period * (settle_periods + n_periods)
    res = simulate(model, sea, duration_s=dur, dt_s=dt, ramp_s=3 * period)
    sel = res.t_s >= res.t_s[-1] - n_periods * period
    t = res.t_s[sel]
    amp = np.empty(6, dtype=complex)
    basis = np.column_stack([np.cos(we * t), np.sin(we * t), np.ones_like(t)])
    for j in range(6):
        coef, *_ = np.linalg.lstsq(basis, res.motions[sel, j], rcond=None)
        amp[j] = coef[0] + 1j * coef[1]  # Re(X e^{-i w t}) = Re X cos + Im X sin
    return amp / amplitude

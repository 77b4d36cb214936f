"""Irregular waves: spectra, dispersion, spreading, random-phase realisations.

Conventions (details in :mod:`solvers.waves.realisation`): heading beta is
the angle from the ship's velocity to the wave propagation direction
(0 following, pi/2 waves travelling to port, pi head seas); elevation
zeta = sum a cos(omega t - k.x + phi); SI units; spectra one-sided in omega
with m0 = Hs^2/16 exactly.

    from solvers.waves import ITTCSpectrum, realise
    sea = realise(ITTCSpectrum(hs_m=5.0, tz_s=7.0), heading_rad=np.pi,
                  duration_s=1000.0, seed=1)
    zeta = sea.elevation_m(x_m, 0.0, t_s, frame_speed_m_s=3.087)
"""
from .dispersion import encounter_frequency_rad_s, group_speed_m_s, phase_speed_m_s, wavenumber_rad_m
from .realisation import MAX_COMPONENTS, STRETCHINGS, Kinematics, WaveRealisation, realise, record_maximum_m
from .sampling import hs_estimate_std_m, m0_estimate_std_m2
from .spectra import ITTCSpectrum, JonswapSpectrum, WaveSpectrum, spectral_moments, wave_steepness
from .spreading import CosineSpreading

__all__ = [
    "CosineSpreading", "ITTCSpectrum", "JonswapSpectrum", "Kinematics", "MAX_COMPONENTS",
    "STRETCHINGS", "WaveRealisation", "WaveSpectrum", "encounter_frequency_rad_s",
    "group_speed_m_s", "hs_estimate_std_m", "m0_estimate_std_m2", "phase_speed_m_s",
    "realise", "record_maximum_m", "spectral_moments", "wave_steepness", "wavenumber_rad_m",
]

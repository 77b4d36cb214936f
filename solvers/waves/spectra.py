"""One-sided wave elevation spectra S(omega) [m^2 s/rad] and their moments.

All spectra are one-sided in the absolute circular frequency omega [rad/s]
and normalised so that the zeroth moment is exactly

    m0 = int_0^inf S(omega) d omega = Hs^2 / 16       [m^2]

(Hs = 4 sqrt(m0), the spectral significant wave height). Moments
m_n = int_0^inf omega^n S d omega [m^2 (rad/s)^n]. Characteristic periods:

    T1 = 2 pi m0 / m1  (mean period),  Tz = 2 pi sqrt(m0 / m2)  (mean zero
    up-crossing period), Tp = 2 pi / omega_p (peak period).

Both spectra here have an omega^-5 tail, so m_n diverges for n >= 4 (the
spectral bandwidth parameter is 1) and m2 converges slowly (the part above
omega_c is ~ omega_c^-2): a record synthesised up to a cut-off frequency has a
slightly longer zero-crossing period than the untruncated spectrum (see
:mod:`solvers.waves.realisation`).

ITTC two-parameter (Bretschneider) spectrum in (Hs, Tz)::

    S(omega) = A omega^-5 exp(-B omega^-4),
    A = (Hs^2 / (4 pi)) (2 pi / Tz)^4,  B = (1 / pi) (2 pi / Tz)^4

so that m0 = A/(4B) = Hs^2/16 exactly and 2 pi sqrt(m0/m2) = Tz exactly.
In general m_n = (A/4) B^((n-4)/4) Gamma((4-n)/4) for n < 4, which gives

    Tp = Tz (5 pi / 4)^(1/4) = 1.4077 Tz,   T1 = Tz pi^(1/4) / Gamma(3/4) = 1.0864 Tz.

(The ITTC form A = 173 Hs^2/T1^4, B = 691/T1^4 is the same spectrum up to
the rounding of those constants.) The cumulative energy fraction is analytic:
F(omega) = exp(-B omega^-4).

JONSWAP in (Hs, Tp, gamma)::

    S(omega) = C omega^-5 exp(-5/4 (omega_p/omega)^4) gamma^r,
    r = exp(-(omega - omega_p)^2 / (2 sigma^2 omega_p^2)),
    sigma = 0.07 for omega <= omega_p, 0.09 for omega > omega_p,

with C fixed by numerical quadrature of the shape (relative accuracy 1e-13)
so that m0 = Hs^2/16 exactly, instead of the usual approximate alpha
(Goda's 1 - 0.287 ln gamma, ~1 % off). gamma = 1 is the Pierson-Moskowitz /
Bretschneider spectrum with the same Tp (i.e. ITTC with Tz = Tp / 1.4077).
Tz/Tp depends on gamma only (0.710 at 1, 0.777 at 3.3); use
:meth:`JonswapSpectrum.from_tz` for a JONSWAP sea given (Hs, Tz).
"""
from __future__ import annotations

import math

import numpy as np
from scipy import integrate, optimize, special

from solvers.errors import InputError, require_positive_finite

_QUAD = dict(epsabs=0.0, epsrel=1e-13, limit=500)


def _omega_array(omega_rad_s) -> np.ndarray:
    w = np.asarray(omega_rad_s, dtype=float)
    if not np.all(np.isfinite(w)):
        raise InputError("omega_rad_s", "must be finite")
    if np.any(w < 0):
        raise InputError("omega_rad_s", "must be >= 0")
    return w


#: Physical ranges of a sea state's parameters: beyond them the spectrum's moments overflow or
#: underflow in double precision, and no sea (model basin to ocean swell) lies outside.
HS_RANGE_M = (1e-6, 100.0)
PERIOD_RANGE_S = (0.01, 1000.0)


def _within(field: str, value, bounds: tuple[float, float], unit: str) -> float:
    """``value`` as a positive finite float within ``bounds``, else InputError on ``field``."""
    v = require_positive_finite(field, value)
    lo, hi = bounds
    if not lo <= v <= hi:
        raise InputError(field, f"must lie in [{lo:g}, {hi:g}] {unit}, got {v:g}")
    return v


def _check_order(order) -> int:
    if int(order) != order or order < 0:
        raise InputError("order", f"must be a non-negative integer, got {order!r}")
    return int(order)


class WaveSpectrum:
    """Base: one-sided S(omega) with m0 = Hs^2/16. Subclasses define :meth:`density_m2_s`."""

    hs_m: float

    # -- to provide -----------------------------------------------------
    def density_m2_s(self, omega_rad_s) -> np.ndarray:  # pragma: no cover - abstract
        """S(omega) [m^2 s/rad] at absolute frequencies ``omega_rad_s`` >= 0."""
        raise NotImplementedError

    @property
    def peak_omega_rad_s(self) -> float:  # pragma: no cover - abstract
        raise NotImplementedError

    # -- derived --------------------------------------------------------
    @property
    def m0_m2(self) -> float:
        """Zeroth moment (variance of the elevation) Hs^2/16 [m^2]."""
        return self.hs_m ** 2 / 16.0

    def moment(self, order: int, omega_min_rad_s: float = 0.0, omega_max_rad_s: float = math.inf) -> float:
        """Spectral moment m_n = int omega^n S d omega over [omega_min, omega_max].

        Units m^2 (rad/s)^n. Returns ``inf`` for n >= 4 over an unbounded
        range (omega^-5 tail). Computed by adaptive quadrature here;
        subclasses with closed forms override it.
        """
        n = _check_order(order)
        a, b = self._range(omega_min_rad_s, omega_max_rad_s)
        if math.isinf(b) and n >= 4:
            return math.inf
        wp = self.peak_omega_rad_s
        def f(w):
            return w ** n * float(self.density_m2_s(w))
        pieces = [p for p in (a, 0.5 * wp, wp, 2.0 * wp, 4.0 * wp) if p >= a]
        pieces = sorted(set([p for p in pieces if p < b] + [b]))
        total = 0.0
        for lo, hi in zip(pieces[:-1], pieces[1:], strict=True):
            total += integrate.quad(f, lo, hi, **_QUAD)[0]
        return total

    def cumulative_fraction(self, omega_rad_s) -> np.ndarray:
        """F(omega) = m0(0..omega)/m0, the fraction of the energy below ``omega_rad_s``."""
        w = _omega_array(omega_rad_s)
        out = np.array([self.moment(0, 0.0, float(x)) for x in np.ravel(w)]) / self.m0_m2
        return out.reshape(w.shape)

    def omega_at_fraction(self, fraction) -> float:
        """Frequency [rad/s] below which ``fraction`` (0 < f < 1) of m0 lies."""
        q = float(fraction)
        if not 0.0 < q < 1.0:
            raise InputError("fraction", "must lie in (0, 1)")
        wp = self.peak_omega_rad_s
        lo, hi = wp * 1e-3, wp * 1e3
        def g(w):
            return float(self.cumulative_fraction(w)) - q
        while g(hi) < 0:
            hi *= 10.0
        return optimize.brentq(g, lo, hi, xtol=1e-14 * wp, rtol=1e-14)

    def _range(self, omega_min_rad_s, omega_max_rad_s):
        a = float(omega_min_rad_s)
        b = float(omega_max_rad_s)
        if math.isnan(a) or math.isnan(b) or a < 0 or math.isinf(a) or b <= a:
            raise InputError("omega_max_rad_s", "need 0 <= omega_min_rad_s < omega_max_rad_s")
        return a, b

    @property
    def tz_s(self) -> float:
        """Mean zero up-crossing period 2 pi sqrt(m0/m2) [s] of the whole spectrum."""
        return 2.0 * math.pi * math.sqrt(self.m0_m2 / self.moment(2))

    @property
    def t1_s(self) -> float:
        """Mean period 2 pi m0/m1 [s]."""
        return 2.0 * math.pi * self.m0_m2 / self.moment(1)

    @property
    def tp_s(self) -> float:
        """Peak period 2 pi / omega_p [s]."""
        return 2.0 * math.pi / self.peak_omega_rad_s

    def integral_of_square_m4_s(self) -> float:
        """int_0^inf S(omega)^2 d omega [m^4 s/rad]; sets the sampling error of m0 estimates."""
        wp = self.peak_omega_rad_s
        def f(w):
            return float(self.density_m2_s(w)) ** 2
        pts = [0.0, 0.5 * wp, wp, 2 * wp, 4 * wp]
        total = sum(integrate.quad(f, lo, hi, **_QUAD)[0] for lo, hi in zip(pts[:-1], pts[1:], strict=True))
        return total + integrate.quad(f, pts[-1], math.inf, **_QUAD)[0]


class ITTCSpectrum(WaveSpectrum):
    """ITTC two-parameter (Bretschneider) spectrum: ``hs_m`` Hs [m], ``tz_s`` Tz [s]."""

    def __init__(self, hs_m: float, tz_s: float):
        self.hs_m = _within("hs_m", hs_m, HS_RANGE_M, "m")
        self._tz_s = _within("tz_s", tz_s, PERIOD_RANGE_S, "s")

    def __repr__(self):
        return f"ITTCSpectrum(hs_m={self.hs_m!r}, tz_s={self._tz_s!r})"

    def __eq__(self, other):
        return type(other) is type(self) and (self.hs_m, self._tz_s) == (other.hs_m, other._tz_s)

    def __hash__(self):
        return hash((type(self).__name__, self.hs_m, self._tz_s))

    @property
    def a_m2_rad4_s4(self) -> float:
        """Constant A = (Hs^2/(4 pi)) (2 pi/Tz)^4 [m^2 rad^4/s^4]."""
        return self.hs_m ** 2 / (4.0 * math.pi) * (2.0 * math.pi / self._tz_s) ** 4

    @property
    def b_rad4_s4(self) -> float:
        """Constant B = (1/pi) (2 pi/Tz)^4 [rad^4/s^4]."""
        return (2.0 * math.pi / self._tz_s) ** 4 / math.pi

    def density_m2_s(self, omega_rad_s) -> np.ndarray:
        w = _omega_array(omega_rad_s)
        out = np.zeros_like(w)
        pos = w > 0
        wp = w[pos]
        out[pos] = self.a_m2_rad4_s4 * wp ** -5 * np.exp(-self.b_rad4_s4 * wp ** -4)
        return out

    @property
    def peak_omega_rad_s(self) -> float:
        return (0.8 * self.b_rad4_s4) ** 0.25

    @property
    def tz_s(self) -> float:
        return self._tz_s

    def moment(self, order: int, omega_min_rad_s: float = 0.0, omega_max_rad_s: float = math.inf) -> float:
        n = _check_order(order)
        a, b = self._range(omega_min_rad_s, omega_max_rad_s)
        A, B = self.a_m2_rad4_s4, self.b_rad4_s4
        if n >= 4:
            if math.isinf(b):
                return math.inf
            return super().moment(n, a, b)
        s = (4.0 - n) / 4.0
        # u = B omega^-4: m_n(a, b) = (A/4) B^(-s) Gamma(s) [Q(s, B/b^4) - Q(s, B/a^4)]
        u_hi = B / b ** 4 if math.isfinite(b) else 0.0
        q_lo = special.gammaincc(s, B / a ** 4) if a > 0 else 0.0
        frac = special.gammaincc(s, u_hi) - q_lo
        return 0.25 * A * B ** (-s) * special.gamma(s) * frac

    def cumulative_fraction(self, omega_rad_s) -> np.ndarray:
        w = _omega_array(omega_rad_s)
        out = np.zeros_like(w)
        pos = w > 0
        out[pos] = np.exp(-self.b_rad4_s4 * w[pos] ** -4)
        return out

    def omega_at_fraction(self, fraction) -> float:
        q = float(fraction)
        if not 0.0 < q < 1.0:
            raise InputError("fraction", "must lie in (0, 1)")
        return (self.b_rad4_s4 / -math.log(q)) ** 0.25


class JonswapSpectrum(WaveSpectrum):
    """JONSWAP spectrum: ``hs_m`` Hs [m], ``tp_s`` Tp [s], peak enhancement ``gamma`` in [1, 20].

    ``sigma_below`` / ``sigma_above`` are the peak widths for omega <= omega_p
    and omega > omega_p (0.07 / 0.09 by default).
    """

    def __init__(self, hs_m: float, tp_s: float, gamma: float = 3.3,
                 sigma_below: float = 0.07, sigma_above: float = 0.09):
        self.hs_m = _within("hs_m", hs_m, HS_RANGE_M, "m")
        self._tp_s = _within("tp_s", tp_s, PERIOD_RANGE_S, "s")
        g = require_positive_finite("gamma", gamma)
        if g < 1.0 or g > 20.0:
            raise InputError("gamma", f"must lie in [1, 20], got {g:g}")
        self.gamma = g
        self.sigma_below = require_positive_finite("sigma_below", sigma_below)
        self.sigma_above = require_positive_finite("sigma_above", sigma_above)
        self._shape_integral_cache = None

    def _key(self):
        return (self.hs_m, self._tp_s, self.gamma, self.sigma_below, self.sigma_above)

    def __repr__(self):
        return ("JonswapSpectrum(hs_m={!r}, tp_s={!r}, gamma={!r}, sigma_below={!r}, sigma_above={!r})"
                .format(*self._key()))

    def __eq__(self, other):
        return type(other) is type(self) and self._key() == other._key()

    def __hash__(self):
        return hash((type(self).__name__,) + self._key())

    @classmethod
    def from_tz(cls, hs_m: float, tz_s: float, gamma: float = 3.3) -> JonswapSpectrum:
        """JONSWAP whose mean zero up-crossing period is ``tz_s`` [s] (Tz/Tp depends on gamma only)."""
        tz = _within("tz_s", tz_s, PERIOD_RANGE_S, "s")
        unit = cls(1.0, 1.0, gamma)
        return cls(hs_m, tz / unit.tz_s, gamma)

    @property
    def peak_omega_rad_s(self) -> float:
        return 2.0 * math.pi / self._tp_s

    @property
    def tp_s(self) -> float:
        return self._tp_s

    def _shape(self, w: np.ndarray) -> np.ndarray:
        wp = self.peak_omega_rad_s
        w = np.atleast_1d(np.asarray(w, dtype=float))
        out = np.zeros_like(w)
        pos = w > 0
        x = w[pos]
        sigma = np.where(x <= wp, self.sigma_below, self.sigma_above)
        r = np.exp(-((x - wp) ** 2) / (2.0 * sigma ** 2 * wp ** 2))
        out[pos] = x ** -5 * np.exp(-1.25 * (wp / x) ** 4) * self.gamma ** r
        return out

    @property
    def _shape_integral(self) -> float:
        if self._shape_integral_cache is None:
            wp = self.peak_omega_rad_s
            def f(w):
                return float(self._shape(w)[0])
            pts = [0.0, 0.5 * wp, 0.8 * wp, wp, 1.25 * wp, 2.0 * wp, 4.0 * wp]
            total = sum(integrate.quad(f, lo, hi, **_QUAD)[0] for lo, hi in zip(pts[:-1], pts[1:], strict=True))
            self._shape_integral_cache = total + integrate.quad(f, pts[-1], math.inf, **_QUAD)[0]
        return self._shape_integral_cache

    @property
    def normalisation_m2(self) -> float:
        """C = (Hs^2/16) / int shape d omega, the constant in front of the shape [m^2 rad^4/s^4]."""
        return self.m0_m2 / self._shape_integral

    def density_m2_s(self, omega_rad_s) -> np.ndarray:
        w = _omega_array(omega_rad_s)
        return self.normalisation_m2 * self._shape(w).reshape(w.shape)

    def moment(self, order: int, omega_min_rad_s: float = 0.0, omega_max_rad_s: float = math.inf) -> float:
        n = _check_order(order)
        if n == 0 and float(omega_min_rad_s) == 0.0 and math.isinf(float(omega_max_rad_s)):
            return self.m0_m2
        return super().moment(n, omega_min_rad_s, omega_max_rad_s)


def wave_steepness(hs_m: float, tz_s: float, g_m_s2: float = 9.81) -> float:
    """Paper eq. 9: s = Hs / (1.56 Tz^2) = 2 pi Hs / (g Tz^2), Hs over the deep-water length at Tz [-]."""
    hs = require_positive_finite("hs_m", hs_m)
    tz = require_positive_finite("tz_s", tz_s)
    return 2.0 * math.pi * hs / (require_positive_finite("g_m_s2", g_m_s2) * tz * tz)


def spectral_moments(spectrum: WaveSpectrum, orders=(0, 1, 2)) -> dict[int, float]:
    """Convenience: {n: m_n} for the listed orders."""
    return {int(n): spectrum.moment(n) for n in orders}

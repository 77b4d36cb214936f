"""Tide at the route: level above chart datum (m, + up) against time (s since the Unix epoch, UTC).

Two forms:

* :class:`TideSeries`: samples (time, level), linear interpolation between
  them; refused outside the sampled interval.
* :class:`HarmonicTide`: ``mean_level_m + sum a_i cos(w_i (t - t_epoch) - phase_i)``
  with ``w_i = 2 pi / period_i`` (or a given speed in deg/h, the tide tables'
  unit), phase in degrees relative to the epoch. Defined at all times.

A leg's tide lags the route's by ``tide_lag_s``: level_leg(t) = level(t - lag)
(a positive lag: high water reaches the leg later).
"""
from __future__ import annotations

import math

import numpy as np

from ..errors import InputError


class TideSeries:
    """Linear interpolation of sampled levels; ``times_s`` strictly increasing."""

    kind = "series"

    def __init__(self, times_s, levels_m, field: str = "tide.series"):
        t = np.asarray(times_s, dtype=float)
        z = np.asarray(levels_m, dtype=float)
        if t.ndim != 1 or len(t) < 2 or z.shape != t.shape:
            raise InputError(field, "needs at least two (time, level) samples of equal count")
        if not (np.all(np.isfinite(t)) and np.all(np.isfinite(z))):
            raise InputError(field + ".levels_m", "must be finite numbers")
        if np.any(np.diff(t) <= 0):
            raise InputError(field + ".times_utc", "must be strictly increasing")
        self.times_s, self.levels_m, self.field = t, z, field

    @property
    def covers_s(self) -> tuple[float, float]:
        return float(self.times_s[0]), float(self.times_s[-1])

    def level_m(self, t_s) -> np.ndarray:
        return np.interp(np.asarray(t_s, dtype=float), self.times_s, self.levels_m)

    def range_m(self, t0_s: float, t1_s: float) -> tuple[float, float]:
        """(min, max) level over [t0, t1] (exact: the ends and the samples between)."""
        inside = self.levels_m[(self.times_s > t0_s) & (self.times_s < t1_s)]
        ends = self.level_m([t0_s, t1_s])
        vals = np.concatenate([ends, inside])
        return float(vals.min()), float(vals.max())

    def interval_min_m(self, t0_s: np.ndarray, t1_s: np.ndarray) -> np.ndarray:
        """Minimum level over each interval [t0, t1] (exact for the piecewise-linear series)."""
        t0 = np.asarray(t0_s, dtype=float)
        t1 = np.asarray(t1_s, dtype=float)
        out = np.minimum(self.level_m(t0), self.level_m(t1))
        i0 = np.searchsorted(self.times_s, t0.ravel(), side="right")
        i1 = np.searchsorted(self.times_s, t1.ravel(), side="left")
        flat = out.ravel()
        # running minimum over node ranges by a sparse table would be faster; the ranges are short
        for k in np.flatnonzero(i1 > i0):
            flat[k] = min(flat[k], float(self.levels_m[i0[k]:i1[k]].min()))
        return flat.reshape(out.shape)


class HarmonicTide:
    """Mean level plus cosine constituents (see the module docstring)."""

    kind = "harmonic"

    def __init__(self, mean_level_m: float, epoch_s: float, amplitudes_m, omegas_rad_s, phases_rad):
        self.mean_level_m = float(mean_level_m)
        self.epoch_s = float(epoch_s)
        self.amplitudes_m = np.asarray(amplitudes_m, dtype=float)
        self.omegas_rad_s = np.asarray(omegas_rad_s, dtype=float)
        self.phases_rad = np.asarray(phases_rad, dtype=float)

    covers_s = (-math.inf, math.inf)

    def level_m(self, t_s) -> np.ndarray:
        t = np.asarray(t_s, dtype=float)
        z = np.full(t.shape, self.mean_level_m)
        for a, w, p in zip(self.amplitudes_m, self.omegas_rad_s, self.phases_rad, strict=True):
            z = z + a * np.cos(w * (t - self.epoch_s) - p)
        return z

    def _dense(self, t0_s: float, t1_s: float) -> np.ndarray:
        # 1/200 of the fastest constituent's period: the extremes to 1.2e-4 of its amplitude
        fastest = float(np.max(self.omegas_rad_s)) if len(self.omegas_rad_s) else 1e-9
        step = 2 * math.pi / fastest / 200.0
        n = int(min(max(2, math.ceil((t1_s - t0_s) / step) + 1), 2_000_000))
        return np.linspace(t0_s, t1_s, n)

    def range_m(self, t0_s: float, t1_s: float) -> tuple[float, float]:
        """(min, max) over [t0, t1], sampled at 1/200 of the fastest constituent's period."""
        z = self.level_m(self._dense(t0_s, t1_s))
        return float(z.min()), float(z.max())

    def interval_min_m(self, t0_s: np.ndarray, t1_s: np.ndarray, n: int = 33) -> np.ndarray:
        """Minimum over each interval, sampled at ``n`` points (ends included)."""
        t0 = np.asarray(t0_s, dtype=float)[..., None]
        t1 = np.asarray(t1_s, dtype=float)[..., None]
        u = np.linspace(0.0, 1.0, n)
        return self.level_m(t0 + (t1 - t0) * u).min(axis=-1)

"""Radiation forces in the time domain (Cummins' equation).

    F_rad(t) = -A_inf xdd(t) - int_0^t K(t - tau) xd(tau) dtau

with the retardation (memory) functions of the zero-speed damping

    K_ij(t) = (2/pi) int_0^inf B_ij(w) cos(w t) dw

and the inverse relations (Ogilvie 1964), used to check a fit:

    B_ij(w) = int_0^inf K_ij(t) cos(w t) dt
    A_ij(w) = A_inf,ij - (1/w) int_0^inf K_ij(t) sin(w t) dt

The convolution costs O(n_steps) per step; the engine uses instead a
state-space realisation per degree-of-freedom pair,

    z' = Ac z + Bc xd_j,   mu_ij = Cc z   (~ int K_ij xd_j),

identified from samples of K_ij(t) by the eigensystem realisation algorithm
(Kung 1978, Juang & Pappa 1985): SVD of the Hankel matrix of the samples,
truncated to the smallest order that rebuilds A(w) and B(w) within the
requested tolerance (capped at ``max_order``). The continuous matrices come
from the discrete ones by the matrix logarithm, taken on the eigenvalues
(Ac = V diag(ln z) V^-1 / dt). Unstable modes, which a truncated fit can
produce, are reflected into the left half-plane and reported.

Reproducibility: every step is deterministic, so the same database gives the
same bits in every process. (``scipy.linalg.logm`` is not: it picks its
number of square roots from randomised 1-norm estimates,
``scipy.sparse.linalg.onenormest``, drawn from NumPy's global random state,
so two fits of one kernel differed in their last bits.) With a cache folder,
:func:`fit_radiation_cached` also stores the fitted matrices, and every
process uses the stored file's contents.

Units: K has the units of B per second (kg/s^2 for a translation pair);
time in s, frequencies in rad/s.
"""
from __future__ import annotations

import hashlib
import inspect
import json
import zipfile
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np
from scipy.interpolate import PchipInterpolator
from scipy.linalg import expm

from ..errors import InputError
from .hydrodb import publish_npz
from .version import model_cache_version


def retardation_functions(omega_rad_s, damping, t_s, tail_power: float | None = 3.0) -> np.ndarray:
    """K(t) from B(w) by the cosine transform.

    ``damping`` has shape (n_omega, ...) (any trailing shape, e.g. 6x6). B is
    taken as linear from B(w_0) down to 0 at w = 0 (B vanishes at zero
    frequency). Beyond the last tabulated frequency w_N it is continued as
    B(w_N) (w_N / w)^p, p = ``tail_power`` (3 by default, the decay of
    surface-piercing 3-D bodies; None for no tail), up to 6 w_N: cutting B off
    at w_N would put a logarithmic error into A(w) near w_N. The table is interpolated (PCHIP) onto a
    grid fine enough that dw * t_max <= 0.3 before the trapezoidal transform:
    on the table's own coarse step the quadrature aliases badly once
    dw * t approaches pi.
    """
    w = np.asarray(omega_rad_s, dtype=float)
    b = np.asarray(damping, dtype=float)
    if w[0] > 0:
        w = np.concatenate([[0.0], w])
        b = np.concatenate([np.zeros((1,) + b.shape[1:]), b])
    t = np.atleast_1d(np.asarray(t_s, dtype=float))
    t_max = max(float(np.max(np.abs(t))), 1e-12)
    w_end = w[-1] * (6.0 if tail_power else 1.0)
    n_fine = int(min(max(len(w), np.ceil(w_end * t_max / 0.3) + 1), 400_000))
    wf = np.linspace(0.0, w_end, n_fine)
    inside = wf <= w[-1]
    bf = np.empty((n_fine,) + b.shape[1:])
    bf[inside] = PchipInterpolator(w, b, axis=0)(wf[inside])
    if tail_power:
        ratio = (w[-1] / wf[~inside]) ** tail_power
        bf[~inside] = b[-1] * ratio.reshape((-1,) + (1,) * (b.ndim - 1))
    weights = np.full(n_fine, wf[1] - wf[0])
    weights[0] = weights[-1] = 0.5 * (wf[1] - wf[0])
    k = np.tensordot(np.cos(np.outer(t, wf)) * weights, bf, axes=(1, 0))
    return (2.0 / np.pi) * k


def rebuild_coefficients(omega_rad_s, t_s, kernel, added_mass_inf=0.0):
    """A(w), B(w) from samples of K(t) by the inverse transforms (trapezoid in t)."""
    w = np.atleast_1d(np.asarray(omega_rad_s, dtype=float))
    t = np.asarray(t_s, dtype=float)
    k = np.asarray(kernel, dtype=float)
    dt = np.diff(t)
    weights = np.zeros_like(t)
    weights[:-1] += dt / 2
    weights[1:] += dt / 2
    wt = np.outer(w, t)
    b = np.tensordot(np.cos(wt) * weights, k, axes=(1, 0))
    a = added_mass_inf - np.tensordot(np.sin(wt) * weights, k, axes=(1, 0)) / w.reshape((-1,) + (1,) * (k.ndim - 1))
    return a, b


@dataclass
class StateSpaceKernel:
    """A single retardation function K(t) ~ C exp(A t) B, continuous time."""

    a: np.ndarray  # (n, n)
    b: np.ndarray  # (n,)
    c: np.ndarray  # (n,)
    order: int
    reflected_modes: int = 0

    def kernel(self, t_s) -> np.ndarray:
        t = np.atleast_1d(t_s)
        return np.array([self.c @ expm(self.a * ti) @ self.b for ti in t])

    def transfer(self, omega_rad_s) -> np.ndarray:
        """K^(w) = int_0^inf K(t) e^{-i w t} dt = C (i w I - A)^-1 B."""
        w = np.atleast_1d(omega_rad_s)
        eye = np.eye(self.order)
        return np.array([self.c @ np.linalg.solve(1j * wi * eye - self.a, self.b) for wi in w])

    def coefficients(self, omega_rad_s, added_mass_inf: float = 0.0):
        """A(w), B(w) implied by the realisation."""
        w = np.atleast_1d(omega_rad_s)
        h = self.transfer(w)
        return added_mass_inf + h.imag / w, h.real


def era_fit(t_s, kernel, order: int) -> StateSpaceKernel:
    """Eigensystem realisation of order ``order`` from equally spaced K(t) samples."""
    t = np.asarray(t_s, dtype=float)
    y = np.asarray(kernel, dtype=float)
    dt = t[1] - t[0]
    if not np.allclose(np.diff(t), dt, rtol=1e-9, atol=0.0):
        raise InputError("t_s", "ERA needs equally spaced samples")
    n = len(y)
    rows = (n - 1) // 2
    h0 = np.lib.stride_tricks.sliding_window_view(y[: 2 * rows], rows)[:rows]
    h1 = np.lib.stride_tricks.sliding_window_view(y[1 : 2 * rows + 1], rows)[:rows]
    u, s, vt = np.linalg.svd(h0)
    r = int(min(order, np.sum(s > s[0] * 1e-12)))
    if r < 1:
        raise InputError("kernel", "is identically zero")
    sr = np.sqrt(s[:r])
    ur, vr = u[:, :r], vt[:r, :].T
    ad = (ur.T @ h1 @ vr) / np.outer(sr, sr)
    obs = ur * sr
    con = (vr * sr).T
    bd = con[:, 0]
    cd = obs[0, :]
    # Ac = logm(Ad) / dt on the eigenvalues z = exp(lam dt); a negative real
    # discrete pole has no real logarithm: its real part ln|z| is kept (the
    # imaginary part i pi of its log leaves only an imaginary term in
    # V diag V^-1, dropped with the round-off of the conjugate pairs). Not
    # scipy.linalg.logm: its randomised norm estimates make the last bits
    # differ from call to call (module docstring).
    z, vec = np.linalg.eig(ad)
    if np.any(z == 0):
        raise np.linalg.LinAlgError("singular discrete realisation (a pole at z = 0)")
    lam = np.log(z.astype(complex)) / dt
    # The kernel samples are C Ad^k B, i.e. K(t) = C exp(Ac t) B with the same B, C.
    reflected = int(np.sum(lam.real >= 0))
    if reflected:
        lam = np.where(lam.real >= 0, -np.abs(lam.real) - 1e-9 + 1j * lam.imag, lam)
    ac = np.real(vec @ np.diag(lam) @ np.linalg.inv(vec))
    return StateSpaceKernel(ac, np.real(bd), np.real(cd), r, reflected)


@dataclass
class PairFit:
    i: int
    j: int
    model: StateSpaceKernel
    error_b: float  # max |B_fit - B| / max |B|
    error_a: float  # max |A_fit - A| / max |A - A_inf| (or |A_inf|)
    # |B(w_max)| / max |B|: above ~0.1 the table stops too early for this pair
    # and the assumed w^-p tail decides part of K(t); extend the frequencies.
    b_end_ratio: float = 0.0


@dataclass
class RadiationModel:
    """State-space radiation for all significant (i, j) pairs, stacked."""

    added_mass_inf: np.ndarray  # (6, 6)
    pairs: list[PairFit] = field(default_factory=list)
    kernel_t_s: np.ndarray | None = None
    kernel: np.ndarray | None = None  # (nt, 6, 6), kept for the convolution cross-check

    def __post_init__(self):
        self._build()

    def _build(self):
        n = sum(p.model.order for p in self.pairs)
        self.n_states = n
        self.a = np.zeros((n, n))
        self.b = np.zeros((n, 6))
        self.c = np.zeros((6, n))
        k = 0
        for p in self.pairs:
            o = p.model.order
            self.a[k : k + o, k : k + o] = p.model.a
            self.b[k : k + o, p.j] = p.model.b
            self.c[p.i, k : k + o] = p.model.c
            k += o

    @property
    def fastest_pole_rad_s(self) -> float:
        """Largest |eigenvalue| of the state matrix (rad/s; 0 without states): what an
        explicit time step must resolve (each pair's block, so cheap)."""
        return max((float(np.max(np.abs(np.linalg.eigvals(p.model.a)))) for p in self.pairs if p.model.order),
                   default=0.0)

    def state_derivative(self, state: np.ndarray, velocity: np.ndarray) -> np.ndarray:
        """dz/dt for body velocities (6,) in the dof frame."""
        return self.a @ state + self.b @ velocity

    def memory_force(self, state: np.ndarray) -> np.ndarray:
        """-int K(t - tau) xd(tau) dtau, (6,), from the states."""
        return -(self.c @ state)

    def quality(self) -> dict:
        return {
            "n_states": self.n_states,
            "pairs": [
                {"i": p.i, "j": p.j, "order": p.model.order, "error_b": p.error_b, "error_a": p.error_a,
                 "reflected_modes": p.model.reflected_modes, "b_end_ratio": p.b_end_ratio}
                for p in self.pairs
            ],
            "max_error_b": max((p.error_b for p in self.pairs), default=0.0),
            "max_error_a": max((p.error_a for p in self.pairs), default=0.0),
        }


def fit_radiation(
    omega_rad_s,
    added_mass,
    damping,
    added_mass_inf,
    *,
    length_scale_m: float,
    tolerance: float = 0.05,
    max_order: int = 16,
    t_max_s: float | None = None,
    dt_s: float | None = None,
    significance: float = 1e-3,
) -> RadiationModel:
    """Fit state-space kernels to every significant pair of a 6x6 database.

    A pair is fitted when max|B_ij| exceeds ``significance`` times the largest
    translational diagonal damping times ``length_scale_m`` to the power of the
    number of rotational indices in (i, j) (a beam or half-length: it turns
    N s/m into N s and N m s); the others are numerical noise of the BEM
    (e.g. the roll damping of a hemisphere about its centre). The order grows until the rebuilt B(w)
    and A(w) are both within ``tolerance`` (relative to the pair's own
    magnitude) or ``max_order`` is reached; the achieved errors are reported.
    """
    w = np.asarray(omega_rad_s, dtype=float)
    am = np.asarray(added_mass, dtype=float)
    bd = np.asarray(damping, dtype=float)
    ainf = np.asarray(added_mass_inf, dtype=float)
    if am.shape != (len(w), 6, 6) or bd.shape != am.shape or ainf.shape != (6, 6):
        raise InputError("hydrodb", "added_mass/damping must be (n_omega, 6, 6), added_mass_inf (6, 6)")
    if dt_s is None:
        # a quarter of the Nyquist step of the table's top frequency: K(t)
        # also carries the assumed tail beyond it, and the ERA needs enough
        # samples per decay time (at the Nyquist step the fits of a 24 m
        # vessel's surge, sway and yaw kernels missed by 25-50 %)
        dt_s = 0.25 * np.pi / w[-1]
    if t_max_s is None:
        # long enough for the memory of a ship-sized body to die out, short
        # enough to keep the Hankel matrix small
        t_max_s = min(40.0, 400 * dt_s)
    t = np.arange(0.0, t_max_s + 0.5 * dt_s, dt_s)
    kern = retardation_functions(w, bd, t)
    if not (np.isfinite(length_scale_m) and length_scale_m > 0):
        raise InputError("length_scale_m", "must be positive and finite")
    b_trans = np.abs(np.einsum("wii->wi", bd)[:, :3]).max() + 1e-300
    pairs = []
    for i in range(6):
        for j in range(6):
            scale = b_trans * length_scale_m ** ((i >= 3) + (j >= 3))
            bmax = np.abs(bd[:, i, j]).max()
            if bmax <= significance * scale:
                continue
            da = np.abs(am[:, i, j] - ainf[i, j]).max()
            ascale = max(da, 1e-3 * abs(ainf[i, j]), 1e-300)
            best = None
            for order in range(2, max_order + 1, 2):
                try:
                    m = era_fit(t, kern[:, i, j], order)
                except (np.linalg.LinAlgError, ValueError):
                    continue
                af, bf = m.coefficients(w, ainf[i, j])
                eb = float(np.abs(bf - bd[:, i, j]).max() / bmax)
                ea = float(np.abs(af - am[:, i, j]).max() / ascale)
                if best is None or max(eb, ea) < max(best.error_b, best.error_a):
                    best = PairFit(i, j, m, eb, ea, float(abs(bd[-1, i, j]) / bmax))
                if eb <= tolerance and ea <= tolerance:
                    break
            if best is not None:
                pairs.append(best)
    return RadiationModel(ainf, pairs, t, kern)


RADIATION_CACHE_VERSION = 1


def radiation_key(omega_rad_s, added_mass, damping, added_mass_inf, **fit_parameters) -> str:
    """Hash of the exact bits of the table and of every parameter of :func:`fit_radiation`
    (defaults filled in)."""
    bound = inspect.signature(fit_radiation).bind(omega_rad_s, added_mass, damping, added_mass_inf, **fit_parameters)
    bound.apply_defaults()
    h = hashlib.sha256()
    for x in (omega_rad_s, added_mass, damping, added_mass_inf):
        h.update(np.ascontiguousarray(x, dtype=np.float64).tobytes())
    params = {k: (None if v is None else float(v)) for k, v in bound.arguments.items()
              if k not in ("omega_rad_s", "added_mass", "damping", "added_mass_inf")}
    params["version"] = RADIATION_CACHE_VERSION

    params["engine"] = model_cache_version()  # another fitting code or library: fitted again
    h.update(json.dumps(params, sort_keys=True).encode())
    return h.hexdigest()


def _model_arrays(model: RadiationModel, key: str) -> dict:
    ps = model.pairs
    return dict(
        added_mass_inf=model.added_mass_inf,
        kernel_t_s=model.kernel_t_s,
        kernel=model.kernel,
        pair_ints=np.array([[p.i, p.j, p.model.order, p.model.reflected_modes] for p in ps],
                           dtype=np.int64).reshape(-1, 4),
        pair_errors=np.array([[p.error_b, p.error_a, p.b_end_ratio] for p in ps], dtype=float).reshape(-1, 3),
        a=np.concatenate([p.model.a.ravel() for p in ps]) if ps else np.zeros(0),
        b=np.concatenate([p.model.b for p in ps]) if ps else np.zeros(0),
        c=np.concatenate([p.model.c for p in ps]) if ps else np.zeros(0),
        key=np.array(key),
        version=np.array(RADIATION_CACHE_VERSION),
    )


def _load_model(path, key: str) -> RadiationModel | None:
    """The cached fit at ``path`` if it is there, readable and of ``key``."""
    try:
        with np.load(path, allow_pickle=False) as d:
            if int(d["version"]) != RADIATION_CACHE_VERSION or str(d["key"]) != key:
                return None
            ints, errs, a, b, c = d["pair_ints"], d["pair_errors"], d["a"], d["b"], d["c"]
            pairs, ka, kv = [], 0, 0
            for (i, j, o, refl), (eb, ea, end) in zip(ints.tolist(), errs.tolist(), strict=True):
                m = StateSpaceKernel(a[ka:ka + o * o].reshape(o, o).copy(), b[kv:kv + o].copy(), c[kv:kv + o].copy(),
                                     o, refl)
                pairs.append(PairFit(i, j, m, eb, ea, end))
                ka += o * o
                kv += o
            return RadiationModel(d["added_mass_inf"], pairs, d["kernel_t_s"], d["kernel"])
    except FileNotFoundError:
        return None
    except (OSError, EOFError, ValueError, KeyError, zipfile.BadZipFile):
        return None


def fit_radiation_cached(omega_rad_s, added_mass, damping, added_mass_inf, *, cache_dir=None,
                         **fit_parameters) -> RadiationModel:
    """:func:`fit_radiation`, stored in ``cache_dir`` (``radiation-<key>.npz``,
    keyed by :func:`radiation_key`) when one is given: the first process to
    fit a table publishes the file (atomic, first writer wins) and every
    process, that one included, uses the file's contents, so all get the same
    bits whatever their thread count or memory layout."""
    if cache_dir is None:
        return fit_radiation(omega_rad_s, added_mass, damping, added_mass_inf, **fit_parameters)

    key = radiation_key(omega_rad_s, added_mass, damping, added_mass_inf, **fit_parameters)
    path = Path(cache_dir) / f"radiation-{key[:32]}.npz"
    model = _load_model(path, key)
    if model is None:
        model = fit_radiation(omega_rad_s, added_mass, damping, added_mass_inf, **fit_parameters)
        publish_npz(path, _model_arrays(model, key), lambda p: _load_model(p, key) is not None)
        model = _load_model(path, key) or model
    return model


def convolution_force(t_s, kernel, velocity_history) -> np.ndarray:
    """-int_0^t K(t - tau) xd(tau) dtau at the last time of a uniformly sampled
    velocity history (n, 6), kernel (nk, 6, 6) on the same step (cross-check)."""
    v = np.asarray(velocity_history, dtype=float)
    k = np.asarray(kernel, dtype=float)
    dt = t_s[1] - t_s[0]
    n = min(len(v), len(k))
    kk = k[:n]  # K(0), K(dt), ...
    vv = v[::-1][:n]  # xd(t), xd(t - dt), ...
    w = np.full(n, dt)
    w[0] = w[-1] = dt / 2
    return -np.einsum("k,kij,kj->i", w, kk, vv)

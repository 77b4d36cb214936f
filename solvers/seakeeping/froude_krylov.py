"""Non-linear Froude-Krylov and hydrostatic forces on the instantaneous wetted hull.

The undisturbed incident-wave pressure (hydrostatic plus dynamic),

    p = -rho g z + rho g sum_i a_i Z(k_i z) cos(theta_i),

is integrated over the part of each hull panel that lies below the local
wave surface at the panel's current position. Deep water: Z = e^{kz} below
the mean level and, above it, the linear extrapolation Z = 1 + k z (the
``"linear"`` stretching of :mod:`solvers.waves.realisation`, consistent with
the linear diffraction and radiation at the mean position). Phases
theta_i = omega_e,i t - k_i (x cos b_i + y sin b_i) + phi_i in the frame
moving with the ship (:mod:`solvers.waves.realisation`).

Wetting: each panel (split into triangles) is clipped by the horizontal
plane through the wave elevation at its centre; the wetted polygon's vector
area and centroid are exact for that plane, so a panel half out of the water
carries half its load. Pressure is evaluated at the wetted centroid.

Force and moment about the centre of gravity G (seakeeping-frame axes):
F = -sum p S_w, M = -sum p (c_w - x_G) x S_w, with S_w the wetted vector
area (normal into the fluid).

The kernels are compiled with numba. The direct sums (``_fk_kernel``,
:meth:`FroudeKrylov.loads_reference`) cost a cos and an exp per panel and
component; in long-crested seas :meth:`FroudeKrylov.loads` evaluates the
same field by a local Taylor expansion on a grid of centres (see
``_fk_kernel_expansion``), equal to the direct sums within 1e-15 relative
per component (tests hold the loads to 1e-10), with O(components)
transcendental calls per evaluation. That kernel also sorts the panels
before clipping: certainly dry ones (lowest possible corner above a bound
of the crest over their column) cost nothing, wholly wet ones are
integrated from body-frame tables (:func:`panel_wet_integrals`), and only
those the surface may cut are placed and clipped; equal to the clipped sums
to round-off. Spread seas use the direct sums.
"""
from __future__ import annotations

import math
from typing import NamedTuple

import numpy as np
from numba import njit

from ..constants import G_M_S2, RHO_SEA_WATER_KG_M3
from ..errors import InputError


# No fastmath in these kernels: with reassociation the vectorised sums depend on
# array alignment, so two processes could differ in the last bits and a campaign
# realisation would not be reproduced bit for bit (it cost 6 % of speed here).
@njit(cache=True)
def _clip_triangle(p0, p1, p2, d0, d1, d2, out):
    """Integrals over the part of triangle (p0, p1, p2) where d <= 0.

    d are signed heights above the cutting plane. Fills ``out`` (10,) with
    [S (vector area, 3), A, int r dA (3), int z r dA (3)] and returns A.
    The second moments make the moment of a linearly varying pressure exact
    (evaluating it at the centroid alone leaves a spurious couple that does
    not vanish with symmetry)."""
    pts = np.empty((4, 3))
    n = 0
    for k in range(3):
        if k == 0:
            a, b, da, db = p0, p1, d0, d1
        elif k == 1:
            a, b, da, db = p1, p2, d1, d2
        else:
            a, b, da, db = p2, p0, d2, d0
        if da <= 0.0:
            pts[n] = a
            n += 1
        if (da <= 0.0) != (db <= 0.0):
            t = da / (da - db)
            pts[n] = a + t * (b - a)
            n += 1
    for i in range(10):
        out[i] = 0.0
    if n < 3:
        return 0.0
    for k in range(1, n - 1):
        v0, v1, v2 = pts[0], pts[k], pts[k + 1]
        cr = np.cross(v1 - v0, v2 - v0) * 0.5
        ar = np.sqrt(cr[0] ** 2 + cr[1] ** 2 + cr[2] ** 2)
        sz = v0[2] + v1[2] + v2[2]
        for i in range(3):
            out[i] += cr[i]
            si = v0[i] + v1[i] + v2[i]
            out[4 + i] += ar * si / 3.0
            # int x_i z dA = (A/12) [sum_k v_ki v_kz + (sum v_ki)(sum v_kz)]
            out[7 + i] += ar / 12.0 * (v0[i] * v0[2] + v1[i] * v1[2] + v2[i] * v2[2] + si * sz)
        out[3] += ar
    return out[3]


@njit(cache=True, inline='always')
def _panel_centre_xy(c, is_tri):
    """Horizontal position of a panel's centre (corner mean; a triangle repeats its last corner)."""
    if is_tri:
        return (c[0, 0] + c[1, 0] + c[2, 0]) / 3.0, (c[0, 1] + c[1, 1] + c[2, 1]) / 3.0
    return 0.25 * (c[0, 0] + c[1, 0] + c[2, 0] + c[3, 0]), 0.25 * (c[0, 1] + c[1, 1] + c[2, 1] + c[3, 1])


@njit(cache=True)
def _phase_sums(omega_e, kx, ky, phase, amp, wavenumber, t, xc, yc, cosv):
    """cos(theta_i) into cosv and the elevation sum a_i cos(theta_i) at (xc, yc)."""
    zeta = 0.0
    for i in range(amp.shape[0]):
        cv = np.cos(omega_e[i] * t - kx[i] * xc - ky[i] * yc + phase[i])
        cosv[i] = cv
        zeta += amp[i] * cv
    return zeta


@njit(cache=True)
def _dynamic_pressure(amp, wavenumber, cosv, zw):
    """p_dyn/(rho g) and its z-derivative at height zw (deep water, linear stretching above 0)."""
    pdyn = 0.0
    dpdyn = 0.0
    if zw <= 0.0:
        for i in range(amp.shape[0]):
            e = amp[i] * np.exp(wavenumber[i] * zw) * cosv[i]
            pdyn += e
            dpdyn += wavenumber[i] * e
    else:
        for i in range(amp.shape[0]):
            e = amp[i] * cosv[i]
            pdyn += e * (1.0 + wavenumber[i] * zw)
            dpdyn += wavenumber[i] * e
    return pdyn, dpdyn


@njit(cache=True)
def _fk_kernel(corners, is_tri, cog, t, amp, kx, ky, omega_e, phase, wavenumber, rho, g, out_force, out_moment,
               wet_area, elevation):
    """Accumulate F and M (about cog) over all panels; corners (n, 4, 3) in the seakeeping frame.

    The incident pressure is evaluated once per panel (value and vertical
    gradient at the centroid of its wetted part) and taken as linear over the
    panel: exact for the hydrostatic part, second order in the panel size for
    the dynamic one."""
    n_pan = corners.shape[0]
    n_comp = amp.shape[0]
    cosv = np.empty(n_comp)
    buf = np.empty((2, 10))
    for i in range(3):
        out_force[i] = 0.0
        out_moment[i] = 0.0
    for j in range(n_pan):
        c = corners[j]
        xc, yc = _panel_centre_xy(c, is_tri[j])
        zeta = _phase_sums(omega_e, kx, ky, phase, amp, wavenumber, t, xc, yc, cosv)
        elevation[j] = zeta
        wa = 0.0
        za = 0.0
        n_tri = 1 if is_tri[j] else 2
        for tri_k in range(n_tri):
            if tri_k == 0:
                a, b, cc = c[0], c[1], c[2]
            else:
                a, b, cc = c[0], c[2], c[3]
            ar = _clip_triangle(a, b, cc, a[2] - zeta, b[2] - zeta, cc[2] - zeta, buf[tri_k])
            wa += ar
            za += buf[tri_k, 6]
        wet_area[j] = wa
        if wa <= 0.0:
            continue
        zw = za / wa
        pdyn, dpdyn = _dynamic_pressure(amp, wavenumber, cosv, zw)
        beta = rho * g * (dpdyn - 1.0)
        alpha = rho * g * (pdyn - zw) - beta * zw  # p(z) = alpha + beta z over the panel
        for tri_k in range(n_tri):
            _add_linear_pressure(buf[tri_k], alpha, beta, cog, out_force, out_moment)


@njit(cache=True, inline='always')
def _add_linear_pressure(bt, alpha, beta, cog, out_force, out_moment):
    """Add the load of p(z) = alpha + beta z on one clipped triangle (integrals ``bt``, see
    :func:`_clip_triangle`): F = -p_c S, M = -[alpha (R1 - G A) + beta (R2 - G R1z)] x n."""
    ar = bt[3]
    if ar <= 0.0:
        return
    p_c = alpha + beta * bt[6] / ar
    nx, ny, nz = bt[0] / ar, bt[1] / ar, bt[2] / ar
    out_force[0] -= p_c * bt[0]
    out_force[1] -= p_c * bt[1]
    out_force[2] -= p_c * bt[2]
    q0 = alpha * (bt[4] - cog[0] * ar) + beta * (bt[7] - cog[0] * bt[6])
    q1 = alpha * (bt[5] - cog[1] * ar) + beta * (bt[8] - cog[1] * bt[6])
    q2 = alpha * (bt[6] - cog[2] * ar) + beta * (bt[9] - cog[2] * bt[6])
    out_moment[0] -= q1 * nz - q2 * ny
    out_moment[1] -= q2 * nx - q0 * nz
    out_moment[2] -= q0 * ny - q1 * nx


@njit(cache=True)
def wave_elevation(x, y, t, amp, kx, ky, omega_e, phase):
    """Incident-wave elevation (m) at points (x, y) of the moving frame at time t."""
    out = np.empty(x.shape[0])
    for j in range(x.shape[0]):
        z = 0.0
        for i in range(amp.shape[0]):
            z += amp[i] * np.cos(omega_e[i] * t - kx[i] * x[j] - ky[i] * y[j] + phase[i])
        out[j] = z
    return out



# --------------------------------------------------------------------------- local (Taylor) expansion kernel
#
# Long-crested seas (one direction b for every component): the incident field
# is the real part of an analytic function of w = z - i s, s = x cos b + y sin b,
#
#     f(w) = sum_i A_i e^{k_i w},   A_i = a_i e^{i (omega_e,i t + phi_i)},
#
# with p_dyn/(rho g) = Re f(z - i s) (z <= 0), zeta = Re f(-i s) and
# d(p_dyn/(rho g))/dz = Re f'(w). Around the centres w_c = -r h - i m h of a
# square grid (spacing h, rows r >= 0 below the mean level) f is expanded in
# Taylor series, f(w) = sum_n c_n (w - w_c)^n with c_n = sum_i A_i k_i^n
# e^{k_i w_c} / n!. Each panel point uses its nearest centre (|w - w_c| <=
# h / sqrt 2), so the truncation error is below
# EXPANSION_TOLERANCE * sum_i a_i e^{k_i z_c} for every component. Cost per
# evaluation: (centres x terms x components) for the coefficients plus
# (points x terms) for the series, against (points x components) cos and exp
# for the direct sum; e^{-i k h} steps the centres along s (one complex
# multiply per centre and component), so the only transcendental calls are
# O(components) per evaluation.

EXPANSION_TOLERANCE = 1e-15
"""Relative truncation bound of the local expansion (per component, of a_i e^{k_i z_c})."""
EXPANSION_KH = 7.0
"""Grid spacing of the centres times the largest wavenumber (sets the number of terms;
39 at 7). The fastest of 5-8 on fishing-24, results equal to 1e-12: docs/performance.md,
"Expansion grid 7 / k_max"."""
EXPANSION_MAX_STEP_M = 3.0
"""Largest grid spacing (m), for seas of long waves only."""


def expansion_terms(kr: float, tolerance: float = EXPANSION_TOLERANCE) -> int:
    """Number L of Taylor coefficients for f (L terms) and f' (L - 1 terms): L - 2 is
    the first order n with kr^n/n! e^kr <= ``tolerance``, kr = k_max |w - w_c| (a bound on
    the remainder of e^{k (w - w_c)} after n terms; f' keeps one order more than that)."""
    n, term = 0, 1.0
    bound = math.exp(kr)
    while term * bound > tolerance:
        n += 1
        term *= kr / n
    return n + 2


@njit(cache=True, inline='always')
def _clip_triangle_scalar(w, j, i0, i1, i2, level, pts, buf, tri):
    """:func:`_clip_triangle` for corners w[j, i0], w[j, i1], w[j, i2] cut at z = level, into
    buf[j, tri], without temporary arrays or views (``pts`` (4, 3) work space); same
    operations, same order."""
    n = 0
    for e in range(3):
        if e == 0:
            ia, ib = i0, i1
        elif e == 1:
            ia, ib = i1, i2
        else:
            ia, ib = i2, i0
        da = w[j, ia, 2] - level
        db = w[j, ib, 2] - level
        if da <= 0.0:
            pts[n, 0] = w[j, ia, 0]
            pts[n, 1] = w[j, ia, 1]
            pts[n, 2] = w[j, ia, 2]
            n += 1
        if (da <= 0.0) != (db <= 0.0):
            t = da / (da - db)
            for q in range(3):
                pts[n, q] = w[j, ia, q] + t * (w[j, ib, q] - w[j, ia, q])
            n += 1
    for i in range(10):
        buf[j, tri, i] = 0.0
    if n < 3:
        return 0.0
    for kk in range(1, n - 1):
        ux = pts[kk, 0] - pts[0, 0]
        uy = pts[kk, 1] - pts[0, 1]
        uz = pts[kk, 2] - pts[0, 2]
        vx = pts[kk + 1, 0] - pts[0, 0]
        vy = pts[kk + 1, 1] - pts[0, 1]
        vz = pts[kk + 1, 2] - pts[0, 2]
        cx = (uy * vz - uz * vy) * 0.5
        cy = (uz * vx - ux * vz) * 0.5
        cz = (ux * vy - uy * vx) * 0.5
        ar = np.sqrt(cx ** 2 + cy ** 2 + cz ** 2)
        sz = pts[0, 2] + pts[kk, 2] + pts[kk + 1, 2]
        buf[j, tri, 0] += cx
        buf[j, tri, 1] += cy
        buf[j, tri, 2] += cz
        for i in range(3):
            si = pts[0, i] + pts[kk, i] + pts[kk + 1, i]
            buf[j, tri, 4 + i] += ar * si / 3.0
            buf[j, tri, 7 + i] += ar / 12.0 * (pts[0, i] * pts[0, 2] + pts[kk, i] * pts[kk, 2]
                                               + pts[kk + 1, i] * pts[kk + 1, 2] + si * sz)
        buf[j, tri, 3] += ar
    return buf[j, tri, 3]


@njit(cache=True)
def _column_phasors(amp, k, omega_e, phase, step_re, step_im, t, h, m0, n_m):
    """A_i e^{-i k_i s_m} for the columns s_m = (m0 + m) h: real and imaginary parts (n_m, N)."""
    n = amp.shape[0]
    er = np.empty((n_m, n))
    ei = np.empty((n_m, n))
    s0 = m0 * h
    for i in range(n):
        ph = omega_e[i] * t + phase[i] - k[i] * s0
        er[0, i] = amp[i] * math.cos(ph)
        ei[0, i] = amp[i] * math.sin(ph)
    for m in range(1, n_m):  # step along s: e^{-i k h}
        for i in range(n):
            er[m, i] = er[m - 1, i] * step_re[i] - ei[m - 1, i] * step_im[i]
            ei[m, i] = er[m - 1, i] * step_im[i] + ei[m - 1, i] * step_re[i]
    return er, ei


@njit(cache=True)
def _centre_coefficients(er, ei, decay, taylor_t, rows, cols):
    """Taylor coefficients c_q = sum_i A_i e^{k_i w_c} k_i^q / q! at the centres (rows[c], cols[c]).

    ``decay`` (N,) is e^{-k h}; ``taylor_t`` (N, L) holds k^q / q!. Returns
    (2 n_centres, L): row 2c the real, 2c + 1 the imaginary parts."""
    n = er.shape[1]
    n_c = rows.shape[0]
    r_max = 0
    for c in range(n_c):
        r_max = max(r_max, rows[c])
    dec = np.empty((r_max + 1, n))
    for i in range(n):
        dec[0, i] = 1.0
    for r in range(1, r_max + 1):
        for i in range(n):
            dec[r, i] = dec[r - 1, i] * decay[i]
    b = np.empty((2 * n_c, n))
    for c in range(n_c):
        for i in range(n):
            d = dec[rows[c], i]
            b[2 * c, i] = er[cols[c], i] * d
            b[2 * c + 1, i] = ei[cols[c], i] * d
    return np.dot(b, taylor_t)


@njit(cache=True)
def _series(coef, centre, dz, ds, with_derivative, out_f, out_df):
    """Re f and Re f' at w_c + dz - i ds for each point (coefficients of its centre)."""
    n_terms = coef.shape[1]
    for j in range(centre.shape[0]):
        cr = coef[2 * centre[j]]
        ci = coef[2 * centre[j] + 1]
        x = dz[j]
        y = ds[j]
        fr = 0.0
        fi = 0.0
        gr = 0.0
        gi = 0.0
        for q in range(n_terms - 1, 0, -1):  # (fr + i fi)(x - i y) + c
            a = fr * x + fi * y + cr[q]
            fi = fi * x - fr * y + ci[q]
            fr = a
            if with_derivative:
                a = gr * x + gi * y + q * cr[q]
                gi = gi * x - gr * y + q * ci[q]
                gr = a
        out_f[j] = fr * x + fi * y + cr[0]
        if with_derivative:
            out_df[j] = gr


@njit(cache=True)
def _grid_columns(s, h):
    """Nearest centre column (relative to the smallest) and offsets for abscissae s."""
    n = s.shape[0]
    mi = np.empty(n, dtype=np.int64)
    lo = 1 << 62
    hi = -(1 << 62)
    for j in range(n):
        q = int(math.floor(s[j] / h + 0.5))
        mi[j] = q
        lo = min(lo, q)
        hi = max(hi, q)
    ds = np.empty(n)
    for j in range(n):
        ds[j] = s[j] - mi[j] * h
        mi[j] -= lo
    return lo, hi - lo + 1, mi, ds


@njit(cache=True)
def _elevation_expansion(x, y, t, amp, k, omega_e, phase, cos_b, sin_b, step_re, step_im, decay, taylor, h):
    """zeta at points (x, y) by the local expansion on the row z = 0."""
    n = x.shape[0]
    s = np.empty(n)
    for j in range(n):
        s[j] = x[j] * cos_b + y[j] * sin_b
    m0, n_m, col, ds = _grid_columns(s, h)
    er, ei = _column_phasors(amp, k, omega_e, phase, step_re, step_im, t, h, m0, n_m)
    coef = _centre_coefficients(er, ei, decay, taylor, np.zeros(n_m, dtype=np.int64), np.arange(n_m))
    out = np.empty(n)
    _series_grouped(coef, col, np.zeros(n), ds, False, out, out)
    return out


@njit(cache=True)
def _horner_block(fr, fi, x, y, cr, ci):
    """Horner steps q = L-1..1 of Re/Im f for the points of one centre (contiguous slices;
    a separate function so that the loop over the points vectorises)."""
    for q in range(cr.shape[0] - 1, 0, -1):  # (fr + i fi)(x - i y) + c
        a_r = cr[q]
        a_i = ci[q]
        for p in range(fr.shape[0]):
            a = fr[p] * x[p] + fi[p] * y[p] + a_r
            fi[p] = fi[p] * x[p] - fr[p] * y[p] + a_i
            fr[p] = a


@njit(cache=True)
def _horner_block_derivative(gr, gi, x, y, cr, ci):
    """As :func:`_horner_block` for f' (coefficients q c_q)."""
    for q in range(cr.shape[0] - 1, 0, -1):
        a_r = q * cr[q]
        a_i = q * ci[q]
        for p in range(gr.shape[0]):
            a = gr[p] * x[p] + gi[p] * y[p] + a_r
            gi[p] = gi[p] * x[p] - gr[p] * y[p] + a_i
            gr[p] = a


@njit(cache=True)
def _series_grouped(coef, centre, dz, ds, with_derivative, out_f, out_df):
    """:func:`_series` with the points taken centre by centre: the same operations on each
    point (bit for bit), but the Horner steps of the points sharing a centre are independent
    and run as one vectorised loop, instead of one dependent chain per point."""
    n = centre.shape[0]
    n_c = coef.shape[0] // 2
    start = np.zeros(n_c + 1, dtype=np.int64)
    for j in range(n):
        start[centre[j] + 1] += 1
    for c in range(n_c):
        start[c + 1] += start[c]
    fill = start[:n_c].copy()
    order = np.empty(n, dtype=np.int64)
    for j in range(n):
        c = centre[j]
        order[fill[c]] = j
        fill[c] += 1
    x = np.empty(n)
    y = np.empty(n)
    for p in range(n):
        x[p] = dz[order[p]]
        y[p] = ds[order[p]]
    fr = np.zeros(n)
    fi = np.zeros(n)
    gr = np.zeros(n if with_derivative else 0)
    gi = np.zeros(n if with_derivative else 0)
    for c in range(n_c):
        lo = start[c]
        hi = start[c + 1]
        if lo == hi:
            continue
        _horner_block(fr[lo:hi], fi[lo:hi], x[lo:hi], y[lo:hi], coef[2 * c], coef[2 * c + 1])
        c0 = coef[2 * c, 0]
        for p in range(lo, hi):
            out_f[order[p]] = fr[p] * x[p] + fi[p] * y[p] + c0
        if with_derivative:
            _horner_block_derivative(gr[lo:hi], gi[lo:hi], x[lo:hi], y[lo:hi], coef[2 * c], coef[2 * c + 1])
            for p in range(lo, hi):
                out_df[order[p]] = gr[p]


DRY_MARGIN_M = 1e-6
"""Margin (m) of the certainly-dry test, far above the round-off of the elevation bound."""


@njit(cache=True)
def _column_crest_bounds(coef0, h):
    """Bounds of zeta over each column |s - s_m| <= h/2 from its row-0 series, (n_m, 2):
    the crest Re c_0 + sum_q |c_q| (h/2)^q (plus :data:`DRY_MARGIN_M`) and the trough
    Re c_0 - sum_q |c_q| (h/2)^q (minus it)."""
    n_m = coef0.shape[0] // 2
    out = np.empty((n_m, 2))
    half = 0.5 * h
    for m in range(n_m):
        b = 0.0
        p = 1.0
        for q in range(1, coef0.shape[1]):
            p *= half
            b += math.sqrt(coef0[2 * m, q] ** 2 + coef0[2 * m + 1, q] ** 2) * p
        out[m, 0] = coef0[2 * m, 0] + b + DRY_MARGIN_M
        out[m, 1] = coef0[2 * m, 0] - b - DRY_MARGIN_M
    return out


@njit(cache=True, inline='always')
def _mark_wholly_wet(j, wet_table, rotation, cog, whole, wet_area, zw_all):
    """Panel j entirely under the water plane: its wetted area is the whole panel's and its
    wetted centroid height the rigid transform of the body-frame first moment."""
    a_tot = wet_table[j, 3]
    whole[j] = True
    wet_area[j] = a_tot
    zw_all[j] = cog[2] + (rotation[2, 0] * wet_table[j, 4] + rotation[2, 1] * wet_table[j, 5]
                          + rotation[2, 2] * wet_table[j, 6]) / a_tot


class FKHull(NamedTuple):
    """Body-frame panel data of :func:`_fk_kernel_expansion`: corners (n, 4, 3) relative
    to G, triangle flags, centres (n, 3) and corner radii (n,) of
    :func:`panel_centres_and_radii`, the whole-panel integrals (n, 28) of
    :func:`panel_wet_integrals`; water density (kg/m^3) and gravity (m/s^2)."""
    corners_body: np.ndarray
    is_tri: np.ndarray
    centre_body: np.ndarray
    radius: np.ndarray
    wet_table: np.ndarray
    rho: float
    g: float


class FKSea(NamedTuple):
    """A long-crested sea for the local expansion (:class:`WaveField`'s arrays, the
    amplitudes apart): wavenumbers, encounter frequencies, phases, direction cosines,
    the column step e^{-i k h} (re, im), the row decay e^{-k h}, the Taylor table
    k^q / q! (N, L) and the grid spacing h (m)."""
    k: np.ndarray
    omega_e: np.ndarray
    phase: np.ndarray
    cos_b: float
    sin_b: float
    step_re: np.ndarray
    step_im: np.ndarray
    decay: np.ndarray
    taylor: np.ndarray
    h: float


class FKWork(NamedTuple):
    """Outputs and work arrays of :func:`_fk_kernel_expansion`: force (3,) and moment (3,),
    per-panel wetted area and elevation, placed corners (n, 4, 3), clipped integrals (n, 2, 10)."""
    force: np.ndarray
    moment: np.ndarray
    wet_area: np.ndarray
    elevation: np.ndarray
    world: np.ndarray
    buf: np.ndarray


class RowCache(NamedTuple):
    """Row-0 cache of :func:`_fk_kernel_expansion` (:func:`row_cache`): key (t, m0, n_m),
    column phasors (re, im), row-0 coefficients and crest bounds; arrays with no rows: no cache."""
    key: np.ndarray
    er: np.ndarray
    ei: np.ndarray
    coef0: np.ndarray
    crest: np.ndarray


@njit(cache=True, inline='always')
def _place_centres(hull, rotation, cog, cos_b, sin_b):
    """Each panel centre's abscissa s along the wave direction and the heights of its
    lowest and highest possible corner (centre height -+ radius), seakeeping frame."""
    cb = hull.centre_body
    n_pan = cb.shape[0]
    s = np.empty(n_pan)
    zlow = np.empty(n_pan)
    zhigh = np.empty(n_pan)
    for j in range(n_pan):
        cx = cog[0] + rotation[0, 0] * cb[j, 0] + rotation[0, 1] * cb[j, 1] + rotation[0, 2] * cb[j, 2]
        cy = cog[1] + rotation[1, 0] * cb[j, 0] + rotation[1, 1] * cb[j, 1] + rotation[1, 2] * cb[j, 2]
        cz = cog[2] + rotation[2, 0] * cb[j, 0] + rotation[2, 1] * cb[j, 1] + rotation[2, 2] * cb[j, 2]
        s[j] = cx * cos_b + cy * sin_b
        zlow[j] = cz - hull.radius[j]
        zhigh[j] = cz + hull.radius[j]
    return s, zlow, zhigh


@njit(cache=True, inline='always')
def _row0(t, amp, sea, m0, n_m, cache):
    """(phasors re, im, row-0 coefficients, crest bounds) of columns m0..m0 + n_m - 1,
    from ``cache`` when it holds this t and these columns, else computed (and cached)."""
    if cache.er.shape[0] >= n_m and cache.key[0] == t and cache.key[1] == m0 and cache.key[2] == n_m:
        return cache.er[:n_m], cache.ei[:n_m], cache.coef0[:2 * n_m], cache.crest[:n_m]
    # elevation (row 0) first: it sets the clipping
    er, ei = _column_phasors(amp, sea.k, sea.omega_e, sea.phase, sea.step_re, sea.step_im, t, sea.h, m0, n_m)
    coef0 = _centre_coefficients(er, ei, sea.decay, sea.taylor, np.zeros(n_m, dtype=np.int64), np.arange(n_m))
    crest = _column_crest_bounds(coef0, sea.h)
    if cache.er.shape[0] >= n_m:
        cache.er[:n_m] = er
        cache.ei[:n_m] = ei
        cache.coef0[:2 * n_m] = coef0
        cache.crest[:n_m] = crest
        cache.key[0] = t
        cache.key[1] = m0
        cache.key[2] = n_m
    return er, ei, coef0, crest


@njit(cache=True, inline='always')
def _sort_by_crest(zlow, zhigh, col, crest, wet_table, wet_area, elevation):
    """Panels certainly dry (marked), certainly wholly wet (``sure_wet``) and the
    candidates (``cand``) by the crest and trough bounds of their columns; returns
    (cand, n_cand, sure_wet, n_sure, lowest candidate corner or 0)."""
    n_pan = zlow.shape[0]
    cand = np.empty(n_pan, dtype=np.int64)
    sure_wet = np.empty(n_pan, dtype=np.int64)
    n_cand = 0
    n_sure = 0
    zmin = 0.0
    for j in range(n_pan):
        if zlow[j] > crest[col[j], 0]:
            wet_area[j] = 0.0
            elevation[j] = np.nan
            continue
        zmin = min(zmin, zlow[j])
        if zhigh[j] < crest[col[j], 1] and wet_table[j, 3] > 0.0:
            elevation[j] = np.inf
            sure_wet[n_sure] = j
            n_sure += 1
            continue
        cand[n_cand] = j
        n_cand += 1
    return cand, n_cand, sure_wet, n_sure, zmin


@njit(cache=True, inline='always')
def _candidate_elevations(amp, coef0, col, ds, cand, n_cand, elevation):
    """The elevation at the candidates' centres from the row-0 series."""
    if amp.shape[0] == 0:
        for q in range(n_cand):
            elevation[cand[q]] = 0.0
        return
    zc = np.empty(n_cand)
    cc = np.empty(n_cand, dtype=np.int64)
    dc = np.empty(n_cand)
    for q in range(n_cand):
        cc[q] = col[cand[q]]
        dc[q] = ds[cand[q]]
    _series_grouped(coef0, cc, np.zeros(n_cand), dc, False, zc, zc)
    for q in range(n_cand):
        elevation[cand[q]] = zc[q]


@njit(cache=True, inline='always')
def _wet_panels(hull, rotation, cog, zlow, zhigh, cand, n_cand, sure_wet, n_sure, work):
    """The wetted panels: the certainly wholly wet ones, then the candidates wholly
    under their plane (from the body-frame tables) or cut by it (placed and clipped
    into ``work.buf``). Returns (wet_idx, n_wet, wetted centroid heights, whole flags)."""
    n_pan = zlow.shape[0]
    wet_table = hull.wet_table
    corners_body = hull.corners_body
    world = work.world
    buf = work.buf
    wet_area = work.wet_area
    pts = np.empty((4, 3))
    zw_all = np.empty(n_pan)
    whole = np.zeros(n_pan, dtype=np.bool_)
    wet_idx = np.empty(n_cand + n_sure, dtype=np.int64)
    n_wet = 0
    for q in range(n_sure):  # certainly wholly wet: as the wholly wet candidates below
        j = sure_wet[q]
        _mark_wholly_wet(j, wet_table, rotation, cog, whole, wet_area, zw_all)
        wet_idx[n_wet] = j
        n_wet += 1
    for q in range(n_cand):
        j = cand[q]
        zeta = work.elevation[j]
        if zlow[j] > zeta:  # every corner above the plane: dry
            wet_area[j] = 0.0
            continue
        a_tot = wet_table[j, 3]
        if zhigh[j] < zeta and a_tot > 0.0:  # every corner below the plane: wholly wet
            _mark_wholly_wet(j, wet_table, rotation, cog, whole, wet_area, zw_all)
            wet_idx[n_wet] = j
            n_wet += 1
            continue
        for c in range(4):
            for a in range(3):
                world[j, c, a] = (cog[a] + rotation[a, 0] * corners_body[j, c, 0]
                                  + rotation[a, 1] * corners_body[j, c, 1] + rotation[a, 2] * corners_body[j, c, 2])
        wa = _clip_triangle_scalar(world, j, 0, 1, 2, zeta, pts, buf, 0)
        za = buf[j, 0, 6]
        n_tri = 1 if hull.is_tri[j] else 2
        if n_tri == 2:
            wa += _clip_triangle_scalar(world, j, 0, 2, 3, zeta, pts, buf, 1)
            za += buf[j, 1, 6]
        else:
            buf[j, 1, 3] = 0.0
        wet_area[j] = wa
        if wa > 0.0:
            zw_all[j] = za / wa
            wet_idx[n_wet] = j
            n_wet += 1
    return wet_idx, n_wet, zw_all, whole


@njit(cache=True, inline='always')
def _wet_pressures(amp, sea, er, ei, coef0, col, ds, n_m, n_rows, wet_idx, n_wet, zw_all):
    """p_dyn/(rho g) and its z-derivative at the wetted centroids: the series of each
    point's nearest centre (row r at z = -r h, column m; row 0 known already), linear
    above the mean level."""
    h = sea.h
    pdyn = np.zeros(n_wet)
    dpdyn = np.zeros(n_wet)
    if amp.shape[0] == 0:
        return pdyn, dpdyn
    slot = np.full((n_rows, n_m), -1, dtype=np.int64)
    rows = np.empty(n_wet, dtype=np.int64)
    cols = np.empty(n_wet, dtype=np.int64)
    n_used = 0
    centre = np.empty(n_wet, dtype=np.int64)
    dzw = np.empty(n_wet)
    dsw = np.empty(n_wet)
    for q in range(n_wet):
        j = wet_idx[q]
        zw = zw_all[j]
        r = min(int(math.floor(-zw / h + 0.5)), n_rows - 1) if zw < 0.0 else 0
        m = col[j]
        if r > 0 and slot[r, m] < 0:
            slot[r, m] = n_used
            rows[n_used] = r
            cols[n_used] = m
            n_used += 1
        centre[q] = slot[r, m]
        dsw[q] = ds[j]
        dzw[q] = zw + r * h if zw < 0.0 else 0.0  # above the mean level: values at z = 0, then linear
    coef = np.empty((2 * (n_used + n_m), sea.taylor.shape[1]))
    if n_used > 0:
        coef[: 2 * n_used] = _centre_coefficients(er, ei, sea.decay, sea.taylor, rows[:n_used], cols[:n_used])
    coef[2 * n_used:] = coef0
    for q in range(n_wet):
        if centre[q] < 0:
            centre[q] = n_used + col[wet_idx[q]]
    _series_grouped(coef, centre, dzw, dsw, True, pdyn, dpdyn)
    for q in range(n_wet):
        zw = zw_all[wet_idx[q]]
        if zw > 0.0:
            pdyn[q] += zw * dpdyn[q]
    return pdyn, dpdyn


@njit(cache=True, inline='always')
def _sum_loads(hull, rotation, cog, wet_idx, n_wet, zw_all, whole, pdyn, dpdyn, work):
    """Add the loads of p(z) = alpha + beta z on the wetted panels to ``work.force`` and
    ``work.moment``: wholly wet panels from their body-frame tables, summed in body axes
    and rotated once, clipped ones triangle by triangle."""
    rho = hull.rho
    g = hull.g
    fb = np.zeros(3)  # load of the wholly wet panels, body axes
    mb = np.zeros(3)
    r2x, r2y, r2z = rotation[2, 0], rotation[2, 1], rotation[2, 2]
    for q in range(n_wet):
        j = wet_idx[q]
        zw = zw_all[j]
        beta = rho * g * (dpdyn[q] - 1.0)
        alpha = rho * g * (pdyn[q] - zw) - beta * zw
        if whole[j]:
            # F = -R [(alpha + beta z_G) S + beta N r2], M = -R [(alpha + beta z_G) P + beta T r2]
            wt = hull.wet_table[j]
            c1 = alpha + beta * cog[2]
            for a in range(3):
                fb[a] -= c1 * wt[a] + beta * (wt[10 + 3 * a] * r2x + wt[11 + 3 * a] * r2y + wt[12 + 3 * a] * r2z)
                mb[a] -= c1 * wt[7 + a] + beta * (wt[19 + 3 * a] * r2x + wt[20 + 3 * a] * r2y + wt[21 + 3 * a] * r2z)
        else:
            for tri_k in range(2):
                _add_linear_pressure(work.buf[j, tri_k], alpha, beta, cog, work.force, work.moment)
    for a in range(3):
        work.force[a] += rotation[a, 0] * fb[0] + rotation[a, 1] * fb[1] + rotation[a, 2] * fb[2]
        work.moment[a] += rotation[a, 0] * mb[0] + rotation[a, 1] * mb[1] + rotation[a, 2] * mb[2]


@njit(cache=True)
def _fk_kernel_expansion(hull, rotation, cog, t, amp, sea, work, cache):
    """As :func:`_fk_kernel` (same clipping, pressure model and sums), with the incident
    field from the local expansion; the panels (``hull``, :class:`FKHull`) are placed
    here (body -> seakeeping frame: ``rotation``, G at ``cog``) at time t (s) in the sea
    ``sea`` (:class:`FKSea`) of amplitudes ``amp`` (m); loads and per-panel values into
    ``work`` (:class:`FKWork`), ``cache`` the row-0 cache (:class:`RowCache`).

    A panel whose lowest possible corner (centre height - radius) lies above
    the bound of the wave crest over its column (:func:`_column_crest_bounds`)
    is certainly dry: it is neither placed, nor its elevation evaluated, nor
    clipped (``wet_area`` 0, ``elevation`` NaN); one whose highest possible
    corner lies below the bound of the trough is certainly wholly wet, and its
    elevation is not evaluated either (``elevation`` +inf). For the others the
    elevation at the centre is evaluated; then a panel whose lowest possible
    corner is above it is dry (not placed, not clipped), one whose highest
    possible corner (centre height + radius) is below it is wholly wet: its
    integrals are the rigid transform of the body-frame ones (``wet_table``;
    no placement, no clipping), and its load is summed in body axes and
    rotated once. Only the panels the surface may cut are placed and
    clipped. All this equals the clipped sums to round-off.

    Row-0 cache: the column phasors, row-0 coefficients and crest bounds
    depend only on t, the amplitudes and the columns (m0, n_m). With a cache
    the caller promises that equal t means equal ``amp`` (the engine's ramped
    amplitudes are a function of t), and an evaluation at the same t and
    columns as the cached one reuses them (RK4's two mid-step stages; a
    step's last stage and the next step's first): the same numbers, computed
    once. Returns (m0, row-0 coefficients)."""
    h = sea.h
    s, zlow, zhigh = _place_centres(hull, rotation, cog, sea.cos_b, sea.sin_b)
    m0, n_m, col, ds = _grid_columns(s, h)
    for i in range(3):
        work.force[i] = 0.0
        work.moment[i] = 0.0
    if amp.shape[0] == 0:
        coef0 = np.empty((0, sea.taylor.shape[1]))
        er = np.empty((0, 0))
        ei = np.empty((0, 0))
        crest = np.empty((n_m, 2))
        crest[:, 0] = DRY_MARGIN_M
        crest[:, 1] = -DRY_MARGIN_M
    else:
        er, ei, coef0, crest = _row0(t, amp, sea, m0, n_m, cache)
    cand, n_cand, sure_wet, n_sure, zmin = _sort_by_crest(zlow, zhigh, col, crest, hull.wet_table, work.wet_area,
                                                          work.elevation)
    # rows needed: down to the lowest possible corner (wetted centroids lie above it)
    n_rows = int(math.floor(-zmin / h + 0.5)) + 1
    if n_cand + n_sure == 0:
        return m0, coef0
    _candidate_elevations(amp, coef0, col, ds, cand, n_cand, work.elevation)
    wet_idx, n_wet, zw_all, whole = _wet_panels(hull, rotation, cog, zlow, zhigh, cand, n_cand, sure_wet, n_sure,
                                                work)
    if n_wet == 0:
        return m0, coef0
    pdyn, dpdyn = _wet_pressures(amp, sea, er, ei, coef0, col, ds, n_m, n_rows, wet_idx, n_wet, zw_all)
    _sum_loads(hull, rotation, cog, wet_idx, n_wet, zw_all, whole, pdyn, dpdyn, work)
    return m0, coef0


@njit(cache=True)
def _elevation_from_row(x, y, cos_b, sin_b, h, m0, coef0, out):
    """zeta at (x, y) from row-0 coefficients of columns m0.. (False if a point's centre is not among them)."""
    n = x.shape[0]
    col = np.empty(n, dtype=np.int64)
    ds = np.empty(n)
    n_m = coef0.shape[0] // 2
    for j in range(n):
        s = x[j] * cos_b + y[j] * sin_b
        q = int(math.floor(s / h + 0.5))
        if q < m0 or q >= m0 + n_m:
            return False
        col[j] = q - m0
        ds[j] = s - q * h
    _series_grouped(coef0, col, np.zeros(n), ds, False, out, out)
    return True

class WaveField:
    """The realisation's components as flat arrays for the compiled kernels.

    Deep water only (finite depth needs the cosh factors; the engine refuses
    it until they are in the kernel). ``speed_m_s`` is the ship's mean speed:
    phases are for the frame moving with it. ``amp`` may be replaced (the
    engine scales it by the start-up ramp); the other arrays are fixed.

    A long-crested sea (every component in one direction) is evaluated by
    the local expansion (``long_crested`` True; grid spacing
    ``expansion_step_m`` = min(EXPANSION_MAX_STEP_M, EXPANSION_KH / k_max), ``expansion_terms``
    coefficients); a spread sea by the direct sums.
    """

    def __init__(self, realisation=None, speed_m_s: float = 0.0):
        if realisation is None:  # calm water
            z = np.zeros(0)
            self.amp = self.kx = self.ky = self.omega_e = self.phase = self.k = z
            self._setup_expansion(np.zeros(1))
            return
        if np.isfinite(realisation.depth_m):
            raise InputError("waves.depth_m", "the time-domain engine supports deep water only for now")
        k = np.asarray(realisation.wavenumber_rad_m, dtype=float)
        b = np.asarray(realisation.direction_rad, dtype=float)
        self.amp = np.ascontiguousarray(realisation.amplitude_m, dtype=float)
        self.k = np.ascontiguousarray(k)
        self.kx = np.ascontiguousarray(k * np.cos(b))
        self.ky = np.ascontiguousarray(k * np.sin(b))
        self.omega_e = np.ascontiguousarray(realisation.omega_rad_s - k * speed_m_s * np.cos(b))
        self.phase = np.ascontiguousarray(realisation.phase_rad, dtype=float)
        self._setup_expansion(b)

    def _setup_expansion(self, direction_rad):
        self._row0 = None  # (t, amp, m0, coefficients) of the last FroudeKrylov evaluation
        self._sea = None  # expansion_sea()
        b = np.asarray(direction_rad, dtype=float)
        self.long_crested = bool(np.all(b == b[0]))
        self.cos_b = float(np.cos(b[0]))
        self.sin_b = float(np.sin(b[0]))
        k_max = float(np.max(self.k)) if self.k.size else 0.0
        h = EXPANSION_MAX_STEP_M if k_max <= 0 else min(EXPANSION_MAX_STEP_M, EXPANSION_KH / k_max)
        self.expansion_step_m = h
        self.expansion_terms = expansion_terms(k_max * h / math.sqrt(2.0))
        self.step_re = np.ascontiguousarray(np.cos(self.k * h))
        self.step_im = np.ascontiguousarray(-np.sin(self.k * h))
        self.decay = np.ascontiguousarray(np.exp(-self.k * h))
        taylor = np.ones((self.expansion_terms, self.k.size))
        for q in range(1, self.expansion_terms):
            taylor[q] = taylor[q - 1] * self.k / q
        self.taylor = np.ascontiguousarray(taylor.T)  # (N, L): k_i^q / q!

    def expansion_sea(self) -> FKSea:
        """The arrays of the local expansion as :func:`_fk_kernel_expansion` takes them (built once: only
        ``amp`` may change, and it is passed apart)."""
        if self._sea is None:
            self._sea = FKSea(self.k, self.omega_e, self.phase, self.cos_b, self.sin_b, self.step_re, self.step_im,
                              self.decay, self.taylor, self.expansion_step_m)
        return self._sea

    def elevation(self, x, y, t: float) -> np.ndarray:
        """zeta (m) at points (x, y) of the moving frame at time t (s).

        Right after :meth:`FroudeKrylov.loads` at the same t and with the same
        ``amp`` array, the z = 0 coefficients of that evaluation are reused
        for points inside the hull's span (the deck openings)."""
        x = np.ascontiguousarray(np.atleast_1d(x), dtype=float)
        y = np.ascontiguousarray(np.broadcast_to(np.atleast_1d(y), x.shape), dtype=float)
        row = self._row0
        if row is not None and row[0] == t and row[1] is self.amp and row[3].shape[0]:
            out = np.empty(x.shape[0])
            if _elevation_from_row(x, y, self.cos_b, self.sin_b, self.expansion_step_m, row[2], row[3], out):
                return out
        if self.long_crested and self.amp.size:
            return _elevation_expansion(x, y, float(t), self.amp, self.k, self.omega_e, self.phase, self.cos_b,
                                        self.sin_b, self.step_re, self.step_im, self.decay, self.taylor,
                                        self.expansion_step_m)
        return self.elevation_direct(x, y, t)

    def elevation_direct(self, x, y, t: float) -> np.ndarray:
        """The direct sum (reference for the expansion)."""
        x = np.ascontiguousarray(np.atleast_1d(x), dtype=float)
        y = np.ascontiguousarray(np.broadcast_to(np.atleast_1d(y), x.shape), dtype=float)
        return wave_elevation(x, y, float(t), self.amp, self.kx, self.ky, self.omega_e, self.phase)


_NO_ROW_CACHE = RowCache(np.full(3, np.nan), np.zeros((0, 0)), np.zeros((0, 0)), np.zeros((0, 0)), np.zeros((0, 2)))
"""Row-0 cache arguments of :func:`_fk_kernel_expansion` that disable it (the Python path:
``WaveField.amp`` may change between calls at the same t)."""


def row_cache(n_panels_span_m: float, waves: WaveField):
    """Row-0 cache arrays of :func:`_fk_kernel_expansion` for hulls whose panel centres lie
    within ``n_panels_span_m`` (m) of G, for the sea ``waves``."""
    n = waves.amp.shape[0]
    cap = int(2.0 * n_panels_span_m / waves.expansion_step_m) + 3
    lt = waves.taylor.shape[1]
    return RowCache(np.full(3, np.nan), np.zeros((cap, n)), np.zeros((cap, n)), np.zeros((2 * cap, lt)),
                    np.zeros((cap, 2)))


def panel_centres_and_radii(corners: np.ndarray, is_triangle: np.ndarray):
    """Each panel's centre (corner mean; a triangle's three corners) (n, 3) and the largest
    distance (m) of one of its corners from it (n,), slightly enlarged (by 1e-9 relative) so
    that round-off never makes a corner lie further out."""
    tri = np.asarray(is_triangle, dtype=bool)
    c = np.asarray(corners, dtype=float)
    centre = np.where(tri[:, None], c[:, :3].mean(axis=1), c.mean(axis=1))
    radius = np.linalg.norm(c - centre[:, None, :], axis=2).max(axis=1)
    return np.ascontiguousarray(centre), np.ascontiguousarray(radius * (1 + 1e-9) + 1e-12)


def panel_wet_integrals(corners: np.ndarray, is_triangle: np.ndarray) -> np.ndarray:
    """Integrals over each whole panel in the body frame (about G), for the wholly wet
    panels of :func:`_fk_kernel_expansion`; (n, 28) rows
    [S (3), A, m1 (3), P (3), N (3x3), T (3x3)] with, summed over the panel's triangles t
    (vertices v, vector area S_t, area A_t, normal n_t = S_t / A_t),
    m1 = sum int r dA, P = sum m1_t x n_t, N = sum n_t m1_t^T and
    T = -sum [n_t]x M2_t, M2_t = int r r^T dA = (A_t / 12)(sum_k v_k v_k^T + (sum v)(sum v)^T).

    With the pose (R, G) and r2 the last row of R, a linear pressure
    p = alpha + beta z on the wholly wet panel gives
    F = -R [(alpha + beta z_G) S + beta N r2] and M_G = -R [(alpha + beta z_G) P + beta T r2]
    (the per-triangle sums of ``_add_linear_pressure`` rewritten with r = G + R r_b),
    and its wetted centroid z_G + (r2 . m1) / A."""
    c = np.asarray(corners, dtype=float)
    tri = np.asarray(is_triangle, dtype=bool)
    out = np.zeros((len(c), 28))
    for j in range(len(c)):
        for t, (i0, i1, i2) in enumerate(((0, 1, 2), (0, 2, 3))):
            if t == 1 and tri[j]:
                break
            v = c[j, [i0, i1, i2]]
            st = 0.5 * np.cross(v[1] - v[0], v[2] - v[0])
            at = float(np.linalg.norm(st))
            if at == 0.0:
                continue
            nt = st / at
            sv = v.sum(axis=0)
            m1 = at * sv / 3.0
            m2 = at / 12.0 * (v.T @ v + np.outer(sv, sv))
            cross_n = np.array([[0.0, -nt[2], nt[1]], [nt[2], 0.0, -nt[0]], [-nt[1], nt[0], 0.0]])
            out[j, 0:3] += st
            out[j, 3] += at
            out[j, 4:7] += m1
            out[j, 7:10] += np.cross(m1, nt)
            out[j, 10:19] += np.outer(nt, m1).ravel()
            out[j, 19:28] -= (cross_n @ m2).ravel()
    return np.ascontiguousarray(out)


class FroudeKrylov:
    """Incident-wave plus hydrostatic loads on a set of hull panels.

    ``corners_body`` (n, 4, 3): panel corners relative to G in body axes
    (triangles repeat their last corner), normals into the fluid by the
    right-hand rule as in :class:`solvers.hull.mesh.Mesh`.

    :meth:`loads` uses the local expansion of the incident field in
    long-crested seas (and calm water) and the direct sums otherwise;
    :meth:`loads_reference` always uses the direct sums (the reference the
    tests hold the expansion to). After a call, ``wet_area_m2`` holds each
    panel's wetted area and ``elevation_m`` the wave elevation at its centre
    (NaN where :meth:`loads` skipped the panel as certainly dry).
    """

    def __init__(self, corners_body: np.ndarray, is_triangle: np.ndarray, rho_kg_m3: float = RHO_SEA_WATER_KG_M3,
                 g_m_s2: float = G_M_S2):
        self.corners_body = np.ascontiguousarray(corners_body, dtype=float)
        self.is_triangle = np.ascontiguousarray(is_triangle, dtype=np.bool_)
        self.rho = float(rho_kg_m3)
        self.g = float(g_m_s2)
        n = len(self.corners_body)
        self._force = np.zeros(3)
        self._moment = np.zeros(3)
        self.wet_area_m2 = np.zeros(n)
        self.elevation_m = np.zeros(n)
        self._world = np.empty((n, 4, 3))  # work arrays of the expansion kernel
        self._buf = np.empty((n, 2, 10))
        self.centre_body, self.radius_m = panel_centres_and_radii(self.corners_body, self.is_triangle)
        self.wet_table = panel_wet_integrals(self.corners_body, self.is_triangle)
        self._hull = FKHull(self.corners_body, self.is_triangle, self.centre_body, self.radius_m, self.wet_table,
                            self.rho, self.g)
        self._work = FKWork(self._force, self._moment, self.wet_area_m2, self.elevation_m, self._world, self._buf)

    @classmethod
    def from_mesh(cls, mesh, cog_ship_m, **kw) -> FroudeKrylov:
        """Panels of a ship-frame mesh, corners taken relative to G."""
        corners = mesh.vertices[mesh.faces] - np.asarray(cog_ship_m, dtype=float)
        return cls(corners, mesh.is_triangle, **kw)

    def loads(self, position_m: np.ndarray, rotation: np.ndarray, t: float, waves: WaveField) -> np.ndarray:
        """(6,) force (N) and moment about G (N m), seakeeping-frame axes.

        ``position_m`` is G in the seakeeping frame, ``rotation`` the body ->
        seakeeping rotation matrix."""
        if not waves.long_crested:
            return self.loads_reference(position_m, rotation, t, waves)
        m0, coef0 = _fk_kernel_expansion(self._hull, np.ascontiguousarray(rotation, dtype=float),
                                         np.ascontiguousarray(position_m, dtype=float), float(t), waves.amp,
                                         waves.expansion_sea(), self._work, _NO_ROW_CACHE)
        waves._row0 = (float(t), waves.amp, m0, coef0)
        return np.concatenate([self._force, self._moment])

    def loads_reference(self, position_m: np.ndarray, rotation: np.ndarray, t: float, waves: WaveField) -> np.ndarray:
        """:meth:`loads` by the direct sums over components (cos and exp per panel and component)."""
        world = self.corners_body @ rotation.T + position_m
        _fk_kernel(
            np.ascontiguousarray(world), self.is_triangle, np.ascontiguousarray(position_m, dtype=float), float(t),
            waves.amp, waves.kx, waves.ky, waves.omega_e, waves.phase, waves.k, self.rho, self.g,
            self._force, self._moment, self.wet_area_m2, self.elevation_m,
        )
        return np.concatenate([self._force, self._moment])

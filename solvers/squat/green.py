"""Green function of a rectangular canal with a rigid still-water plane.

Neumann Green function of the double-body flow in a canal of width W (walls at
y_c = +-W/2 about the canal centre line) and depth h (bed z = -h, rigid plane
z = 0): all mirror images of a unit source, G = sum_images 1/r (regularised;
the 1/(4 pi) applied later), summed in exact, rapidly convergent pieces:
parallel planes by Breit's (1991) modal form (rho >= h) or direct images plus
an Euler-Maclaurin tail (rho < h), the walls' logarithms in closed form
(Newman 1992), evanescent modes only within 5 h. Infinite depth or width are
limits of the same. The solver integrates the near images over the panels and
takes the smooth remainder at the centroid. Additive constants of G are
dropped (the closed double body's net source is zero). Derivation:
docs/derivations/canal-green.md.
"""
from __future__ import annotations

import math
from enum import IntEnum

import numpy as np
from numba import njit, prange


class GreenKind(IntEnum):
    """Which planes the Green function mirrors besides the still-water plane
    (numba compiles the members as constants)."""
    OPEN = 0  # unbounded, or open deep water: no remainder
    DEPTH = 1  # finite depth, infinite width
    WIDTH = 2  # infinite depth, finite width
    CANAL = 3  # finite depth and width

K_IMAGES = 10  # direct image terms each way before the analytic tail
RHO_MODAL = 5.0  # columns farther than RHO_MODAL * h carry only the log mode

# near-image skip masks in the (family, k) notation of _p_images: bit
# (fam*3 + k + 1), fam 0 <-> a = z - z', fam 1 <-> a = z + z', image term
# 1/sqrt(rho^2 + (a + 2 h k)^2).
#   depth planes: source (0,0), surface mirror (1,0), bed mirror (1,1),
#   z' - 2h (0,1), z' + 2h (0,-1)
MASK_DEPTH = (1 << 1) | (1 << 4) | (1 << 5) | (1 << 2) | (1 << 0)
#   wall planes (deep canal, u = y_c - W/2): source (0,0), wall +W/2 (1,0), wall -W/2 (1,1)
MASK_WALLS = (1 << 1) | (1 << 4) | (1 << 5)


@njit(cache=True)
def _k0_large(x):
    """K0(x) for x >= 2 (Abramowitz & Stegun 9.8.6, relative error < 2e-7)."""
    t = 2.0 / x
    return (
        math.exp(-x)
        / math.sqrt(x)
        * (
            1.25331414
            + t * (-0.07832358 + t * (0.02189568 + t * (-0.01062446 + t * (0.00587872
                                                                      + t * (-0.00251540 + t * 0.00053208)))))
        )
    )


@njit(cache=True)
def _p_images(rho, z, zp, h, mask):
    """Parallel-plane sum by images with analytic tails, excluding the images
    flagged in ``mask`` (see MASK_DEPTH); the regularised form P_img."""
    K = K_IMAGES
    s = 0.0
    r2 = rho * rho
    for fam in range(2):
        a = z - zp if fam == 0 else z + zp
        for k in range(-K, K + 1):
            if -1 <= k <= 1 and (mask >> (fam * 3 + k + 1)) & 1:
                continue
            e = a + 2.0 * h * k
            s += 1.0 / math.sqrt(r2 + e * e)
        for sgn in (1.0, -1.0):
            X = sgn * a + 2.0 * h * (K + 0.5)
            q = math.sqrt(X * X + r2)
            s += -math.log(X + q) / (2.0 * h) + (-2.0 * h * X / (q * q * q)) / 24.0
    return s


@njit(cache=True)
def _q_modal(rho, z, zp, h):
    """Evanescent modes (4/h) sum K0(n pi rho/h) cos cos, for rho >= h."""
    s = 0.0
    n = 1
    while True:
        arg = n * math.pi * rho / h
        if arg > 40.0:
            break
        s += _k0_large(arg) * math.cos(n * math.pi * z / h) * math.cos(n * math.pi * zp / h)
        n += 1
    return 4.0 * s / h


@njit(cache=True)
def _near_sum(rho, z, zp, h, mask):
    """The masked images as plain 1/r (what _p_images leaves out)."""
    s = 0.0
    r2 = rho * rho
    for fam in range(2):
        a = z - zp if fam == 0 else z + zp
        for k in range(-1, 2):
            if (mask >> (fam * 3 + k + 1)) & 1:
                e = a + 2.0 * h * k
                s += 1.0 / math.sqrt(r2 + e * e)
    return s


@njit(cache=True)
def column_p(rho, z, zp, h, c_h, mask):
    """Parallel-plane column P(rho; z, z') minus its masked near images,
    regularised so that P -> -(2/h) ln rho far away (no constant)."""
    if rho < h:
        return _p_images(rho, z, zp, h, mask) - c_h
    s = -2.0 / h * math.log(rho) - _near_sum(rho, z, zp, h, mask)
    if rho < RHO_MODAL * h:
        s += _q_modal(rho, z, zp, h)
    return s


def regularisation_constant(h: float) -> float:
    """C(h) = P_img - P_modal (the images-with-tail and modal forms differ by
    this constant only; compared at rho = h, z = z' = -h/2)."""
    rho, z = h, -0.5 * h
    return float(_p_images(rho, z, z, h, 0) - (-2.0 / h * math.log(rho) + _q_modal(rho, z, z, h)))


@njit(cache=True)
def _ln_sinh2(a, b):
    """ln(sinh^2 a + sin^2 b) without overflow."""
    aa = abs(a)
    if aa > 20.0:
        e = math.exp(-2.0 * aa)
        return 2.0 * aa + math.log(0.25 * (1.0 - e) ** 2 + math.sin(b) ** 2 * e)
    return math.log(math.sinh(a) ** 2 + math.sin(b) ** 2)


@njit(cache=True)
def _ln_ratio(a, b):
    """ln((sinh^2 a + sin^2 b)/(a^2 + b^2)), smooth through a = b = 0."""
    r2 = a * a + b * b
    if r2 < 1e-8:
        return (a * a - b * b) / 3.0
    return _ln_sinh2(a, b) - math.log(r2)


@njit(cache=True, nogil=True, inline="always")
def ln_ratio_grad(a, b):
    """Partial derivatives (d/da, d/db) of :func:`_ln_ratio`."""
    r2 = a * a + b * b
    if r2 < 1e-8:
        return 2.0 * a / 3.0, -2.0 * b / 3.0
    den = math.sinh(a) ** 2 + math.sin(b) ** 2
    return (2.0 * math.sinh(a) * math.cosh(a) / den - 2.0 * a / r2,
            2.0 * math.sin(b) * math.cos(b) / den - 2.0 * b / r2)


@njit(cache=True)
def _family_hw(xi, eta, z, zp, h, W, c_h, mask_m0, mask_m1):
    """One wall-image family (finite h and W): the closed-form log sum over
    all its columns, plus the evanescent modes of the three columns nearest
    in eta (m*, m* +- 1), minus the near images of column 0 (mask_m0) and
    column -1 (mask_m1: the wall at -W/2 for the mirrored family)."""
    a = math.pi * xi / (2.0 * W)
    mstar = round(eta / (2.0 * W))
    s = 0.0
    handled_log = False
    for dm in range(-1, 2):
        m = mstar + dm
        e = eta - 2.0 * W * m
        rho = math.sqrt(xi * xi + e * e)
        mask = 0
        if m == 0:
            mask = mask_m0
        elif m == -1:
            mask = mask_m1
        if dm == 0 and rho < h:
            # log of the whole family combined with this column's own log
            b = math.pi * e / (2.0 * W)
            s += -(_ln_ratio(a, b) + 2.0 * math.log(math.pi / (2.0 * W))) / h
            s += _p_images(rho, z, zp, h, mask) - c_h
            handled_log = True
        else:
            if rho < RHO_MODAL * h:
                if rho < h:
                    s += _p_images(rho, z, zp, h, mask) - c_h + 2.0 / h * math.log(rho)
                else:
                    s += _q_modal(rho, z, zp, h) - _near_sum(rho, z, zp, h, mask)
            elif mask != 0:
                s -= _near_sum(rho, z, zp, h, mask)
    if not handled_log:
        s += -_ln_sinh2(a, math.pi * eta / (2.0 * W)) / h
    return s


@njit(cache=True)
def remainder(x, c, kind, h, W, y0, c_h, c_w, part):
    return remainder_w(x, c, kind, h, W, y0, c_h, c_w, part, True)


@njit(cache=True)
def remainder_w(x, c, kind, h, W, y0, c_h, c_w, part, wall_near):
    """Smooth remainder R = G - (near images) for field point x and source
    point c, both in the ship's water frame (canal centre at y = -y0).

    kind: a :class:`GreenKind` (as an int).
    part: 0 all, 1 the offset-independent share, 2 the offset-dependent one.
    wall_near: False when the wall images are far from the whole hull and
    are not integrated over panels (then nothing is subtracted for them).
    """
    if kind == GreenKind.OPEN:
        return 0.0
    xi = x[0] - c[0]
    if kind == GreenKind.DEPTH:
        if part == 2:
            return 0.0
        rho = math.sqrt(xi * xi + (x[1] - c[1]) ** 2)
        return column_p(rho, x[2], c[2], h, c_h, MASK_DEPTH)
    if kind == GreenKind.WIDTH:
        if part == 1:
            return 0.0
        u = x[1] + y0 - 0.5 * W
        up = c[1] + y0 - 0.5 * W
        s = 0.0
        mw = MASK_WALLS if wall_near else 1 << 1
        for fam in range(2):
            e = x[2] - c[2] if fam == 0 else x[2] + c[2]
            rho = math.sqrt(xi * xi + e * e)
            s += column_p(rho, u, up, W, c_w, mw)
        return s
    s = 0.0
    if part != 2:
        s += _family_hw(xi, x[1] - c[1], x[2], c[2], h, W, c_h, MASK_DEPTH, 0)
    if part != 1:
        mw = MASK_DEPTH if wall_near else 0
        s += _family_hw(xi, x[1] + c[1] + 2.0 * y0 - W, x[2], c[2], h, W, c_h, mw, mw)
    return s


@njit(cache=True)
def _wall_log_mode(xi, eta, h, W):
    """The walls' log mode -ln(sinh^2 a + sin^2 b) / h, a = k xi, b = k eta,
    k = pi / 2W, and its derivatives along xi and eta (large |a|: the
    asymptotic form, d/db ~ 0)."""
    k = math.pi / (2.0 * W)
    a = k * xi
    b = k * eta
    if abs(a) > 20.0:
        return -_ln_sinh2(a, b) / h, -2.0 * math.copysign(1.0, a) * k / h, 0.0
    sa, ca_ = math.sinh(a), math.cosh(a)
    sb, cb = math.sin(b), math.cos(b)
    den = sa * sa + sb * sb
    return -math.log(den) / h, -(2.0 * sa * ca_ * k) / (den * h), -(2.0 * sb * cb * k) / (den * h)


@njit(cache=True, nogil=True, inline="always")
def wall_column_near(xi, eta, h, W):
    """True if a wall-image column of the pair (xi = x0 - c0, eta = x1 + c1
    + 2 y0 - W) lies within RHO_MODAL h: there its evanescent modes matter."""
    mstar = round(eta / (2.0 * W))
    for dm in range(-1, 2):
        e = eta - 2.0 * W * (mstar + dm)
        if xi * xi + e * e < (RHO_MODAL * h) ** 2:
            return True
    return False


@njit(cache=True, nogil=True, inline="always")
def wall_log_pair(xi, eta, n0, n1, h, W):
    """The walls' log mode at a pair and its derivative along the source
    normal n (d xi/dc0 = -1, d eta/dc1 = +1)."""
    val, dval_dxi, dval_deta = _wall_log_mode(xi, eta, h, W)
    return val, -dval_dxi * n0 + dval_deta * n1


@njit(cache=True, nogil=True, inline="always")
def wall_family_far_s(x0, x1, c0, c1, n0, n1, h, W, y0):
    """:func:`wall_family_far` on scalars (field point x, source point c,
    source normal n; no array views in assembly loops)."""
    xi = x0 - c0
    eta = x1 + c1 + 2.0 * y0 - W
    if wall_column_near(xi, eta, h, W):
        return 0.0, 0.0, False
    val, dval = wall_log_pair(xi, eta, n0, n1, h, W)
    return val, dval, True


@njit(cache=True)
def wall_family_far(x, c, nrm, h, W, y0):
    """Offset-dependent remainder (finite h and W, walls far) and its
    derivative along the source normal ``nrm``, in closed form, or
    (0, 0, False) when a wall-image column is within RHO_MODAL * h (then
    the evanescent modes matter and :func:`remainder_w` must be used)."""
    return wall_family_far_s(x[0], x[1], c[0], c[1], nrm[0], nrm[1], h, W, y0)


@njit(cache=True, nogil=True, inline="always")
def own_family_log_s(x0, x1, c0, c1, n0, n1, kind, h, W):
    """The whole offset-independent Green function (direct column with all its
    depth images) and its derivative along the source normal when the
    source column is farther than RHO_MODAL * h (finite depth; kind 1 or 3):
    the log mode(s) alone. Field point (x0, x1), source point (c0, c1),
    source normal (n0, n1) as scalars. Returns (value, derivative, ok)."""
    xi = x0 - c0
    eta = x1 - c1
    rho2 = xi * xi + eta * eta
    if rho2 < (RHO_MODAL * h) ** 2:
        return 0.0, 0.0, False
    if kind == GreenKind.CANAL:
        for dm in (-1, 1):  # neighbouring wall-period columns of the same family
            e = eta - 2.0 * W * dm
            if xi * xi + e * e < (RHO_MODAL * h) ** 2:
                return 0.0, 0.0, False
        val, dxi, deta = _wall_log_mode(xi, eta, h, W)
    else:
        val = -math.log(rho2) / h
        dxi = -2.0 * xi / (rho2 * h)
        deta = -2.0 * eta / (rho2 * h)
    return val, -dxi * n0 - deta * n1, True


@njit(cache=True, nogil=True, inline="always")
def own_family_far_s(x0, x1, x2, c0, c1, c2, n0, n1, n2, kind, h, W):
    """:func:`own_family_far` on scalars (no array views in assembly loops)."""
    val, dval, ok = own_family_log_s(x0, x1, c0, c1, n0, n1, kind, h, W)
    if not ok:
        return 0.0, 0.0, False
    xi = x0 - c0
    eta = x1 - c1
    rho2 = xi * xi + eta * eta
    # minus the near images of the direct column (as points): field-point
    # maps z -> z, -z, -2h - z, z + 2h, z - 2h
    z = x2
    for q in range(5):
        if q == 0:
            zm = z
        elif q == 1:
            zm = -z
        elif q == 2:
            zm = -2.0 * h - z
        elif q == 3:
            zm = z + 2.0 * h
        else:
            zm = z - 2.0 * h
        ez = zm - c2
        r2 = rho2 + ez * ez
        r = math.sqrt(r2)
        val -= 1.0 / r
        # d/dc (1/|xm - c|) . n = (xm - c).n / r^3
        dval -= (xi * n0 + eta * n1 + ez * n2) / (r2 * r)
    return val, dval, True


@njit(cache=True)
def own_family_far(x, c, nrm, kind, h, W):
    """Offset-independent remainder and its derivative along the source
    normal in closed form when the source column is farther than
    RHO_MODAL * h (finite depth; kind 1 or 3): the log mode(s) minus the five
    near depth images as points. Returns (value, derivative, ok)."""
    return own_family_far_s(x[0], x[1], x[2], c[0], c[1], c[2], nrm[0], nrm[1], nrm[2], kind, h, W)


TABLE_RHO_STEPS = 160  # nodes over 0 <= rho <= RHO_MODAL h
TABLE_Z_STEPS = 32  # nodes over the hull's depth range, for z and z'


@njit(cache=True, parallel=True, nogil=True)
def _fill_column_table(h, c_h, zmin, nr, nz, tab):
    rmax = RHO_MODAL * h
    dr = rmax / nr
    dz = -zmin / nz
    eps_r = 1e-4 * h
    for i in prange(nr + 1):
        rho = i * dr
        for j in range(nz + 1):
            z = zmin + j * dz
            for k in range(nz + 1):
                zp = zmin + k * dz
                tab[i, j, k, 0] = column_p(rho, z, zp, h, c_h, MASK_DEPTH)
                if i == 0:
                    tab[i, j, k, 1] = 0.0  # even in rho
                else:
                    tab[i, j, k, 1] = (column_p(rho + eps_r, z, zp, h, c_h, MASK_DEPTH)
                                       - column_p(rho - eps_r, z, zp, h, c_h, MASK_DEPTH)) / (2 * eps_r)
                tab[i, j, k, 2] = (column_p(rho, z, zp + eps_r, h, c_h, MASK_DEPTH)
                                   - column_p(rho, z, zp - eps_r, h, c_h, MASK_DEPTH)) / (2 * eps_r)


def column_table(h: float, c_h: float, zmin: float) -> np.ndarray:
    """Table of the direct column T(rho, z, z') = column_p (near images
    removed) and its derivatives dT/drho, dT/dz' on a regular grid
    rho in [0, RHO_MODAL h], z, z' in [zmin, 0] (trilinear interpolation error
    ~1e-4 relative: T varies on the scale of the distance to the nearest
    image not integrated over panels, >= h)."""
    tab = np.empty((TABLE_RHO_STEPS + 1, TABLE_Z_STEPS + 1, TABLE_Z_STEPS + 1, 3))
    _fill_column_table(h, c_h, zmin, TABLE_RHO_STEPS, TABLE_Z_STEPS, tab)
    return tab


@njit(cache=True, nogil=True, inline="always")
def own_family_table_s(x0, x1, x2, c0, c1, c2, n0, n1, n2, kind, h, W, tab, zmin):
    """Offset-independent remainder and its source-normal derivative for a
    column nearer than RHO_MODAL h, from the table of :func:`column_table`
    plus, for a finite width, the closed-form wall-period log modes; points
    and the source normal as scalars. Returns (value, derivative, ok); ok
    is False outside the table."""
    xi = x0 - c0
    eta = x1 - c1
    rho = math.sqrt(xi * xi + eta * eta)
    rmax = RHO_MODAL * h
    if rho >= rmax or x2 < zmin or c2 < zmin:
        return 0.0, 0.0, False
    if kind == GreenKind.CANAL:
        for dm in (-1, 1):
            e = eta - 2.0 * W * dm
            if xi * xi + e * e < rmax * rmax:
                return 0.0, 0.0, False
    nr = tab.shape[0] - 1
    nz = tab.shape[1] - 1
    fr = rho / rmax * nr
    fz = (x2 - zmin) / (-zmin) * nz
    fp = (c2 - zmin) / (-zmin) * nz
    i = min(int(fr), nr - 1)
    j = min(int(fz), nz - 1)
    k = min(int(fp), nz - 1)
    tr, tz, tp = fr - i, fz - j, fp - k
    out0 = 0.0
    out1 = 0.0
    out2 = 0.0
    for di in range(2):
        wi = tr if di else 1.0 - tr
        for dj in range(2):
            wj = tz if dj else 1.0 - tz
            for dk in range(2):
                w = wi * wj * (tp if dk else 1.0 - tp)
                out0 += w * tab[i + di, j + dj, k + dk, 0]
                out1 += w * tab[i + di, j + dj, k + dk, 1]
                out2 += w * tab[i + di, j + dj, k + dk, 2]
    val = out0
    dval = out2 * n2
    if rho > 0.0:
        dval += out1 * (-(xi * n0 + eta * n1) / rho)
    if kind == GreenKind.CANAL:
        kk = math.pi / (2.0 * W)
        a = kk * xi
        b = kk * eta
        val += -(_ln_ratio(a, b) + 2.0 * math.log(kk)) / h
        fa, fb = ln_ratio_grad(a, b)
        # d/dc: a = k (x0 - c0), b = k (x1 - c1)
        dval += (fa * kk * n0 + fb * kk * n1) / h
    return val, dval, True


def near_image_maps(depth_m: float, width_m: float, offset_m: float, unbounded: bool = False):
    """Isometries applied to the *field point* that stand for the near images
    of every source panel, split into (offset-independent, offset-dependent)
    lists of rows (sy, ty, sz, tz): y -> sy y + ty, z -> sz z + tz.

    Must match the masks used by :func:`remainder`."""
    if unbounded:
        return np.array([[1.0, 0.0, 1.0, 0.0]]), np.zeros((0, 4))
    zmaps = [(1.0, 0.0), (-1.0, 0.0)]
    if math.isfinite(depth_m):
        h = depth_m
        zmaps += [(-1.0, -2.0 * h), (1.0, 2.0 * h), (1.0, -2.0 * h)]
    own = [(1.0, 0.0, sz, tz) for sz, tz in zmaps]
    walls = []
    if math.isfinite(width_m):
        W, y0 = width_m, offset_m
        for ty in (W - 2.0 * y0, -W - 2.0 * y0):
            walls += [(-1.0, ty, sz, tz) for sz, tz in zmaps]
    return np.array(own), np.array(walls).reshape(-1, 4)


def total_green(x, c, depth_m: float, width_m: float, offset_m: float = 0.0) -> float:
    """Full regularised G = sum of all images of 1/r at points (for tests and
    notebooks; up to an additive constant)."""
    x = np.asarray(x, float)
    c = np.asarray(c, float)
    kind, h, W, c_h, c_w = green_params(depth_m, width_m)
    own, walls = near_image_maps(depth_m, width_m, offset_m)
    s = remainder(x, c, int(kind), h, W, offset_m, c_h, c_w, 0)
    for sy, ty, sz, tz in np.vstack([own, walls]):
        xm = np.array([x[0], sy * x[1] + ty, sz * x[2] + tz])
        s += 1.0 / np.linalg.norm(xm - c)
    return float(s)


def green_params(depth_m: float, width_m: float):
    """(kind, h, W, C(h), C(W)) for :func:`remainder`."""
    hf, wf = math.isfinite(depth_m), math.isfinite(width_m)
    kind = GreenKind((GreenKind.DEPTH if hf else 0) + (GreenKind.WIDTH if wf else 0))
    h = depth_m if hf else 0.0
    W = width_m if wf else 0.0
    c_h = regularisation_constant(h) if hf else 0.0
    c_w = regularisation_constant(W) if (wf and not hf) else 0.0
    return kind, h, W, c_h, c_w

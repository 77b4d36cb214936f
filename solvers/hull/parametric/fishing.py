"""Parametric small fishing vessel (stern trawler / seiner type): round bilge,
immersed transom, cut-away forefoot, raked and flared bow, sheered and
cambered deck, bulwark with freeing ports.

``build(params) -> HullGeometry`` returns a closed, watertight panel mesh in
the ship frame (x forward from midship, y to port, z up from the keel; normals
out of the hull; metres) whose top is the deck surface, plus the deck edge, the
bulwark and the freeing ports both sides (what the water-on-deck model needs).
The offsets are closed-form (waterline from C_wp, sections y = b (1 - (1 - zeta)^n)
with the blend solved for C_b and LCB); bulwarks are not part of the closed
surface. Freeing-port area by the Torremolinos Protocol reg. II/12
(``"fishing"``) or ICLL 1966/88 reg. 24(1) (``"load_line"``). The form, the
parameter table (keys, units, defaults) and the port rules: docs/hulls-fishing.md.
Bad input raises ``InputError("hull.<key>", rule)``.
"""
from __future__ import annotations

import math
from dataclasses import asdict, dataclass, replace

import numpy as np
from scipy.optimize import brentq

from ...errors import InputError, LimitError
from ...validate import integer, known_keys, number_at
from ..geometry import Bulwark, FreeingPort, HullGeometry
from ..mesh import Mesh

FIELD = "hull"
#: ICLL 1966 reg. 33 standard height of a forecastle for L <= 30 m, m
FORECASTLE_STANDARD_HEIGHT_M = 1.80
MAX_PANELS = 40_000

# key -> (default or None if required, lower bound, upper bound, unit/description)
_MESH_KEYS = {"n_stations": (48, 8, 200), "n_below": (12, 3, 60), "n_above": (4, 1, 30), "n_deck": (5, 2, 40)}
_PORT_KEYS = {"x_m", "length_m", "height_m", "side", "sill_m"}
_LAYOUT_KEYS = {"count_per_side", "length_m", "height_m", "sill_m"}


@dataclass(frozen=True)
class FishingHullParams:
    """Validated parameters (SI). See the module docstring for their meaning."""

    lpp_m: float
    beam_m: float
    draft_m: float
    depth_m: float
    block_coefficient: float
    waterplane_coefficient: float
    midship_coefficient: float
    lcb_m: float | None
    sheer_fore_m: float
    sheer_aft_m: float
    camber_m: float
    transom_width_m: float
    transom_immersion_m: float
    run_length_m: float
    forefoot_length_m: float
    forefoot_height_m: float
    bow_flare_m: float
    stem_rake_m: float
    forecastle_length_m: float
    forecastle_height_m: float
    forecastle_break_m: float
    bulwark_height_m: float
    bulwark_x_aft_m: float
    bulwark_x_fore_m: float
    freeing_port_rule: str
    freeing_ports: object  # dict (layout) or list of dicts (explicit ports)
    n_stations: int
    n_below: int
    n_above: int
    n_deck: int
    name: str


def standard_sheer_m(lpp_m: float) -> tuple[float, float]:
    """ICLL 1966 reg. 38(8) standard sheer at (FP, AP), m: 50 (L/3 + 10) mm
    and 25 (L/3 + 10) mm with L in metres (the profile between is parabolic)."""
    base = lpp_m / 3.0 + 10.0
    return 0.050 * base, 0.025 * base


def validate(params: dict) -> FishingHullParams:
    """Check ``params`` (the vessel file's hull object) and fill defaults.

    Raises :class:`InputError` naming ``hull.<key>`` and the broken rule.
    """
    known = set(FishingHullParams.__dataclass_fields__) - set(_MESH_KEYS) - {"name"}
    known |= {"mesh", "name"}
    known_keys(FIELD, params, known)

    L = number_at(params, "lpp_m", FIELD, None, 8.0, 80.0)
    B = number_at(params, "beam_m", FIELD, None, 0.1 * L, L / 2.0)
    T = number_at(params, "draft_m", FIELD, None, 0.1 * B, 0.8 * B)
    D = number_at(params, "depth_m", FIELD, None, T, 3.0 * T, lo_open=True)
    if D - T < 0.02 * T:
        raise InputError(f"{FIELD}.depth_m", "freeboard depth_m - draft_m must be at least 2% of "
                                             f"the draught, got {D - T:g} m")
    cb = number_at(params, "block_coefficient", FIELD, None, 0.30, 0.80)
    cwp = number_at(params, "waterplane_coefficient", FIELD, 0.80, 0.60, 0.95)
    cm = number_at(params, "midship_coefficient", FIELD, 0.86, 0.55, 0.97)
    lcb = number_at(params, "lcb_m", FIELD, None, -0.10 * L, 0.05 * L, allow_none=True)
    sf_std, sa_std = standard_sheer_m(L)
    sheer_f = number_at(params, "sheer_fore_m", FIELD, sf_std, 0.0, 0.15 * L)
    sheer_a = number_at(params, "sheer_aft_m", FIELD, sa_std, 0.0, 0.15 * L)
    camber = number_at(params, "camber_m", FIELD, B / 50.0, 0.0, 0.1 * B)
    tw = number_at(params, "transom_width_m", FIELD, 0.6 * B, 0.05 * B, 0.95 * B)
    ti = number_at(params, "transom_immersion_m", FIELD, 0.15 * T, 0.0, 0.8 * T, lo_open=True)
    run = number_at(params, "run_length_m", FIELD, 0.30 * L, 0.05 * L, 0.5 * L)
    ffl = number_at(params, "forefoot_length_m", FIELD, 0.20 * L, 0.02 * L, 0.5 * L)
    ffh = number_at(params, "forefoot_height_m", FIELD, 0.35 * T, 0.0, 0.8 * T)
    flare = number_at(params, "bow_flare_m", FIELD, 0.06 * B, 0.0, 0.25 * B)
    rake = number_at(params, "stem_rake_m", FIELD, 0.05 * L, 0.0, 0.2 * L)
    fcl = number_at(params, "forecastle_length_m", FIELD, 0.0, 0.0, 0.5 * L)
    fch = number_at(params, "forecastle_height_m", FIELD, FORECASTLE_STANDARD_HEIGHT_M if fcl > 0 else 0.0, 0.0, 4.0)
    fcb = number_at(params, "forecastle_break_m", FIELD, 0.3, 0.05, 2.0)
    if fcl > 0 and fch <= 0:
        raise InputError(f"{FIELD}.forecastle_height_m", "must be > 0 when forecastle_length_m > 0")
    if fcl > 0 and fcb >= fcl:
        raise InputError(f"{FIELD}.forecastle_break_m", "must be shorter than forecastle_length_m")
    bh = number_at(params, "bulwark_height_m", FIELD, 1.0, 0.0, 3.0)
    x_stem = 0.5 * L + rake  # the stem at the deck
    bxa = number_at(params, "bulwark_x_aft_m", FIELD, -0.5 * L, -0.5 * L, x_stem)
    # with a forecastle the well (and its bulwark) ends at the forecastle break;
    # None = resolved in build() from the deck edge
    bxf = number_at(params, "bulwark_x_fore_m", FIELD, None if fcl > 0 else x_stem, -0.5 * L, x_stem, allow_none=True)
    if bh > 0 and bxf is not None and bxf - bxa < 0.05 * L:
        raise InputError(f"{FIELD}.bulwark_x_fore_m", "bulwark must extend at least 5% of lpp_m "
                                                      "forward of bulwark_x_aft_m")
    rule = params.get("freeing_port_rule", "fishing")
    if rule not in ("fishing", "load_line"):
        raise InputError(f"{FIELD}.freeing_port_rule", "must be 'fishing' (Torremolinos reg. II/12) or 'load_line' "
                                                       f"(ICLL reg. 24), got {rule!r}")
    ports = params.get("freeing_ports", {})
    if ports is None:
        ports = {}
    if not isinstance(ports, (dict, list)):
        raise InputError(f"{FIELD}.freeing_ports", "must be a layout object or a list of ports")

    mesh = params.get("mesh", {}) or {}
    known_keys(f"{FIELD}.mesh", mesh, _MESH_KEYS)
    counts = {k: integer(f"{FIELD}.mesh.{k}", mesh.get(k, dflt), lo, hi, int_only=True)
              for k, (dflt, lo, hi) in _MESH_KEYS.items()}

    # form feasibility
    if run + ffl > 0.9 * L:
        raise InputError(f"{FIELD}.run_length_m", "run_length_m + forefoot_length_m must not exceed 0.9 lpp_m")
    bt = 0.5 * tw / (0.5 * B)
    if cwp <= 0.5 * bt + 0.5 * (1 - 0.5 * bt):
        raise InputError(f"{FIELD}.waterplane_coefficient", "too small for transom_width_m: needs a waterline "
                         f"exponent >= 1 (C_wp > {0.5 * bt + 0.5 * (1 - 0.5 * bt):.3f})")
    if cb >= cm * cwp:
        raise InputError(f"{FIELD}.block_coefficient", "must be below midship_coefficient * "
                                                       f"waterplane_coefficient = {cm * cwp:.3f}")
    p = _waterline_exponent(cwp, bt)
    b75 = 0.5 * B * (1 - 0.75 ** p)
    if b75 + flare >= 0.5 * B * (1 - 0.75 ** 40):
        raise InputError(f"{FIELD}.bow_flare_m", "too large: deck half-breadth at 0.375 L forward would exceed the "
                                                 f"half beam ({0.5 * B - b75:.3f} m available)")

    return FishingHullParams(
        lpp_m=L, beam_m=B, draft_m=T, depth_m=D, block_coefficient=cb, waterplane_coefficient=cwp,
        midship_coefficient=cm, lcb_m=lcb, sheer_fore_m=sheer_f, sheer_aft_m=sheer_a, camber_m=camber,
        transom_width_m=tw, transom_immersion_m=ti, run_length_m=run, forefoot_length_m=ffl,
        forefoot_height_m=ffh, bow_flare_m=flare, stem_rake_m=rake, forecastle_length_m=fcl,
        forecastle_height_m=fch, forecastle_break_m=fcb, bulwark_height_m=bh,
        bulwark_x_aft_m=bxa, bulwark_x_fore_m=bxf, freeing_port_rule=rule, freeing_ports=ports,
        name=str(params.get("name", "fishing")), **counts,
    )


def _waterline_exponent(cwp: float, bt_frac: float) -> float:
    """Exponent p of the waterline ``1 - t^p`` giving C_wp with a transom of
    half-breadth ``bt_frac * B/2``: C_wp = bt/2 + c (1 - bt/2), c = p/(p+1)."""
    c = (cwp - 0.5 * bt_frac) / (1.0 - 0.5 * bt_frac)
    return c / (1.0 - c)


class FishingForm:
    """The analytic hull form: offsets as functions of x0 (and z), with the
    section fullness solved for C_b (and LCB). Lengths in metres."""

    def __init__(self, p: FishingHullParams):
        self.p = p
        L, B, T = p.lpp_m, p.beam_m, p.draft_m
        self.half_beam_m = 0.5 * B
        self.bt_m = 0.5 * p.transom_width_m
        self.wl_exponent = _waterline_exponent(p.waterplane_coefficient, self.bt_m / self.half_beam_m)
        t75 = 0.75
        b75 = self.half_beam_m * (1 - t75 ** self.wl_exponent)
        self.deck_exponent = math.log(1.0 - (b75 + p.bow_flare_m) / self.half_beam_m) / math.log(t75)
        self.n_mid = p.midship_coefficient / (1.0 - p.midship_coefficient)
        self.s_fore, self.s_aft = self._solve_fullness()
        self.design_volume_m3 = p.block_coefficient * L * B * T

    # --- longitudinal distributions (vectorised over x0) -----------------------
    def _t(self, x0):
        return np.clip(np.abs(np.asarray(x0, dtype=float)) / (0.5 * self.p.lpp_m), 0.0, 1.0)

    def waterline_half_breadth_m(self, x0):
        x0 = np.asarray(x0, dtype=float)
        t = self._t(x0)
        core = 1.0 - t ** self.wl_exponent
        return np.where(x0 >= 0, self.half_beam_m * core, self.bt_m + (self.half_beam_m - self.bt_m) * core)

    def deck_half_breadth_m(self, x0):
        x0 = np.asarray(x0, dtype=float)
        t = self._t(x0)
        fore = self.half_beam_m * (1.0 - t ** self.deck_exponent)
        return np.where(x0 >= 0, fore, self.waterline_half_breadth_m(x0))

    def keel_height_m(self, x0):
        p = self.p
        x0 = np.asarray(x0, dtype=float)
        xa = -0.5 * p.lpp_m + p.run_length_m
        xf = 0.5 * p.lpp_m - p.forefoot_length_m
        z_t = p.draft_m - p.transom_immersion_m
        aft = z_t * np.clip((xa - x0) / p.run_length_m, 0.0, 1.0) ** 2
        fore = p.forefoot_height_m * np.clip((x0 - xf) / p.forefoot_length_m, 0.0, 1.0) ** 2
        return aft + fore

    @property
    def forecastle_break_x0_m(self) -> float | None:
        """x0 of the forecastle's aft bulkhead (centre of the break), or None."""
        p = self.p
        return 0.5 * p.lpp_m - p.forecastle_length_m if p.forecastle_length_m > 0 else None

    def deck_at_side_m(self, x0):
        """Weather deck at side: parabolic sheer plus, with a forecastle, its
        height raised over a smooth (smoothstep) break of ``forecastle_break_m``."""
        p = self.p
        x0 = np.asarray(x0, dtype=float)
        t = self._t(x0)
        z = p.depth_m + np.where(x0 >= 0, p.sheer_fore_m, p.sheer_aft_m) * t ** 2
        xb = self.forecastle_break_x0_m
        if xb is not None:
            xi = np.clip((x0 - (xb - 0.5 * p.forecastle_break_m)) / p.forecastle_break_m, 0.0, 1.0)
            z = z + p.forecastle_height_m * xi * xi * (3.0 - 2.0 * xi)
        return z

    def camber_local_m(self, x0):
        return self.p.camber_m * self.deck_half_breadth_m(x0) / self.half_beam_m

    # end values of the section exponent: a V section at the stem, a fuller
    # (n = 2, area coefficient 2/3) section at the immersed transom
    N_STEM = 1.0
    N_TRANSOM = 2.0

    def section_exponent(self, x0, s_fore=None, s_aft=None):
        """Section exponent n(x0): n_m amidships, N_STEM / N_TRANSOM at the ends,
        ``n = n_e + (n_m - n_e)(1 - t^2)^s``; the blend exponents s (fore, aft)
        carry the fullness (small s: full body, large s: fine ends); smooth
        (no knuckle in the sectional area curve) amidships for every s."""
        x0 = np.asarray(x0, dtype=float)
        s_fore = self.s_fore if s_fore is None else s_fore
        s_aft = self.s_aft if s_aft is None else s_aft
        t = self._t(x0)
        fore = x0 >= 0
        ne = np.where(fore, self.N_STEM, self.N_TRANSOM)
        s = np.where(fore, s_fore, s_aft)
        return ne + (self.n_mid - ne) * (1.0 - t ** 2) ** s

    def rake_shift_m(self, x0, z):
        """Forward shift of a point at height z (stem rake, bow only)."""
        p = self.p
        x0 = np.asarray(x0, dtype=float)
        zf = float(self.deck_at_side_m(0.5 * p.lpp_m))
        w = np.clip(x0 / (0.5 * p.lpp_m), 0.0, 1.0) ** 2
        return p.stem_rake_m * w * np.clip((np.asarray(z) - p.draft_m) / (zf - p.draft_m), 0.0, 1.0)

    # --- volume and fullness ------------------------------------------------------
    _NX = 2001

    def _areas(self, x0, s_fore, s_aft):
        d = self.p.draft_m - self.keel_height_m(x0)
        n = self.section_exponent(x0, s_fore, s_aft)
        return 2.0 * self.waterline_half_breadth_m(x0) * d * n / (n + 1.0)

    def _volume_lcb(self, s_fore, s_aft):
        x = np.linspace(-0.5 * self.p.lpp_m, 0.5 * self.p.lpp_m, self._NX)
        a = self._areas(x, s_fore, s_aft)
        v = np.trapezoid(a, x)
        return v, np.trapezoid(a * x, x) / v

    def _solve_fullness(self):
        p = self.p
        target = p.block_coefficient * p.lpp_m * p.beam_m * p.draft_m
        lo, hi = 0.02, 30.0

        def vol_err(nf, na):
            return self._volume_lcb(nf, na)[0] - target

        def solve_same():
            def f(n):
                return vol_err(n, n)

            if f(lo) < 0 or f(hi) > 0:
                vmin, vmax = (self._volume_lcb(hi, hi)[0], self._volume_lcb(lo, lo)[0])
                k = p.lpp_m * p.beam_m * p.draft_m
                raise InputError(f"{FIELD}.block_coefficient", "not attainable with this waterplane, midship "
                                 f"section and keel profile: range [{vmin / k:.3f}, {vmax / k:.3f}]")
            n = brentq(f, lo, hi, xtol=1e-10)
            return n, n

        if p.lcb_m is None:
            return solve_same()

        def nf_for(na):
            def f(nf):
                return vol_err(nf, na)

            if f(lo) < 0 or f(hi) > 0:
                return None
            return brentq(f, lo, hi, xtol=1e-10)

        # scan the aft fullness, keep those for which the forebody can close the volume
        grid = np.geomspace(lo, hi, 41)
        pts = []
        for na in grid:
            nf = nf_for(na)
            if nf is not None:
                pts.append((na, nf, self._volume_lcb(nf, na)[1]))
        if not pts:
            return solve_same()
        lcbs = np.array([q[2] for q in pts])
        if not (lcbs.min() <= p.lcb_m <= lcbs.max()):
            raise InputError(f"{FIELD}.lcb_m", "not attainable with this block coefficient and form: range "
                                               f"[{lcbs.min():.3f}, {lcbs.max():.3f}] m from midship")
        i = int(np.argmin(np.abs(lcbs - p.lcb_m)))
        j = i + 1 if i + 1 < len(pts) and (lcbs[i] - p.lcb_m) * (lcbs[i + 1] - p.lcb_m) <= 0 else max(i - 1, 0)
        a, b = sorted((pts[i][0], pts[j][0]))
        if a == b:
            return pts[i][1], pts[i][0]
        def g(na):
            return self._volume_lcb(nf_for(na), na)[1] - p.lcb_m

        na = brentq(g, a, b, xtol=1e-10)
        return nf_for(na), na

    def hydrostatics_summary(self) -> dict:
        """Form coefficients of the analytic form at the design draught."""
        p = self.p
        v, lcb = self._volume_lcb(self.s_fore, self.s_aft)
        x = np.linspace(-0.5 * p.lpp_m, 0.5 * p.lpp_m, self._NX)
        awp = 2.0 * np.trapezoid(self.waterline_half_breadth_m(x), x)
        return {
            "volume_m3": float(v),
            "block_coefficient": float(v / (p.lpp_m * p.beam_m * p.draft_m)),
            "waterplane_coefficient": float(awp / (p.lpp_m * p.beam_m)),
            "midship_coefficient": float(self.n_mid / (self.n_mid + 1.0)),
            "prismatic_coefficient": float(v / (p.lpp_m * p.beam_m * p.draft_m * self.n_mid / (self.n_mid + 1.0))),
            "lcb_m": float(lcb),
            "waterline_exponent": float(self.wl_exponent),
            "section_exponent_mid": float(self.n_mid),
            "section_blend_exponent_fore": float(self.s_fore),
            "section_blend_exponent_aft": float(self.s_aft),
            "deadrise_midship_deg": float(math.degrees(math.atan(p.draft_m / (self.n_mid * self.half_beam_m)))),
            "entrance_half_angle_deg": float(math.degrees(math.atan(self.half_beam_m * self.wl_exponent
                                                                    / (0.5 * p.lpp_m)))),
        }

    # --- sections ---------------------------------------------------------------------
    def port_ring(self, x0: float, n_below: int, n_above: int, n_deck: int) -> np.ndarray:
        """Port half section at x0 as points (y, z) from the keel (y = 0) up the
        side to the deck edge and across the deck to the centreline (y = 0).
        Below the waterline the points are spaced evenly in arc length; one
        point lies exactly on the design waterline."""
        p = self.p
        T = p.draft_m
        zk = float(self.keel_height_m(x0))
        b = float(self.waterline_half_breadth_m(x0))
        bd = float(self.deck_half_breadth_m(x0))
        zs = float(self.deck_at_side_m(x0))
        cam = float(self.camber_local_m(x0))
        n = float(self.section_exponent(x0))
        d = T - zk
        # below: dense parameter, then resample evenly in arc length
        zeta = np.linspace(0.0, 1.0, 801)
        yb = b * (1.0 - (1.0 - zeta) ** n)
        zb = zk + zeta * d
        seg = np.hypot(np.diff(yb), np.diff(zb))
        arc = np.concatenate([[0.0], np.cumsum(seg)])
        if arc[-1] > 0:
            target = np.linspace(0.0, arc[-1], n_below + 1)
            zeta_r = np.interp(target, arc, zeta)
        else:
            zeta_r = np.linspace(0.0, 1.0, n_below + 1)
        below = np.column_stack([b * (1.0 - (1.0 - zeta_r) ** n), zk + zeta_r * d])
        below[-1] = (b, T)
        # topsides: straight line from the waterline to the deck edge
        r = np.linspace(0.0, 1.0, n_above + 1)[1:]
        above = np.column_stack([b + (bd - b) * r, T + (zs - T) * r])
        # deck: from the edge to the centreline
        q = np.linspace(0.0, 1.0, n_deck + 1)[1:]
        yd = bd * (1.0 - q)
        deck = np.column_stack([yd, zs + cam * (1.0 - (1.0 - q) ** 2)])
        return np.vstack([below, above, deck])


def _merge(vertices: np.ndarray, faces: np.ndarray, tol: float = 1e-9):
    """Merge coincident vertices and turn collapsed quads into triangles
    (drop panels with fewer than three distinct corners). Returns the
    vertices, the faces and the indices of the input faces kept."""
    key = np.round(vertices / tol).astype(np.int64)
    _, first, inverse = np.unique(key, axis=0, return_index=True, return_inverse=True)
    inverse = inverse.ravel()
    v = vertices[first]
    f = inverse[faces]
    out, kept = [], []
    for i, row in enumerate(f):
        uniq = []
        for k in row:
            if not uniq or (k != uniq[-1]):
                uniq.append(k)
        if len(uniq) > 1 and uniq[-1] == uniq[0]:
            uniq.pop()
        if len(uniq) == 4:
            out.append(uniq)
            kept.append(i)
        elif len(uniq) == 3:
            out.append(uniq + [uniq[2]])
            kept.append(i)
    return v, np.array(out, dtype=np.int64), np.array(kept, dtype=np.int64)


def _hull_mesh(form: FishingForm, name: str) -> tuple[Mesh, np.ndarray, np.ndarray]:
    """Closed hull mesh, port deck edge (aft -> fore) and the indices of the
    deck panels (both sides) in the mesh."""
    p = form.p
    L = p.lpp_m
    ns = p.n_stations
    expected = 2 * (ns + 8) * (p.n_below + p.n_above + p.n_deck)
    if expected > MAX_PANELS:
        raise LimitError(f"{FIELD}.mesh", f"about {expected} panels would exceed the limit of {MAX_PANELS}")
    u = np.arange(ns + 1) / ns
    # half uniform, half cosine spacing: denser at the ends without slivers
    x0s = -0.5 * L + L * (0.5 * u + 0.25 * (1.0 - np.cos(np.pi * u)))
    xb = form.forecastle_break_x0_m
    if xb is not None:  # resolve the forecastle break with its own stations
        w = p.forecastle_break_m
        brk = np.linspace(xb - 0.5 * w, xb + 0.5 * w, 7)
        x0s = np.concatenate([x0s[(x0s < brk[0] - 0.25 * w) | (x0s > brk[-1] + 0.25 * w)], brk])
        x0s.sort()
        ns = len(x0s) - 1
    rings = [form.port_ring(x0, p.n_below, p.n_above, p.n_deck) for x0 in x0s]
    m = len(rings[0])
    verts = []
    for x0, ring in zip(x0s, rings, strict=True):
        x = x0 + form.rake_shift_m(x0, ring[:, 1])
        verts.append(np.column_stack([x, ring[:, 0], ring[:, 1]]))
    V = np.vstack(verts)  # index (station k, point j) -> k*m + j
    faces = []
    for k in range(ns):
        for j in range(m - 1):
            a, b = k * m + j, k * m + j + 1
            c, d = (k + 1) * m + j + 1, (k + 1) * m + j
            # ring runs keel -> side -> deck -> centreline (anticlockwise seen
            # from aft on the port side); outward normal needs (a, d, c, b)
            faces.append([a, d, c, b])
    faces = np.array(faces)
    edge_idx = p.n_below + p.n_above
    deck = np.tile(np.arange(m - 1) >= edge_idx, ns)
    # transom (port half): horizontal strips between the outline and the centreline
    ring0 = rings[0]
    base = len(V)
    cl = np.column_stack([np.full(m, -0.5 * L), np.zeros(m), ring0[:, 1]])
    V = np.vstack([V, cl])
    tf = []
    for j in range(m - 1):
        tf.append([base + j, j, j + 1, base + j + 1])
    faces = np.vstack([faces, np.array(tf)])
    deck = np.concatenate([deck, np.zeros(len(tf), bool)])
    port = Mesh(V, faces)
    if port.volume < 0:  # pragma: no cover - guard against an orientation slip
        port = port.flipped()
    # starboard: mirror image with the vertex order reversed *and* rotated so
    # that a warped quad is split along the mirror of the same diagonal (the
    # 0-2 split of solvers.hull.clip): exact port/starboard symmetry of every
    # clipped volume, not only of the panel vector areas
    sv = port.vertices * np.array([1.0, -1.0, 1.0])
    sf = port.faces[:, [2, 1, 0, 3]] + len(port.vertices)
    v, f, kept = _merge(np.vstack([port.vertices, sv]), np.vstack([port.faces, sf]))
    mesh = Mesh(v, f, name=name)
    deck_panels = np.nonzero(np.concatenate([deck, deck])[kept])[0]
    # port deck edge, aft -> fore
    deck_edge = np.vstack([verts[k][edge_idx] for k in range(ns + 1)])
    return mesh, deck_edge, deck_panels


# --- freeing ports ---------------------------------------------------------------------
def required_freeing_port_area_m2(bulwark_length_m: float, lpp_m: float, bulwark_height_m: float,
                                  rule: str = "fishing") -> float:
    """Minimum freeing-port area on EACH side for one well, m^2.

    ``rule="fishing"``: A = K l, K = 0.07 for L >= 24 m, 0.035 for L <= 12 m,
    linear between (Torremolinos Protocol 1993 reg. II/12(1); NZ Maritime Rule
    40D.23). ``rule="load_line"``: A = 0.7 + 0.035 l (l <= 20 m), 0.07 l
    (l > 20 m) (ICLL 1966/88 reg. 24(1); IS Code A.749 6.8.2). In both, l is
    capped at 0.7 L, and for an average bulwark height h above 1.2 m the area
    grows by 0.004 m^2 per metre of well per 0.1 m (h - 1.2); below 0.9 m it may
    shrink by the same rate per 0.1 m (0.9 - h) (the reduction is applied).
    Standard (or greater) sheer is assumed (ICLL adds up to 50% with no sheer).
    """
    well_m = min(float(bulwark_length_m), 0.7 * float(lpp_m))
    if rule == "fishing":
        k = float(np.interp(lpp_m, [12.0, 24.0], [0.035, 0.07]))
        a = k * well_m
    elif rule == "load_line":
        a = 0.7 + 0.035 * well_m if well_m <= 20.0 else 0.07 * well_m
    else:
        raise InputError(f"{FIELD}.freeing_port_rule", f"unknown rule {rule!r}")
    h = float(bulwark_height_m)
    if h > 1.2:
        a += 0.004 * well_m * (h - 1.2) / 0.1
    elif h < 0.9:
        a -= 0.004 * well_m * (0.9 - h) / 0.1
    return max(a, 0.0)


def _default_ports(p: FishingHullParams, deck_edge: np.ndarray, required: float) -> list[FreeingPort]:
    return layout_ports(p.freeing_ports, p.bulwark_x_aft_m, p.bulwark_x_fore_m, p.bulwark_height_m, deck_edge, required,
                        f"{FIELD}.freeing_ports")


def layout_ports(lay: dict, x_aft_m: float, x_fore_m: float, bulwark_height_m: float, deck_edge: np.ndarray,
                 required: float, pre: str, length_m: float | None = None) -> list[FreeingPort]:
    """Freeing ports (both sides) of a well ``x_aft_m..x_fore_m`` from a layout
    ``{count_per_side, length_m, height_m, sill_m}`` (count from ``required``,
    the area per side, when omitted); ``pre`` names the field in errors."""
    known_keys(pre, lay, _LAYOUT_KEYS)
    bh = bulwark_height_m
    h = number_at(lay, "height_m", pre, min(0.30, 0.45 * bh), 0.02, bh)
    sill = number_at(lay, "sill_m", pre, 0.0, 0.0, bh)
    if sill + h > bh:
        raise InputError(f"{pre}.height_m", "sill_m + height_m must not exceed bulwark_height_m")
    lp = number_at(lay, "length_m", pre, 0.80, 0.05, 5.0)
    if lay and "count_per_side" in lay:
        n = integer(f"{pre}.count_per_side", lay["count_per_side"], 1, 50, int_only=True)
    else:
        n = max(1, math.ceil(required / (lp * h) - 1e-9))
    bulwark_m = x_fore_m - x_aft_m
    if n * lp > 0.8 * bulwark_m:
        raise InputError(pre, f"{n} ports of {lp:g} m do not fit in 80% of the {bulwark_m:.2f} m bulwark")
    # lowest point of the deck at side within the well
    xs = np.linspace(x_aft_m, x_fore_m, 401)
    zs = np.interp(xs, deck_edge[:, 0], deck_edge[:, 2])
    x_low = float(xs[np.argmin(zs)])
    # central half of the well around x_low (clipped inside the well)
    c0 = min(max(x_low - 0.25 * bulwark_m, x_aft_m), x_fore_m - 0.5 * bulwark_m)
    c1 = c0 + 0.5 * bulwark_m
    n_c = min(n, math.ceil(2 * n / 3))
    n_rest = n - n_c
    n_aft = int(round(n_rest * (c0 - x_aft_m) / max(bulwark_m - 0.5 * bulwark_m, 1e-9)))
    n_fore = n_rest - n_aft
    centres = []

    def spread(a, b, k):
        if k <= 0:
            return []
        return list(a + (np.arange(k) + 0.5) * (b - a) / k)

    centres += spread(x_aft_m, c0, n_aft)
    centres += spread(c0, c1, n_c)
    centres += spread(c1, x_fore_m, n_fore)
    ports = []
    for side in ("port", "starboard"):
        for xc in centres:
            ports.append(FreeingPort(x_m=float(xc), length_m=lp, height_m=h, side=side, sill_m=sill))
    return ports


def _explicit_ports(p: FishingHullParams) -> list[FreeingPort]:
    return explicit_ports(p.freeing_ports, p.bulwark_x_aft_m, p.bulwark_x_fore_m, p.bulwark_height_m,
                          f"{FIELD}.freeing_ports")


def explicit_ports(items: list, x_aft_m: float, x_fore_m: float, bulwark_height_m: float,
                   pre: str) -> list[FreeingPort]:
    """Freeing ports given one by one ``{x_m, length_m, height_m, side, sill_m}``, checked against the well."""
    ports = []
    bh = bulwark_height_m
    for i, d in enumerate(items):
        f = f"{pre}[{i}]"
        if not isinstance(d, dict):
            raise InputError(f, "must be an object with x_m, length_m, height_m, side")
        known_keys(f, d, _PORT_KEYS)
        side = d.get("side")
        if side not in ("port", "starboard"):
            raise InputError(f"{f}.side", f"must be 'port' or 'starboard', got {side!r}")
        lp = number_at(d, "length_m", f, None, 0.0, 10.0, lo_open=True)
        h = number_at(d, "height_m", f, None, 0.0, bh, lo_open=True)
        sill = number_at(d, "sill_m", f, 0.0, 0.0, bh)
        if sill + h > bh + 1e-12:
            raise InputError(f"{f}.height_m", "sill_m + height_m must not exceed bulwark_height_m")
        x = number_at(d, "x_m", f, None)
        if x - 0.5 * lp < x_aft_m - 1e-9 or x + 0.5 * lp > x_fore_m + 1e-9:
            raise InputError(f"{f}.x_m", f"port must lie within the bulwark [{x_aft_m:g}, {x_fore_m:g}] m")
        ports.append(FreeingPort(x_m=x, length_m=lp, height_m=h, side=side, sill_m=sill))
    for side in ("port", "starboard"):
        s = sorted((q for q in ports if q.side == side), key=lambda q: q.x_m)
        for a, b in zip(s, s[1:], strict=False):
            if a.x_m + 0.5 * a.length_m > b.x_m - 0.5 * b.length_m + 1e-9:
                raise InputError(pre, f"{side} ports at x = {a.x_m:g} and {b.x_m:g} m overlap")
    return ports


# --- entry point ----------------------------------------------------------------------
def build(params: dict) -> HullGeometry:
    """Build the fishing-vessel hull from ``params`` (see module docstring).

    Returns a :class:`HullGeometry` whose mesh is closed up to the deck with
    outward normals; ``deck_edge_m`` is the port deck edge aft to fore;
    ``bulwark`` and ``freeing_ports`` (both sides) are filled when
    ``bulwark_height_m > 0``; by default the bulwark runs the whole deck edge
    from the transom to the stem (where port and starboard meet); the well is
    taken as closed aft by a transom bulwark of the same height
    (``meta["well"]``); with a forecastle it ends forward at the foot of the
    forecastle break (its bulkhead). ``meta`` carries the form coefficients, the
    required and fitted freeing-port area per side and whether the rule is met,
    and ``deck_panels``: the indices of the mesh panels that form the weather
    deck (the surface S_d the water-on-deck pressure acts on).
    """
    p = validate(params)
    form = FishingForm(p)
    xb = form.forecastle_break_x0_m
    x_break_deck = None
    if xb is not None:  # the well ends at the foot of the forecastle break
        x0 = xb - 0.5 * p.forecastle_break_m
        x_break_deck = float(x0 + form.rake_shift_m(x0, form.deck_at_side_m(x0)))
        if p.bulwark_x_fore_m is None:
            p = replace(p, bulwark_x_fore_m=x_break_deck)
        if p.bulwark_height_m > 0 and p.bulwark_x_fore_m - p.bulwark_x_aft_m < 0.05 * p.lpp_m:
            raise InputError(f"{FIELD}.bulwark_x_fore_m", "bulwark must extend at least 5% of lpp_m "
                                                          "forward of bulwark_x_aft_m")
        form.p = p
    mesh, deck_edge, deck_panels = _hull_mesh(form, p.name)
    meta = {"family": "fishing", "params": asdict(p), "form": form.hydrostatics_summary(),
            "deck_panels": deck_panels}
    bulwark = None
    ports: list[FreeingPort] = []
    if p.bulwark_height_m > 0:
        sel = (deck_edge[:, 0] >= p.bulwark_x_aft_m - 1e-9) & (deck_edge[:, 0] <= p.bulwark_x_fore_m + 1e-9)
        xs = np.unique(np.concatenate([deck_edge[sel, 0], [p.bulwark_x_aft_m, p.bulwark_x_fore_m]]))
        top = np.column_stack([
            xs,
            np.interp(xs, deck_edge[:, 0], deck_edge[:, 1]),
            np.interp(xs, deck_edge[:, 0], deck_edge[:, 2]) + p.bulwark_height_m,
        ])
        bulwark = Bulwark(height_m=p.bulwark_height_m, x_aft_m=p.bulwark_x_aft_m, x_fore_m=p.bulwark_x_fore_m,
                          top_m=top)
        required = required_freeing_port_area_m2(bulwark.length_m, p.lpp_m, p.bulwark_height_m, p.freeing_port_rule)
        if isinstance(p.freeing_ports, list):
            ports = _explicit_ports(p)
        else:
            ports = _default_ports(p, deck_edge, required)
        fitted = {s: sum(q.area_m2 for q in ports if q.side == s) for s in ("port", "starboard")}
        if p.bulwark_x_fore_m >= float(deck_edge[-1, 0]) - 1e-9:
            fore_end = "stem"
        elif x_break_deck is not None and abs(p.bulwark_x_fore_m - x_break_deck) < 1e-6:
            fore_end = "forecastle bulkhead"
        else:
            fore_end = "open"
        meta["well"] = {"aft_end": "transom bulwark" if p.bulwark_x_aft_m <= -0.5 * p.lpp_m + 1e-9 else "open",
                        "fore_end": fore_end}
        meta["freeing_ports"] = {
            "rule": p.freeing_port_rule,
            "required_area_per_side_m2": required,
            "fitted_area_m2": fitted,
            "rule_met": bool(min(fitted.values()) >= required - 1e-9),
        }
    elif isinstance(p.freeing_ports, list) and p.freeing_ports:
        raise InputError(f"{FIELD}.freeing_ports", "freeing ports need a bulwark (bulwark_height_m > 0)")
    return HullGeometry(
        mesh=mesh, lpp_m=p.lpp_m, beam_m=p.beam_m, depth_m=p.depth_m, design_draft_m=p.draft_m,
        name=p.name, deck_edge_m=deck_edge, bulwark=bulwark, freeing_ports=ports, meta=meta,
    )

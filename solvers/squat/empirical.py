"""Empirical ship-squat formulas, to set beside the panel-method result.

Each formula is a plain function of one :class:`SquatCase` and returns an
:class:`EmpiricalSquat`: the maximum squat it predicts (m, positive down),
where on the hull it acts (``'bow'``, ``'stern'`` or ``'midship'`` for a
bodily sinkage), whether the case lies inside the ranges of ship and channel
the formula was derived from (``valid``) and, if not, which ranges are broken
(``violations``). A formula outside its range still returns its number: the
flag tells the reader how much to trust it; bad *input* (non-physical
dimensions, supercritical speed) raises :class:`~solvers.errors.InputError`.

Symbols (SI; knots only where a formula is defined in knots, then named so)
-------------------------------------------------------------------------------
L = Lpp (m), B beam (m), T draught (m), C_B block coefficient, V = C_B L B T
displaced volume (m^3), U speed through the water (m/s), V_k = U in knots,
h water depth (m), g = 9.81 m/s^2, F_nh = U / sqrt(g h) depth Froude number,
A_s = C_M B T midship section (m^2, C_M = 0.98 unless given),
A_c wetted channel cross-section (m^2), S = A_s / A_c blockage,
W channel bottom width (m), n bank slope (horizontal per vertical),
h_T trench height above the bottom (restricted channel, m).

Channel types (PIANC): **U** unrestricted (open, shallow water, W = inf),
**R** restricted (dredged trench of height h_T < h in a wider shallow area),
**C** canal (banks reach the surface).
Cross-sections: canal A_c = W h + n h^2, top width W_top = W + 2 n h, mean
depth h_m = A_c / W_top. For R the *equivalent canal* (the trench banks
continued to the surface, A_c = W h + n h^2) is used, as Huuska's K_1 chart
assumes; the trench height enters through K_1(S, h_T/h).

Sources
-------
[PIANC14] PIANC (2014) *Harbour Approach Channels Design Guidelines*,
    Report 121 of MarCom WG 49, section 4 and annex on squat.
[PIANC97] PIANC (1997) *Approach Channels, A Guide for Design*, WG 30.
[Briggs06] Briggs, M.J. (2006) *Ship squat predictions for ship/tow
    simulator*, ERDC/CHL CHETN-I-72, US Army Engineer R&D Center.
[Briggs09] Briggs, M.J., Vantorre, M., Uliczka, K., Debaillon, P. (2009)
    Prediction of squat for underkeel clearance, *Handbook of Coastal and
    Ocean Engineering*, ch. 26 (the PIANC formulas with their ranges).
[Briggs13] Briggs, Kopp, Ankudinov, Silver (2013) Comparison of measured
    ship squat with numerical and empirical methods, *J. Ship Research*
    57(1) 73-85.
[EM1613] USACE EM 1110-2-1613 (2006) *Hydraulic Design of Deep-Draft
    Navigation Projects*, squat section.
Primary papers are cited with each formula.

How the coefficients were checked (and what was not)
----------------------------------------------------
The formula *shapes and coefficients* below are the ones PIANC (1997, 2014)
and Briggs (2006, 2009, 2013) print. From this workplace the primary texts
could not be opened; independent cross-checks that were possible:
Tuck's C_z = 1.46 and the seed-case number (13.8 mm, physics brief);
Barrass (2004) S_2 = A_s/(A_c - A_s), exponent 2/3 and 2.08, divisor 30
(MIT Design Lab squat pages); Huuska/Guliev C_s = 2.4, K_s = 7.45 s_1 + 0.76
for s_1 > 0.03, s_1 = S/K_1 (R) or S (C), and a polynomial fit of Huuska's
K_1 chart (public squat calculator of the Finnish Transport Infrastructure
Agency, github.com/finnishtransportagency/dvk, squat/src/utils). Validity
ranges are those of the Briggs (2006, 2009) tables; entries marked (†) in
the docstrings are the least certain and must be checked against PIANC
(2014) before the flags are relied on in design.

Not implemented (no verified published form available here): Romisch's
restricted-channel (R) critical speed, Yoshimura's equivalent speed for R
and C channels, Tuck's (1967) finite-width canal form (PIANC uses Huuska's
K_s as the canal extension of Tuck's formula), Eryuzlu & Hausser (1978).
Calling those raises :class:`FormNotAvailable` (an InputError naming the
channel field); :func:`all_estimates` leaves them out.
"""
from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass, field

from solvers.constants import G_M_S2
from solvers.errors import InputError, require_finite, require_positive_finite

KNOT_M_S = 1852.0 / 3600.0


class FormNotAvailable(InputError):
    """The formula has no implemented form for this channel type (an
    InputError naming the channel field, so callers that only catch
    InputError still get a clear message)."""

__all__ = [
    "SquatCase",
    "EmpiricalSquat",
    "icorels",
    "tuck",
    "huuska_guliev",
    "barrass",
    "barrass_simplified",
    "romisch",
    "eryuzlu",
    "yoshimura",
    "all_estimates",
    "FORMULAS",
    "RANGES",
    "FormNotAvailable",
]


# --------------------------------------------------------------------------------------
# input
# --------------------------------------------------------------------------------------
@dataclass(frozen=True)
class SquatCase:
    """A ship at speed in a channel: the common input of every formula.

    Parameters
    ----------
    lpp_m, beam_m, draft_m : ship length between perpendiculars, beam and
        (even-keel) draught, m.
    block_coefficient : C_B = V / (L B T), in (0, 1].
    speed_m_s : speed through the water, m/s (>= 0).
    depth_m : water depth h (in the channel / trench), m; must exceed draft_m.
    channel_width_m : bottom width W of the canal or trench, m; ``inf`` for
        unrestricted water (the default).
    bank_slope : side slope n of the banks, horizontal per vertical (0 =
        vertical walls, as in the seed canal).
    trench_height_m : for a restricted channel (R), the trench height h_T
        above its bottom, 0 < h_T < depth_m; None for a canal or open water.
    displacement_m3 : displaced volume V, m^3; None: C_B L B T. When given it
        must agree with C_B L B T to 2 %.
    midship_coefficient : C_M, A_s = C_M B T (0.98 unless known).
    g_m_s2 : gravity.

    Raises InputError for non-physical input (field names as above).
    """

    lpp_m: float
    beam_m: float
    draft_m: float
    block_coefficient: float
    speed_m_s: float
    depth_m: float
    channel_width_m: float = math.inf
    bank_slope: float = 0.0
    trench_height_m: float | None = None
    displacement_m3: float | None = None
    midship_coefficient: float = 0.98
    g_m_s2: float = G_M_S2

    def __post_init__(self):
        set_ = lambda k, v: object.__setattr__(self, k, v)  # noqa: E731 (frozen dataclass)
        for name in ("lpp_m", "beam_m", "draft_m", "depth_m", "g_m_s2"):
            set_(name, require_positive_finite(name, getattr(self, name)))
        cb = require_positive_finite("block_coefficient", self.block_coefficient)
        if cb > 1.0:
            raise InputError("block_coefficient", f"must be at most 1, got {cb:g}")
        set_("block_coefficient", cb)
        cm = require_positive_finite("midship_coefficient", self.midship_coefficient)
        if cm > 1.0:
            raise InputError("midship_coefficient", f"must be at most 1, got {cm:g}")
        set_("midship_coefficient", cm)
        u = require_finite("speed_m_s", self.speed_m_s)
        if u < 0:
            raise InputError("speed_m_s", f"must be >= 0, got {u:g}")
        set_("speed_m_s", u)
        w = require_positive_finite("channel_width_m", self.channel_width_m, allow_inf=True)
        set_("channel_width_m", w)
        n = require_finite("bank_slope", self.bank_slope)
        if n < 0:
            raise InputError("bank_slope", f"must be >= 0 (horizontal per vertical), got {n:g}")
        set_("bank_slope", n)

        if self.beam_m >= self.lpp_m:
            raise InputError("beam_m", "must be smaller than lpp_m")
        if self.depth_m <= self.draft_m:
            raise InputError("depth_m", f"must exceed draft_m ({self.draft_m:g} m): the ship is aground")
        if math.isfinite(w) and w < self.beam_m:
            raise InputError("channel_width_m", f"must be at least beam_m ({self.beam_m:g} m)")
        if self.trench_height_m is not None:
            if not math.isfinite(w):
                raise InputError("trench_height_m", "a trench needs a finite channel_width_m")
            ht = require_positive_finite("trench_height_m", self.trench_height_m)
            if ht >= self.depth_m:
                raise InputError("trench_height_m", "must be below depth_m (use trench_height_m=None for a canal)")
            set_("trench_height_m", ht)
        if self.displacement_m3 is not None:
            vol = require_positive_finite("displacement_m3", self.displacement_m3)
            box = self.lpp_m * self.beam_m * self.draft_m
            if abs(vol - cb * box) > 0.02 * vol:
                raise InputError(
                    "displacement_m3",
                    f"{vol:g} m^3 disagrees with block_coefficient*L*B*T = {cb * box:g} m^3 by more than 2 %",
                )
            set_("displacement_m3", vol)
        # (W >= B, h > T and C_M <= 1 already give S = C_M B T / (W h + n h^2) < 1)
        if self.depth_froude >= 1.0:
            raise InputError(
                "speed_m_s",
                f"depth Froude number U/sqrt(g h) = {self.depth_froude:.3f} must be below 1: "
                "the formulas are for displacement ships below the critical speed",
            )

    # --- derived quantities ------------------------------------------------------------
    @property
    def channel_kind(self) -> str:
        """'U' unrestricted, 'R' restricted (trench), 'C' canal."""
        if not math.isfinite(self.channel_width_m):
            return "U"
        return "R" if self.trench_height_m is not None else "C"

    @property
    def volume_m3(self) -> float:
        if self.displacement_m3 is not None:
            return self.displacement_m3
        return self.block_coefficient * self.lpp_m * self.beam_m * self.draft_m

    @property
    def speed_kn(self) -> float:
        return self.speed_m_s / KNOT_M_S

    @property
    def depth_froude(self) -> float:
        """F_nh = U / sqrt(g h)."""
        return self.speed_m_s / math.sqrt(self.g_m_s2 * self.depth_m)

    @property
    def ship_section_m2(self) -> float:
        """A_s = C_M B T."""
        return self.midship_coefficient * self.beam_m * self.draft_m

    @property
    def channel_section_m2(self) -> float:
        """A_c = W h + n h^2 (equivalent canal for R); inf for open water."""
        if not math.isfinite(self.channel_width_m):
            return math.inf
        return self.channel_width_m * self.depth_m + self.bank_slope * self.depth_m**2

    @property
    def top_width_m(self) -> float:
        return self.channel_width_m + 2.0 * self.bank_slope * self.depth_m

    @property
    def blockage(self) -> float:
        """S = A_s / A_c (0 in open water)."""
        return self.ship_section_m2 / self.channel_section_m2

    @property
    def slenderness_volume(self) -> float:
        """V / L^2, m (the length scale of the slender-body formulas)."""
        return self.volume_m3 / self.lpp_m**2


# --------------------------------------------------------------------------------------
# result
# --------------------------------------------------------------------------------------
@dataclass(frozen=True)
class EmpiricalSquat:
    """One formula's answer.

    name : formula label; sinkage_max_m : the squat it predicts, m, positive
    down (for 'midship' a bodily sinkage, else the sinkage at that end);
    where : 'bow' | 'stern' | 'midship'; valid : the case lies inside every
    published range of the formula; violations : the broken ranges, human
    readable; reference : the source.
    """

    name: str
    sinkage_max_m: float
    where: str
    valid: bool
    violations: list[str] = field(default_factory=list)
    reference: str = ""


class _Ranges:
    """Collects range violations for one formula."""

    def __init__(self, case: SquatCase, kinds: str):
        self.violations: list[str] = []
        if case.channel_kind not in kinds:
            self.violations.append(f"channel type {case.channel_kind} not in {'/'.join(kinds)}")

    def check(self, label: str, value: float, lo: float | None, hi: float | None) -> None:
        if (lo is not None and value < lo) or (hi is not None and value > hi):
            lo_s = "-inf" if lo is None else f"{lo:g}"
            hi_s = "inf" if hi is None else f"{hi:g}"
            self.violations.append(f"{label} = {value:.4g} outside [{lo_s}, {hi_s}]")

    def check_all(self, case: SquatCase, ranges: dict[str, tuple[float | None, float | None]]) -> None:
        """Check the named quantities (keys of :func:`_quantities`) against (lo, hi)."""
        q = _quantities(case)
        for label, (lo, hi) in ranges.items():
            self.check(label, q[label], lo, hi)

    def result(self, name: str, sinkage_m: float, where: str, reference: str) -> EmpiricalSquat:
        return EmpiricalSquat(name, float(sinkage_m), where, not self.violations, list(self.violations), reference)


def _shallow_factor(case: SquatCase) -> float:
    """F_nh^2 / sqrt(1 - F_nh^2), the Tuck speed function."""
    f2 = case.depth_froude**2
    return f2 / math.sqrt(1.0 - f2)


def _ratios(case: SquatCase) -> tuple[float, float, float]:
    """(B/T, h/T, L/B)."""
    return case.beam_m / case.draft_m, case.depth_m / case.draft_m, case.lpp_m / case.beam_m


def _quantities(case: SquatCase) -> dict[str, float]:
    """The dimensionless numbers the validity ranges are stated in."""
    bt, ht, lb = _ratios(case)
    return {"C_B": case.block_coefficient, "B/T": bt, "L/B": lb, "h/T": ht, "F_nh": case.depth_froude}


# Validity ranges (Briggs 2006 / PIANC 2014 tables; see the module docstring)
RANGES: dict[str, dict[str, tuple[float | None, float | None]]] = {
    "icorels": {"C_B": (0.6, 0.8), "B/T": (2.19, 3.5), "L/B": (5.5, 8.5), "h/T": (1.1, 2.0), "F_nh": (None, 0.7)},
    "huuska_guliev": {"C_B": (0.6, 0.8), "B/T": (2.19, 3.5), "L/B": (5.5, 8.5), "h/T": (1.1, 2.0), "F_nh": (None, 0.7)},
    "barrass": {"C_B": (0.5, 0.85), "h/T": (1.1, 1.4)},
    "romisch": {"C_B": (0.6, 0.8), "L/B": (3.7, 6.0), "h/T": (1.19, 2.25)},
    "eryuzlu": {"C_B": (0.8, None), "h/T": (1.1, 2.5), "B/T": (2.4, 3.0)},
    "yoshimura": {"C_B": (0.55, 0.8), "B/T": (2.5, 5.0), "L/B": (3.7, 6.0), "h/T": (1.2, 2.0)},
}


# --------------------------------------------------------------------------------------
# formulas
# --------------------------------------------------------------------------------------
TUCK_CZ = 1.46


def tuck(case: SquatCase, *, c_z: float = TUCK_CZ) -> EmpiricalSquat:
    """Tuck (1966) slender-body sinkage in open shallow water (midship).

    s = C_z (V / L^2) F_nh^2 / sqrt(1 - F_nh^2)   [m, positive down]

    with C_z = 1.46 (Tuck & Taylor 1970, average over merchant hulls; Tuck's
    C_z follows from the hull's sectional-area curve, about 1.4-1.6).
    Tuck, E.O. (1966) Shallow-water flows past slender bodies, *J. Fluid
    Mech.* 26, 81-95; Tuck & Taylor (1970) Shallow water problems in ship
    hydrodynamics, 8th ONR Symp.; as given in [PIANC14], [Briggs06].
    Theory: linear, slender (B, T << L), subcritical (F_nh < 1), laterally
    unbounded water (channel type U); PIANC quotes no empirical C_B/B/T
    range. Returns the midship (bodily) sinkage; the trim term C_theta V/L^3
    needs the hull's sectional-area curve and is left to the panel method.
    Tuck's 1967 finite-width canal form is not implemented here (PIANC uses
    Huuska's K_s, :func:`huuska_guliev`, as the canal extension).
    At 1 m/s the MEGA JUMBO of the seed case (V = 242911 m^3, L = 364.9 m,
    h = 19.65 m) gives 13.85 mm (physics brief: 13.8 mm).
    """
    c_z = require_positive_finite("c_z", c_z)
    r = _Ranges(case, "U")
    s = c_z * case.slenderness_volume * _shallow_factor(case)
    return r.result("Tuck (1966)", s, "midship", "Tuck (1966); Tuck & Taylor (1970); PIANC (2014)")


def icorels(case: SquatCase) -> EmpiricalSquat:
    """ICORELS (1980) bow squat, unrestricted shallow water.

    S_b = 2.4 (V / L^2) F_nh^2 / sqrt(1 - F_nh^2)   [m]

    Tuck's form with C_s = 2.4 fitted to bow squat (ICORELS, *Report of
    Working Group 4 of Permanent Technical Committee II*, PIANC Bull. 37,
    1980); [PIANC97], [PIANC14], [Briggs06].
    Validity (Briggs 2006 table): channel U; C_B 0.6-0.8; B/T 2.19-3.5;
    L/B 5.5-8.5; h/T 1.1-2.0; F_nh <= 0.7.
    """
    r = _Ranges(case, "U")
    r.check_all(case, RANGES["icorels"])
    s = 2.4 * case.slenderness_volume * _shallow_factor(case)
    return r.result("ICORELS (1980)", s, "bow", "ICORELS (1980); PIANC (1997, 2014); Briggs (2006)")


# Polynomial fit of Huuska's (1976) K_1 chart, K_1 = a0 + a1 S + a2 S^2 + a3 S^3
# for h_T/h in bins (<= 0.3, <= 0.5, <= 0.7, <= 1.0); K_1 = 1 above (a canal).
# Source: Finnish Transport Infrastructure Agency (Vaylavirasto) squat
# calculator, github.com/finnishtransportagency/dvk, squat/src/utils.
_HUUSKA_K1 = (
    (0.3, (0.46, 15.85, 124.06, -380.04)),
    (0.5, (0.21, 28.20, -53.17, 87.97)),
    (0.7, (1.10, -5.55, 167.76, -417.72)),
    (1.0, (0.82, 6.11, 16.90, -70.86)),
)


def huuska_k1(blockage: float, trench_ratio: float) -> float:
    """Huuska's correction K_1(S, h_T/h) for a restricted (trench) channel."""
    for upper, (a0, a1, a2, a3) in _HUUSKA_K1:
        if trench_ratio <= upper:
            return a0 + a1 * blockage + a2 * blockage**2 + a3 * blockage**3
    return 1.0


def huuska_blockage_factor(case: SquatCase) -> tuple[float, float]:
    """(K_s, s_1) of Huuska (1976): K_s = 7.45 s_1 + 0.76 if s_1 > 0.03 else 1.

    s_1 = S for a canal, S / K_1 for a restricted channel, 0 (K_s = 1) in
    open water.
    """
    kind = case.channel_kind
    if kind == "U":
        return 1.0, 0.0
    s = case.blockage
    s1 = s if kind == "C" else s / huuska_k1(s, case.trench_height_m / case.depth_m)
    return (7.45 * s1 + 0.76 if s1 > 0.03 else 1.0), s1


def huuska_guliev(case: SquatCase, *, c_s: float = 2.4) -> EmpiricalSquat:
    """Huuska (1976) / Guliev (1971) bow squat with the blockage factor K_s.

    S_b = C_s (V / L^2) F_nh^2 / sqrt(1 - F_nh^2) K_s   [m],  C_s = 2.4

    K_s = 7.45 s_1 + 0.76 for s_1 > 0.03, else 1; s_1 = S (canal),
    S / K_1(S, h_T/h) (restricted, Huuska's chart), K_s = 1 in open water.
    Huuska, O. (1976) *On the evaluation of underkeel clearances in Finnish
    waterways*, Helsinki Univ. of Technology, Ship Hydrodynamics Lab. Rep. 9;
    Guliev, U.M. (1971) On squat calculations for vessels going in shallow
    water and through channels, PIANC Bull. 1(7) 17-20; [PIANC14],
    [Briggs06]. (The Finnish fairway calculator also offers C_s = 2.0.)
    Validity (Briggs 2006 table): channel U, R, C; C_B 0.6-0.8;
    B/T 2.19-3.5; L/B 5.5-8.5; h/T 1.1-2.0; F_nh <= 0.7; S 0.06-0.3 and
    h_T/h 0.22-0.81 (R, C).
    """
    c_s = require_positive_finite("c_s", c_s)
    r = _Ranges(case, "URC")
    r.check_all(case, RANGES["huuska_guliev"])
    if case.channel_kind != "U":
        r.check("S", case.blockage, 0.06, 0.3)
    if case.channel_kind == "R":
        r.check("h_T/h", case.trench_height_m / case.depth_m, 0.22, 0.81)
    ks, _ = huuska_blockage_factor(case)
    s = c_s * case.slenderness_volume * _shallow_factor(case) * ks
    return r.result("Huuska/Guliev (1976)", s, "bow", "Huuska (1976); Guliev (1971); PIANC (2014)")


def barrass_width_of_influence_m(case: SquatCase) -> float:
    """Barrass's width of influence F_B = 7.04 B / C_B^0.85, m: beyond it the
    banks do not matter (open water is a canal of this width)."""
    return 7.04 * case.beam_m / case.block_coefficient**0.85


def _barrass_blockage(case: SquatCase) -> tuple[float, bool]:
    """(S, capped): S = A_s / A_c with A_c limited to F_B h (width of influence)."""
    a_open = barrass_width_of_influence_m(case) * case.depth_m
    a_c = min(case.channel_section_m2, a_open)
    return case.ship_section_m2 / a_c, a_c == a_open


def _barrass_where(cb: float) -> str:
    if abs(cb - 0.7) < 0.005:
        return "midship"  # even-keel sinkage
    return "bow" if cb > 0.7 else "stern"


def barrass(case: SquatCase) -> EmpiricalSquat:
    """Barrass (2004) maximum squat, any channel.

    S_max = C_B S_2^(2/3) V_k^2.08 / 30   [m],  S_2 = S / (1 - S)

    V_k in knots; S = A_s/A_c, where A_c is limited to F_B h with Barrass's
    width of influence F_B = 7.04 B / C_B^0.85 (open water, and canals wider
    than F_B). At the bow for C_B > 0.7, at the stern for C_B < 0.7, even
    keel at 0.7. Barrass, C.B. (2004) *Ship Design and Performance for
    Masters and Mates*, Elsevier, ch. on squat; [PIANC14], [Briggs06].
    Validity (Briggs 2006 table): channel U, R, C; C_B 0.5-0.85;
    h/T 1.1-1.4; S 0.1-0.25 (the blockage check applies to R and C only,
    open water takes S from F_B by construction). For R the equivalent
    canal is used (Barrass gives no trench section).
    """
    r = _Ranges(case, "URC")
    r.check_all(case, RANGES["barrass"])
    s, capped = _barrass_blockage(case)
    if case.channel_kind != "U" and not capped:
        r.check("S", s, 0.1, 0.25)
    s2 = s / (1.0 - s)
    sink = case.block_coefficient * s2 ** (2.0 / 3.0) * case.speed_kn**2.08 / 30.0
    return r.result("Barrass (2004)", sink, _barrass_where(case.block_coefficient),
                    "Barrass (2004); PIANC (2014); Briggs (2006)")


def barrass_simplified(case: SquatCase) -> EmpiricalSquat:
    """Barrass's simplified squat, open water and confined channels.

    S_max = K C_B V_k^2 / 100   [m],  K = 5.74 S^0.76 limited to [1, 2]

    K = 1 in open water (S <= 0.1: S_max = C_B V_k^2/100), K = 2 in confined
    channels (S ~ 0.25: S_max = C_B V_k^2/50); V_k in knots. S as in
    :func:`barrass` (A_c limited to the width of influence). Barrass, C.B.
    (1979) A unified approach to squat calculations for ships, PIANC Bull.
    32, 3-10; Barrass (2004, see :func:`barrass`); [Briggs06].
    Validity: channel U, R, C; C_B 0.5-0.85; h/T 1.1-1.4; S 0.1-0.265
    (R, C). Bow for C_B > 0.7, stern below.
    """
    r = _Ranges(case, "URC")
    r.check_all(case, RANGES["barrass"])
    s, capped = _barrass_blockage(case)
    if case.channel_kind != "U" and not capped:
        r.check("S", s, 0.1, 0.265)
    k = min(max(5.74 * s**0.76, 1.0), 2.0)
    sink = k * case.block_coefficient * case.speed_kn**2 / 100.0
    return r.result("Barrass simplified (1979)", sink, _barrass_where(case.block_coefficient),
                    "Barrass (1979, 2004); Briggs (2006)")


def romisch_critical_speed_m_s(case: SquatCase) -> float:
    """Romisch's critical speed V_cr, m/s.

    U: V_cr = 0.58 [(h/T)(L/B)]^0.125 sqrt(g h);
    C: V_cr = K_C sqrt(g h_m), K_C = [2 sin(arcsin(1 - S)/3)]^1.5 (Schijf's
       limit speed), h_m = A_c / W_top.
    R: not implemented (InputError).
    """
    kind = case.channel_kind
    if kind == "U":
        _, ht, lb = _ratios(case)
        return 0.58 * (ht * lb) ** 0.125 * math.sqrt(case.g_m_s2 * case.depth_m)
    if kind == "C":
        k_c = (2.0 * math.sin(math.asin(1.0 - case.blockage) / 3.0)) ** 1.5
        h_m = case.channel_section_m2 / case.top_width_m
        return k_c * math.sqrt(case.g_m_s2 * h_m)
    raise FormNotAvailable("trench_height_m", "Romisch's restricted-channel (R) critical speed is not implemented")


def romisch(case: SquatCase) -> EmpiricalSquat:
    """Romisch (1989) bow and stern squat; the larger is returned.

    S_bow = C_V C_F K_dT T,   S_stern = C_V K_dT T   [m]
    C_V = 8 (U/V_cr)^2 [(U/V_cr - 0.5)^4 + 0.0625]   (speed factor)
    C_F = (10 C_B B / L)^2                            (bow form factor)
    K_dT = 0.155 sqrt(h/T)                            (squat at critical speed)
    V_cr from :func:`romisch_critical_speed_m_s` (U and C channels).
    Romisch, K. (1989) Empfehlungen zur Bemessung von Hafeneinfahrten,
    *Wasserbauliche Mitteilungen* 1, TU Dresden, 39-63; [PIANC14], [Briggs06].
    Validity (Briggs 2006 table): channel U, R, C (R not implemented here);
    C_B 0.6-0.8; L/B 3.7-6.0; h/T 1.19-2.25; B/T tested at 2.6 only (not
    flagged); the speed factor is fitted for U <= V_cr (flagged above).
    """
    r = _Ranges(case, "UC")
    r.check_all(case, RANGES["romisch"])
    _, ht, lb = _ratios(case)
    v_cr = romisch_critical_speed_m_s(case)
    x = case.speed_m_s / v_cr
    r.check("U/V_cr", x, None, 1.0)
    c_v = 8.0 * x**2 * ((x - 0.5) ** 4 + 0.0625)
    c_f = (10.0 * case.block_coefficient / lb) ** 2
    k_dt = 0.155 * math.sqrt(ht)
    bow = c_v * c_f * k_dt * case.draft_m
    stern = c_v * k_dt * case.draft_m
    where, s = ("bow", bow) if bow >= stern else ("stern", stern)
    return r.result("Romisch (1989)", s, where, "Romisch (1989); PIANC (2014); Briggs (2006)")


def eryuzlu(case: SquatCase) -> EmpiricalSquat:
    """Eryuzlu et al. (1994) bow squat.

    S_b = 0.298 (h^2/T) (U/sqrt(g T))^2.289 (h/T)^(-2.972) K_b   [m]
    K_b = 3.1 / sqrt(W/B) for W/B < 9.61 (canals), else 1.

    Eryuzlu, N.E., Cao, Y.L., D'Agnolo, F. (1994) Underkeel requirements for
    large vessels in shallow waterways, 28th PIANC Int. Navigation Congress,
    Sevilla, paper S II-2, 17-25; [PIANC14], [Briggs06]. Derived for full
    tankers and bulk carriers.
    Validity (Briggs 2006 table): channel U, C; C_B >= 0.8; h/T 1.1-2.5 (†);
    B/T 2.4-3.0 (†). (Eryuzlu & Hausser 1978 is not implemented.)
    W/B uses the bottom width W.
    """
    r = _Ranges(case, "UC")
    r.check_all(case, RANGES["eryuzlu"])
    _, ht, _ = _ratios(case)
    wb = case.channel_width_m / case.beam_m
    k_b = 3.1 / math.sqrt(wb) if wb < 9.61 else 1.0
    fnt = case.speed_m_s / math.sqrt(case.g_m_s2 * case.draft_m)
    s = 0.298 * (case.depth_m**2 / case.draft_m) * fnt**2.289 * ht**-2.972 * k_b
    return r.result("Eryuzlu et al. (1994)", s, "bow", "Eryuzlu, Cao & D'Agnolo (1994); PIANC (2014)")


def yoshimura(case: SquatCase) -> EmpiricalSquat:
    """Yoshimura (1986) maximum (bow) squat, unrestricted water.

    S_max = [(0.7 + 1.5 T/h)(C_B B/L) + 15 (T/h)(C_B B/L)^3] V_e^2 / g   [m]

    V_e = U in open water (the equivalent speed for R and C channels is
    not implemented: InputError). Yoshimura, Y. (1986) Mathematical model
    for the manoeuvring ship motion in shallow water, *J. Kansai Soc. Naval
    Arch.* 200; as given in [PIANC14], [Briggs06].
    Validity (Briggs 2006 table): channel U (R, C with V_e); C_B 0.55-0.8;
    B/T 2.5-5.0 (†); L/B 3.7-6.0 (†); h/T 1.2-2.0 (†).
    """
    if case.channel_kind != "U":
        raise FormNotAvailable("channel_width_m",
                               "Yoshimura's equivalent speed for restricted channels and canals is not implemented")
    r = _Ranges(case, "U")
    r.check_all(case, RANGES["yoshimura"])
    q = case.block_coefficient * case.beam_m / case.lpp_m
    t_h = case.draft_m / case.depth_m
    s = ((0.7 + 1.5 * t_h) * q + 15.0 * t_h * q**3) * case.speed_m_s**2 / case.g_m_s2
    return r.result("Yoshimura (1986)", s, "bow", "Yoshimura (1986); PIANC (2014); Briggs (2006)")


FORMULAS: dict[str, Callable[[SquatCase], EmpiricalSquat]] = {
    "tuck": tuck,
    "icorels": icorels,
    "huuska_guliev": huuska_guliev,
    "barrass": barrass,
    "barrass_simplified": barrass_simplified,
    "romisch": romisch,
    "eryuzlu": eryuzlu,
    "yoshimura": yoshimura,
}


def all_estimates(case: SquatCase) -> list[EmpiricalSquat]:
    """Every formula that has a form for this channel type, in FORMULAS order.

    Formulas outside their ranges are included with ``valid=False``; those
    with no implemented form for the channel type (Romisch in R, Yoshimura
    in R/C) are left out.
    """
    out = []
    for fn in FORMULAS.values():
        try:
            out.append(fn(case))
        except FormNotAvailable:
            pass
    return out

"""Viscous roll damping: Ikeda's method (simplified), measured decay
coefficients, or a fixed fraction of critical.

The engine's roll moment is -B1 phi' - B2 |phi'| phi' (N m s/rad, N m s^2/rad^2).
Three ways to set B1, B2 (``method``):

* ``ikeda`` (default): the simplified prediction formula of Kawahara, Maekawa
  & Ikeda (STAB 2009, "A simple prediction formula of roll damping of
  conventional cargo ships on the basis of Ikeda's method and its
  limitation") for the frictional (Kato's formula), eddy-making and
  bilge-keel components, from the hull's L, B, d, C_b, C_m, OG and the
  bilge keels; Ikeda's forward-speed corrections (friction x (1 + 4.1 U/(w L)),
  eddy x (0.04 K)^2/(1 + (0.04 K)^2), K = w L / U) and hull-lift component
  (Ikeda, Himeno & Tanaka 1978; ITTC 7.5-02-07-04.5 2.2.2). The wave
  component is the BEM's own roll radiation damping when the model has one
  (adding the formula's would count it twice); without hydrodynamics the
  formula's wave component is added as a linear term. All components are
  evaluated at the natural roll frequency; the equivalent linear damping
  B_eq(phi_a) over roll amplitudes 2-30 deg is fitted by least squares as
  B1 + (8 / 3 pi) w phi_a B2, which is exact for friction, lift and eddy
  (eddy is quadratic in the roll rate) and leaves the bilge keels' small
  departure from that form as ``fit_max_rel_error``. Outside the formula's
  range (2.5 <= B/d <= 4.5, 0.5 <= C_b <= 0.85, 0.9 <= C_m <= 0.99,
  -1.5 <= OG/d <= 0.2, w_hat <= 1, bilge keels 0.05 <= l_BK/L <= 0.4,
  0.01 <= b_BK/B <= 0.06) the result carries a warning per parameter;
* ``decay``: measured decay coefficients of phi'' + 2 alpha phi' + beta
  |phi'| phi' + w_n^2 phi = 0 (ITTC 7.5-02-07-04.5, 3.3): B1 = 2 alpha I,
  B2 = beta I with I the roll inertia plus added inertia;
* ``critical_fraction``: B1 = 2 zeta sqrt(I C44), B2 = 0 (the engine's
  former default, zeta = 0.05, kept for comparison).

Sign and axis conventions: OG is from the calm waterline down to G (m,
positive downward, Ikeda's); w_hat = w sqrt(B / 2g); B_hat = B44 / (rho V B^2)
sqrt(B / 2g) with V = C_b L B d.
"""
from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from ..constants import G_M_S2, RHO_SEA_WATER_KG_M3
from ..errors import InputError
from ..validate import number

NU_SEA_WATER_M2_S = 1.14e-6  # kinematic viscosity at about 15 C (the authors' program's value)
METHODS = ("ikeda", "decay", "critical_fraction")
DEFAULT_CRITICAL_FRACTION = 0.05
FIT_AMPLITUDES_DEG = np.arange(2.0, 30.1, 1.0)

# the simplified formula's range of validity (Kawahara, Maekawa & Ikeda 2009)
VALIDITY = {
    "B/d": (2.5, 4.5),
    "C_b": (0.5, 0.85),
    "C_m": (0.9, 0.99),
    "OG/d": (-1.5, 0.2),
    "l_BK/L": (0.05, 0.4),
    "b_BK/B": (0.01, 0.06),
}
OMEGA_HAT_MAX = 1.0


@dataclass(frozen=True)
class IkedaHull:
    """What the simplified formula needs of a hull (SI; ``og_m`` positive
    downward from the waterline to G). Bilge keels: length and breadth of
    one keel of a pair, 0 for none."""

    lpp_m: float
    beam_m: float
    draft_m: float
    block_coefficient: float
    midship_coefficient: float
    og_m: float
    bilge_keel_length_m: float = 0.0
    bilge_keel_breadth_m: float = 0.0

    @property
    def volume_m3(self) -> float:
        return self.block_coefficient * self.lpp_m * self.beam_m * self.draft_m

    @property
    def has_bilge_keels(self) -> bool:
        return self.bilge_keel_length_m > 0.0 and self.bilge_keel_breadth_m > 0.0


def validity_warnings(hull: IkedaHull, omega_rad_s: float | None = None, g_m_s2: float = G_M_S2) -> list[str]:
    """One sentence per parameter outside the simplified formula's range."""
    values = {"B/d": hull.beam_m / hull.draft_m, "C_b": hull.block_coefficient, "C_m": hull.midship_coefficient,
              "OG/d": hull.og_m / hull.draft_m}
    if hull.has_bilge_keels:
        values["l_BK/L"] = hull.bilge_keel_length_m / hull.lpp_m
        values["b_BK/B"] = hull.bilge_keel_breadth_m / hull.beam_m
    out = []
    for name, x in values.items():
        lo, hi = VALIDITY[name]
        if not lo <= x <= hi:
            out.append(f"{name} = {x:.3g} is outside the simplified Ikeda formula's range [{lo:g}, {hi:g}]")
    if omega_rad_s is not None:
        w_hat = omega_rad_s * math.sqrt(hull.beam_m / (2.0 * g_m_s2))
        if w_hat > OMEGA_HAT_MAX:
            out.append(f"w_hat = {w_hat:.3g} exceeds the simplified Ikeda formula's range (<= {OMEGA_HAT_MAX:g})")
    return out


def _poly(x: float, coefficients) -> float:
    """sum c_k x^k, highest power first (Horner)."""
    acc = 0.0
    for c in coefficients:
        acc = acc * x + c
    return acc


def _wave_hat(bd: float, cb: float, cm: float, ogd: float, w_hat: float) -> float:
    """Wave component B_W_hat of the simplified formula (its eqs. for A1, A2, A3)."""
    x4 = 1.0 - ogd
    a11 = _poly(cb, (_poly(bd, (-0.002222, 0.040871, -0.286866, 0.599424)),
                     _poly(bd, (0.010185, -0.161176, 0.904989, -1.641389)),
                     _poly(bd, (-0.015422, 0.220371, -1.084987, 1.834167))))
    a12 = _poly(cb, (_poly(bd, (-0.0628667, 0.4989259, 0.52735, -10.7918672, 16.616327)),
                     _poly(bd, (0.1140667, -0.8108963, -2.2186833, 25.1269741, -37.7729778)),
                     _poly(bd, (-0.0589333, 0.2639704, 3.1949667, -21.8126569, 31.4113508)),
                     _poly(bd, (0.0107667, 0.0018704, -1.2494083, 6.9427931, -10.2018992))))
    a13 = _poly(cb, (_poly(bd, (0.192207, -2.787462, 12.507855, -14.764856)),
                     _poly(bd, (-0.350563, 5.222348, -23.974852, 29.007851)),
                     _poly(bd, (0.237096, -3.535062, 16.368376, -20.539908)),
                     _poly(bd, (-0.067119, 0.966362, -4.407535, 5.894703))))
    aa11 = _poly(cb, (_poly(bd, (17.945, -166.294, 489.799, -493.142)),
                      _poly(bd, (-25.507, 236.275, -698.683, 701.494)),
                      _poly(bd, (9.077, -84.332, 249.983, -250.787))))
    aa12 = _poly(cb, (_poly(bd, (-16.872, 156.399, -460.689, 463.848)),
                      _poly(bd, (24.015, -222.507, 658.027, -660.665)),
                      _poly(bd, (-8.56, 79.549, -235.827, 236.579))))
    aa1 = (aa11 * cm + aa12) * (1.0 - x4) + 1.0
    a1 = _poly(x4, (a11, a12, a13)) * aa1
    a2 = _poly(x4, (-1.402, 7.189, -10.993, 9.45))
    a3_poly = [
        _poly(cb, (-7686.0287, 30131.5678, -49048.9664, 42480.7709, -20665.147, 5355.2035, -577.8827)),
        _poly(cb, (61639.9103, -241201.0598, 392579.5937, -340629.4699, 166348.6917, -43358.7938, 4714.7918)),
        _poly(cb, (-130677.4903, 507996.2604, -826728.7127, 722677.104, -358360.7392, 95501.4948, -10682.8619)),
        _poly(cb, (-110034.6584, 446051.22, -724186.4643, 599411.9264, -264294.7189, 58039.7328, -4774.6414)),
        _poly(cb, (709672.0656, -2803850.2395, 4553780.5017, -3888378.9905, 1839829.259, -457313.6939, 46600.823)),
        _poly(cb, (-822735.9289, 3238899.7308, -5256636.5472, 4500543.147, -2143487.3508, 538548.1194,
                   -55751.1528)),
        _poly(cb, (299122.8727, -1175773.1606, 1907356.1357, -1634256.8172, 780020.9393, -196679.7143,
                   20467.0904)),
    ]
    aa311 = (_poly(cb, (-17.102, 41.495, -33.234, 8.8007)) * x4 + _poly(cb, (36.566, -89.203, 71.8, -18.108)))
    aa31 = _poly(bd, (-0.3767, 3.39, -10.356, 11.588)) * aa311
    aa32 = _poly(bd, (-0.0727, 0.7, -1.2818))
    xx4 = x4 - aa32
    aa3 = aa31 * (_poly(xx4, (-1.05584, 12.688, -63.70534, 172.84571, -274.05701, 257.68705, -141.40915, 44.13177,
                              -7.1654, 0.0)) + _poly(bd, (-0.0495, 0.4518, -0.61655)))
    a3 = _poly(x4, a3_poly) + aa3
    return a1 / w_hat * math.exp(-a2 * (math.log(w_hat) - a3) ** 2 / 1.44)


def _eddy_hat(bd: float, cb: float, cm: float, ogd: float, phi_rad: float, w_hat: float) -> float:
    """Eddy component B_E_hat at zero speed (the formula's C_R regression)."""
    ae = (-0.0182 * cb + 0.0155) * (bd - 1.8) ** 3 + _poly(cb, (-79.414, 215.695, -215.883, 93.894, -14.848))
    be1 = ((3.98 * cb - 5.1525) * (-0.2 * bd + 1.6) * ogd
           * ((0.9717 * cb ** 2 - 1.55 * cb + 0.723) * ogd + 0.04567 * cb + 0.9408))
    be2 = (0.25 * ogd + 0.95) * ogd + _poly(cb, (-219.2, 443.7, -283.3, 59.6))
    be3 = -15.0 * cb * bd + 46.5 * cb + 11.2 * bd - 28.6
    cr = ae * math.exp(be1 + be2 * cm ** be3)
    return 4.0 * w_hat * phi_rad / (3.0 * math.pi * cb * bd ** 3) * cr


def _bilge_keel_hat(bd, cb, cm, ogd, phi_deg, w_hat, lbkl, bbkb) -> float:
    """Bilge-keel component B_BK_hat (the formula takes the amplitude in degrees)."""
    f1 = (-0.3651 * cb + 0.3907) * (bd - 2.83) ** 2 - 2.21 * cb + 2.632
    f2 = _poly(phi_deg, (0.00255, 0.122, 0.4794))
    f3 = (-0.8913 * bbkb ** 2 - 0.0733 * bbkb) * lbkl ** 2 + (5.2857 * bbkb ** 2 - 0.01185 * bbkb + 0.00189) * lbkl
    b1 = (5.0 * bbkb + 0.3 * bd - 0.2 * lbkl + 0.00125 * phi_deg ** 2 - 0.0425 * phi_deg - 1.86) * ogd
    b2 = -15.0 * bbkb + 1.2 * cb - 0.1 * bd - 0.0657 * ogd ** 2 + 0.0586 * ogd + 1.6164
    b3 = 2.5 * ogd + 15.75
    return f1 * f2 * f3 * math.exp(b1 + b2 * cm ** b3) * w_hat


@dataclass(frozen=True)
class IkedaComponents:
    """Equivalent linear roll damping at one amplitude and frequency:
    each component nondimensional (``*_hat``) and the total in N m s/rad."""

    friction_hat: float
    wave_hat: float
    eddy_hat: float
    lift_hat: float
    bilge_keel_hat: float
    scale_n_m_s: float  # B44 = B_hat * scale

    @property
    def total_hat(self) -> float:
        return self.friction_hat + self.wave_hat + self.eddy_hat + self.lift_hat + self.bilge_keel_hat

    def to_dict(self) -> dict:
        return {"friction_hat": self.friction_hat, "wave_hat": self.wave_hat, "eddy_hat": self.eddy_hat,
                "lift_hat": self.lift_hat, "bilge_keel_hat": self.bilge_keel_hat, "total_hat": self.total_hat}


def simplified_ikeda(hull: IkedaHull, roll_amplitude_rad: float, omega_rad_s: float, speed_m_s: float = 0.0, *,
                     rho_kg_m3: float = RHO_SEA_WATER_KG_M3, nu_m2_s: float = NU_SEA_WATER_M2_S,
                     g_m_s2: float = G_M_S2) -> IkedaComponents:
    """The components of the simplified Ikeda formula at roll amplitude
    ``roll_amplitude_rad`` (> 0), frequency ``omega_rad_s`` (> 0) and
    forward speed ``speed_m_s`` (>= 0). Evaluates outside the range of
    validity too (see :func:`validity_warnings`)."""
    L, B, d = hull.lpp_m, hull.beam_m, hull.draft_m
    cb, cm = hull.block_coefficient, hull.midship_coefficient
    phi, w, U = abs(float(roll_amplitude_rad)), float(omega_rad_s), float(speed_m_s)
    if not (phi > 0 and w > 0 and U >= 0):
        raise InputError("roll_damping", "roll amplitude and frequency must be > 0 and the speed >= 0")
    bd, ogd = B / d, hull.og_m / d
    w_hat = w * math.sqrt(B / (2.0 * g_m_s2))
    scale = rho_kg_m3 * hull.volume_m3 * B ** 2 / math.sqrt(B / (2.0 * g_m_s2))

    # friction (Kato), radius and area of the equivalent cylinder of the formula; Ikeda's speed factor
    rf = d * ((0.887 + 0.145 * cb) * (1.7 + cb * bd) - 2.0 * ogd) / math.pi
    sf = L * (1.75 * d + cb * B)
    cf = 1.328 * (3.22 * rf ** 2 * phi ** 2 * w / (2.0 * math.pi * nu_m2_s)) ** -0.5
    bf = 4.0 / (3.0 * math.pi) * rho_kg_m3 * sf * rf ** 3 * phi * w * cf * (1.0 + 4.1 * U / (w * L))

    # eddy making, with Ikeda's forward-speed reduction
    be_hat = _eddy_hat(bd, cb, cm, ogd, phi, w_hat)
    if U > 0:
        k = 0.04 * w * L / U
        be_hat *= k * k / (1.0 + k * k)

    # hull lift (ITTC 7.5-02-07-04.5 2.2.2): lift centre l_o = 0.3 d, roll-axis lever l_R = 0.5 d
    kappa = 0.0 if cm <= 0.92 else (0.1 if cm <= 0.97 else 0.3)
    k_n = 2.0 * math.pi * d / L + kappa * (4.1 * B / L - 0.045)
    lo, lr, og = 0.3 * d, 0.5 * d, hull.og_m
    bl = 0.5 * rho_kg_m3 * L * d * U * k_n * lo * lr * (1.0 - 1.4 * og / lr + 0.7 * og ** 2 / (lo * lr))

    bbk_hat = 0.0
    if hull.has_bilge_keels:
        bbk_hat = _bilge_keel_hat(bd, cb, cm, ogd, math.degrees(phi), w_hat, hull.bilge_keel_length_m / L,
                                  hull.bilge_keel_breadth_m / B)
    return IkedaComponents(friction_hat=bf / scale, wave_hat=_wave_hat(bd, cb, cm, ogd, w_hat), eddy_hat=be_hat,
                           lift_hat=bl / scale, bilge_keel_hat=bbk_hat, scale_n_m_s=scale)


@dataclass
class RollDamping:
    """The roll damping a model uses: B1 (N m s/rad), B2 (N m s^2/rad^2),
    how they were obtained, and the warnings that go with them."""

    method: str
    linear_n_m_s: float
    quadratic_n_m_s2: float
    natural_frequency_rad_s: float | None = None
    roll_inertia_kg_m2: float | None = None  # rigid-body plus added inertia
    c44_n_m: float | None = None
    includes_wave: bool = False  # True when B1 carries a wave component (no BEM radiation)
    details: dict = field(default_factory=dict)
    warnings: list = field(default_factory=list)

    @property
    def critical_n_m_s(self) -> float | None:
        if self.roll_inertia_kg_m2 and self.c44_n_m and self.c44_n_m > 0:
            return 2.0 * math.sqrt(self.roll_inertia_kg_m2 * self.c44_n_m)
        return None

    def equivalent_linear_n_m_s(self, roll_rate_std_rad_s: float) -> float:
        """Stochastic linearisation for a Gaussian roll rate of standard
        deviation ``roll_rate_std_rad_s``: B1 + sqrt(8/pi) sigma B2."""
        return self.linear_n_m_s + math.sqrt(8.0 / math.pi) * roll_rate_std_rad_s * self.quadratic_n_m_s2

    def ratio(self, b_n_m_s: float) -> float | None:
        c = self.critical_n_m_s
        return None if not c else b_n_m_s / c

    def to_dict(self) -> dict:
        return {"method": self.method, "linear_n_m_s": self.linear_n_m_s, "quadratic_n_m_s2": self.quadratic_n_m_s2,
                "linear_ratio": self.ratio(self.linear_n_m_s),
                "natural_frequency_rad_s": self.natural_frequency_rad_s, "includes_wave": self.includes_wave,
                **self.details, "warnings": list(self.warnings)}


def ikeda_roll_damping(hull: IkedaHull, omega_rad_s: float, speed_m_s: float = 0.0, *, include_wave: bool = False,
                       roll_inertia_kg_m2: float | None = None, c44_n_m: float | None = None,
                       rho_kg_m3: float = RHO_SEA_WATER_KG_M3, g_m_s2: float = G_M_S2) -> RollDamping:
    """B1, B2 from the simplified Ikeda formula at ``omega_rad_s`` (the
    natural roll frequency), fitted over roll amplitudes 2-30 deg (module
    docstring). ``include_wave``: add the formula's wave component to B1."""
    phis = np.radians(FIT_AMPLITUDES_DEG)
    comps = [simplified_ikeda(hull, p, omega_rad_s, speed_m_s, rho_kg_m3=rho_kg_m3, g_m_s2=g_m_s2) for p in phis]
    scale = comps[0].scale_n_m_s
    b_eq = np.array([(c.friction_hat + c.eddy_hat + c.lift_hat + c.bilge_keel_hat
                      + (c.wave_hat if include_wave else 0.0)) * scale for c in comps])
    design = np.column_stack([np.ones_like(phis), 8.0 / (3.0 * math.pi) * omega_rad_s * phis])
    (b1, b2), *_ = np.linalg.lstsq(design, b_eq, rcond=None)
    fit = design @ np.array([b1, b2])
    at10 = simplified_ikeda(hull, math.radians(10.0), omega_rad_s, speed_m_s, rho_kg_m3=rho_kg_m3, g_m_s2=g_m_s2)
    details = {"hull": {"lpp_m": hull.lpp_m, "beam_m": hull.beam_m, "draft_m": hull.draft_m,
                        "block_coefficient": hull.block_coefficient, "midship_coefficient": hull.midship_coefficient,
                        "og_m": hull.og_m, "bilge_keel_length_m": hull.bilge_keel_length_m,
                        "bilge_keel_breadth_m": hull.bilge_keel_breadth_m},
               "speed_m_s": float(speed_m_s), "components_at_10deg": at10.to_dict(),
               "fit_max_rel_error": float(np.max(np.abs(fit - b_eq) / b_eq))}
    return RollDamping("ikeda", float(b1), float(max(b2, 0.0)), float(omega_rad_s), roll_inertia_kg_m2, c44_n_m,
                       include_wave, details, validity_warnings(hull, omega_rad_s, g_m_s2))


def critical_fraction_damping(fraction: float, roll_inertia_kg_m2: float, c44_n_m: float,
                              omega_rad_s: float | None = None) -> RollDamping:
    """B1 = 2 fraction sqrt(I C44), B2 = 0 (0 when C44 <= 0)."""
    b1 = 2.0 * fraction * math.sqrt(roll_inertia_kg_m2 * c44_n_m) if c44_n_m > 0 else 0.0
    return RollDamping("critical_fraction", b1, 0.0, omega_rad_s, roll_inertia_kg_m2, c44_n_m,
                       details={"critical_fraction": fraction})


def decay_damping(alpha_1_per_s: float, beta_per_rad: float, roll_inertia_kg_m2: float, c44_n_m: float,
                  omega_rad_s: float | None = None) -> RollDamping:
    """B1 = 2 alpha I, B2 = beta I from measured decay coefficients."""
    return RollDamping("decay", 2.0 * alpha_1_per_s * roll_inertia_kg_m2, beta_per_rad * roll_inertia_kg_m2,
                       omega_rad_s, roll_inertia_kg_m2, c44_n_m,
                       details={"alpha_1_per_s": alpha_1_per_s, "beta_per_rad": beta_per_rad})


def parse_roll_damping(raw, field_name: str = "roll_damping") -> dict:
    """Validate a roll-damping definition (vessel file key ``roll_damping`` or
    a campaign option) and return it normalised:
    ``{"method": "ikeda", "bilge_keels": {"length_m", "breadth_m"} | None}``,
    ``{"method": "decay", "alpha_1_per_s", "beta_per_rad"}`` or
    ``{"method": "critical_fraction", "fraction"}``. A bare method name is
    accepted for ``ikeda`` and ``critical_fraction`` (fraction 0.05)."""
    if isinstance(raw, str):
        raw = {"method": raw}
    if not isinstance(raw, dict):
        raise InputError(field_name, "must be a method name or an object with 'method'")
    method = raw.get("method")
    if method not in METHODS:
        raise InputError(f"{field_name}.method", f"must be one of {', '.join(METHODS)}, got {method!r}")
    allowed = {"ikeda": {"method", "bilge_keels"}, "decay": {"method", "alpha_1_per_s", "beta_per_rad"},
               "critical_fraction": {"method", "fraction"}}[method]
    unknown = sorted(set(raw) - allowed)
    if unknown:
        raise InputError(f"{field_name}.{unknown[0]}", f"unknown key for method {method}; allowed: "
                                                       f"{', '.join(sorted(allowed))}")
    if method == "ikeda":
        bk = raw.get("bilge_keels")
        if bk is None:
            return {"method": "ikeda", "bilge_keels": None}
        if not isinstance(bk, dict) or not {"length_m", "breadth_m"} <= set(bk) <= {"length_m", "breadth_m",
                                                                                      "x_centre_m"}:
            raise InputError(f"{field_name}.bilge_keels", "must be an object with length_m and breadth_m "
                                                          "(one keel of the pair) and optionally x_centre_m")
        keels = {"length_m": number(f"{field_name}.bilge_keels.length_m", bk["length_m"], 0.0, lo_open=True),
                 "breadth_m": number(f"{field_name}.bilge_keels.breadth_m", bk["breadth_m"], 0.0, lo_open=True)}
        if "x_centre_m" in bk:
            keels["x_centre_m"] = number(f"{field_name}.bilge_keels.x_centre_m", bk["x_centre_m"])
        return {"method": "ikeda", "bilge_keels": keels}
    if method == "decay":
        for k in ("alpha_1_per_s", "beta_per_rad"):
            if k not in raw:
                raise InputError(f"{field_name}.{k}", "is required for method decay")
        return {"method": "decay", "alpha_1_per_s": number(f"{field_name}.alpha_1_per_s", raw["alpha_1_per_s"], 0.0),
                "beta_per_rad": number(f"{field_name}.beta_per_rad", raw["beta_per_rad"], 0.0)}
    return {"method": "critical_fraction",
            "fraction": number(f"{field_name}.fraction", raw.get("fraction", DEFAULT_CRITICAL_FRACTION), 0.0, 2.0)}


def midship_section_area_m2(mesh, draft_m: float, x_m: float = 0.0) -> float:
    """Area (m^2) of the hull's section at ``x_m`` below the waterline z =
    ``draft_m`` (ship frame, upright): the closed section contour cut from
    the panels, A = -sum over its parts below the waterline of int (z - d) dy
    (the waterline itself adds nothing to that integral)."""
    v = mesh.vertices
    f = mesh.faces
    tris = np.concatenate([f[:, [0, 1, 2]], f[~mesh.is_triangle][:, [0, 2, 3]]])
    p = v[tris]  # (n, 3, 3)
    s = p[:, :, 0] - x_m
    s[s == 0.0] = 1e-12  # a vertex on the cut plane counts as just forward of it
    cross = (np.min(s, axis=1) < 0) & (np.max(s, axis=1) > 0)
    area = 0.0
    for tri, dist in zip(p[cross], s[cross], strict=True):
        pts = []
        for i, j in ((0, 1), (1, 2), (2, 0)):
            if (dist[i] < 0) != (dist[j] < 0):
                t = dist[i] / (dist[i] - dist[j])
                pts.append(tri[i] + t * (tri[j] - tri[i]))
        if len(pts) != 2:
            continue
        a, b = pts
        n = np.cross(tri[1] - tri[0], tri[2] - tri[0])
        # orient the segment along e_x x n: counter-clockwise in (y, z) for an outward normal
        if np.dot(b - a, np.array([0.0, -n[2], n[1]])) < 0:
            a, b = b, a
        (ya, za), (yb, zb) = a[1:], b[1:]
        if za > draft_m and zb > draft_m:
            continue
        if za > draft_m or zb > draft_m:  # clip at the waterline
            t = (draft_m - za) / (zb - za)
            yc = ya + t * (yb - ya)
            if za > draft_m:
                ya, za = yc, draft_m
            else:
                yb, zb = yc, draft_m
        area -= (0.5 * (za + zb) - draft_m) * (yb - ya)
    return float(area)

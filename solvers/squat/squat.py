"""From hydrodynamic forces to sinkage, trim, heel and keel clearance.

Signs (docs/conventions.md, physics.md part B, the squat paper's Table 2):
F1..F3 (N) along water-frame x (forward), y (port), z (up); F4..F6 (N m)
about x, y, z through midship on the waterline, so F3 < 0 is suction down
and F5 > 0 turns the bow up. Sinkage s is positive down, trim t positive by
the head (bow down), heel phi positive to starboard (F4 > 0 lifts port).
Archimedes with the waterplane quantities about midship (A_w, S_f, I_f):

    rho g (A_w s + S_f t) = -F3,     rho g (S_f s + I_f t) = -F5,
    phi = F4 / (rho g V GM).

Sinkage at the perpendiculars s_fore = s + t L/2, s_aft = s - t L/2; heel
sinkage B/2 |phi|; the deepest corner of the L x B x T frame box sinks by
s_max = s + |t| L/2 + |phi| B/2 and the keel clearance is K = h - T - s_max.

With the double body (:func:`squat_from_forces`) everything scales with U^2
(linear squat, the paper's Table 2 at 1 m/s); the free-surface method
(:mod:`solvers.squat.free_surface`) gives the forces at the speed itself
(:func:`squat_at_speed`, factor 1).
Tuck's shallow-water factor 1/sqrt(1 - F_nh^2), F_nh = U/sqrt(g h), is
reported beside; the keel clearance is given both linear
(``keel_clearance_m``, as the paper) and with the factor
(``keel_clearance_corrected_m``, conservative); the allowable speed uses the
corrected one. F_nh >= :data:`MAX_DEPTH_FROUDE` is refused: the factor (and
the rigid-lid double-body model) breaks down towards the critical speed.
"""
from __future__ import annotations

import math
from dataclasses import asdict, dataclass

import numpy as np

from ..constants import G_M_S2, RHO_SEA_WATER_KG_M3
from ..errors import InputError

MAX_DEPTH_FROUDE = 0.7


def depth_froude(speed_m_s: float, depth_m: float, g: float = G_M_S2) -> float:
    return 0.0 if not math.isfinite(depth_m) else speed_m_s / math.sqrt(g * depth_m)


def checked_depth_froude(speed_m_s: float, depth_m: float, g: float = G_M_S2, field: str = "speed_m_s",
                         theory: str = "linear double-body squat") -> float:
    """F_nh = U/sqrt(g h); InputError naming ``field`` at F_nh >= MAX_DEPTH_FROUDE, where ``theory``
    (the model the caller runs) breaks down towards the critical speed."""
    fnh = depth_froude(speed_m_s, depth_m, g)
    if fnh >= MAX_DEPTH_FROUDE:
        raise InputError(
            field,
            f"depth Froude number {fnh:.3f} >= {MAX_DEPTH_FROUDE} (U = {speed_m_s:g} m/s, h = {depth_m:g} m): "
            f"{theory} is not valid towards the critical speed",
        )
    return fnh


def shallow_water_factor(speed_m_s: float, depth_m: float, g: float = G_M_S2, field: str = "speed_m_s") -> float:
    """Tuck's 1/sqrt(1 - F_nh^2); InputError at F_nh >= MAX_DEPTH_FROUDE."""
    fnh = checked_depth_froude(speed_m_s, depth_m, g, field)
    return 1.0 / math.sqrt(1.0 - fnh * fnh)


def sinkage_trim(f3_n: float, f5_nm: float, waterplane_area_m2: float, sf_m3: float, if_m4: float,
                 rho: float = RHO_SEA_WATER_KG_M3, g: float = G_M_S2) -> tuple[float, float]:
    """(s_m positive down, t_rad positive by the head) from F3 (up) and F5 (bow up)."""
    a = np.array([[waterplane_area_m2, sf_m3], [sf_m3, if_m4]]) * rho * g
    s, t = np.linalg.solve(a, [-f3_n, -f5_nm])
    return float(s), float(t)


@dataclass
class SquatResult:
    """Squat of one ship at one track offset and speed (see module docstring)."""

    offset_m: float
    speed_m_s: float
    F1_N: float
    F2_N: float
    F3_N: float
    F4_Nm: float
    F5_Nm: float
    F6_Nm: float
    sinkage_m: float
    trim_rad: float
    heel_rad: float
    sinkage_fore_m: float
    sinkage_aft_m: float
    sinkage_heel_m: float
    sinkage_max_m: float
    keel_clearance_m: float
    shallow_water_factor: float
    depth_froude: float
    keel_clearance_corrected_m: float
    method: str = "double_body"
    critical_speed_m_s: float | None = None
    speed_limit_m_s: float | None = None
    feedback_iterations: int = 0
    allowable_speed_m_s: float | None = None
    allowable_speed_limited_by: str | None = None
    side_force_at_allowable_N: float | None = None
    yaw_moment_at_allowable_Nm: float | None = None
    allowable_speed_tolerance_m_s: float | None = None

    def to_dict(self) -> dict:
        """JSON-able: non-finite numbers (keel clearance in infinitely deep
        water, an unbounded allowable speed) become None; the allowable-speed
        fields appear only when a required keel clearance was given."""
        out = {}
        for k, v in asdict(self).items():
            if k in _OPTIONAL and self.allowable_speed_limited_by is None:
                continue
            if isinstance(v, (float, np.floating)):
                v = float(v) if math.isfinite(v) else None
            out[k] = v
        return out


_OPTIONAL = ("allowable_speed_m_s", "allowable_speed_limited_by", "side_force_at_allowable_N",
             "yaw_moment_at_allowable_Nm", "allowable_speed_tolerance_m_s")


@dataclass(frozen=True)
class ShipParticulars:
    """What the squat equations need of the ship: Lpp, beam, draught (m),
    waterplane area (m^2), first/second moments about midship (m^3, m^4),
    displaced volume (m^3) and GM (m)."""

    lpp_m: float
    beam_m: float
    draft_m: float
    waterplane_area_m2: float
    sf_m3: float
    if_m4: float
    displacement_m3: float
    gm_m: float


def squat_from_forces(forces_unit: np.ndarray, ship: ShipParticulars, depth_m: float, offset_m: float,
                      speed_m_s: float = 1.0, rho: float = RHO_SEA_WATER_KG_M3, g: float = G_M_S2,
                      required_ukc_m: float | None = None, bed_depth_m: float | None = None,
                      speed_cap_m_s: float = math.inf) -> SquatResult:
    """SquatResult at ``speed_m_s`` from the forces at 1 m/s (F1..F6).

    ``depth_m`` sets the depth Froude number; ``bed_depth_m`` (default the
    same) is the water depth under the ship used for the keel clearance;
    ``speed_cap_m_s`` caps the allowable speed (the section's speed limit)."""
    hb = depth_m if bed_depth_m is None else bed_depth_m
    fac = shallow_water_factor(speed_m_s, depth_m, g)
    res = squat_at_speed(np.asarray(forces_unit, float) * speed_m_s**2, ship, depth_m, offset_m, speed_m_s,
                         rho, g, hb, fac)
    if required_ukc_m is not None:
        unit = (squat_from_forces(forces_unit, ship, depth_m, offset_m, 1.0, rho, g, None, bed_depth_m)
                if speed_m_s != 1.0 else res)
        u, why = allowable_speed(unit.sinkage_max_m, hb - ship.draft_m, required_ukc_m, depth_m, g)
        if u > speed_cap_m_s:
            u, why = speed_cap_m_s, "speed_limit"
        res.allowable_speed_m_s = u
        res.allowable_speed_limited_by = why
        if math.isfinite(u):
            fac_u = 1.0 / math.sqrt(1.0 - depth_froude(u, depth_m, g) ** 2)
            res.side_force_at_allowable_N = float(forces_unit[1] * u * u * fac_u)
            res.yaw_moment_at_allowable_Nm = float(forces_unit[5] * u * u * fac_u)
        else:
            res.side_force_at_allowable_N = math.inf
            res.yaw_moment_at_allowable_Nm = math.inf
    return res


def squat_at_speed(forces: np.ndarray, ship: ShipParticulars, depth_m: float, offset_m: float, speed_m_s: float,
                   rho: float = RHO_SEA_WATER_KG_M3, g: float = G_M_S2, bed_depth_m: float | None = None,
                   factor: float = 1.0) -> SquatResult:
    """SquatResult from the forces (F1..F6) at ``speed_m_s`` itself; the
    corrected clearance applies ``factor`` to the deepest-corner sinkage
    (1.0: the forces already hold the free surface)."""
    f = np.asarray(forces, float)
    s, t = sinkage_trim(f[2], f[4], ship.waterplane_area_m2, ship.sf_m3, ship.if_m4, rho, g)
    phi = f[3] / (rho * g * ship.displacement_m3 * ship.gm_m)
    half_l, half_b = 0.5 * ship.lpp_m, 0.5 * ship.beam_m
    s_heel = half_b * abs(phi)
    s_max = s + abs(t) * half_l + s_heel
    hb = depth_m if bed_depth_m is None else bed_depth_m
    return SquatResult(
        offset_m=float(offset_m), speed_m_s=float(speed_m_s),
        F1_N=f[0], F2_N=f[1], F3_N=f[2], F4_Nm=f[3], F5_Nm=f[4], F6_Nm=f[5],
        sinkage_m=s, trim_rad=t, heel_rad=phi,
        sinkage_fore_m=s + t * half_l, sinkage_aft_m=s - t * half_l,
        sinkage_heel_m=s_heel, sinkage_max_m=s_max,
        keel_clearance_m=hb - ship.draft_m - s_max,
        shallow_water_factor=float(factor), depth_froude=depth_froude(speed_m_s, depth_m, g),
        keel_clearance_corrected_m=hb - ship.draft_m - factor * s_max,
    )


def allowable_speed(s_max_unit_m: float, static_clearance_m: float, required_ukc_m: float, depth_m: float,
                    g: float = G_M_S2) -> tuple[float, str]:
    """Largest U with  static_clearance - s_max(1 m/s) U^2 / sqrt(1 - U^2/(g h)) >= K_min.

    The deepest-corner sinkage grows monotonically with U, so the root is
    unique; with q = U^2, a = s_max(1 m/s), R = clearance - K_min it is the
    positive root of a^2 q^2 + (R^2/(g h)) q - R^2 = 0 (closed form,
    residual-checked). Capped at F_nh = MAX_DEPTH_FROUDE (returned reason
    "depth_froude"); 0 when the static clearance is already below K_min
    ("static_clearance"); reason "keel_clearance" otherwise."""
    R = static_clearance_m - required_ukc_m
    if not math.isfinite(static_clearance_m):
        return math.inf, "infinite_depth"
    u_cap = MAX_DEPTH_FROUDE * math.sqrt(g * depth_m) if math.isfinite(depth_m) else math.inf
    if R <= 0:
        return 0.0, "static_clearance"
    a = s_max_unit_m
    if a <= 0:
        return (u_cap, "depth_froude")
    if math.isfinite(depth_m):
        b = R * R / (g * depth_m)
        q = (-b + math.sqrt(b * b + 4 * a * a * R * R)) / (2 * a * a)
    else:
        q = R / a
    u = math.sqrt(q)
    if u >= u_cap:
        return u_cap, "depth_froude"
    fac = 1.0 / math.sqrt(1.0 - (u * u / (g * depth_m) if math.isfinite(depth_m) else 0.0))
    assert abs(a * q * fac - R) <= 1e-9 * max(R, 1e-12) + 1e-12
    return u, "keel_clearance"

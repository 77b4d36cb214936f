"""Build a :class:`~solvers.seakeeping.simulation.SeakeepingModel` from a vessel.

What is taken from where (all documented defaults can be overridden):

* mass and centre of gravity: the displacement at the vessel's draught
  (mass = rho V from the panelled hull in calm water), LCG over the LCB so
  the ship floats at even keel, KG from the loading;
* radii of gyration: roll 0.40 B, pitch and yaw 0.25 L (the usual ITTC
  estimates for small vessels; give measured ones when known);
* hull panels (:func:`solvers.hull.panelling.panel_hull`): the shell and the
  outer face of the bulwark carry the Froude-Krylov and hydrostatic
  pressure. With a bulwark the deck panels are left to the water-on-deck
  model; a hull given as a plain mesh (no bulwark) keeps its deck in the
  pressure integral, so sea water on the deck acts at once and drains as the
  wave passes - the limit of a deck with no bulwark;
* linear hydrodynamics (optional): Capytaine on the wetted hull at the
  design draught, cached; the state-space radiation fit with the half-beam
  as its length scale, cached beside it (with ``cache_dir`` every process
  uses the stored files' bits);
* the angle of vanishing stability for the stability-failure criterion from
  the hull's GZ curve at the same displacement and KG;
* viscous roll damping (:mod:`solvers.seakeeping.roll_damping`): the
  ``roll_damping`` argument, else the vessel file's ``roll_damping``, else
  Ikeda's (simplified) method from the hull at the natural roll frequency,
  with the BEM's roll radiation damping as its wave component; explicit
  ``roll_damping_linear_n_m_s`` / ``roll_damping_quadratic_n_m_s2`` override all.
"""
from __future__ import annotations

import math
from dataclasses import replace

import numpy as np
from scipy.spatial import cKDTree

from ..constants import G_M_S2, RHO_SEA_WATER_KG_M3
from ..errors import InputError, require_finite
from ..hull.panelling import panel_hull, panel_wetted_hull
from ..hull.stability import gz_curve
from ..hull.vessel import Vessel, load_vessel
from .froude_krylov import FroudeKrylov, WaveField
from .hydrodb import compute_hydrodb
from .radiation import fit_radiation_cached
from .rigid_body import MassProperties
from .roll_damping import (
    IkedaHull,
    RollDamping,
    critical_fraction_damping,
    decay_damping,
    ikeda_roll_damping,
    midship_section_area_m2,
    parse_roll_damping,
)
from .simulation import CourseKeeping, SeakeepingModel
from .water_on_deck import DeckModel, bulwark_openings

DEFAULT_HULL_PANELS = 1200
DEFAULT_WETTED_PANELS = 500
BLOCK_PANEL_FACTOR = 2.0  # forecastle and deckhouse panels relative to the hull's panel size
#: Lengths between perpendiculars (m) the engine is documented for (docs/seakeeping.md, "Range"):
#: small vessels, validated on the 24.6 m fishing-24; its panel counts, step and deck model are sized for them.
LPP_RANGE_M = (10.0, 100.0)


def check_documented_range(vessel, field: str = "vessel") -> None:
    """InputError on ``field`` for a vessel (:class:`solvers.hull.vessel.Vessel`) whose Lpp is
    outside :data:`LPP_RANGE_M`."""
    lo, hi = LPP_RANGE_M
    if not lo <= vessel.lpp_m <= hi:
        raise InputError(field, f"{vessel.name}: Lpp {vessel.lpp_m:g} m is outside the seakeeping engine's "
                                f"documented range of {lo:g} to {hi:g} m (small vessels, docs/seakeeping.md)")


def check_floats_upright(vessel, kg_m: float, field: str = "kg_m") -> None:
    """InputError on ``field`` when KG ``kg_m`` (m above keel) is at or above KM at the design
    draught (GM <= 0: the vessel cannot float upright at that loading)."""
    km = vessel.upright_hydrostatics().km_m
    if kg_m >= km:
        raise InputError(field, f"KG {kg_m:g} m is at or above {vessel.name}'s KM {km:.3f} m at its draught "
                                f"{vessel.draft_m:g} m (GM {km - kg_m:.3f} m <= 0): it cannot float upright")


def _deck_mask(mesh, draft_m: float) -> np.ndarray:
    """Deck panels: facing up (n_z > 0.7) and above the waterline."""
    return (mesh.normals[:, 2] > 0.7) & (mesh.centers[:, 2] > draft_m)


SYMMETRIC_DOFS = (0, 2, 4)  # surge, heave, pitch; sway, roll and yaw are antisymmetric


def _port_starboard_symmetric(mesh, rel_tol: float = 1e-6) -> bool:
    v = mesh.vertices
    scale = float(np.ptp(v, axis=0).max())
    mirrored = v * np.array([1.0, -1.0, 1.0])
    d, _ = cKDTree(v).query(mirrored)
    return bool(np.max(d) <= rel_tol * scale)


def symmetrised(db):
    """The database of a port-starboard symmetric hull with the couplings
    between symmetric and antisymmetric modes set to exactly zero (they are
    zero by symmetry; the BEM leaves round-off there that the radiation fit
    would otherwise model). Diffraction is left as computed."""
    mask = np.ones((6, 6), dtype=bool)
    for i in range(6):
        for j in range(6):
            if (i in SYMMETRIC_DOFS) != (j in SYMMETRIC_DOFS):
                mask[i, j] = False
    return replace(db, added_mass=db.added_mass * mask, damping=db.damping * mask,
                   added_mass_inf=db.added_mass_inf * mask)


def build_model(vessel, kg_m: float | None = None, speed_m_s: float = 0.0, *, hull_panels: int = DEFAULT_HULL_PANELS,
                hydrodynamics: bool = True, wetted_panels: int = DEFAULT_WETTED_PANELS, omega_rad_s=None,
                headings_rad=None, cache_dir=None, radii_of_gyration_m=None,
                roll_damping=None, roll_damping_linear_n_m_s: float | None = None,
                roll_damping_quadratic_n_m_s2: float | None = None, course: CourseKeeping | None = None,
                discharge_coefficient_top: float = 0.6,
                discharge_coefficient_port: float = 0.6, non_return_ports: bool = False,
                rho_kg_m3: float = RHO_SEA_WATER_KG_M3) -> SeakeepingModel:
    """A seakeeping model of ``vessel`` (a :class:`solvers.hull.vessel.Vessel`,
    a catalogue name, path or definition dict) at KG ``kg_m`` (m above keel;
    default the vessel's) and mean speed ``speed_m_s``."""
    v = vessel if isinstance(vessel, Vessel) else load_vessel(vessel)
    kg = v.kg_m if kg_m is None else require_finite("kg_m", kg_m)
    if kg is None:
        raise InputError("kg_m", "the loading is needed: give kg_m (or gm_m in the vessel file)")
    speed = require_finite("speed_m_s", speed_m_s)
    if speed < 0:
        raise InputError("speed_m_s", "must be >= 0")
    hull = v.hull
    T = v.draft_m
    arr = v.arrangement
    well_masks = []
    if arr is None:
        has_bulwark = hull.bulwark is not None and hull.deck_edge_m is not None
        panels = panel_hull(hull.mesh, n_panels=hull_panels, bulwark=hull.bulwark if has_bulwark else None,
                            deck_edge_m=hull.deck_edge_m if has_bulwark else None)
        deck_mask = _deck_mask(panels, T) if has_bulwark else np.zeros(panels.n_panels, bool)
        if has_bulwark:
            well_masks = [deck_mask]
        shell = panels.extract(~deck_mask)
    else:
        panels, well_masks, shell = _arranged_panels(arr, hull, T, hull_panels)
        deck_mask = np.any(well_masks, axis=0) if well_masks else np.zeros(panels.n_panels, bool)

    # equilibrium in calm water from the same panels the engine integrates
    g0 = np.array([0.0, 0.0, kg])
    fk0 = FroudeKrylov.from_mesh(shell, g0, rho_kg_m3=rho_kg_m3)
    f = fk0.loads(np.array([0.0, 0.0, kg - T]), np.eye(3), 0.0, WaveField())
    if f[2] <= 0:
        raise InputError("draft_m", "the hull is not immersed at its draught")
    x_g = -f[4] / f[2]
    cog = np.array([x_g, 0.0, kg])
    mass_kg = f[2] / G_M_S2
    kxx, kyy, kzz = radii_of_gyration_m or (0.40 * v.beam_m, 0.25 * v.lpp_m, 0.25 * v.lpp_m)
    mass = MassProperties(mass_kg, tuple(cog), kxx, kyy, kzz)
    hull_fk = FroudeKrylov.from_mesh(shell, cog, rho_kg_m3=rho_kg_m3)
    rest = np.array([x_g, 0.0, kg - T])

    deck = None
    if arr is None and well_masks:
        tops, ports = bulwark_openings(hull.deck_edge_m, hull.bulwark, hull.freeing_ports, cog, segment_length_m=1.0,
                                       cd_top=discharge_coefficient_top, cd_port=discharge_coefficient_port,
                                       non_return=non_return_ports)
        dm = panels.extract(deck_mask)
        deck = DeckModel(dm.vertices[dm.faces] - cog, dm.is_triangle, tops, ports, rho_kg_m3=rho_kg_m3)
    elif arr is not None and well_masks:
        wells = []
        for well, mask in zip(arr.wells, well_masks, strict=True):
            tops, ports = bulwark_openings(hull.deck_edge_m, well.bulwark, well.freeing_ports, cog,
                                           segment_length_m=1.0, cd_top=discharge_coefficient_top,
                                           cd_port=discharge_coefficient_port, non_return=non_return_ports)
            # the side is closed where an open forecastle's plating stands over the well
            tops = [o for o in tops if not any(a <= o.point_m[0] + cog[0] <= b for a, b in well.closed_x_m)]
            dm = panels.extract(mask)
            wells.append(DeckModel(dm.vertices[dm.faces] - cog, dm.is_triangle, tops, ports, rho_kg_m3=rho_kg_m3))
        deck = tuple(wells)

    if hull.deck_edge_m is not None:
        e = np.asarray(hull.deck_edge_m, float)
        ye, ze = float(np.interp(0.0, e[:, 0], e[:, 1])), float(np.interp(0.0, e[:, 0], e[:, 2]))
    else:
        ye, ze = v.beam_m / 2, v.depth_m
    side_points = np.array([[0.0, ye, ze], [0.0, -ye, ze]]) - cog

    curve = gz_curve(v.stability_mesh, kg, np.radians(np.arange(0.0, 91.0, 5.0)), draft_m=T, lcg_m=x_g)
    if np.max(curve.gz_m) <= 0.0:
        raise InputError("kg_m", f"at KG {kg:g} m the GZ curve is nowhere positive up to 90 deg: the ship cannot float "
                                 "upright or at an angle of loll")
    avs = curve.vanishing_angle_rad

    a_inf = radiation = db = None
    if hydrodynamics:
        wet = panel_wetted_hull(hull.mesh, T, n_panels=wetted_panels)
        size = float(np.sqrt(np.median(wet.areas)))
        omega_max = math.sqrt(2 * math.pi * G_M_S2 / (6.0 * size))  # six panels per wavelength
        omega = np.linspace(0.1, omega_max, 30) if omega_rad_s is None else np.asarray(omega_rad_s, float)
        heads = np.radians(np.arange(0.0, 360.0, 30.0)) if headings_rad is None else np.asarray(headings_rad, float)
        db = compute_hydrodb(wet, omega, heads, rotation_center_m=(x_g, 0.0, kg - T), rho_kg_m3=rho_kg_m3,
                             cache_dir=cache_dir)
        if _port_starboard_symmetric(wet):
            db = symmetrised(db)
        # with a cache folder the fit is stored beside the database: every process uses the same bits
        radiation = fit_radiation_cached(db.omega_rad_s, db.added_mass, db.damping, db.added_mass_inf,
                                         length_scale_m=v.beam_m / 2, cache_dir=cache_dir)
        a_inf = db.added_mass_inf

    damping = model_roll_damping(v, roll_damping, mass, kg, curve.gm_m, db, speed, rho_kg_m3,
                                 roll_damping_linear_n_m_s, roll_damping_quadratic_n_m_s2)
    return SeakeepingModel(
        mass=mass, hull=hull_fk, rest_position_m=rest, deck=deck, added_mass_inf=a_inf, radiation=radiation,
        hydrodb=db, roll_damping_linear_n_m_s=damping.linear_n_m_s,
        roll_damping_quadratic_n_m_s2=damping.quadratic_n_m_s2, roll_damping=damping, course=course or CourseKeeping(),
        speed_m_s=speed, deck_side_points_body_m=side_points, vanishing_stability_rad=avs, gm_m=curve.gm_m,
        rho_kg_m3=rho_kg_m3,
    )


def _arranged_panels(arr, hull, draft_m: float, hull_panels: int):
    """Panels of a hull with a deck arrangement: (all hull panels, one deck mask per well, the
    Froude-Krylov shell). The shell is the hull without the wells' deck and without the deck under
    the weathertight blocks, plus the sides and top of the blocks that count as weathertight
    (the same as in the GZ curve); deck outside every well and every block stays in the shell
    (water there acts at once and drains: no bulwark holds it)."""
    bulwarks = [w.bulwark for w in arr.wells if w.bulwark.height_m > 0]
    panels = panel_hull(hull.mesh, n_panels=hull_panels, bulwark=bulwarks or None, deck_edge_m=hull.deck_edge_m)
    deck = _deck_mask(panels, draft_m)
    c = panels.centers
    covered = deck & arr.covered(c[:, 0], c[:, 1])
    taken = np.zeros(panels.n_panels, bool)
    masks = []
    for w in arr.wells:
        m = deck & ~covered & ~taken & (c[:, 0] >= w.x_aft_m) & (c[:, 0] <= w.x_fore_m)
        if not np.any(m):
            raise InputError("arrangement.wells", f"well {w.name!r} has no deck panels between x = {w.x_aft_m:g} and "
                                                  f"{w.x_fore_m:g} m (refine hull_panels?)")
        taken |= m
        masks.append(m)
    shell = panels.extract(~taken & ~covered)
    # the blocks stand above the waterline and are flat-sided: panels twice the hull's size (a quarter of
    # the count) keep their cost in the Froude-Krylov integral small (test_arrangement: the forecastle's
    # buoyancy in the engine matches its GZ within 2 % at 40 deg)
    size = BLOCK_PANEL_FACTOR * float(panels.meta.get("panel_size_m") or 0.5)
    for _, block, counts in arr.build_blocks(size):
        if counts:
            keep = np.ones(block.n_panels, bool)
            keep[block.meta["bottom_panels"]] = False
            shell = shell + block.extract(keep)
    return panels, masks, shell


def ikeda_hull(vessel, kg_m: float):
    """The simplified Ikeda formula's description of ``vessel`` at KG
    ``kg_m``: C_b from the displaced volume at the design draught, C_m from
    the hull's midship section, OG = T - KG (positive downward), bilge keels
    from the vessel file's ``roll_damping.bilge_keels``."""
    L, B, T = vessel.lpp_m, vessel.beam_m, vessel.draft_m
    volume = vessel.upright_hydrostatics().displacement_m3
    cm = midship_section_area_m2(vessel.hull.mesh, T) / (B * T)
    bk = parse_roll_damping(vessel.definition.get("roll_damping", "ikeda")).get("bilge_keels") or {}
    return IkedaHull(L, B, T, volume / (L * B * T), cm, T - kg_m, bk.get("length_m", 0.0), bk.get("breadth_m", 0.0))


def model_roll_damping(vessel, roll_damping, mass, kg_m: float, gm_m: float, db, speed_m_s: float, rho_kg_m3: float,
                       linear_n_m_s: float | None = None, quadratic_n_m_s2: float | None = None):
    """The :class:`~solvers.seakeeping.roll_damping.RollDamping` of a model
    (see the module docstring for the order of precedence). The natural roll
    frequency uses the roll added inertia of the BEM at that frequency
    (fixed-point iteration) or none without hydrodynamics."""
    i44 = mass.inertia_kg_m2[0, 0]
    c44 = mass.mass_kg * G_M_S2 * gm_m
    inertia_inf = inertia = i44 if db is None else i44 + db.added_mass_inf[3, 3]
    omega = math.sqrt(c44 / inertia) if c44 > 0 else None
    if db is not None and omega is not None:
        for _ in range(20):
            inertia = i44 + db.at_frequency(omega)[0][3, 3]
            new = math.sqrt(c44 / inertia)
            if abs(new - omega) < 1e-9 * omega:
                break
            omega = new
        omega = new
    if linear_n_m_s is not None or quadratic_n_m_s2 is not None:
        return RollDamping("explicit", float(linear_n_m_s or 0.0), float(quadratic_n_m_s2 or 0.0), omega, inertia,
                           c44)
    source = "argument" if roll_damping is not None else "vessel"
    spec = parse_roll_damping(roll_damping if roll_damping is not None
                              else vessel.definition.get("roll_damping", "ikeda"))
    if spec["method"] == "critical_fraction":
        # on I44 + A44(infinity), as the engine's former default
        out = critical_fraction_damping(spec["fraction"], inertia_inf, c44, omega)
    elif spec["method"] == "decay":
        out = decay_damping(spec["alpha_1_per_s"], spec["beta_per_rad"], inertia, c44, omega)
    elif omega is None:
        out = RollDamping("ikeda", 0.0, 0.0, None, inertia, c44,
                          warnings=["GM <= 0: no natural roll frequency, no Ikeda damping"])
    else:
        if roll_damping is not None and spec.get("bilge_keels"):
            hull = replace(ikeda_hull(vessel, kg_m), bilge_keel_length_m=spec["bilge_keels"]["length_m"],
                           bilge_keel_breadth_m=spec["bilge_keels"]["breadth_m"])
        else:
            hull = ikeda_hull(vessel, kg_m)
        out = ikeda_roll_damping(hull, omega, speed_m_s, include_wave=db is None, roll_inertia_kg_m2=inertia,
                                 c44_n_m=c44, rho_kg_m3=rho_kg_m3)
    out.details["source"] = source
    return out

"""Six-degree-of-freedom time-domain simulation with water on deck and capsize.

Equation of motion, seakeeping frame (moving with the mean speed U; x
forward, y port, z up; about the centre of gravity G):

    (M_rb(R) + A_inf) nu' = F_FK+HS(eta, t) + F_D(t) + F_mem(z) + F_deck
                            + F_roll damping + F_course keeping + W
    eta' = nu,   z' = A_r z + B_r nu,   V_deck' = Q_in - Q_out

eta = (x_G, y_G, z_G, phi, theta, psi), nu its rate. M_rb(R) carries the
body inertia rotated to the current attitude. The angular rates are taken as
the Euler-angle rates (gyroscopic couplings omega x I omega neglected): exact
for roll alone and second order in the pitch and yaw rates, which a course-
kept ship keeps small. Radiation (A_inf, memory states z) and diffraction
(F_D) are linear about the mean position, the Froude-Krylov and hydrostatic
forces (F_FK+HS) and water on deck non-linear (see the modules).

Forward speed: the wave phases use the encounter frequency; radiation uses
the zero-speed retardation functions and diffraction the zero-speed transfer
function at each component's wave frequency, its time dependence at the
encounter frequency (encounter-frequency approximation; hydrodb module).

Course keeping (documented defaults, :class:`CourseKeeping`): an autopilot
acting as a yaw spring-damper (natural period 20 s, damping ratio 0.7 on the
yaw inertia) and soft surge/sway springs (period 60 s, critical damping)
that hold the mean track against drift without affecting the wave-frequency
motions.

Roll damping: potential damping alone over-predicts resonant roll, so a
viscous roll moment -B1 phi' - B2 |phi'| phi' is added. ``build_model`` sets
B1, B2 (Ikeda's method by default; :mod:`solvers.seakeeping.roll_damping`)
and keeps how in ``roll_damping``; a model built directly without B1 gets 5 %
of critical damping on the linear roll mode, B2 = 0.

Integration: classical fourth-order Runge-Kutta with a fixed step; waves are
ramped in over ``ramp_s`` (half-cosine) to avoid a start-up transient.

Events (IMO's direct stability assessment, MSC.1/Circ.1627): *stability
failure* when |phi| exceeds min(40 deg, the angle of vanishing stability);
*capsize* when |phi| exceeds 90 deg, after which the run stops.
"""
from __future__ import annotations

import math
import time
from dataclasses import dataclass, field

import numpy as np

from ..constants import G_M_S2, RHO_SEA_WATER_KG_M3
from ..errors import InputError, LimitError, require_positive_finite
from . import stepper
from .froude_krylov import FroudeKrylov, WaveField
from .rigid_body import MassProperties, rotation_matrix
from .stepper import CAPSIZE_ROLL_RAD
from .water_on_deck import DeckModel

MAX_STEPS = 2_000_000  # a worker never runs an unbounded loop
DEFAULT_DT_S = 0.125
"""The engine's default RK4 step (s). Step study (docs/performance.md, "Step
size"; fishing-24 with water on deck, 300 s and 1000 s, against 0.0125 s):
roll and heave rms within 0.1 %, roll and deck-water maxima within 0.5 %,
record variances within 0.2 %; 0.2 s fails (3.7 % in the roll variance).
A binary fraction, so step times t = n dt are exact."""
RK4_MAX_LAMBDA_DT = 2.5
"""Largest |lambda| dt accepted for the radiation states (RK4 is stable on the
negative real axis up to 2.785 and on the imaginary axis up to 2.828)."""
STABILITY_FAILURE_ROLL_RAD = math.radians(40.0)


@dataclass(frozen=True)
class CourseKeeping:
    """Autopilot and track-keeping springs (periods in s, damping ratios)."""

    yaw_period_s: float = 20.0
    yaw_damping_ratio: float = 0.7
    track_period_s: float = 60.0
    track_damping_ratio: float = 1.0


@dataclass
class SeakeepingModel:
    """Everything a run needs, independent of the sea state."""

    mass: MassProperties
    hull: FroudeKrylov
    rest_position_m: np.ndarray  # G in the seakeeping frame at rest (3,)
    deck: DeckModel | tuple | None = None  # one well, or a tuple of wells (each its own volume and level)
    added_mass_inf: np.ndarray | None = None  # (6, 6)
    radiation: object | None = None  # RadiationModel
    hydrodb: object | None = None  # HydroDatabase, for diffraction
    roll_damping_linear_n_m_s: float | None = None
    roll_damping_quadratic_n_m_s2: float = 0.0
    roll_damping: object | None = None  # RollDamping: method, components, warnings (for the records)
    course: CourseKeeping = field(default_factory=CourseKeeping)
    speed_m_s: float = 0.0
    deck_side_points_body_m: np.ndarray | None = None  # (2, 3) port/starboard deck at side, midship
    vanishing_stability_rad: float | None = None
    gm_m: float | None = None
    rho_kg_m3: float = RHO_SEA_WATER_KG_M3
    g_m_s2: float = G_M_S2

    def __post_init__(self):
        if isinstance(self.deck, (list, tuple)):
            self.deck = None if not self.deck else (self.deck[0] if len(self.deck) == 1 else tuple(self.deck))
        self.rest_position_m = np.asarray(self.rest_position_m, dtype=float)
        if self.added_mass_inf is None:
            self.added_mass_inf = np.zeros((6, 6))
        m = self.mass.mass_kg
        inertia = self.mass.inertia_kg_m2
        a = self.added_mass_inf
        g = self.g_m_s2
        if self.roll_damping_linear_n_m_s is None:
            c44 = m * g * (self.gm_m if self.gm_m and self.gm_m > 0 else 0.0)
            self.roll_damping_linear_n_m_s = 2 * 0.05 * math.sqrt((inertia[0, 0] + a[3, 3]) * c44) if c44 > 0 else 0.0
        ck = self.course
        w_yaw = 2 * math.pi / ck.yaw_period_s
        izz = inertia[2, 2] + a[5, 5]
        self._k_yaw = izz * w_yaw**2
        self._c_yaw = 2 * ck.yaw_damping_ratio * izz * w_yaw
        w_tr = 2 * math.pi / ck.track_period_s
        self._k_track = np.array([(m + a[0, 0]) * w_tr**2, (m + a[1, 1]) * w_tr**2])
        self._c_track = np.array([2 * ck.track_damping_ratio * (m + a[0, 0]) * w_tr,
                                  2 * ck.track_damping_ratio * (m + a[1, 1]) * w_tr])

    @property
    def wells(self) -> tuple:
        """The deck's wells (DeckModel each); empty without a deck."""
        d = self.deck
        return () if d is None else ((d,) if isinstance(d, DeckModel) else tuple(d))

    @property
    def n_volumes(self) -> int:
        """Deck-water volumes in the state vector: one per well, at least one."""
        return max(len(self.wells), 1)

    @property
    def stability_failure_roll_rad(self) -> float:
        avs = self.vanishing_stability_rad
        return min(STABILITY_FAILURE_ROLL_RAD, avs) if avs else STABILITY_FAILURE_ROLL_RAD


@dataclass
class SimulationResult:
    """Time histories (SI, seakeeping frame) and events of one run."""

    t_s: np.ndarray
    motions: np.ndarray  # (n, 6): x, y, z of G (m, relative to rest), roll, pitch, yaw (rad)
    wave_elevation_m: np.ndarray  # at the mean position of G
    deck_water_m3: np.ndarray
    relative_deck_m: np.ndarray  # (n, 2): deck at side midship minus local wave, port and starboard
    stability_failure_time_s: float | None
    capsize_time_s: float | None
    dt_s: float
    n_steps: int
    timings_s: dict = field(default_factory=dict)
    well_water_m3: np.ndarray | None = None  # (n, n_wells) with more than one well; deck_water_m3 their sum

    @property
    def capsized(self) -> bool:
        return self.capsize_time_s is not None

    def to_dict(self) -> dict:
        return {
            "t_s": self.t_s.tolist(),
            "surge_m": self.motions[:, 0].tolist(),
            "sway_m": self.motions[:, 1].tolist(),
            "heave_m": self.motions[:, 2].tolist(),
            "roll_rad": self.motions[:, 3].tolist(),
            "pitch_rad": self.motions[:, 4].tolist(),
            "yaw_rad": self.motions[:, 5].tolist(),
            "wave_elevation_m": self.wave_elevation_m.tolist(),
            "deck_water_m3": self.deck_water_m3.tolist(),
            "relative_deck_port_m": self.relative_deck_m[:, 0].tolist(),
            "relative_deck_starboard_m": self.relative_deck_m[:, 1].tolist(),
            **({} if self.well_water_m3 is None else {"well_water_m3": self.well_water_m3.tolist()}),
            "stability_failure_time_s": self.stability_failure_time_s,
            "capsize_time_s": self.capsize_time_s,
            "dt_s": self.dt_s,
        }


class _Dynamics:
    def __init__(self, model: SeakeepingModel, waves: WaveField, diffraction_coefficients, ramp_s: float,
                 external=None):
        self.m = model
        self.external = external  # callable t -> (6,) force/moment about G, or None
        self.waves = waves
        self.full_amp = waves.amp.copy()
        self.dc = diffraction_coefficients  # (N, 6) complex or None
        self.ramp_s = ramp_s
        n_rad = model.radiation.n_states if model.radiation is not None else 0
        self.n_rad = n_rad
        self.weight = np.array([0.0, 0.0, -model.mass.mass_kg * model.g_m_s2, 0.0, 0.0, 0.0])
        self.mass_fixed = np.array(model.added_mass_inf, dtype=float)
        self.mass_fixed[:3, :3] += model.mass.mass_kg * np.eye(3)
        # wall time per force term (s), for the performance report
        self.timings = {"froude_krylov": 0.0, "diffraction": 0.0, "radiation": 0.0, "water_on_deck": 0.0,
                        "equations": 0.0}

    def ramp(self, t):
        if self.ramp_s <= 0 or t >= self.ramp_s:
            return 1.0
        return 0.5 * (1.0 - math.cos(math.pi * t / self.ramp_s))

    def outside_level(self, t):
        return lambda pts: self.waves.elevation(pts[:, 0], pts[:, 1], t)

    def derivative(self, t, y):
        m = self.m
        eta, nu = y[:6], y[6:12]
        zr = y[12 : 12 + self.n_rad]
        wells = m.wells
        nv = m.n_volumes
        rot = rotation_matrix(eta[3], eta[4], eta[5])
        pos = eta[:3]
        r = self.ramp(t)
        self.waves.amp = self.full_amp * r
        clock = time.perf_counter
        t0 = clock()
        f = m.hull.loads(pos, rot, t, self.waves) + self.weight
        t1 = clock()
        if self.dc is not None:
            f += r * np.real(self.dc.T @ np.exp(-1j * self.waves.omega_e * t))
        t2 = clock()
        dz = np.zeros(0)
        if m.radiation is not None:
            f += m.radiation.memory_force(zr)
            dz = m.radiation.state_derivative(zr, nu)
        t3 = clock()
        dvols = np.zeros(nv)
        m_deck = None
        for w, deck in enumerate(wells):  # inflow at the level clipped by the spill level, then Buchner's loads
            vol = max(y[len(y) - nv + w], 0.0)
            dvols[w], fd, md = deck.rate_and_loads(vol, pos, rot, nu, self.outside_level(t))
            f += fd
            m_deck = md if m_deck is None else m_deck + md
        t4 = clock()
        if self.external is not None:
            f += self.external(t)
        # viscous roll damping, course keeping
        f[3] -= m.roll_damping_linear_n_m_s * nu[3] + m.roll_damping_quadratic_n_m_s2 * abs(nu[3]) * nu[3]
        f[5] -= m._k_yaw * eta[5] + m._c_yaw * nu[5]
        d = eta[:2] - m.rest_position_m[:2]
        f[:2] -= m._k_track * d + m._c_track * nu[:2]
        mass = self.mass_fixed.copy()  # M_rb translational block + A_inf; the rotated inertia added here
        mass[3:, 3:] += rot @ m.mass.inertia_kg_m2 @ rot.T
        if m_deck is not None:  # the deck water's vertical inertia (Buchner's rho a_v h, implicit)
            mass += m_deck
        acc = np.linalg.solve(mass, f)
        out = np.empty_like(y)
        out[:6] = nu
        out[6:12] = acc
        out[12 : 12 + self.n_rad] = dz
        out[len(y) - nv:] = dvols
        tm = self.timings
        tm["froude_krylov"] += t1 - t0
        tm["diffraction"] += t2 - t1
        tm["radiation"] += t3 - t2
        tm["water_on_deck"] += t4 - t3
        tm["equations"] += clock() - t4
        return out, acc


def diffraction_coefficients(hydrodb, realisation, amplitude=None):
    """Complex force coefficients c_i (N, 6) with F_D(t) = Re sum_i c_i e^{-i w_e,i t}."""
    if hydrodb is None:
        return None
    a = realisation.amplitude_m if amplitude is None else amplitude
    heading = float(np.mean(realisation.direction_rad))
    x = hydrodb.diffraction_at(realisation.omega_rad_s, heading)  # (N, 6)
    return x * (a * np.exp(-1j * realisation.phase_rad))[:, None]


def simulate(model: SeakeepingModel, realisation=None, *, duration_s: float, dt_s: float, ramp_s: float = 20.0,
             output_every: int = 1, initial_offset=None, stop_at_capsize: bool = True,
             external_load=None, initial_deck_water_m3: float = 0.0, progress=None,
             compiled: bool | None = None) -> SimulationResult:
    """Run one realisation (``realisation`` None for calm water).

    ``initial_offset`` (6,) is added to the rest position (e.g. a heel for a
    decay test); ``external_load(t) -> (6,)`` an applied force and moment about
    G in seakeeping axes (N, N m), e.g. a wind heeling moment;
    ``initial_deck_water_m3`` water on deck at the start; ``progress(t_s,
    duration_s)`` is called about every 1 % of the steps (for a progress
    bar; not at the end). Returns histories sampled every ``output_every`` steps.

    ``compiled``: None (default) runs long-crested and calm seas without an
    external load in the compiled loop (:mod:`solvers.seakeeping.stepper`,
    equal to the Python loop to round-off) and everything else in Python;
    False forces the Python loop (the reference), True refuses a run the
    compiled loop cannot do. The compiled run's ``timings_s`` has only
    ``"compiled"`` (the split across force terms is measured by
    ``benchmarks/seakeeping.py``).
    """
    dur = require_positive_finite("duration_s", duration_s)
    dt = require_positive_finite("dt_s", dt_s)
    n_steps = int(math.ceil(dur / dt))
    if model.radiation is not None and model.radiation.fastest_pole_rad_s * dt > RK4_MAX_LAMBDA_DT:
        lam = model.radiation.fastest_pole_rad_s
        raise InputError("dt_s", f"{dt:g} s is too long for the radiation state space (its fastest pole, "
                                 f"{lam:.3g} rad/s, needs dt_s <= {RK4_MAX_LAMBDA_DT / lam:.3g} s for RK4)")
    if n_steps > MAX_STEPS:
        raise LimitError("duration_s", f"{n_steps} steps exceed the limit of {MAX_STEPS} (raise dt_s or shorten)")
    if output_every < 1:
        raise InputError("output_every", "must be >= 1")
    waves = WaveField(realisation, speed_m_s=model.speed_m_s)
    dc = diffraction_coefficients(model.hydrodb, realisation) if realisation is not None else None
    dyn = _Dynamics(model, waves, dc, ramp_s, external_load)
    n_rad = dyn.n_rad
    nv = model.n_volumes
    y = np.zeros(12 + n_rad + nv)
    y[:3] = model.rest_position_m
    if initial_offset is not None:
        y[:6] += np.asarray(initial_offset, dtype=float)
    if initial_deck_water_m3:
        if model.deck is None:
            raise InputError("initial_deck_water_m3", "the model has no deck (no bulwark to hold water)")
        y[12 + n_rad] = float(initial_deck_water_m3)  # into the first well
    n_out = n_steps // output_every + 1
    t_out = np.empty(n_out)
    mot = np.empty((n_out, 6))
    zeta = np.empty(n_out)
    vol = np.empty(n_out)
    rel = np.full((n_out, 2), np.nan)
    wvol = np.zeros((n_out, nv))
    fail_t = cap_t = None
    g_rest = model.rest_position_m

    def record(k, t, y):
        waves.amp = dyn.full_amp * dyn.ramp(t)  # the recorded sea is the ramped one the ship feels
        t_out[k] = t
        mot[k] = y[:6]
        mot[k, :3] -= g_rest
        zeta[k] = waves.elevation(np.array([g_rest[0]]), np.array([0.0]), t)[0] if realisation is not None else 0.0
        vol[k] = (y[-1] if nv == 1 else float(np.sum(y[-nv:]))) if model.deck is not None else 0.0
        wvol[k] = y[-nv:]
        if model.deck_side_points_body_m is not None:
            rot = rotation_matrix(y[3], y[4], y[5])
            pts = model.deck_side_points_body_m @ rot.T + y[:3]
            sea = waves.elevation(pts[:, 0], pts[:, 1], t) if realisation is not None else np.zeros(2)
            rel[k] = pts[:, 2] - sea

    progress_every = max(1, n_steps // 100)
    can_compile = waves.long_crested and external_load is None
    if compiled and not can_compile:
        raise InputError("compiled", "the compiled loop needs a long-crested (or calm) sea and no external load")
    if can_compile and compiled is not False:
        return _simulate_compiled(model, dyn, waves, dc, y, n_steps, dt, dur, output_every, stop_at_capsize,
                                  realisation is not None, progress, progress_every,
                                  (t_out, mot, zeta, vol, rel, wvol))

    record(0, 0.0, y)
    k_out = 1
    t = 0.0
    failure_roll = model.stability_failure_roll_rad
    for step in range(1, n_steps + 1):
        k1, _ = dyn.derivative(t, y)
        k2, _ = dyn.derivative(t + dt / 2, y + dt / 2 * k1)
        k3, _ = dyn.derivative(t + dt / 2, y + dt / 2 * k2)
        k4, _ = dyn.derivative(t + dt, y + dt * k3)
        y = y + dt / 6 * (k1 + 2 * k2 + 2 * k3 + k4)
        t = step * dt
        for w, deck in enumerate(model.wells):
            y[len(y) - nv + w] = _spill(deck, y, len(y) - nv + w)
        if not np.all(np.isfinite(y)):
            raise FloatingPointError(f"the motion diverged at t = {t:.3f} s (dt_s too large?)")
        roll = abs(y[3])
        if fail_t is None and roll > failure_roll:
            fail_t = t
        if cap_t is None and roll > CAPSIZE_ROLL_RAD:
            cap_t = t
        if step % output_every == 0 and k_out < n_out:
            record(k_out, t, y)
            k_out += 1
        if progress is not None and step % progress_every == 0:
            progress(t, dur)
        if cap_t is not None and stop_at_capsize:
            if step % output_every != 0 and k_out < n_out:
                record(k_out, t, y)
                k_out += 1
            break
    return SimulationResult(t_out[:k_out], mot[:k_out], zeta[:k_out], vol[:k_out], rel[:k_out], fail_t, cap_t, dt,
                            step, dict(dyn.timings), wvol[:k_out] if nv > 1 else None)


def _simulate_compiled(model, dyn, waves, dc, y, n_steps, dt, dur, output_every, stop_at_capsize, has_sea, progress,
                       progress_every, outputs) -> SimulationResult:
    """The loop of :func:`simulate` in :func:`solvers.seakeeping.stepper.run_steps`, in chunks
    of ``progress_every`` steps when there is a progress callback (one call otherwise)."""
    t_out, mot, zeta, vol, rel, wvol = outputs
    sea = stepper.sea_arrays(waves, dc, dyn.ramp_s)
    ship = stepper.ship_arrays(model, dyn.mass_fixed, float(dyn.weight[2]))
    work = stepper.work_arrays(model, waves)
    y = np.ascontiguousarray(y, dtype=float)
    stepper._record(0, 0.0, y, sea, ship, has_sea, t_out, mot, zeta, vol, rel, 0, np.zeros((0, sea.taylor.shape[1])),
                    wvol)
    k_out, fail_t, cap_t = 1, math.nan, math.nan
    chunk = progress_every if progress is not None else n_steps
    first = 1
    step = 0
    t0 = time.perf_counter()
    while first <= n_steps:
        last = min(n_steps, first + chunk - 1)
        status, step, k_out, fail_t, cap_t = stepper.run_steps(
            y, first, last, dt, output_every, stop_at_capsize, has_sea, sea, ship, work, k_out, fail_t,
            cap_t, t_out, mot, zeta, vol, rel, wvol)
        if status == stepper.STATUS_DIVERGED:
            raise FloatingPointError(f"the motion diverged at t = {step * dt:.3f} s (dt_s too large?)")
        if progress is not None and step % progress_every == 0:
            progress(step * dt, dur)
        if status == stepper.STATUS_CAPSIZED:
            break
        first = last + 1
    timings = {"compiled": time.perf_counter() - t0}
    fail = None if math.isnan(fail_t) else float(fail_t)
    cap = None if math.isnan(cap_t) else float(cap_t)
    return SimulationResult(t_out[:k_out], mot[:k_out], zeta[:k_out], vol[:k_out], rel[:k_out], fail, cap, dt,
                            int(step), timings, wvol[:k_out] if wvol.shape[1] > 1 else None)


def _spill(deck: DeckModel, y, index: int = -1) -> float:
    """Volume kept in a well (its volume ``y[index]``): never negative, never above the spill level."""
    vol = max(float(y[index]), 0.0)
    if vol == 0.0:
        return 0.0
    rot = rotation_matrix(y[3], y[4], y[5])
    centers, areas = deck.deck_state(y[:3], rot)
    a = np.abs(areas[:, 2])
    spill = deck.spill_level(y[:3], rot)
    cap = float(np.sum(a * np.maximum(spill - centers[:, 2], 0.0)))
    return min(vol, cap)

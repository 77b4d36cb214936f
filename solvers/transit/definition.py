"""The transit definition: a ship, a route of legs, a tide, a departure window, a criterion.

JSON format in docs/transits.md; :func:`load_transit` reads a file, a dict
or a JSON string and refuses every bad input with
:class:`~solvers.errors.InputError` naming the field (dotted path, e.g.
``route[2].length_m``). SI units throughout (m, s, m/s, rad inside; degrees
only where a name says ``_deg``); times are ISO 8601 strings with a UTC
offset (``2027-03-01T06:00:00Z``), held as seconds since the Unix epoch.

What needs the tide (a leg too shallow even at the highest tide of the
window, a tide series that does not cover the window plus the transit) is
checked here too, from the legs' transit times (length / speed) and lags.
"""
from __future__ import annotations

import json
import math
from dataclasses import dataclass, field
from datetime import UTC, datetime
from pathlib import Path

import numpy as np

from ..constants import RHO_SEA_WATER_KG_M3
from ..errors import InputError, require_finite, require_positive_finite
from ..hull.vessel import load_vessel
from ..jsonfile import read_json_object
from ..squat.canal import RectangularCanal, make_canal
from .tide import HarmonicTide, TideSeries

MAX_LEGS = 200
MAX_DEPARTURES = 20_000
MAX_TIDE_SAMPLES = 200_000
MAX_CONSTITUENTS = 60
MAX_DEFINITION_BYTES = 20_000_000
#: Physical bounds (beyond them the numbers only overflow): a leg's length (m), its time (s),
#: a tide level's magnitude above or below chart datum (m; the largest tidal ranges are ~16 m),
#: a wave period (s), GM (m).
MAX_LEG_LENGTH_M = 1_000_000.0
MAX_LEG_DURATION_S = 86_400.0
MAX_TIDE_LEVEL_M = 100.0
MIN_TP_S, MAX_TP_S = 0.5, 60.0
#: Constituent periods accepted (h): the shallow-water M8 is 3.1 h, the solar annual Sa 8766 h.
MIN_PERIOD_H, MAX_PERIOD_H = 1.0, 100_000.0
MAX_GM_M = 100.0
SQUAT_METHODS = ("double_body", "free_surface")
SQUAT_MESHES = ("coarse", "medium", "fine")

TOP_KEYS = {"name", "description", "vessel", "draught_fore_m", "draught_aft_m", "gm_m", "water_density_kg_m3",
            "squat", "hydrodynamics", "tide", "route", "departures", "criterion", "max_draught"}
LEG_KEYS = {"name", "length_m", "canal", "offset_m", "speed_m_s", "allowance_m", "tide_lag_s", "waves"}
WAVE_KEYS = {"hs_m", "tp_s", "heading_deg", "gamma", "spreading_s"}
SQUAT_KEYS = {"method", "mesh", "tide_step_m", "free_surface"}
HYDRO_KEYS = {"panels", "omega_min_rad_s", "omega_max_rad_s", "n_omega", "depth_ratios", "roll_damping_ratio",
              "roll_radius_m", "pitch_radius_m", "heading_step_deg"}
#: Depth-to-draught ratios h/T the wave response is solved at (shared by all legs; inf = deep water).
DEFAULT_DEPTH_RATIOS = (1.05, 1.1, 1.2, 1.35, 1.5, 2.0, 3.0, math.inf)


@dataclass(frozen=True)
class Waves:
    """A short-crested JONSWAP sea on a leg; ``heading_rad`` the mean direction the
    waves travel relative to the ship's course (0 following, pi/2 travelling to
    port, i.e. from starboard, pi head seas); ``spreading_s`` cos-2s (half-angle
    form, :class:`solvers.waves.CosineSpreading`) or None for long-crested."""

    hs_m: float
    tp_s: float
    heading_rad: float
    gamma: float = 3.3
    spreading_s: float | None = None


@dataclass(frozen=True)
class Leg:
    """One leg of the route: uniform section (depths to chart datum), straight track."""

    name: str
    length_m: float
    canal: dict  # as make_canal takes it, depths below chart datum
    offset_m: float
    speed_m_s: float
    allowance_m: float
    tide_lag_s: float
    waves: Waves | None
    charted_depth_m: float  # the shallowest bed under the hull on the track, below chart datum

    @property
    def duration_s(self) -> float:
        return self.length_m / self.speed_m_s


@dataclass(frozen=True)
class SquatOptions:
    method: str = "double_body"
    mesh: str = "coarse"
    tide_step_m: float = 0.5  # the tide-level lattice the squat is solved on (m)
    free_surface: dict | None = None


@dataclass(frozen=True)
class HydroOptions:
    panels: int = 400
    omega_min_rad_s: float = 0.1
    omega_max_rad_s: float = 1.5
    n_omega: int = 15
    depth_ratios: tuple = DEFAULT_DEPTH_RATIOS
    roll_damping_ratio: float = 0.05  # linear viscous roll damping, fraction of critical
    roll_radius_m: float | None = None  # default 0.40 B
    pitch_radius_m: float | None = None  # default 0.25 Lpp
    heading_step_deg: float = 15.0


@dataclass
class Transit:
    name: str
    vessel: object  # what load_vessel takes
    draught_fore_m: float
    draught_aft_m: float
    gm_m: float | None
    rho_kg_m3: float
    squat: SquatOptions
    hydro: HydroOptions
    tide: TideSeries | HarmonicTide
    legs: list[Leg]
    start_s: float
    end_s: float
    step_s: float
    max_p_touch: float
    min_net_ukc_m: float
    max_draught_departure_s: float | None = None
    source: dict = field(default_factory=dict)

    @property
    def draught_mean_m(self) -> float:
        return 0.5 * (self.draught_fore_m + self.draught_aft_m)

    @property
    def departures_s(self) -> np.ndarray:
        n = int(math.floor((self.end_s - self.start_s) / self.step_s + 1e-9)) + 1
        return self.start_s + self.step_s * np.arange(n)

    @property
    def leg_entry_s(self) -> np.ndarray:
        """Time from departure to entering each leg (s)."""
        d = np.array([leg.duration_s for leg in self.legs])
        return np.concatenate([[0.0], np.cumsum(d)[:-1]])

    @property
    def transit_time_s(self) -> float:
        return float(sum(leg.duration_s for leg in self.legs))

    def tide_interval_s(self, i: int) -> tuple[float, float]:
        """Route-tide times spanned by leg i over the whole window (s)."""
        leg = self.legs[i]
        t_in = self.leg_entry_s[i]
        return (self.start_s + t_in - leg.tide_lag_s, self.end_s + t_in + leg.duration_s - leg.tide_lag_s)

    def tide_range_m(self, i: int) -> tuple[float, float]:
        """(lowest, highest) tide level leg i sees over the window (m above chart datum)."""
        return self.tide.range_m(*self.tide_interval_s(i))


def parse_utc(field_name: str, text) -> float:
    """Seconds since the Unix epoch of an ISO 8601 time with a UTC offset."""
    if not isinstance(text, str):
        raise InputError(field_name, f"must be an ISO 8601 time string with a UTC offset, got {text!r}")
    try:
        dt = datetime.fromisoformat(text.strip().replace("Z", "+00:00").replace("z", "+00:00"))
    except ValueError:
        raise InputError(field_name, f"not an ISO 8601 time: {text!r}") from None
    if dt.tzinfo is None:
        raise InputError(field_name, f"needs a UTC offset ('Z' or '+00:00'): {text!r}")
    return dt.timestamp()


def format_utc(t_s: float) -> str:
    return datetime.fromtimestamp(round(float(t_s), 3), tz=UTC).strftime("%Y-%m-%dT%H:%M:%SZ")


def _obj(d, name: str, keys: set) -> dict:
    if not isinstance(d, dict):
        raise InputError(name, "must be an object")
    extra = set(d) - keys
    if extra:
        raise InputError(f"{name}.{sorted(extra)[0]}" if name else sorted(extra)[0],
                         f"unknown key; allowed: {', '.join(sorted(keys))}")
    return d


def _req(d: dict, key: str, prefix: str):
    if key not in d:
        raise InputError(prefix + key, "is required")
    return d[key]


def _nonneg(name: str, value) -> float:
    x = require_finite(name, value)
    if x < 0:
        raise InputError(name, f"must be >= 0, got {x:g}")
    return x


def _level(name: str, value) -> float:
    x = require_finite(name, value)
    if abs(x) > MAX_TIDE_LEVEL_M:
        raise InputError(name, f"must lie within {MAX_TIDE_LEVEL_M:g} m of chart datum, got {x:g}")
    return x


def _int_in(name: str, value, lo: int, hi: int) -> int:
    if isinstance(value, bool) or not isinstance(value, (int, float)) or value != int(value):
        raise InputError(name, f"must be an integer, got {value!r}")
    if not lo <= int(value) <= hi:
        raise InputError(name, f"must lie in [{lo}, {hi}], got {int(value)}")
    return int(value)


def _waves(d, p: str) -> Waves | None:
    if d is None:
        return None
    _obj(d, p, WAVE_KEYS)
    hs = require_positive_finite(p + ".hs_m", _req(d, "hs_m", p + "."))
    tp = require_positive_finite(p + ".tp_s", _req(d, "tp_s", p + "."))
    if not MIN_TP_S <= tp <= MAX_TP_S:
        raise InputError(p + ".tp_s", f"must lie in [{MIN_TP_S:g}, {MAX_TP_S:g}] s, got {tp:g}")
    heading = math.radians(require_finite(p + ".heading_deg", _req(d, "heading_deg", p + ".")))
    gamma = require_positive_finite(p + ".gamma", d.get("gamma", 3.3))
    if not 1.0 <= gamma <= 20.0:
        raise InputError(p + ".gamma", f"must lie in [1, 20], got {gamma:g}")
    s = d.get("spreading_s")
    if s is not None:
        s = require_positive_finite(p + ".spreading_s", s)
        if s > 500:
            raise InputError(p + ".spreading_s", "must be <= 500 (omit it for a long-crested sea)")
    steep = 2 * math.pi * hs / (9.81 * tp * tp)
    if steep > 1.0 / 15.0:
        raise InputError(p + ".hs_m", f"Hs {hs:g} m at Tp {tp:g} s is steeper than breaking (2 pi Hs/(g Tp^2) = "
                                      f"{steep:.3f} > 1/15)")
    return Waves(hs, tp, heading, gamma, s)


def _bed_depth(canal, offset_m: float, beam_m: float, p: str) -> float:
    """Shallowest bed under the hull at the offset (m below chart datum); the hull must fit."""
    if isinstance(canal, RectangularCanal):
        if abs(offset_m) + 0.5 * beam_m >= 0.5 * canal.width_m:
            raise InputError(p + ".offset_m", f"offset {offset_m:g} m puts the hull side into the canal wall")
        return canal.depth_m
    pts = canal.points_y_z_m
    ys = np.linspace(offset_m - 0.5 * beam_m, offset_m + 0.5 * beam_m, 41)
    if ys[0] <= pts[0, 0] or ys[-1] >= pts[-1, 0]:
        raise InputError(p + ".offset_m", f"offset {offset_m:g} m puts the hull outside the section")
    return float(np.min(canal.depth_at(ys)))


def _tide(d) -> TideSeries | HarmonicTide:
    if not isinstance(d, dict) or len(d) != 1 or next(iter(d)) not in ("series", "harmonic"):
        raise InputError("tide", "must be {\"series\": {...}} or {\"harmonic\": {...}}")
    if "series" in d:
        s = _obj(d["series"], "tide.series", {"times_utc", "levels_m"})
        times, levels = _req(s, "times_utc", "tide.series."), _req(s, "levels_m", "tide.series.")
        if not isinstance(times, list) or not isinstance(levels, list):
            raise InputError("tide.series", "times_utc and levels_m must be lists")
        if len(times) > MAX_TIDE_SAMPLES:
            raise InputError("tide.series.times_utc", f"at most {MAX_TIDE_SAMPLES} samples")
        if len(times) != len(levels):
            raise InputError("tide.series.levels_m", f"{len(levels)} levels for {len(times)} times")
        t = [parse_utc(f"tide.series.times_utc[{i}]", x) for i, x in enumerate(times)]
        z = [_level(f"tide.series.levels_m[{i}]", x) for i, x in enumerate(levels)]
        return TideSeries(t, z)
    h = _obj(d["harmonic"], "tide.harmonic", {"mean_level_m", "epoch_utc", "constituents"})
    mean = _level("tide.harmonic.mean_level_m", _req(h, "mean_level_m", "tide.harmonic."))
    epoch = parse_utc("tide.harmonic.epoch_utc", _req(h, "epoch_utc", "tide.harmonic."))
    cons = _req(h, "constituents", "tide.harmonic.")
    if not isinstance(cons, list) or not cons:
        raise InputError("tide.harmonic.constituents", "must be a non-empty list")
    if len(cons) > MAX_CONSTITUENTS:
        raise InputError("tide.harmonic.constituents", f"at most {MAX_CONSTITUENTS}")
    amps, omegas, phases = [], [], []
    for i, c in enumerate(cons):
        p = f"tide.harmonic.constituents[{i}]"
        _obj(c, p, {"name", "amplitude_m", "period_h", "speed_deg_h", "phase_deg"})
        amps.append(_level(p + ".amplitude_m", _nonneg(p + ".amplitude_m", _req(c, "amplitude_m", p + "."))))
        if ("period_h" in c) == ("speed_deg_h" in c):
            raise InputError(p, "give period_h or speed_deg_h (one of them)")
        if "period_h" in c:
            key, period_h = "period_h", require_positive_finite(p + ".period_h", c["period_h"])
        else:
            key, period_h = "speed_deg_h", 360.0 / require_positive_finite(p + ".speed_deg_h", c["speed_deg_h"])
        if not MIN_PERIOD_H <= period_h <= MAX_PERIOD_H:
            raise InputError(f"{p}.{key}",
                             f"the period {period_h:g} h is not in [{MIN_PERIOD_H:g}, {MAX_PERIOD_H:g}] h")
        omegas.append(2 * math.pi / (3600.0 * period_h))
        phases.append(math.radians(require_finite(p + ".phase_deg", c.get("phase_deg", 0.0))))
    if abs(mean) + sum(amps) > MAX_TIDE_LEVEL_M:
        raise InputError("tide.harmonic.constituents", f"the tide reaches {abs(mean) + sum(amps):g} m from chart "
                                                       f"datum, more than {MAX_TIDE_LEVEL_M:g} m")
    return HarmonicTide(mean, epoch, amps, omegas, phases)


def _read(source) -> dict:
    if isinstance(source, dict):
        return source
    if isinstance(source, (str, Path)) and not str(source).lstrip().startswith("{"):
        return read_json_object(Path(source), "transit", MAX_DEFINITION_BYTES, "transit")
    try:
        d = json.loads(source)
    except (TypeError, json.JSONDecodeError) as exc:
        raise InputError("transit", f"not valid JSON ({exc})") from None
    if not isinstance(d, dict):
        raise InputError("transit", "a transit definition is a JSON object")
    return d


def load_transit(source) -> Transit:
    """A :class:`Transit` from a file path, a JSON string or a dict (docs/transits.md)."""
    d = _obj(_read(source), "", TOP_KEYS)
    vessel_spec = _req(d, "vessel", "")
    if not isinstance(vessel_spec, (str, dict)):
        raise InputError("vessel", "must be a catalogue name, a vessel file path or a vessel definition object")
    v = load_vessel(vessel_spec)
    tf = require_positive_finite("draught_fore_m", _req(d, "draught_fore_m", ""))
    ta = require_positive_finite("draught_aft_m", _req(d, "draught_aft_m", ""))
    for name, t in (("draught_fore_m", tf), ("draught_aft_m", ta)):
        if t >= v.depth_m:
            raise InputError(name, f"{t:g} m is not below the vessel's depth {v.depth_m:g} m")
    gm = d.get("gm_m", v.gm_m)
    if gm is None:
        raise InputError("gm_m", "is required (the vessel definition gives no GM or KG)")
    gm = require_positive_finite("gm_m", gm)
    if gm > MAX_GM_M:
        raise InputError("gm_m", f"must be at most {MAX_GM_M:g} m, got {gm:g}")
    rho = require_positive_finite("water_density_kg_m3", d.get("water_density_kg_m3", RHO_SEA_WATER_KG_M3))
    if not 990.0 <= rho <= 1050.0:
        raise InputError("water_density_kg_m3", f"must lie in [990, 1050] (fresh to salt water), got {rho:g}")

    sq = _obj(d.get("squat", {}), "squat", SQUAT_KEYS)
    method = sq.get("method", "double_body")
    if method not in SQUAT_METHODS:
        raise InputError("squat.method", f"must be one of {', '.join(SQUAT_METHODS)}, got {method!r}")
    mesh = sq.get("mesh", "coarse")
    if mesh not in SQUAT_MESHES:
        raise InputError("squat.mesh", f"must be one of {', '.join(SQUAT_MESHES)}, got {mesh!r}")
    step = require_positive_finite("squat.tide_step_m", sq.get("tide_step_m", 0.5))
    if not 0.05 <= step <= 5.0:
        raise InputError("squat.tide_step_m", f"must lie in [0.05, 5] m, got {step:g}")
    fs = sq.get("free_surface")
    if fs is not None and method != "free_surface":
        raise InputError("squat.free_surface", "applies to method free_surface only")
    squat = SquatOptions(method, mesh, step, fs)

    hy = _obj(d.get("hydrodynamics", {}), "hydrodynamics", HYDRO_KEYS)
    hd = HydroOptions()
    ratios = hy.get("depth_ratios", list(hd.depth_ratios))
    if not isinstance(ratios, list) or len(ratios) < 2 or len(ratios) > 20:
        raise InputError("hydrodynamics.depth_ratios", "must be a list of 2 to 20 depth-to-draught ratios")
    rs = []
    for i, r in enumerate(ratios):
        x = math.inf if isinstance(r, str) and r.strip().lower() == "inf" else \
            require_positive_finite(f"hydrodynamics.depth_ratios[{i}]", r, allow_inf=True)
        if x <= 1.0:
            raise InputError(f"hydrodynamics.depth_ratios[{i}]", "must exceed 1 (water deeper "
                                                                 f"than the draught), got {x:g}")
        rs.append(x)
    if any(b <= a for a, b in zip(rs, rs[1:], strict=False)):
        raise InputError("hydrodynamics.depth_ratios", "must be strictly increasing")
    wmin = require_positive_finite("hydrodynamics.omega_min_rad_s", hy.get("omega_min_rad_s", hd.omega_min_rad_s))
    wmax = require_positive_finite("hydrodynamics.omega_max_rad_s", hy.get("omega_max_rad_s", hd.omega_max_rad_s))
    if wmax <= wmin:
        raise InputError("hydrodynamics.omega_max_rad_s", "must exceed omega_min_rad_s")
    hstep = require_positive_finite("hydrodynamics.heading_step_deg", hy.get("heading_step_deg", hd.heading_step_deg))
    if hstep > 90 or abs(round(360.0 / hstep) * hstep - 360.0) > 1e-6:
        raise InputError("hydrodynamics.heading_step_deg", "must divide 360 and be at most 90")
    zeta = _nonneg("hydrodynamics.roll_damping_ratio", hy.get("roll_damping_ratio", hd.roll_damping_ratio))
    if zeta > 1.0:
        raise InputError("hydrodynamics.roll_damping_ratio", "must lie in [0, 1] (fraction of critical)")
    hydro = HydroOptions(
        panels=_int_in("hydrodynamics.panels", hy.get("panels", hd.panels), 100, 3000),
        omega_min_rad_s=wmin, omega_max_rad_s=wmax,
        n_omega=_int_in("hydrodynamics.n_omega", hy.get("n_omega", hd.n_omega), 4, 100),
        depth_ratios=tuple(rs), roll_damping_ratio=zeta,
        roll_radius_m=None if hy.get("roll_radius_m") is None else
        require_positive_finite("hydrodynamics.roll_radius_m", hy["roll_radius_m"]),
        pitch_radius_m=None if hy.get("pitch_radius_m") is None else
        require_positive_finite("hydrodynamics.pitch_radius_m", hy["pitch_radius_m"]),
        heading_step_deg=hstep,
    )

    tide = _tide(_req(d, "tide", ""))

    dep = _obj(_req(d, "departures", ""), "departures", {"start_utc", "end_utc", "step_s"})
    start = parse_utc("departures.start_utc", _req(dep, "start_utc", "departures."))
    end = parse_utc("departures.end_utc", _req(dep, "end_utc", "departures."))
    step_s = require_positive_finite("departures.step_s", _req(dep, "step_s", "departures."))
    if end < start:
        raise InputError("departures.end_utc", "must not be before start_utc")
    n_dep = int(math.floor((end - start) / step_s + 1e-9)) + 1
    if n_dep > MAX_DEPARTURES:
        raise InputError("departures.step_s", f"gives {n_dep} departures, more than {MAX_DEPARTURES}")

    crit = _obj(_req(d, "criterion", ""), "criterion", {"max_p_touch", "min_net_ukc_m"})
    pmax = require_positive_finite("criterion.max_p_touch", _req(crit, "max_p_touch", "criterion."))
    if pmax >= 1:
        raise InputError("criterion.max_p_touch", f"must lie in (0, 1), got {pmax:g}")
    min_net = _nonneg("criterion.min_net_ukc_m", crit.get("min_net_ukc_m", 0.0))

    route = _req(d, "route", "")
    if not isinstance(route, list) or not route:
        raise InputError("route", "must be a non-empty list of legs")
    if len(route) > MAX_LEGS:
        raise InputError("route", f"at most {MAX_LEGS} legs")
    legs = []
    for i, ld in enumerate(route):
        p = f"route[{i}]"
        _obj(ld, p, LEG_KEYS)
        name = str(ld.get("name", f"leg {i + 1}"))
        length = require_positive_finite(p + ".length_m", _req(ld, "length_m", p + "."))
        if length > MAX_LEG_LENGTH_M:
            raise InputError(p + ".length_m", f"must be at most {MAX_LEG_LENGTH_M:g} m, got {length:g}")
        canal_spec = _req(ld, "canal", p + ".")
        try:
            canal = make_canal(canal_spec)
        except InputError as exc:
            raise InputError(p + "." + exc.field, exc.rule) from None
        if not math.isfinite(canal.depth_m):
            raise InputError(p + ".canal.depth_m", "must be finite (the tide acts on a charted depth)")
        offset = require_finite(p + ".offset_m", ld.get("offset_m", 0.0))
        speed = require_positive_finite(p + ".speed_m_s", _req(ld, "speed_m_s", p + "."))
        if speed > 50.0:  # solvers.squat.speeds.MAX_SPEED_M_S
            raise InputError(p + ".speed_m_s", f"must be at most 50 m/s, got {speed:g}")
        if length / speed > MAX_LEG_DURATION_S:
            raise InputError(p + ".speed_m_s", f"the leg takes {length / speed:g} s at {speed:g} m/s, more than "
                                               f"{MAX_LEG_DURATION_S:g} s")
        allowance = _nonneg(p + ".allowance_m", ld.get("allowance_m", 0.0))
        lag = require_finite(p + ".tide_lag_s", ld.get("tide_lag_s", 0.0))
        if abs(lag) > 86_400:
            raise InputError(p + ".tide_lag_s", "must lie within one day")
        waves = _waves(ld.get("waves"), p + ".waves")
        bed = _bed_depth(canal, offset, v.beam_m, p)
        legs.append(Leg(name, length, canal.to_dict(), offset, speed, allowance, lag, waves, bed))

    md = d.get("max_draught")
    md_s = None
    if md is not None:
        _obj(md, "max_draught", {"departure_utc"})
        md_s = parse_utc("max_draught.departure_utc", _req(md, "departure_utc", "max_draught."))
        if not start <= md_s <= end:
            raise InputError("max_draught.departure_utc", "must lie in the departure window")

    tr = Transit(name=str(d.get("name", "transit")), vessel=vessel_spec, draught_fore_m=tf, draught_aft_m=ta, gm_m=gm,
                 rho_kg_m3=rho, squat=squat, hydro=hydro, tide=tide, legs=legs, start_s=start, end_s=end,
                 step_s=step_s, max_p_touch=pmax, min_net_ukc_m=min_net, max_draught_departure_s=md_s, source=d)

    # what needs the tide: coverage first, then the legs' depths at the highest tide
    c0, c1 = tide.covers_s
    for i, leg in enumerate(legs):
        a, b = tr.tide_interval_s(i)
        if a < c0 - 1e-6 or b > c1 + 1e-6:
            raise InputError("tide.series.times_utc",
                             f"covers {format_utc(c0)}..{format_utc(c1)}, but leg {i} ({leg.name}) needs the tide over "
                             f"{format_utc(a)}..{format_utc(b)} (the window plus the transit time and the leg's lag)")
    tmax = max(tf, ta)
    for i, leg in enumerate(legs):
        hi = tr.tide_range_m(i)[1]
        if leg.charted_depth_m + hi <= tmax:
            fld = f"route[{i}].canal." + ("depth_m" if "depth_m" in leg.canal else "points_y_z_m")
            raise InputError(fld, f"the bed under the hull is {leg.charted_depth_m:g} m below chart datum: even at the "
                                  f"highest tide of the window ({hi:.3f} m) the water "
                                  f"({leg.charted_depth_m + hi:.3f} m) "
                                  f"is not deeper than the draught {tmax:g} m")
    return tr

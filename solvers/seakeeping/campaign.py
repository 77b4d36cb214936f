"""Seakeeping campaigns: a grid of (loading, sea state, heading) cells, each
simulated over several independent realisations (docs/campaigns.md).

A campaign definition is a JSON object (every number with its unit in its
key)::

    {"name": "paper table 1", "vessel": "fishing-24", "speed_kn": 6,
     "loadings_kg_m": [2.24], "sea_states": [{"hs_m": 5, "tz_s": 7},
                                             {"tz_s": 6, "hs_m_range": [2, 4, 1]}],
     "headings_deg": [0, 30, 60, 90, 120, 150, 180],
     "realisations_per_cell": 1, "duration_s": 1000, "seed": 20061,
     "options": {"dt_s": 0.125, "hull_panels": 1200, "wetted_panels": 500, "hydrodynamics": true},
     "criteria": {"roll_limit_deg": 40, "vm_limit_m3": 20, "zr_limit_m": 2.0,
                  "capsize_probability_limit": 0.01, "exposure_s": 10800, "risk": 0.01}}

Instead of ``loadings_kg_m`` and ``sea_states`` a campaign may list
``tables``: ``[{"name": ..., "loadings_kg_m": [...], "sea_states": [...]}]``,
each the cartesian product of its loadings and sea states (the paper's three
tables share neither), with the headings common to all.

Cells are numbered in this fixed order: table by table (a campaign without
``tables`` is one table), loading by loading as listed, sea state by sea
state as listed (an Hs range ascending), heading by heading as listed. The
seed of realisation r of cell c is drawn from
``numpy.random.SeedSequence(entropy=seed, spawn_key=(c, r))``, so a rerun
reproduces every record bit for bit and any one realisation can be run
again alone (a crashed worker's task). Changing the grid renumbers the
cells, and so changes their seeds.

Work is bounded: ``total_simulated_s`` = cells x realisations x duration
must not exceed :data:`MAX_SIMULATED_S` (a :class:`~solvers.errors.LimitError`
naming the figure and the limit).
"""
from __future__ import annotations

import json
import math
import time
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from ..errors import InputError, LimitError
from ..hull.vessel import load_vessel
from ..jsonfile import read_json_object
from ..stats.campaign import json_safe
from ..stats.extremes import HOURS_3_S
from ..validate import known_keys, non_empty_list, number
from . import build_model
from .model import check_documented_range, check_floats_upright
from .roll_damping import parse_roll_damping
from .run import MAX_DURATION_S, check_sea_state, model_deck_capacity_m3, run_realisation
from .simulation import DEFAULT_DT_S, MAX_STEPS
from .statistics import record_statistics
from .version import engine_version

KNOT_M_S = 1852.0 / 3600.0

MAX_SIMULATED_S = 720_000.0
"""Budget of one campaign: total simulated time (cells x realisations x
duration) [s]. The paper's 63 cells x 10 realisations x 1000 s = 630 000 s
fit with 14 % to spare (the engine's speed, so the wall time: docs/performance.md)."""
MAX_CELLS = 2000
MAX_REALISATIONS_PER_CELL = 1000
MAX_HS_RANGE_VALUES = 100
MAX_DEFINITION_BYTES = 1_000_000
RAMP_S = 20.0  # wave ramp-in of run_realisation (discarded by the statistics)

TOP_KEYS = {"name", "description", "vessel", "speed_kn", "loadings_kg_m", "sea_states", "tables", "headings_deg",
            "realisations_per_cell", "duration_s", "seed", "options", "criteria"}
TABLE_KEYS = {"name", "loadings_kg_m", "sea_states"}
#: Longest campaign or table name, and description, characters.
MAX_NAME_CHARS = 200
MAX_DESCRIPTION_CHARS = 2000
#: Largest seed: 64 bits (SeedSequence takes any integer; a bound keeps it storable and quick).
MAX_SEED = 2**64 - 1
OPTION_DEFAULTS = {"dt_s": DEFAULT_DT_S, "hull_panels": 1200, "wetted_panels": 500, "hydrodynamics": True,
                   "n_wave_components": 200, "roll_damping": "vessel"}
ROLL_DAMPING_OPTIONS = ("vessel", "ikeda", "critical_fraction")
"""options.roll_damping: ``vessel`` (the vessel file's ``roll_damping``, by
default Ikeda's method), ``ikeda`` (Ikeda's method, with the vessel file's
bilge keels) or ``critical_fraction`` (5 % of critical, the engine's former
default, for comparison); solvers.seakeeping.roll_damping."""
CRITERIA_KEYS = {"roll_limit_deg", "vm_limit_m3", "zr_limit_m", "capsize_probability_limit",
                 "stability_failure_probability_limit", "exposure_s", "risk", "confidence", "zr_reading"}
ZR_READINGS = ("relative", "apparent")
"""criteria.zr_reading: which Z_re the Z_r limit judges: ``relative`` (the
deck edge at side midship relative to the wave) or ``apparent`` (the height
of water above the deck edge while the deck is wet); solvers.seakeeping.statistics."""
LIMIT_KEYS = ("zr_limit_m", "roll_limit_deg", "vm_limit_m3", "capsize_probability_limit",
              "stability_failure_probability_limit")
MAX_HULL_PANELS = 20_000
MAX_WETTED_PANELS = 5_000
MIN_WAVE_COMPONENTS, MAX_WAVE_COMPONENTS = 16, 10_000  # random frequencies in the bands (solvers.waves.realisation)


@dataclass(frozen=True)
class Cell:
    """One grid point: ``index`` in the campaign's fixed order, KG ``kg_m``
    (m above keel), significant height ``hs_m`` (m), zero-crossing period
    ``tz_s`` (s), wave heading ``heading_deg`` (deg; 0 following, 90 beam
    from starboard, 180 head seas) and the ``table`` it belongs to."""

    index: int
    kg_m: float
    hs_m: float
    tz_s: float
    heading_deg: float
    table: str = ""

    def to_dict(self) -> dict:
        return {"index": self.index, "table": self.table, "kg_m": self.kg_m, "hs_m": self.hs_m, "tz_s": self.tz_s,
                "heading_deg": self.heading_deg}


@dataclass(frozen=True)
class Campaign:
    """A validated campaign (build with :func:`load_campaign`)."""

    name: str
    vessel: object  # catalogue name, file path (str) or definition dict
    speed_kn: float
    tables: tuple  # ({"name", "loadings_kg_m", "sea_states": [{"hs_m", "tz_s"}]}, ...)
    headings_deg: tuple
    realisations_per_cell: int
    duration_s: float
    seed: int
    options: dict
    criteria: dict
    description: str = ""
    cells: tuple = field(default=())

    @property
    def speed_m_s(self) -> float:
        return self.speed_kn * KNOT_M_S

    @property
    def n_realisations(self) -> int:
        """Total realisations (tasks) of the campaign."""
        return len(self.cells) * self.realisations_per_cell

    @property
    def total_simulated_s(self) -> float:
        """cells x realisations per cell x duration [s]."""
        return len(self.cells) * self.realisations_per_cell * self.duration_s

    def cell(self, index: int) -> Cell:
        if not isinstance(index, (int, np.integer)) or isinstance(index, bool) or not 0 <= index < len(self.cells):
            raise InputError("cell_index", f"must be an integer in [0, {len(self.cells) - 1}]")
        return self.cells[int(index)]

    def seed_for(self, cell_index: int, realisation_index: int) -> int:
        """Seed of one realisation: a non-negative int < 2^63 (fits a signed
        64-bit column) from SeedSequence(entropy=seed, spawn_key=(cell, realisation))."""
        c = self.cell(cell_index).index
        if (not isinstance(realisation_index, (int, np.integer)) or isinstance(realisation_index, bool)
                or not 0 <= realisation_index < MAX_REALISATIONS_PER_CELL):
            raise InputError("realisation_index", f"must be an integer in [0, {MAX_REALISATIONS_PER_CELL - 1}]")
        ss = np.random.SeedSequence(entropy=self.seed, spawn_key=(c, int(realisation_index)))
        return int(ss.generate_state(1, dtype=np.uint64)[0]) >> 1

    def to_dict(self) -> dict:
        """The normalised definition (defaults filled in, Hs ranges expanded,
        always as ``tables``); ``load_campaign(c.to_dict())`` gives the same campaign."""
        return {
            "name": self.name, "description": self.description, "vessel": self.vessel, "speed_kn": self.speed_kn,
            "tables": [{"name": t["name"], "loadings_kg_m": list(t["loadings_kg_m"]),
                        "sea_states": [dict(s) for s in t["sea_states"]]} for t in self.tables],
            "headings_deg": list(self.headings_deg), "realisations_per_cell": self.realisations_per_cell,
            "duration_s": self.duration_s, "seed": self.seed, "options": dict(self.options),
            "criteria": dict(self.criteria),
        }


# ---------------------------------------------------------------- validation

def _sea_states(prefix: str, raw, duration_s: float) -> list[dict]:
    out = []
    for i, s in enumerate(non_empty_list(prefix, raw, 500)):
        f = f"{prefix}[{i}]"
        known_keys(f, s, {"hs_m", "tz_s", "hs_m_range"})
        if "tz_s" not in s:
            raise InputError(f"{f}.tz_s", "is required")
        tz = number(f"{f}.tz_s", s["tz_s"], lo=0.0, lo_open=True)
        if ("hs_m" in s) == ("hs_m_range" in s):
            raise InputError(f"{f}.hs_m", "give either hs_m or hs_m_range [lo, hi, step]")
        if "hs_m" in s:
            hs_values = [number(f"{f}.hs_m", s["hs_m"], lo=0.0, lo_open=True)]
        else:
            r = s["hs_m_range"]
            if not isinstance(r, list) or len(r) != 3:
                raise InputError(f"{f}.hs_m_range", "must be [lo_m, hi_m, step_m]")
            lo = number(f"{f}.hs_m_range[0]", r[0], lo=0.0, lo_open=True)
            hi = number(f"{f}.hs_m_range[1]", r[1], lo=lo)
            step = number(f"{f}.hs_m_range[2]", r[2], lo=0.0, lo_open=True)
            k = (hi - lo) / step
            if k + 1 > MAX_HS_RANGE_VALUES:
                raise InputError(f"{f}.hs_m_range", f"at most {MAX_HS_RANGE_VALUES} values")
            if abs(k - round(k)) > 1e-6:
                raise InputError(f"{f}.hs_m_range", "hi - lo must be a whole number of steps")
            hs_values = [round(lo + j * step, 9) for j in range(int(round(k)) + 1)]
        for hs in hs_values:
            try:
                check_sea_state(hs, tz)
            except InputError as exc:
                raise InputError(f"{f}.{exc.field}", exc.rule) from None
            out.append({"hs_m": hs, "tz_s": tz})
    if duration_s <= RAMP_S + 10 * max(s["tz_s"] for s in out):
        raise InputError("duration_s", f"must exceed the {RAMP_S:g} s ramp by at least ten wave periods "
                                       f"(longest Tz {max(s['tz_s'] for s in out):g} s)")
    return out


def _vessel(raw):
    if not isinstance(raw, (str, dict)):
        raise InputError("vessel", "must be a catalogue name, a vessel file path or a vessel definition object")
    try:
        v = load_vessel(raw)
    except InputError as exc:
        f = exc.field if exc.field == "vessel" else f"vessel.{exc.field}"
        raise InputError(f, exc.rule) from None
    return raw, v


def read_definition(source: dict | str | Path) -> dict:
    """The raw definition: a dict as is, or a JSON file read (bounded in
    size) with a relative vessel file path resolved against the file's folder."""
    if isinstance(source, dict):
        return source
    p = Path(source)
    d = read_json_object(p, "campaign", MAX_DEFINITION_BYTES, "campaign")
    vessel = d.get("vessel")
    if isinstance(vessel, str) and vessel.endswith(".json") and not Path(vessel).is_absolute():
        local = p.resolve().parent / vessel
        if local.is_file():
            d = dict(d, vessel=str(local))
    return d


def load_campaign(source: dict | str | Path) -> Campaign:
    """Validate a campaign definition (dict, or path of a JSON file) strictly.

    Every bad entry raises :class:`InputError` naming its dotted field
    (``sea_states[2].hs_m``, ``criteria.risk``, ``vessel.lpp_m``); a
    campaign beyond the budget raises :class:`LimitError` with the figure.
    """
    d = read_definition(source)
    known_keys("", d, TOP_KEYS, root="campaign")
    name = d.get("name", "campaign")
    if not isinstance(name, str) or not name.strip() or len(name) > MAX_NAME_CHARS:
        raise InputError("name", f"must be a non-empty string of at most {MAX_NAME_CHARS} characters")
    description = d.get("description", "")
    if not isinstance(description, str) or len(description) > MAX_DESCRIPTION_CHARS:
        raise InputError("description", f"must be a string of at most {MAX_DESCRIPTION_CHARS} characters")
    for key in ("vessel", "speed_kn", "headings_deg", "realisations_per_cell", "duration_s", "seed", "criteria"):
        if key not in d:
            raise InputError(key, "is required")
    vessel, v = _vessel(d["vessel"])

    check_documented_range(v)
    speed_kn = number("speed_kn", d["speed_kn"], lo=0.0, hi=40.0)

    duration_s = number("duration_s", d["duration_s"], lo=0.0, lo_open=True, hi=MAX_DURATION_S)
    seed = d["seed"]
    if isinstance(seed, bool) or not isinstance(seed, int) or not 0 <= seed <= MAX_SEED:
        raise InputError("seed", f"must be an integer from 0 to {MAX_SEED} (64 bits)")
    n_real = number("realisations_per_cell", d["realisations_per_cell"], lo=1, hi=MAX_REALISATIONS_PER_CELL,
                  integer=True)

    headings = [number(f"headings_deg[{i}]", h, lo=0.0, hi=360.0)
                for i, h in enumerate(non_empty_list("headings_deg", d["headings_deg"], 72))]
    if any(h >= 360.0 for h in headings):
        raise InputError("headings_deg", "must lie in [0, 360) deg")
    if len(set(headings)) != len(headings):
        raise InputError("headings_deg", "must not repeat a heading")

    if "tables" in d:
        for key in ("loadings_kg_m", "sea_states"):
            if key in d:
                raise InputError(key, "give either tables or loadings_kg_m and sea_states, not both")
        raw_tables = non_empty_list("tables", d["tables"], 50)
    else:
        for key in ("loadings_kg_m", "sea_states"):
            if key not in d:
                raise InputError(key, "is required (or give tables)")
        raw_tables = [{"name": name, "loadings_kg_m": d["loadings_kg_m"], "sea_states": d["sea_states"]}]
        base = ""
    tables = []
    seen_names = set()
    seen_points = set()
    for ti, t in enumerate(raw_tables):
        base = f"tables[{ti}]." if "tables" in d else ""
        known_keys(base.rstrip(".") or "campaign", t, TABLE_KEYS)
        tname = t.get("name", f"table {ti + 1}")
        if not isinstance(tname, str) or not tname.strip() or len(tname) > MAX_NAME_CHARS:
            raise InputError(f"{base}name", f"must be a non-empty string of at most {MAX_NAME_CHARS} characters")
        if tname in seen_names:
            raise InputError(f"{base}name", f"table name {tname!r} repeated")
        seen_names.add(tname)
        if "loadings_kg_m" not in t or "sea_states" not in t:
            raise InputError(f"{base}loadings_kg_m" if "loadings_kg_m" not in t else f"{base}sea_states", "is required")
        kgs = [number(f"{base}loadings_kg_m[{i}]", k, lo=0.0, lo_open=True, hi=v.depth_m * 3 if v.depth_m else None)
               for i, k in enumerate(non_empty_list(f"{base}loadings_kg_m", t["loadings_kg_m"], 20))]
        if len(set(kgs)) != len(kgs):
            raise InputError(f"{base}loadings_kg_m", "must not repeat a loading")
        for i, kg in enumerate(kgs):
            check_floats_upright(v, kg, f"{base}loadings_kg_m[{i}]")
        seas = _sea_states(f"{base}sea_states", t["sea_states"], duration_s)
        for kg in kgs:
            for s in seas:
                key = (kg, s["hs_m"], s["tz_s"])
                if key in seen_points:
                    raise InputError(f"{base}sea_states", f"KG {kg:g} m, Hs {s['hs_m']:g} m, Tz {s['tz_s']:g} s "
                                                          "appears twice in the campaign")
                seen_points.add(key)
        tables.append({"name": tname, "loadings_kg_m": kgs, "sea_states": seas})

    opts = d.get("options", {})
    known_keys("options", opts, set(OPTION_DEFAULTS))
    options = dict(OPTION_DEFAULTS)
    if "dt_s" in opts:
        options["dt_s"] = number("options.dt_s", opts["dt_s"], lo=0.001, hi=0.5)
    if "hull_panels" in opts:
        options["hull_panels"] = number("options.hull_panels", opts["hull_panels"], lo=100, hi=MAX_HULL_PANELS,
                                      integer=True)
    if "wetted_panels" in opts:
        options["wetted_panels"] = number("options.wetted_panels", opts["wetted_panels"], lo=50,
                                        hi=MAX_WETTED_PANELS, integer=True)
    if "n_wave_components" in opts:
        options["n_wave_components"] = number("options.n_wave_components", opts["n_wave_components"],
                                            lo=MIN_WAVE_COMPONENTS, hi=MAX_WAVE_COMPONENTS, integer=True)
    if "roll_damping" in opts:
        if opts["roll_damping"] not in ROLL_DAMPING_OPTIONS:
            raise InputError("options.roll_damping", f"must be one of {', '.join(ROLL_DAMPING_OPTIONS)}, "
                                                     f"got {opts['roll_damping']!r}")
        options["roll_damping"] = opts["roll_damping"]
    if "hydrodynamics" in opts:
        if not isinstance(opts["hydrodynamics"], bool):
            raise InputError("options.hydrodynamics", "must be true or false")
        options["hydrodynamics"] = opts["hydrodynamics"]
    steps = duration_s / options["dt_s"]

    if steps > MAX_STEPS:
        raise LimitError("options.dt_s", f"duration_s / dt_s = {steps:.0f} steps exceeds {MAX_STEPS}")

    criteria = _criteria(d["criteria"])

    cells = []
    for t in tables:
        for kg in t["loadings_kg_m"]:
            for s in t["sea_states"]:
                for h in headings:
                    cells.append(Cell(len(cells), kg, s["hs_m"], s["tz_s"], h, t["name"]))
    if len(cells) > MAX_CELLS:
        raise LimitError("tables" if "tables" in d else "sea_states", f"{len(cells)} cells exceed {MAX_CELLS}")
    total = len(cells) * n_real * duration_s
    if total > MAX_SIMULATED_S:
        raise LimitError("realisations_per_cell",
                         f"total simulated time {len(cells)} cells x {n_real} realisations x {duration_s:g} s = "
                         f"{total:.0f} s exceeds the budget of {MAX_SIMULATED_S:.0f} s")
    return Campaign(name=name, description=description, vessel=vessel, speed_kn=speed_kn, tables=tuple(tables),
                    headings_deg=tuple(headings), realisations_per_cell=n_real, duration_s=duration_s, seed=seed,
                    options=options, criteria=criteria, cells=tuple(cells))


def _criteria(raw) -> dict:
    known_keys("criteria", raw, CRITERIA_KEYS)
    out = {k: None for k in LIMIT_KEYS}
    for k in ("zr_limit_m", "roll_limit_deg", "vm_limit_m3"):
        if raw.get(k) is not None:
            out[k] = number(f"criteria.{k}", raw[k], lo=0.0, lo_open=True)
    if out["roll_limit_deg"] is not None and out["roll_limit_deg"] > 90.0:
        raise InputError("criteria.roll_limit_deg", "must be <= 90 deg (beyond is a capsize)")
    for k in ("capsize_probability_limit", "stability_failure_probability_limit"):
        if raw.get(k) is not None:
            out[k] = number(f"criteria.{k}", raw[k], lo=0.0, lo_open=True)
            if out[k] >= 1.0:
                raise InputError(f"criteria.{k}", "must lie in (0, 1)")
    if all(out[k] is None for k in LIMIT_KEYS):
        raise InputError("criteria", f"give at least one of {', '.join(LIMIT_KEYS)}")
    out["exposure_s"] = number("criteria.exposure_s", raw.get("exposure_s", HOURS_3_S), lo=0.0, lo_open=True,
                             hi=30 * 86400.0)
    out["risk"] = number("criteria.risk", raw.get("risk", 0.01), lo=0.0, lo_open=True)
    if out["risk"] >= 1.0:
        raise InputError("criteria.risk", "must lie in (0, 1)")
    out["zr_reading"] = raw.get("zr_reading", "relative")
    if out["zr_reading"] not in ZR_READINGS:
        raise InputError("criteria.zr_reading", f"must be one of {', '.join(ZR_READINGS)}, got {out['zr_reading']!r}")
    out["confidence"] = number("criteria.confidence", raw.get("confidence", 0.95), lo=0.0, lo_open=True)
    if out["confidence"] >= 1.0:
        raise InputError("criteria.confidence", "must lie in (0, 1)")
    return out


# ---------------------------------------------------------------- execution

_MODELS: dict = {}
_MODEL_CACHE_SIZE = 8


def _model_for(campaign: Campaign, kg_m: float, cache_dir=None):
    """The engine model of ``campaign`` at KG ``kg_m``, cached in this process
    by (vessel, KG, speed, options, headings)."""
    o = campaign.options
    key = (json.dumps(campaign.vessel, sort_keys=True), float(kg_m), campaign.speed_kn,
           tuple(sorted(o.items())), campaign.headings_deg)
    model = _MODELS.get(key)
    if model is None:
        model = build_model(campaign.vessel, kg_m=kg_m, speed_m_s=campaign.speed_m_s,
                            hull_panels=o["hull_panels"], wetted_panels=o["wetted_panels"],
                            hydrodynamics=o["hydrodynamics"], headings_rad=np.radians(campaign.headings_deg),
                            cache_dir=cache_dir, roll_damping=_roll_damping_argument(o.get("roll_damping", "vessel"),
                                                                                     campaign.vessel))
        if len(_MODELS) >= _MODEL_CACHE_SIZE:
            _MODELS.pop(next(iter(_MODELS)))
        _MODELS[key] = model
    return model


def _roll_damping_argument(option: str, vessel):
    """build_model's ``roll_damping`` for a campaign option: None (the
    vessel's own) for ``vessel``; ``ikeda`` keeps the vessel file's bilge keels."""
    if option == "vessel":
        return None
    if option == "ikeda":
        own = parse_roll_damping(load_vessel(vessel).definition.get("roll_damping", "ikeda"))
        return own if own["method"] == "ikeda" else "ikeda"
    return option


def run_campaign_realisation(campaign: Campaign, cell_index: int, realisation_index: int, *, cache_dir=None,
                             on_result=None) -> dict:
    """Simulate realisation ``realisation_index`` of cell ``cell_index`` and
    return its JSON-able record: the statistics block of
    :func:`solvers.seakeeping.statistics.record_statistics` (exposure and risk
    of the campaign's criteria; ``zr_m0_m2``, ``n_deck_wetting``,
    ``roll_m0_rad2``, ``n_roll_periods``, ``record_s``, ``water_maxima_m3``,
    ``capsized``, ``capsize_time_s``, ``stability_failure``,
    ``stability_failure_time_s``, ``deck_capacity_m3`` (m^3, the deck well at
    rest up to the lowest bulwark top; None without a bulwark),
    ``vm_exceeds_deck_capacity``, ...) plus ``cell_index``,
    ``realisation_index``, ``seed``, the cell's ``kg_m``, ``hs_m``, ``tz_s``,
    ``heading_deg``, ``wall_s`` (s, model build included), ``engine_version``
    (:mod:`solvers.seakeeping.version`) and ``model_cache_key`` (the
    hydrodynamic database's key, None without hydrodynamics). Non-finite
    numbers become None. Deterministic: the same campaign, cell and index
    give the same record (but ``wall_s``, ``realtime_factor``).
    ``on_result``: optional callable given the full-rate
    :class:`~solvers.seakeeping.simulation.SimulationResult` (e.g. to keep a
    time history for plots); it does not change the record."""
    cell = campaign.cell(cell_index)
    seed = campaign.seed_for(cell_index, realisation_index)
    t0 = time.perf_counter()
    model = _model_for(campaign, cell.kg_m, cache_dir)
    result, _ = run_realisation(model, hs_m=cell.hs_m, tz_s=cell.tz_s, heading_rad=math.radians(cell.heading_deg),
                                duration_s=campaign.duration_s, seed=seed, dt_s=campaign.options["dt_s"],
                                ramp_s=RAMP_S, n_components=campaign.options["n_wave_components"])
    sim_wall = time.perf_counter() - t0
    if on_result is not None:
        on_result(result)
    crit = campaign.criteria
    stats = record_statistics(result, discard_s=RAMP_S, exposure_s=crit["exposure_s"], risk=crit["risk"],
                              deck_capacity_m3=model_deck_capacity_m3(model),
                              roll_damping=getattr(model, "roll_damping", None))

    db = getattr(model, "hydrodb", None)
    rec = {"cell_index": cell.index, "realisation_index": int(realisation_index), "seed": seed,
           "kg_m": cell.kg_m, "hs_m": cell.hs_m, "tz_s": cell.tz_s, "heading_deg": cell.heading_deg, **stats,
           "engine_version": engine_version(), "model_cache_key": getattr(db, "key", None) or None}
    rec["simulated_s"] = float(result.t_s[-1])
    rec["wall_s"] = time.perf_counter() - t0
    rec["realtime_factor"] = rec["simulated_s"] / sim_wall if sim_wall > 0 else None
    return json_safe(rec)

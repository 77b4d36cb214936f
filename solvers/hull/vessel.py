"""Vessel definitions: JSON files naming a hull and its particulars.

Format (docs/vessel-format.md)::

    {"name": "kcs-model", "lpp_m": 4.367, "draft_m": 0.205, "gm_m": 0.6,
     "hull": {"mesh": "kcs/hull.stl.gz", "scale": 1.0, "units": "m",
              "x_origin": "aft_perpendicular", "z_origin": "keel"}}

or ``"hull": {"parametric": "container", ...params}``. Catalogue entries
are the JSON files in ``solvers/hull/catalogue/``; a relative ``mesh`` path
resolves against the vessel file's folder, then against the folder named by
the environment variable ``FAIRWAY_HULL_DATA`` (or ``hull_data_dir``).
Imported meshes are cached per (file, mtime, units, scale).
"""
from __future__ import annotations

import json
import os
from dataclasses import dataclass, field, replace
from pathlib import Path

import numpy as np

from ..errors import InputError, require_finite, require_positive_finite
from ..jsonfile import read_json_object
from ..validate import known_keys
from .arrangement import deck_edge_from_mesh, parse_arrangement
from .checks import MeshReport
from .formats import UNITS_TO_M, read_mesh
from .geometry import HullGeometry
from .hydrostatics import hydrostatics
from .mesh import Mesh

CATALOGUE_DIR = Path(__file__).resolve().parent / "catalogue"
HULL_DATA_ENV = "FAIRWAY_HULL_DATA"

TOP_KEYS = {"name", "description", "lpp_m", "beam_m", "draft_m", "depth_m", "kg_m", "gm_m", "hull",
            "published", "notes", "roll_damping", "arrangement"}
#: hull keys the arrangement's wells replace (the bulwark and ports are given per well)
BULWARK_HULL_KEYS = ("bulwark_height_m", "bulwark_x_aft_m", "bulwark_x_fore_m", "freeing_port_rule", "freeing_ports")
MESH_KEYS = {"mesh", "scale", "units", "x_origin", "z_origin"}
X_ORIGINS = ("midship", "aft_perpendicular")
Z_ORIGINS = ("keel", "waterline")
MAX_DEFINITION_BYTES = 1_000_000
_MESH_CACHE: dict[tuple, tuple[Mesh, MeshReport]] = {}
_MESH_CACHE_SIZE = 8
#: Most bytes of arrays the per-process mesh cache holds (oldest read dropped first; a mesh larger
#: than this is not cached). A 1M-facet STL is about 150 MB of arrays once checked.
MESH_CACHE_MAX_BYTES = 256 * 2**20
#: Parametric hulls and deck arrangements built per process, by their definition (a campaign request,
#: each of its tasks and each hydrostatic check load the same vessel; building fishing-24 costs seconds).
_BUILT_CACHE: dict[tuple, object] = {}
_BUILT_CACHE_SIZE = 16


class MissingHullData(InputError):
    """The mesh file a vessel definition names is not where it may be looked for."""


@dataclass
class Vessel:
    """A loaded vessel: particulars (SI) and the hull in the ship frame.

    ``kg_m`` and ``gm_m`` are both filled when either is given (the other
    follows from the hull's KM at ``draft_m``, upright, even keel); both are
    None when neither is known.
    """

    name: str
    lpp_m: float
    beam_m: float
    draft_m: float
    depth_m: float
    kg_m: float | None
    gm_m: float | None
    hull: HullGeometry
    definition: dict
    mesh_report: MeshReport | None = None
    source: str | None = None
    meta: dict = field(default_factory=dict)
    arrangement: object | None = None  # solvers.hull.arrangement.Arrangement
    # (hull mesh, draft_m, Hydrostatics) of the last upright_hydrostatics()
    _upright: tuple | None = field(default=None, repr=False, compare=False)

    def hydrostatics(self, draft_m: float | None = None, kg_m: float | None = None, **kw):
        return hydrostatics(self.hull.mesh, self.draft_m if draft_m is None else draft_m,
                            kg_m=self.kg_m if kg_m is None else kg_m, **kw)

    @property
    def stability_mesh(self) -> Mesh:
        """The surface the GZ curve is computed on: the hull plus the weathertight
        volumes of the deck arrangement (IS Code 2008 Part B 3.6.2)."""
        return self.hull.mesh if self.arrangement is None else self.arrangement.stability_mesh

    def upright_hydrostatics(self):
        """Hydrostatics upright, even keel, at ``draft_m``, without KG (a
        copy each call). Computed once per hull mesh object and draught:
        :func:`load_vessel` already needs them for KM when GM or KG is given."""
        c = self._upright
        if c is None or c[0] is not self.hull.mesh or c[1] != self.draft_m:
            c = (self.hull.mesh, self.draft_m, hydrostatics(self.hull.mesh, self.draft_m))
            self._upright = c
        return replace(c[2])


def catalogue_names() -> list[str]:
    """Names of the catalogue vessels (JSON files in solvers/hull/catalogue)."""
    return sorted(p.stem for p in CATALOGUE_DIR.glob("*.json"))


def _number(d: dict, key: str, prefix: str = "", required: bool = True):
    if key not in d:
        if required:
            raise InputError(prefix + key, "is required")
        return None
    return require_positive_finite(prefix + key, d[key])


def _read_definition(source) -> tuple[dict, Path | None]:
    if isinstance(source, dict):
        return source, None
    s = str(source)
    p = Path(s)
    looks_like_file = s.endswith(".json") or os.sep in s or p.is_file()
    if not looks_like_file:
        cat = CATALOGUE_DIR / f"{s}.json"
        if not cat.is_file():
            raise InputError("vessel", f"unknown vessel {s!r}: neither a file nor a catalogue name "
                                       f"({', '.join(catalogue_names())})")
        p = cat
    d = read_json_object(p, "vessel", MAX_DEFINITION_BYTES, "vessel")
    return d, p.resolve().parent


def resolve_mesh_path(mesh: str, base_dir: Path | None, hull_data_dir=None) -> Path:
    """Where a vessel file's ``mesh`` path points; MissingHullData if nowhere."""
    p = Path(mesh)
    if p.is_absolute():
        if p.is_file():
            return p
        raise MissingHullData("hull.mesh", f"mesh file not found: {p}")
    tried = []
    if base_dir is not None:
        tried.append(base_dir / p)
    data = hull_data_dir if hull_data_dir is not None else os.environ.get(HULL_DATA_ENV)
    if data:
        tried.append(Path(data) / p)
    for t in tried:
        if t.is_file():
            return t
    where = ", ".join(str(t) for t in tried)
    hint = (f"put {mesh} under the folder named by the environment variable {HULL_DATA_ENV} "
            f"(the benchmark hull data, shared/hulls in the project's workspace)")
    if not data:
        hint += f"; {HULL_DATA_ENV} is not set"
    raise MissingHullData("hull.mesh", f"mesh file {mesh!r} not found (looked in: {where or 'nowhere'}); {hint}")


def _definition_key(*parts) -> str | None:
    """A canonical key for JSON-like ``parts``, or None when they are not JSON (then nothing is cached)."""
    try:
        return json.dumps(parts, sort_keys=True, allow_nan=True)
    except (TypeError, ValueError):
        return None


def _has_none(key: tuple) -> bool:
    return any(k is None or (isinstance(k, tuple) and _has_none(k)) for k in key)


def _built(key: tuple | None, build):
    """``build()``, kept per process under ``key`` (None: not kept). The objects are shared: callers
    derive new ones (dataclasses.replace) and never change them."""
    if key is None or _has_none(key):
        return build()
    hit = _BUILT_CACHE.get(key)
    if hit is None:
        hit = build()
        while len(_BUILT_CACHE) >= _BUILT_CACHE_SIZE:
            _BUILT_CACHE.pop(next(iter(_BUILT_CACHE)))
        _BUILT_CACHE[key] = hit
    return hit


def _cached_read(path: Path, units: str, scale: float, lpp_m: float) -> tuple[Mesh, MeshReport]:
    st = path.stat()
    key = (str(path.resolve()), st.st_mtime_ns, st.st_size, units, float(scale), float(lpp_m))
    hit = _MESH_CACHE.get(key)
    if hit is None:
        hit = read_mesh(path, units=units, scale=scale, expected_length_m=lpp_m)
        size = _array_bytes(hit[0])
        if size <= MESH_CACHE_MAX_BYTES:
            while _MESH_CACHE and (len(_MESH_CACHE) >= _MESH_CACHE_SIZE or size + sum(
                    _array_bytes(m) for m, _ in _MESH_CACHE.values()) > MESH_CACHE_MAX_BYTES):
                _MESH_CACHE.pop(next(iter(_MESH_CACHE)))
            _MESH_CACHE[key] = hit
    return hit


def _array_bytes(mesh: Mesh) -> int:
    """Bytes of the arrays a mesh holds now (vertices, faces and the derived arrays computed so far)."""
    return sum(v.nbytes for v in vars(mesh).values() if isinstance(v, np.ndarray))


def load_vessel(source, hull_data_dir=None) -> Vessel:
    """Load a vessel from a catalogue name, a JSON file path or a dict.

    Strict: unknown keys, missing or non-positive particulars and bad hull
    options raise ``InputError`` naming the field (``lpp_m``,
    ``hull.x_origin``, ...). A mesh file that cannot be found raises
    :class:`MissingHullData` saying which file to put where.
    """
    d, base_dir = _read_definition(source)
    known_keys("", d, TOP_KEYS, root="vessel")
    name = d.get("name")
    if not isinstance(name, str) or not name.strip():
        raise InputError("name", "is required (a non-empty string)")
    lpp = _number(d, "lpp_m")
    draft = _number(d, "draft_m")
    beam = _number(d, "beam_m", required=False)
    depth = _number(d, "depth_m", required=False)
    if "kg_m" in d and "gm_m" in d:
        raise InputError("gm_m", "give kg_m or gm_m, not both")
    kg = _number(d, "kg_m", required=False)
    gm_given = None
    if "gm_m" in d:
        gm_given = require_finite("gm_m", d["gm_m"])
    for key in ("published",):
        if key in d and not isinstance(d[key], dict):
            raise InputError(key, "must be an object of published values")
    roll_damping = None
    if "roll_damping" in d:
        from ..seakeeping.roll_damping import parse_roll_damping  # noqa: PLC0415 import cycle: solvers.seakeeping imports hull.vessel
        roll_damping = parse_roll_damping(d["roll_damping"])
    hull_def = d.get("hull")
    if not isinstance(hull_def, dict):
        raise InputError("hull", "is required: an object with either 'mesh' or 'parametric'")
    report = None
    hull_key: tuple | None = None
    if "parametric" in hull_def and "mesh" in hull_def:
        raise InputError("hull", "give either 'mesh' (a file) or 'parametric' (a hull family), not both")
    if "parametric" in hull_def:
        params = {k: v for k, v in hull_def.items() if k != "parametric"}
        for k, v in (("lpp_m", lpp), ("beam_m", beam), ("draft_m", draft), ("depth_m", depth)):
            if v is not None and k not in params:
                params[k] = v
        from .parametric import build_parametric  # noqa: PLC0415 the parametric hull builders load scipy.optimize (0.1 s on every `import solvers.hull`); only a parametric vessel needs them
        hull_key = ("parametric", _definition_key(hull_def["parametric"], params))
        hull = _built(hull_key, lambda: build_parametric(hull_def["parametric"], params))
        beam = beam or hull.beam_m
        depth = depth or hull.depth_m
    elif "mesh" in hull_def:
        known_keys("hull", hull_def, MESH_KEYS)
        mesh_rel = hull_def["mesh"]
        if not isinstance(mesh_rel, str) or not mesh_rel:
            raise InputError("hull.mesh", "must be a file path")
        units = hull_def.get("units", "m")
        if units not in UNITS_TO_M:
            raise InputError("hull.units", f"unknown length unit {units!r}; known: {', '.join(UNITS_TO_M)}")
        scale = require_positive_finite("hull.scale", hull_def.get("scale", 1.0))
        x_origin = hull_def.get("x_origin", "midship")
        if x_origin not in X_ORIGINS:
            raise InputError("hull.x_origin", f"must be one of {', '.join(X_ORIGINS)}, got {x_origin!r}")
        z_origin = hull_def.get("z_origin", "keel")
        if z_origin not in Z_ORIGINS:
            raise InputError("hull.z_origin", f"must be one of {', '.join(Z_ORIGINS)}, got {z_origin!r}")
        path = resolve_mesh_path(mesh_rel, base_dir, hull_data_dir)
        mesh, cached_report = _cached_read(path, units, scale, lpp)
        st = path.stat()
        hull_key = ("mesh", str(path.resolve()), st.st_mtime_ns, st.st_size,
                    _definition_key(hull_def, name, lpp, draft, beam, depth))
        report = replace(cached_report, messages=list(cached_report.messages), extent_m=list(cached_report.extent_m))
        dx = -0.5 * lpp if x_origin == "aft_perpendicular" else 0.0
        dz = draft if z_origin == "waterline" else 0.0
        mesh = Mesh(mesh.vertices + np.array([dx, 0.0, dz]), mesh.faces, name, {"source": str(path)})
        zmin = float(mesh.vertices[:, 2].min())
        if abs(zmin) > 0.02 * draft:
            report.say(f"lowest point of the hull is at z = {zmin:.4g} m, not at the keel z = 0")
        beam = beam or float(np.ptp(mesh.vertices[:, 1]))
        depth = depth or float(mesh.vertices[:, 2].max())
        hull = HullGeometry(mesh=mesh, lpp_m=lpp, beam_m=beam, depth_m=depth, design_draft_m=draft, name=name,
                            meta={"source": str(path)})
    else:
        raise InputError("hull", "must have either 'mesh' (a file) or 'parametric' (a hull family)")
    arrangement = None
    if "arrangement" in d:
        given = [k for k in BULWARK_HULL_KEYS if k in hull_def]
        if given:
            raise InputError(f"hull.{given[0]}", "with an arrangement the bulwark and freeing ports are given per well "
                                                 "(arrangement.wells)")
        arrangement = _built(("arrangement", hull_key, _definition_key(d["arrangement"], draft, lpp)),
                             lambda: parse_arrangement(d["arrangement"], hull, draft, lpp))
        edge = hull.deck_edge_m
        if edge is None:
            edge = deck_edge_from_mesh(hull.mesh, draft)
        # the hull's own bulwark: replaced
        meta = {k: v for k, v in hull.meta.items() if k not in ("freeing_ports", "well")}
        hull = replace(hull, bulwark=None, freeing_ports=[], deck_edge_m=edge, meta=meta)
    if draft > depth * (1 + 1e-9):
        raise InputError("draft_m", f"draft {draft:g} m must not exceed the depth {depth:g} m")
    keels = (roll_damping or {}).get("bilge_keels")
    if keels:  # a bilge keel must fit the hull it is on
        if keels["length_m"] > lpp:
            raise InputError("roll_damping.bilge_keels.length_m",
                             f"{keels['length_m']:g} m exceeds the length between perpendiculars {lpp:g} m")
        xc = keels.get("x_centre_m", 0.0)
        if abs(xc) + 0.5 * keels["length_m"] > 0.5 * lpp * (1 + 1e-9):
            raise InputError("roll_damping.bilge_keels.x_centre_m",
                             f"a {keels['length_m']:g} m keel centred at x = {xc:g} m runs outside the hull "
                             f"(the perpendiculars are at +-{0.5 * lpp:g} m)")
        if keels["breadth_m"] > 0.25 * beam:
            raise InputError("roll_damping.bilge_keels.breadth_m",
                             f"{keels['breadth_m']:g} m exceeds a quarter of the beam ({0.25 * beam:g} m): "
                             "not a bilge keel")
    gm = None
    upright = None
    if kg is not None or gm_given is not None:
        upright = (hull.mesh, draft, hydrostatics(hull.mesh, draft))
        km = upright[2].km_m
        if kg is not None:
            gm = km - kg
        else:
            gm = gm_given
            kg = km - gm
            if kg <= 0:
                raise InputError("gm_m", f"gm_m {gm:g} m puts G {kg:.4g} m from the keel (KM at draft "
                                         f"{draft:g} m is {km:.4g} m): "
                                         "below the keel; is gm_m at the hull's scale?")
    return Vessel(name=name, lpp_m=lpp, beam_m=float(beam), draft_m=draft, depth_m=float(depth), kg_m=kg, gm_m=gm,
                  hull=hull, definition=dict(d), mesh_report=report,
                  source=None if base_dir is None else str(base_dir), _upright=upright, arrangement=arrangement)

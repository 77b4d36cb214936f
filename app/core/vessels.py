"""Vessels on the service side: the catalogue, an organisation's own vessels, uploaded meshes.

A request never names a server-side file. A vessel with a mesh hull is
posted as multipart: the definition (JSON) and the mesh file. The file is
written to a staging folder, the vessel loaded and checked from there, and
only then stored (a refused upload leaves nothing) as ``<FAIRWAY_HOME>/meshes/<sha256>/mesh<ext>`` (``ext`` from the
uploaded file name: .stl, .gdf, .csv, optionally .gz) and the stored
definition's ``hull.mesh`` becomes ``{"sha256": ..., "ext": ...}``; only
:func:`definition_for_solver` turns that back into a path, inside the
service. Any other string naming a file in a JSON definition is refused.
A mesh belongs to the organisation that uploaded it: a JSON definition may
name it by that reference only when it is one of the organisation's own
(:func:`own_mesh_reference`); any other reference is the same 422, whether the
mesh exists elsewhere or not. No answer names a server path
(:func:`load_definition` takes them out of the solver's messages).

Workers load a job's vessel with :func:`load_job_vessel`.
"""
from __future__ import annotations

import contextlib
import functools
import hashlib
import json
import logging
import os
import re
import shutil
import time
import uuid
from pathlib import Path
from typing import Any

from sqlalchemy import select
from sqlalchemy.orm import Session

from solvers.errors import InputError
from solvers.hull.panelling import MESH_DENSITIES
from solvers.hull.vessel import CATALOGUE_DIR, MissingHullData, load_vessel
from solvers.hull.vessel import catalogue_names as solver_catalogue_names
from solvers.squat.free_surface import FreeSurfaceSquatSolver, section_limits
from solvers.squat.lifting import check_lifting_canal, check_lifting_hull
from solvers.squat.shallow_water import ShallowWaterGrid
from solvers.squat.speeds import check_below_limit, check_free_surface_speeds
from solvers.squat.study import prepare

from . import upload_check
from .bounds import check_json_values
from .errors import NotFound, Unavailable
from .jsonable import compute_hydrostatics, jsonable
from .models import Job, Vessel, utcnow
from .pagination import decode_name_token, encode_name_token, paginate, split_page
from .settings import Settings

log = logging.getLogger("fairway.api")

MESH_EXTENSIONS = (".stl", ".gdf", ".csv")
_EXT_RE = re.compile(r"(\.(?:stl|gdf|csv))(\.gz)?$", re.IGNORECASE)
# keys whose string values would name a file on the server
_PATH_KEYS = re.compile(r"(^|_)(mesh|path|file|filename|dir|directory)$", re.IGNORECASE)
MAX_DEFINITION_DEPTH = 12


# --- catalogue ---------------------------------------------------------------

def catalogue_names() -> list[str]:
    """Names of the built-in vessels."""
    return sorted(solver_catalogue_names())


@functools.lru_cache(maxsize=64)
def _catalogue_entry(name: str) -> tuple[dict, dict]:
    definition = json.loads((CATALOGUE_DIR / f"{name}.json").read_text())
    return jsonable(definition), compute_hydrostatics(_catalogue_vessel(name))


def catalogue_out(name: str) -> dict[str, Any]:
    definition, hydro = _catalogue_entry(name)
    return {
        "id": name,
        "name": name,
        "source": "catalogue",
        "definition": definition,
        "hydrostatics": hydro,
        "mesh_sha256": None,
        "created_at": None,
    }


def catalogue_listed(name: str) -> dict[str, Any]:
    """:func:`catalogue_out`, or for a vessel whose hull data this server lacks its definition
    with ``available: false`` and no hydrostatics (a list must not fail for one missing hull)."""
    try:
        return catalogue_out(name)
    except Unavailable:
        definition = jsonable(json.loads((CATALOGUE_DIR / f"{name}.json").read_text()))
        return {"id": name, "name": name, "source": "catalogue", "definition": definition, "hydrostatics": None,
                "available": False, "mesh_sha256": None, "created_at": None}


# --- definitions and meshes ----------------------------------------------------

def refuse_server_paths(definition: Any, field: str = "", depth: int = 0) -> None:
    """422 if any string in the definition names a file (keys like mesh, path, file)."""
    if depth > MAX_DEFINITION_DEPTH:
        raise InputError(field or "body", f"nested deeper than {MAX_DEFINITION_DEPTH} levels")
    if isinstance(definition, dict):
        for k, v in definition.items():
            sub = f"{field}.{k}" if field else str(k)
            if isinstance(v, str) and _PATH_KEYS.search(str(k)):
                raise InputError(
                    sub, "a request may not name a file on the server; upload the mesh as the multipart part 'mesh'"
                )
            refuse_server_paths(v, sub, depth + 1)
    elif isinstance(definition, list):
        for i, v in enumerate(definition):
            refuse_server_paths(v, f"{field}.{i}", depth + 1)


def mesh_extension(filename: str | None) -> str:
    m = _EXT_RE.search(filename or "")
    if not m:
        raise InputError(
            "mesh", f"file name must end in one of {', '.join(MESH_EXTENSIONS)} (optionally .gz), got {filename!r}"
        )
    return m.group(1).lower() + (m.group(2) or "").lower()


#: Uploads are written here (one folder per request) and checked before they are published as
#: ``meshes/<sha256>/mesh<ext>``; a refused one is removed, a leftover of a killed process after an hour.
INCOMING = ".incoming"
INCOMING_MAX_AGE_S = 3600


def stage_mesh(settings: Settings, data: bytes, filename: str | None) -> tuple[Path, dict[str, str]]:
    """Write an upload to its own staging folder; returns (its path, the reference it will be stored as)."""
    ext = mesh_extension(filename)
    if not data:
        raise InputError("mesh", "the uploaded file is empty")
    incoming = settings.meshes_dir / INCOMING
    _remove_stale(incoming)
    folder = incoming / uuid.uuid4().hex
    folder.mkdir(parents=True)
    path = folder / f"mesh{ext}"
    path.write_bytes(data)
    return path, {"sha256": hashlib.sha256(data).hexdigest(), "ext": ext}


def publish_mesh(settings: Settings, staged: Path, ref: dict[str, str]) -> None:
    """Move a checked upload to its content-addressed place (kept as is when already there)."""
    final = mesh_path(settings, ref)
    final.parent.mkdir(parents=True, exist_ok=True)
    if final.exists():
        discard_mesh(staged)
    else:
        os.replace(staged, final)
        staged.parent.rmdir()


def discard_mesh(staged: Path) -> None:
    staged.unlink(missing_ok=True)
    with contextlib.suppress(OSError):
        staged.parent.rmdir()


def _remove_stale(incoming: Path) -> None:
    if not incoming.is_dir():
        return
    cutoff = time.time() - INCOMING_MAX_AGE_S
    for folder in incoming.iterdir():
        with contextlib.suppress(OSError):
            if folder.stat().st_mtime < cutoff:
                shutil.rmtree(folder)


def mesh_path(settings: Settings, ref: dict[str, str]) -> Path:
    sha, ext = str(ref.get("sha256", "")), str(ref.get("ext", ""))
    if not re.fullmatch(r"[0-9a-f]{64}", sha) or ext not in {e + gz for e in MESH_EXTENSIONS for gz in ("", ".gz")}:
        raise InputError("hull.mesh", "not a stored mesh reference")
    return settings.meshes_dir / sha / f"mesh{ext}"


def definition_for_solver(definition: dict[str, Any], settings: Settings,
                          mesh_file: Path | None = None) -> dict[str, Any]:
    """The stored definition with its mesh reference turned into the stored file's path
    (or ``mesh_file``: an upload being checked)."""
    out = dict(definition)
    hull = out.get("hull")
    if isinstance(hull, dict) and isinstance(hull.get("mesh"), dict):
        hull = dict(hull)
        hull["mesh"] = str(mesh_file or mesh_path(settings, hull["mesh"]))
        out["hull"] = hull
    return out


def load_definition(definition: dict[str, Any], settings: Settings, mesh_file: Path | None = None):
    """``solvers.hull.vessel.load_vessel`` on a stored definition; an InputError's rule names
    no server path (the stored mesh is "the uploaded mesh")."""
    try:
        return load_vessel(definition_for_solver(definition, settings, mesh_file))
    except InputError as exc:
        raise type(exc)(exc.field, without_server_paths(exc.rule, settings)) from None


def check_upload(definition: dict[str, Any], settings: Settings, staged: Path) -> tuple[dict, str | None]:
    """(hydrostatics, name) of a definition with a staged mesh, checked out of this process; an
    InputError's rule names no server path."""
    try:
        return upload_check.check_vessel(definition_for_solver(definition, settings, staged))
    except InputError as exc:
        raise type(exc)(exc.field, without_server_paths(exc.rule, settings)) from None


def without_server_paths(text: str, settings: Settings) -> str:
    meshes = re.escape(str(settings.meshes_dir))
    text = re.sub(meshes + r"""/[^\s'",;)]+""", "the uploaded mesh", text)
    return text.replace(str(settings.home), "FAIRWAY_HOME")


MESH_REFERENCE_RULE = ("not a mesh your organisation uploaded; upload the file as the multipart part 'mesh' "
                       "(docs/service.md)")


def own_mesh_reference(session: Session, org_id: str, ref: Any, settings: Settings) -> str:
    """The sha256 of ``ref`` ({sha256, ext}) when the organisation uploaded that mesh and it is
    still stored; else a 422 on ``hull.mesh`` that says the same for every other reference."""
    refused = InputError("hull.mesh", MESH_REFERENCE_RULE)
    if not isinstance(ref, dict) or set(ref) != {"sha256", "ext"}:
        raise refused
    try:
        path = mesh_path(settings, ref)
    except InputError:
        raise refused from None
    rows = session.scalars(select(Vessel.definition).where(
        Vessel.org_id == org_id, Vessel.mesh_sha256 == ref["sha256"]))
    if not any((d.get("hull") or {}).get("mesh") == ref for d in rows) or not path.is_file():
        raise refused
    return ref["sha256"]


def create_vessel(
    session: Session,
    org_id: str,
    definition: Any,
    settings: Settings,
    upload: tuple[str | None, bytes] | None = None,
) -> Vessel:
    """Validate, load and store a vessel (added to the session, not committed). Raises InputError (422)."""
    if not isinstance(definition, dict):
        raise InputError("body", "a vessel definition must be a JSON object")
    refuse_server_paths(definition)
    check_json_values(definition)
    definition = dict(definition)
    mesh_sha = None
    hull = definition.get("hull")
    if upload is None and isinstance(hull, dict) and isinstance(hull.get("mesh"), dict):
        mesh_sha = own_mesh_reference(session, org_id, hull["mesh"], settings)
    if upload is not None:
        hull = definition.get("hull")
        if hull is None:
            hull = {}
        if not isinstance(hull, dict):
            raise InputError("hull", "must be an object")
        if "parametric" in hull:
            raise InputError("mesh", "a parametric hull takes no mesh file")
        staged, ref = stage_mesh(settings, upload[1], upload[0])
        definition["hull"] = {**hull, "mesh": ref}
        mesh_sha = ref["sha256"]
    else:
        staged = None
    try:
        if staged is None:
            loaded = load_definition(definition, settings)  # InputError -> 422
            hydro, loaded_name = compute_hydrostatics(loaded), getattr(loaded, "name", None)
        else:  # a mesh: read and checked in a child process (app/core/upload_check.py)
            hydro, loaded_name = check_upload(definition, settings, staged)
        name = definition.get("name") or loaded_name or "vessel"
        if not isinstance(name, str) or not name.strip() or len(name) > 200:
            raise InputError("name", "must be a non-empty string of at most 200 characters")
        if staged is not None:
            publish_mesh(settings, staged, definition["hull"]["mesh"])
            staged = None
    finally:
        if staged is not None:  # refused: nothing of the upload stays on disk
            discard_mesh(staged)
    row = Vessel(
        org_id=org_id,
        name=name.strip(),
        definition=jsonable(definition),
        hydrostatics=hydro,
        mesh_sha256=mesh_sha,
        created_at=utcnow(),
    )
    session.add(row)
    session.flush()
    return row


def vessel_out(row: Vessel) -> dict[str, Any]:
    return {
        "id": row.id,
        "name": row.name,
        "source": "organisation",
        "definition": row.definition,
        "hydrostatics": row.hydrostatics,
        "mesh_sha256": row.mesh_sha256,
        "created_at": row.created_at,
    }


def get_own_vessel(session: Session, org_id: str, vessel_id: str) -> Vessel | None:
    row = session.get(Vessel, vessel_id)
    return row if row is not None and row.org_id == org_id else None


def resolve_ref(session: Session, org_id: str, ref: str, *, field: str = "vessel") -> dict[str, str]:
    """``{"catalogue": name}`` or ``{"id": vessel_id}`` for a request's vessel, else a 422 naming ``field``."""
    if ref in catalogue_names():
        return {"catalogue": ref}
    if get_own_vessel(session, org_id, ref) is not None:
        return {"id": ref}
    raise InputError(field, f"{ref!r} is neither a catalogue vessel nor one of your vessel ids")


def definition_vessel_ref(session: Session, org_id: str, body: Any, what: str, prefix: str = "") -> dict[str, str]:
    """The vessel reference of a JSON definition (``what``: e.g. "a campaign definition"), after its
    shape and bounded values are checked: ``vessel`` a catalogue name or one of ``org_id``'s vessel
    ids, never a path or an inline definition. InputError naming ``prefix`` + the field."""
    if not isinstance(body, dict):
        raise InputError(prefix.rstrip(".") or "body", f"must be a JSON object ({what})")
    check_json_values(body, prefix.rstrip("."))
    vessel = body.get("vessel")
    if vessel is None:
        raise InputError(f"{prefix}vessel", "is required")
    if not isinstance(vessel, str) or not vessel.strip():
        raise InputError(f"{prefix}vessel", "must be a catalogue name or one of your vessel ids")
    return resolve_ref(session, org_id, vessel, field=f"{prefix}vessel")


@functools.lru_cache(maxsize=16)
def _catalogue_vessel(name: str):
    try:
        return load_vessel(name)
    except MissingHullData as exc:  # the rule lists the folders looked in: the log's, not the answer's
        log.warning("catalogue vessel %r: %s", name, exc.rule)
        raise Unavailable(f"catalogue vessel {name!r} needs hull data that is not installed on this server "
                          "(FAIRWAY_HULL_DATA; see README)", code="hull-data-missing",
                          title="Hull data not installed") from None


def load_ref(session: Session, org_id: str, ref: dict[str, str], settings: Settings):
    """The loaded vessel for a resolved reference (catalogue vessels cached per process)."""
    if "catalogue" in ref:
        return _catalogue_vessel(ref["catalogue"])
    row = get_own_vessel(session, org_id, ref["id"])
    if row is None:
        raise InputError("vessel", f"vessel {ref['id']!r} no longer exists")
    return load_definition(row.definition, settings)


def load_job_vessel(session: Session, job: Job, settings: Settings):
    """The loaded ``solvers.hull.vessel.Vessel`` a job's request names — for the workers.

    Pass it to ``run_squat_study(vessel=...)``. A user vessel's stored definition
    is NOT loadable as is (its ``hull.mesh`` is a ``{sha256, ext}`` reference):
    use this, or :func:`definition_for_solver`, never the raw ``vessels.definition``.
    """
    ref = job.request.get("vessel_ref") or {}
    if "catalogue" in ref and ref["catalogue"] not in catalogue_names():
        # load_vessel also reads file paths: never hand it anything but a catalogue name
        raise InputError("vessel", f"catalogue vessel {ref['catalogue']!r} no longer exists")
    if "catalogue" not in ref and "id" not in ref:
        raise InputError("vessel", "the job's request names no resolved vessel (vessel_ref)")
    return load_ref(session, job.org_id, ref, settings)


def api_field(field: str) -> str:
    """A solver's field name in the request's terms: ``offsets_m[2]`` -> ``offsets_m.2``."""
    return re.sub(r"\[(\d+)\]", r".\1", field)


def squat_solver_checks(session: Session, org_id: str, ref: dict[str, str], body, settings: Settings) -> None:
    """The squat solver's cheap input checks (``solvers.squat.study.prepare``: no panelling, tens of ms
    once the vessel is loaded): draught vs depth, beam vs width, hull inside the canal at every
    offset, a GM known; the free-surface method's speed and patch refusals; the lifting method's
    rectangular canal, drifted hull clear of the walls and a trailing edge. Raises ``InputError``
    with the request's field names."""
    vessel = load_ref(session, org_id, ref, settings)
    try:
        v, canal, _, ship, speed = prepare(vessel, body.canal.for_solver(), list(body.offsets_m), 1.0, body.gm_m,
                                           body.required_ukc_m, body.mesh, body.method, body.speeds_m_s)
        if body.method == "free_surface":
            _free_surface_checks(v, canal, ship, speed, body)
        elif body.method == "lifting":
            check_lifting_canal(canal, list(body.offsets_m), ship, body.drift_deg)
            check_lifting_hull(v, body.mesh)  # a trailing edge to shed the wake from: tens of ms
        if body.method != "free_surface" and body.speeds_m_s:
            _speed_limit_checks(v, canal, ship, body.speeds_m_s)
    except InputError as exc:
        raise InputError(api_field(exc.field), exc.rule) from None


def _free_surface_checks(v, canal, ship, speed_m_s: float, body) -> None:
    """The free-surface method's own refusals before any solve (finite depth, the speed limit, a
    patch long enough for the disturbance at this speed), for the study's speed and each of
    ``speeds_m_s``. The Schijf speed needs the hull's midship
    area (101 sections cut from the mesh): 0.4-0.7 s a request, measured on a loaded 2-core machine."""
    grid = ShallowWaterGrid(**body.solver_method()["free_surface"]) if body.free_surface else None
    solver = FreeSurfaceSquatSolver(v.hull.mesh, v.draft_m, ship, canal, MESH_DENSITIES[body.mesh], grid)
    solver.check_speed(speed_m_s)
    check_free_surface_speeds(solver, body.speeds_m_s or [])


def _speed_limit_checks(v, canal, ship, speeds_m_s: list[float]) -> None:
    """Every double-body speed below the section's speed limit (0.9 x Schijf's critical speed or
    less): the same midship-area cost as the free-surface checks, paid only when speeds are given."""
    check_below_limit(speeds_m_s, *section_limits(v.hull.mesh, ship, canal))


def list_vessels(session: Session, org_id: str, page_size: int, page_token: str | None,
                 source: str | None = None) -> dict[str, Any]:
    """The vessels a request may name: the catalogue first (by name, ``source: "catalogue"``), then
    the organisation's own, newest first; ``source`` keeps one of the two. One page token runs
    through both (a name token in the catalogue, a row token after it)."""
    after = decode_name_token(page_token) if page_token else None
    in_catalogue = page_token is None or after is not None
    items: list[dict[str, Any]] = []
    if in_catalogue and source != "organisation":
        names = [n for n in catalogue_names() if after is None or n > after]
        items = [catalogue_listed(n) for n in names[:page_size]]
        if len(names) > page_size:
            return {"items": items, "next_page_token": encode_name_token(items[-1]["name"])}
    if source == "catalogue":
        return {"items": items, "next_page_token": None}
    room = page_size - len(items)
    mine = select(Vessel).where(Vessel.org_id == org_id)
    if room == 0:  # a page of catalogue vessels: the next one starts with the organisation's
        more = session.scalars(mine.limit(1)).first() is not None
        return {"items": items, "next_page_token": encode_name_token(items[-1]["name"]) if more else None}
    rows = list(session.scalars(paginate(mine, Vessel, room, None if in_catalogue else page_token)))
    rows, token = split_page(rows, room)
    return {"items": items + [vessel_out(r) for r in rows], "next_page_token": token}


def not_found(vessel_id: str) -> NotFound:
    return NotFound(f"no vessel with id {vessel_id!r}")

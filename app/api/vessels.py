"""``/v1/vessels`` (an organisation's vessels) and ``/v1/catalogue/vessels`` (built-in, readable by all)."""
from __future__ import annotations

import json
from typing import Literal

from fastapi import APIRouter, Depends, Query, Request
from fastapi.concurrency import run_in_threadpool
from sqlalchemy.orm import Session

from .. import idempotency
from ..core import vessels
from ..core.settings import Settings
from ..problems import JSON_HINT, Problem, not_json_rule, responses, validation_problem
from ..schemas.vessels import CatalogueList, VesselOut, VesselPage
from .deps import Principal, current_principal, get_session, get_settings, idempotency_key, page_size

router = APIRouter(tags=["vessels"])

_BODY_DOC = {
    "requestBody": {
        "required": True,
        "description": "A vessel definition (docs/vessel-format.md) as JSON, or multipart with the parts "
        "'definition' (the JSON text) and 'mesh' (the hull mesh file: .stl, .gdf or .csv, optionally .gz). "
        "A definition may not name a file on the server.",
        "content": {
            "application/json": {"schema": {"type": "object"}, "example": {
                "name": "my ship", "lpp_m": 364.9, "beam_m": 57.0, "draft_m": 17.0, "depth_m": 30.0, "gm_m": 5.0,
                "hull": {"parametric": "container", "block_coefficient": 0.687, "waterplane_coefficient": 0.8126,
                         "midship_coefficient": 0.984, "lcb_m": -5.65, "lcf_m": -16.44, "if_m4": 1.38e8,
                         "bulb": {"length_m": 9.1, "area_ratio": 0.08, "height_ratio": 0.7},
                         "transom": {"immersion_ratio": 0.08, "width_ratio": 0.4, "section_coefficient": 0.9,
                                     "keel_rise_ratio": 0.25},
                         "flare_ratio": 0.5}}},
            "multipart/form-data": {
                "schema": {
                    "type": "object",
                    "required": ["definition", "mesh"],
                    "properties": {
                        "definition": {"type": "string", "description": "Vessel definition JSON"},
                        "mesh": {"type": "string", "format": "binary"},
                    },
                }
            },
        },
    }
}


def _parse_json(data: str | bytes, field: str) -> object:
    """JSON text -> value; 422 on ``field`` when it is not JSON or nests too deeply for the parser
    (``json`` raises RecursionError past ~1000 levels: a hostile body, not a server error)."""
    try:
        return json.loads(data)
    except json.JSONDecodeError as exc:
        raise validation_problem(field, not_json_rule(exc.msg, exc.doc, exc.pos)) from None
    except UnicodeDecodeError as exc:
        raise validation_problem(field, f"is not JSON: {exc}") from None
    except RecursionError:
        raise validation_problem(
            field, f"nested deeper than {vessels.MAX_DEFINITION_DEPTH} levels") from None


async def _read_vessel_request(request: Request) -> tuple[object, tuple[str | None, bytes] | None, bytes]:
    """(definition, upload or None, bytes to hash for idempotency)."""
    ctype = request.headers.get("content-type", "").lower()
    if ctype.startswith("multipart/form-data"):
        form = await request.form(max_files=1, max_fields=4)
        text = form.get("definition")
        mesh = form.get("mesh")
        if not isinstance(text, str):
            raise validation_problem("definition", "the multipart part 'definition' (vessel JSON text) is required")
        if mesh is None or isinstance(mesh, str):
            raise validation_problem("mesh", "the multipart part 'mesh' (a file) is required")
        definition = _parse_json(text, "definition")
        data = await mesh.read()
        return definition, (mesh.filename, data), text.encode() + b"\0" + data
    if ctype.startswith("application/json") or not ctype:
        raw = await request.body()
        if not raw:
            raise validation_problem("body", "a vessel definition is required")
        return _parse_json(raw, "body"), None, raw
    raise Problem(415, f"{JSON_HINT}, or multipart/form-data with a mesh; not {ctype!r}")


@router.post(
    "/v1/vessels",
    status_code=201,
    response_model=VesselOut,
    summary="Define a vessel (parametric, or with an uploaded mesh); answered with its hydrostatics",
    responses={201: {"headers": {"Location": {"schema": {"type": "string"}}}}, **responses(401, 413, 415, 422)},
    openapi_extra=_BODY_DOC,
)
async def create_vessel(
    request: Request,
    principal: Principal = Depends(current_principal),
    session: Session = Depends(get_session),
    settings: Settings = Depends(get_settings),
    key: str | None = Depends(idempotency_key),
):
    definition, upload, raw = await _read_vessel_request(request)
    req_hash = idempotency.request_hash("POST", request.url.path, raw)

    def work():
        replay = idempotency.lookup(session, principal.org_id, key, req_hash)
        if replay is not None:
            return replay
        row = vessels.create_vessel(session, principal.org_id, definition, settings, upload)
        response, _ = idempotency.commit_answer(
            session, principal.org_id, key, req_hash, 201, vessels.vessel_out(row),
            {"Location": f"/v1/vessels/{row.id}"},
        )
        return response

    return await run_in_threadpool(work)


@router.get("/v1/vessels", response_model=VesselPage,
            summary="The vessels you may name: the catalogue (by name), then your organisation's (newest first)",
            responses=responses(401, 422))
def list_vessels(
    page_token: str | None = Query(default=None, max_length=500),
    source: Literal["catalogue", "organisation"] | None = Query(
        default=None, description="Only the catalogue's vessels, or only your organisation's"),
    size: int = Depends(page_size),
    principal: Principal = Depends(current_principal),
    session: Session = Depends(get_session),
):
    return vessels.list_vessels(session, principal.org_id, size, page_token, source)


@router.get(
    "/v1/vessels/{vessel_id}",
    response_model=VesselOut,
    summary="One of your vessels (or a catalogue vessel by name)",
    responses=responses(401, 404, 503),
)
def get_vessel(vessel_id: str, principal: Principal = Depends(current_principal),
               session: Session = Depends(get_session)):
    row = vessels.get_own_vessel(session, principal.org_id, vessel_id)
    if row is not None:
        return vessels.vessel_out(row)
    if vessel_id in vessels.catalogue_names():
        return vessels.catalogue_out(vessel_id)
    raise vessels.not_found(vessel_id)


@router.get("/v1/catalogue/vessels", response_model=CatalogueList, summary="The built-in vessels",
            responses=responses(401))
def list_catalogue(principal: Principal = Depends(current_principal)):
    return {"items": [{"name": n, "href": f"/v1/catalogue/vessels/{n}"} for n in vessels.catalogue_names()]}


@router.get(
    "/v1/catalogue/vessels/{name}",
    response_model=VesselOut,
    summary="A built-in vessel's definition and hydrostatics",
    responses=responses(401, 404, 503),
)
def get_catalogue_vessel(name: str, principal: Principal = Depends(current_principal)):
    if name not in vessels.catalogue_names():
        raise Problem(404, f"no catalogue vessel named {name!r}")
    return vessels.catalogue_out(name)

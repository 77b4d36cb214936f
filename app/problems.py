"""RFC 9457 problem details: every 4xx/5xx answer is ``application/problem+json``.

A problem body has ``type`` (a URI reference naming the kind of problem,
relative to the service: ``/problems/<slug>``), ``title`` (short, the same for
every problem of that type), ``status``, ``detail`` (this occurrence),
``instance`` (the request path) and, for validation problems, ``errors``: a
list of ``{field, rule}`` with ``field`` a dotted path into the request
(``canal.width_m``, ``offsets_m.2``, ``X-API-Key``).

Routes raise :class:`Problem`; the core raises :class:`solvers.errors.InputError`
(422) and the domain errors of :mod:`app.core.errors` (:func:`domain_problem`:
404, 409, 503); :func:`install` registers the handlers that turn those, FastAPI's
request validation, unknown routes and unexpected errors into problem bodies.
:func:`responses` declares them in the OpenAPI spec.
"""
from __future__ import annotations

import logging
from collections.abc import Mapping, Sequence
from typing import Any

from fastapi import FastAPI, Request
from fastapi.exceptions import RequestValidationError
from fastapi.responses import JSONResponse
from pydantic import BaseModel, Field
from sqlalchemy.exc import OperationalError
from starlette.exceptions import HTTPException as StarletteHTTPException
from starlette.routing import Match

from solvers.errors import InputError

from .core.errors import Conflict, DomainError, NotFound, Unavailable

log = logging.getLogger("fairway.api")

MEDIA_TYPE = "application/problem+json"

# status -> (type slug, title) for problems raised without a specific type
_DEFAULTS: dict[int, tuple[str, str]] = {
    400: ("bad-request", "Bad request"),
    401: ("unauthorized", "Missing or invalid API key"),
    403: ("forbidden", "Forbidden"),
    404: ("not-found", "Not found"),
    405: ("method-not-allowed", "Method not allowed"),
    409: ("conflict", "Conflict"),
    413: ("payload-too-large", "Request too large"),
    415: ("unsupported-media-type", "Unsupported media type"),
    422: ("validation-error", "Invalid request"),
    500: ("internal-error", "Internal server error"),
    501: ("not-implemented", "Not implemented"),
    503: ("unavailable", "Service unavailable"),
}


class FieldError(BaseModel):
    field: str = Field(description="Dotted path of the offending input, e.g. canal.width_m or offsets_m.2")
    rule: str = Field(description="The rule it broke")


class ProblemDetail(BaseModel):
    """RFC 9457 problem details."""

    type: str = Field(description="URI reference naming the problem type, e.g. /problems/validation-error")
    title: str
    status: int
    detail: str
    instance: str = Field(description="Path of the request that caused it")
    errors: list[FieldError] | None = Field(default=None, description="Validation problems, one per field")


class Problem(Exception):
    """An error answered as problem+json."""

    def __init__(
        self,
        status: int,
        detail: str,
        *,
        slug: str | None = None,
        title: str | None = None,
        errors: list[dict[str, str]] | None = None,
        headers: dict[str, str] | None = None,
    ):
        default_slug, default_title = _DEFAULTS.get(status, ("error", "Error"))
        self.status = status
        self.detail = detail
        self.slug = slug or default_slug
        self.title = title or default_title
        self.errors = errors
        self.headers = headers or {}
        super().__init__(detail)


def validation_problem(field: str, rule: str) -> Problem:
    return Problem(422, f"{field}: {rule}", errors=[{"field": field, "rule": rule}])


#: HTTP status of each domain error of the core.
DOMAIN_STATUS: dict[type[DomainError], int] = {NotFound: 404, Conflict: 409, Unavailable: 503}


def domain_problem(exc: DomainError) -> Problem:
    """The problem answering a domain error: its status, its ``code`` as the type's slug and its
    title (else the status's defaults), its detail."""
    status = next(s for cls, s in DOMAIN_STATUS.items() if isinstance(exc, cls))
    return Problem(status, exc.detail, slug=exc.code, title=exc.title)


def problem_body(problem: Problem, instance: str) -> dict[str, Any]:
    body: dict[str, Any] = {
        "type": f"/problems/{problem.slug}",
        "title": problem.title,
        "status": problem.status,
        "detail": problem.detail,
        "instance": instance,
    }
    if problem.errors is not None:
        body["errors"] = problem.errors
    return body


def problem_response(request: Request, problem: Problem) -> JSONResponse:
    return JSONResponse(
        problem_body(problem, request.url.path),
        status_code=problem.status,
        media_type=MEDIA_TYPE,
        headers=problem.headers,
    )


_SOURCES = ("body", "query", "path", "header", "cookie")


def field_errors(errors: Sequence[Mapping[str, Any]], prefix: str = "") -> list[dict[str, str]]:
    """``{field, rule}`` from pydantic error dicts: dotted field (under ``prefix``), plain rule."""
    out = []
    for err in errors:
        loc = [str(p) for p in err.get("loc", ())
               # union-branch tags pydantic adds ("function-after[...]", "literal['inf']", "float")
               if not (isinstance(p, str) and ("[" in p or p in ("float", "int", "str")))]
        if not prefix and len(loc) > 1 and loc[0] in _SOURCES:
            loc = loc[1:]
        field = ".".join([prefix, *loc] if prefix else loc) or prefix or "body"
        rule = str(err.get("msg", "invalid")).removeprefix("Value error, ")
        out.append({"field": field, "rule": rule})
    return out


def not_json_rule(msg: str, doc: str | bytes, pos: int) -> str:
    """The rule of a body that is not JSON: the parser's message at line and column (1-based)."""
    text = doc.decode("utf-8", "replace") if isinstance(doc, bytes) else str(doc)
    pos = max(0, min(int(pos), len(text)))
    line = text.count("\n", 0, pos) + 1
    column = pos - (text.rfind("\n", 0, pos) + 1) + 1
    return f"is not JSON: {msg} at line {line}, column {column}"


JSON_HINT = "send the body as JSON with the header Content-Type: application/json"


def errors_from_validation(exc: RequestValidationError, content_type: str = "") -> list[dict[str, str]]:
    """``{field, rule}`` of a request's validation errors. A body that is not JSON is named ``body``
    with the line and column (FastAPI's own error names the character offset as the field); a body
    sent without the JSON content type (FastAPI then does not parse it) gets a hint."""
    raw = list(exc.errors())
    for err in raw:
        loc = tuple(err.get("loc", ()))
        if err.get("type") == "json_invalid" and loc[:1] == ("body",):
            pos = loc[1] if len(loc) > 1 and isinstance(loc[1], int) else 0
            msg = (err.get("ctx") or {}).get("error", "invalid JSON")
            return [{"field": "body", "rule": not_json_rule(msg, getattr(exc, "body", "") or "", pos)}]
        if loc == ("body",) and not content_type.lower().startswith("application/json"):
            got = f"got Content-Type {content_type!r}" if content_type else "no Content-Type header was sent"
            return [{"field": "body", "rule": f"{JSON_HINT} ({got})"}]
    return field_errors(raw)


_METHODS = ("GET", "HEAD", "POST", "PUT", "PATCH", "DELETE", "OPTIONS")


def allowed_methods(request: Request) -> list[str]:
    """Every method some route serves at this request's path (Starlette's 405 names only the first
    route's, e.g. POST for /v1/squat-studies, which also answers GET)."""
    routes = request.app.router.routes
    return [m for m in _METHODS
            if any(r.matches({**request.scope, "method": m})[0] == Match.FULL for r in routes)]


def install(app: FastAPI) -> None:
    """Register the exception handlers that answer problem+json."""

    @app.exception_handler(Problem)
    async def _problem(request: Request, exc: Problem):
        return problem_response(request, exc)

    @app.exception_handler(DomainError)
    async def _domain_error(request: Request, exc: DomainError):
        return problem_response(request, domain_problem(exc))

    @app.exception_handler(InputError)
    async def _input_error(request: Request, exc: InputError):
        return problem_response(request, validation_problem(exc.field, exc.rule))

    @app.exception_handler(RequestValidationError)
    async def _validation(request: Request, exc: RequestValidationError):
        errors = errors_from_validation(exc, request.headers.get("content-type", ""))
        detail = "; ".join(f"{e['field']}: {e['rule']}" for e in errors)
        return problem_response(request, Problem(422, detail, errors=errors))

    @app.exception_handler(StarletteHTTPException)
    async def _http(request: Request, exc: StarletteHTTPException):
        detail = exc.detail if isinstance(exc.detail, str) else str(exc.detail)
        headers = dict(exc.headers or {})
        if exc.status_code == 400:
            # FastAPI's undecodable body, Starlette's malformed multipart: an invalid request body
            return problem_response(request, validation_problem("body", detail))
        if exc.status_code == 405:
            headers["Allow"] = ", ".join(allowed_methods(request))
        return problem_response(request, Problem(exc.status_code, detail, headers=headers))

    @app.exception_handler(OperationalError)
    async def _database_unavailable(request: Request, exc: OperationalError):
        # the database does not answer or cannot write (PostgreSQL down, SQLite disk full or read-only):
        # the service is unavailable, not broken; the driver's text stays in the log
        log.error("database unavailable on %s %s: %s", request.method, request.url.path, exc.orig)
        return problem_response(request, Problem(
            503, "the database is not answering or cannot write; try again later",
            slug="database-unavailable", title="Database unavailable", headers={"Retry-After": "30"}))

    @app.exception_handler(Exception)
    async def _unexpected(request: Request, exc: Exception):
        log.exception("unhandled error on %s %s", request.method, request.url.path)
        return problem_response(request, Problem(500, "an unexpected error occurred; it has been logged"))


def responses(*statuses: int) -> dict[int | str, dict[str, Any]]:
    """OpenAPI ``responses=`` entries declaring problem+json answers (500, and 503 for an unavailable
    database, always included)."""
    out: dict[int | str, dict[str, Any]] = {}
    for status in sorted({*statuses, 500, 503}):
        _, title = _DEFAULTS.get(status, ("error", "Error"))
        out[status] = {
            "description": title,
            "content": {MEDIA_TYPE: {"schema": {"$ref": "#/components/schemas/ProblemDetail"}}},
        }
    return out


def rewrite_default_validation(spec: dict[str, Any]) -> None:
    """Replace FastAPI's default 422 (``HTTPValidationError``, application/json) by problem+json."""
    problem = {MEDIA_TYPE: {"schema": {"$ref": "#/components/schemas/ProblemDetail"}}}
    for ops in spec.get("paths", {}).values():
        for op in ops.values():
            for code, resp in op.get("responses", {}).items():
                if str(code)[0] in "45" and "application/json" in resp.get("content", {}):
                    resp["content"] = dict(problem)
                    resp["description"] = _DEFAULTS.get(int(code), ("", resp.get("description", "")))[1]
    schemas = spec.get("components", {}).get("schemas", {})
    for name in ("HTTPValidationError", "ValidationError"):
        schemas.pop(name, None)

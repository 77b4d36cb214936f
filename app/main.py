"""The FastAPI application: ``create_app(settings=None)``.

``uvicorn --factory app.main:create_app`` (what ``fairway serve`` runs) builds
it from the environment; tests pass their own :class:`~app.core.settings.Settings`.
The app does not migrate the database: ``fairway serve`` / ``fairway db
upgrade`` call :func:`app.migrate.upgrade` first.
"""
from __future__ import annotations

from importlib.metadata import PackageNotFoundError, version

from fastapi import FastAPI
from fastapi.middleware.cors import CORSMiddleware
from fastapi.openapi.utils import get_openapi
from fastapi_offline import FastAPIOffline

from . import problems
from .core import upload_check
from .core.db import database
from .core.settings import Settings, load_settings
from .limits import BodyLimitMiddleware
from .ratelimit import RateLimitMiddleware

DESCRIPTION = """\
Operational limits for ships: squat on an off-centre track in a canal
(allowable speed versus track offset for a required keel clearance), and
seakeeping campaigns of a small vessel with water on deck (Monte Carlo over
loadings, sea states and headings: the largest safe Hs per Tz and heading),
and transit plans (probability of touching the bottom per departure along a
route of legs under a tide: go or no-go, tidal windows, maximum draught).

Authenticate with an organisation's key in the `X-API-Key` header
(`fairway keys create --org NAME`). Studies run asynchronously: a POST answers
202 with a `Location` to poll. Errors are `application/problem+json`
(RFC 9457). Units are SI and named in every field (`_m`, `_m_s`, `_s`);
degrees only where the name says `_deg`. Limits and settings: docs/service.md.
"""


def _version() -> str:
    try:
        return version("fairway")
    except PackageNotFoundError:  # pragma: no cover - source checkout without install
        return "0"


def create_app(settings: Settings | None = None) -> FastAPI:
    settings = settings or load_settings()
    # Swagger UI (/docs) and ReDoc (/redoc) with their scripts and styles served from the fastapi-offline
    # package under /static-offline-docs: they work where the network is closed (no CDN).
    app = FastAPIOffline(
        title="Fairway",
        version=_version(),
        description=DESCRIPTION,
        openapi_url="/openapi.json",
        docs_url="/docs",
        redoc_url="/redoc",
    )
    app.state.settings = settings
    app.state.db = database(settings)
    upload_check.warm()  # the mesh-checking child process starts now, not at the first upload

    problems.install(app)

    # Imported here, not at the top: `fairway serve` imports this module for create_app before its
    # uvicorn API processes start, and with the routers (solvers, matplotlib) loaded in that
    # supervisor a respawned API process and multiprocessing's resource tracker outlived
    # `fairway serve --api-processes 2` (tests/hardening/test_api_processes.py).
    from . import dashboard  # noqa: PLC0415 see above
    from .api import (  # noqa: PLC0415 see above
        batches,
        downloads,
        health,
        jobs,
        plots,
        seakeeping,
        squat_studies,
        transit_plans,
        vessels,
    )

    for module in (health, vessels, squat_studies, plots, downloads, seakeeping, transit_plans, batches, jobs):
        app.include_router(module.router)
    dashboard.install(app)

    # Outermost first: CORS (only when origins are configured), the rate limits, then the body bound.
    app.add_middleware(BodyLimitMiddleware, settings=settings)
    app.add_middleware(RateLimitMiddleware, settings=settings)
    if settings.cors_origin_list:
        app.add_middleware(
            CORSMiddleware,
            allow_origins=settings.cors_origin_list,
            allow_methods=["GET", "POST"],
            allow_headers=["X-API-Key", "Content-Type", "Idempotency-Key"],
            expose_headers=["Location"],
        )

    def openapi():
        if app.openapi_schema is None:
            schema = get_openapi(
                title=app.title, version=app.version, description=app.description, routes=app.routes
            )
            components = schema.setdefault("components", {}).setdefault("schemas", {})
            problem = problems.ProblemDetail.model_json_schema(ref_template="#/components/schemas/{model}")
            components.update(problem.pop("$defs", {}))
            components["ProblemDetail"] = problem
            problems.rewrite_default_validation(schema)
            app.openapi_schema = schema
        return app.openapi_schema

    app.openapi = openapi  # type: ignore[method-assign]  # FastAPI's documented hook for a custom schema
    return app

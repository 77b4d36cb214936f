"""Dependencies shared by the routes: settings, session, caller, page size.

The ones that do no I/O are ``async def``: FastAPI runs a plain ``def`` dependency in the
thread pool (a hop, two thread switches, per request), an ``async`` one in the event loop."""
from __future__ import annotations

from fastapi import Depends, Header, Query, Request

from ..auth import Principal, current_principal, get_session
from ..core.settings import Settings
from ..problems import validation_problem

__all__ = ["Principal", "current_principal", "get_session", "get_settings", "page_size", "idempotency_key"]


async def get_settings(request: Request) -> Settings:
    return request.app.state.settings


async def page_size(
    page_size: int | None = Query(default=None, ge=1, description="Items per page (at most FAIRWAY_MAX_PAGE_SIZE)"),
    settings: Settings = Depends(get_settings),
) -> int:
    if page_size is None:
        return min(settings.default_page_size, settings.max_page_size)
    if page_size > settings.max_page_size:
        raise validation_problem("page_size", f"at most {settings.max_page_size}")
    return page_size


async def idempotency_key(
    key: str | None = Header(
        default=None,
        alias="Idempotency-Key",
        min_length=1,
        max_length=255,
        description="Repeat a POST safely: the same key and body replay the first answer",
    ),
) -> str | None:
    return key


"""Rate limits: an ASGI middleware answering 429 problem+json with ``Retry-After``.

Three moving-window limits (the ``limits`` library), each a setting in the
``limits`` notation (``"600/minute"``, ``"20/minute;200/hour"``):

``rate_limit_per_client``  every request of one client address;
``rate_limit_per_key``     every request carrying one ``X-API-Key`` (counted by
                           the key's sha256, never the key itself);
``rate_limit_auth_failures`` answers 401 to one client address: once it is
                           used up, that client's requests are all refused
                           (429) until the window moves on: a key guesser gets
                           a handful of tries a minute, not thousands.

``/healthz`` is not limited (probes). Counters live in
``rate_limit_storage_url``: unset, in this process's memory (the embedded
default; with ``--api-processes N`` each process counts apart, so the
effective limits are up to N times higher), or Redis
(``redis://host:6379/1``: shared by every API process and machine). The
client address is the connection's peer; behind a proxy run uvicorn with
``--forwarded-allow-ips`` so that it is the client's.
"""
from __future__ import annotations

import hashlib
import json
import logging
import math
import time

from limits import parse_many
from limits.storage import storage_from_string
from limits.strategies import MovingWindowRateLimiter
from starlette.concurrency import run_in_threadpool
from starlette.types import ASGIApp, Receive, Scope, Send

from .core.settings import Settings
from .problems import MEDIA_TYPE, Problem, problem_body

log = logging.getLogger("fairway.api")

#: Paths never limited.
EXEMPT_PATHS = frozenset({"/healthz"})


class RateLimiter:
    """The three limits of ``settings`` over one storage (shared by every request of this process)."""

    def __init__(self, settings: Settings):
        url = settings.rate_limit_storage_url or "memory://"
        self.in_memory = url.startswith("memory://")
        self.storage = storage_from_string(url)
        self.strategy = MovingWindowRateLimiter(self.storage)
        self.per_client = parse_many(settings.rate_limit_per_client)
        self.per_key = parse_many(settings.rate_limit_per_key)
        self.auth_failures = parse_many(settings.rate_limit_auth_failures)

    def _retry_after_s(self, items, *ids: str) -> int:
        now = time.time()
        resets = [self.strategy.get_window_stats(item, *ids).reset_time for item in items]
        return max(1, math.ceil(max(resets) - now))

    def check(self, client: str, key: str | None) -> tuple[str, int] | None:
        """Count this request; (what was exceeded, Retry-After s) if it must be refused, else None."""
        used_up = [item for item in self.auth_failures if not self.strategy.test(item, "auth-failures", client)]
        if used_up:
            return ("too many failed authentications from this client",
                    self._retry_after_s(used_up, "auth-failures", client))
        for item in self.per_client:
            if not self.strategy.hit(item, "client", client):
                return f"more than {item} requests from this client", self._retry_after_s([item], "client", client)
        if key is not None:
            digest = hashlib.sha256(key.encode("utf-8", "surrogateescape")).hexdigest()[:32]
            for item in self.per_key:
                if not self.strategy.hit(item, "key", digest):
                    return f"more than {item} requests with this API key", self._retry_after_s([item], "key", digest)
        return None

    def failed_authentication(self, client: str) -> None:
        for item in self.auth_failures:
            self.strategy.hit(item, "auth-failures", client)


class RateLimitMiddleware:
    def __init__(self, app: ASGIApp, settings: Settings):
        self.app = app
        self.enabled = settings.rate_limit_enabled
        self.limiter = RateLimiter(settings) if self.enabled else None

    async def _call(self, fn, *args):
        """The limiter's calls: direct in memory, in a thread for a network storage (Redis)."""
        assert self.limiter is not None  # __call__ calls the limiter only when it is enabled
        if self.limiter.in_memory:
            return fn(*args)

        return await run_in_threadpool(fn, *args)

    async def _refuse(self, scope, send, why: str, retry_after_s: int) -> None:
        problem = Problem(429, f"rate limit: {why}; retry after {retry_after_s} s", slug="rate-limited",
                          title="Too many requests")
        body = json.dumps(problem_body(problem, scope.get("path", ""))).encode()
        await send({"type": "http.response.start", "status": 429,
                    "headers": [(b"content-type", MEDIA_TYPE.encode()), (b"content-length", str(len(body)).encode()),
                                (b"retry-after", str(retry_after_s).encode())]})
        await send({"type": "http.response.body", "body": body})

    async def __call__(self, scope: Scope, receive: Receive, send: Send) -> None:
        limiter = self.limiter  # None when rate limiting is not enabled
        if limiter is None or scope["type"] != "http" or scope.get("path") in EXEMPT_PATHS:
            await self.app(scope, receive, send)
            return
        client = (scope.get("client") or ("unknown", 0))[0]
        key = None
        for name, value in scope.get("headers") or ():
            if name == b"x-api-key":
                key = value.decode("latin-1")
                break
        try:
            refused = await self._call(limiter.check, client, key)
        except Exception as exc:  # storage (Redis) down: serve rather than refuse everyone
            log.warning("rate limit storage unavailable, request not counted: %s", exc)
            refused = None
        if refused is not None:
            await self._refuse(scope, send, *refused)
            return
        status: list[int] = []

        async def watch(message):
            if message["type"] == "http.response.start":
                status.append(message["status"])
            await send(message)

        await self.app(scope, receive, watch)
        if status and status[0] == 401:
            try:
                await self._call(limiter.failed_authentication, client)
            except Exception as exc:
                log.warning("rate limit storage unavailable, failure not counted: %s", exc)

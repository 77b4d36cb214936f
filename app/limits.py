"""Request body bounds: an ASGI middleware answering 413 problem+json.

JSON bodies are limited to ``settings.max_body_bytes``; multipart bodies (mesh
uploads) to ``settings.max_upload_bytes``. A declared ``Content-Length`` over
the limit is refused before reading; otherwise the body is read up to the
limit (chunked bodies included) and replayed to the application.
"""
from __future__ import annotations

import json

from starlette.types import ASGIApp, Receive, Scope, Send

from .core.settings import Settings
from .problems import MEDIA_TYPE, Problem, problem_body


class BodyLimitMiddleware:
    def __init__(self, app: ASGIApp, settings: Settings):
        self.app = app
        self.settings = settings

    def _limit(self, scope) -> int:
        headers = dict(scope.get("headers") or [])
        ctype = headers.get(b"content-type", b"").decode("latin-1").lower()
        if ctype.startswith("multipart/"):
            return self.settings.max_upload_bytes
        return self.settings.max_body_bytes

    async def _too_large(self, scope, send, limit: int) -> None:
        problem = Problem(413, f"request body exceeds the limit of {limit} bytes")
        body = json.dumps(problem_body(problem, scope.get("path", ""))).encode()
        await send(
            {
                "type": "http.response.start",
                "status": 413,
                "headers": [(b"content-type", MEDIA_TYPE.encode()), (b"content-length", str(len(body)).encode())],
            }
        )
        await send({"type": "http.response.body", "body": body})

    async def __call__(self, scope: Scope, receive: Receive, send: Send) -> None:
        if scope["type"] != "http" or scope.get("method") in ("GET", "HEAD", "OPTIONS"):
            await self.app(scope, receive, send)
            return
        limit = self._limit(scope)
        headers = dict(scope.get("headers") or [])
        declared = headers.get(b"content-length")
        if declared is not None:
            try:
                if int(declared) > limit:
                    await self._too_large(scope, send, limit)
                    return
            except ValueError:
                pass
        chunks: list[bytes] = []
        size = 0
        while True:
            message = await receive()
            if message["type"] == "http.disconnect":
                return
            chunk = message.get("body", b"")
            size += len(chunk)
            if size > limit:
                await self._too_large(scope, send, limit)
                return
            chunks.append(chunk)
            if not message.get("more_body", False):
                break
        body = b"".join(chunks)
        replayed = False

        async def replay():
            nonlocal replayed
            if not replayed:
                replayed = True
                return {"type": "http.request", "body": body, "more_body": False}
            return await receive()

        await self.app(scope, replay, send)

"""``Idempotency-Key`` on POST: the same key and body replay the first answer.

Per organisation, a key is bound to the first successful (2xx) answer given
for it: its status, JSON body and ``Location`` header. A later request with
the same key and the same body (sha256 of method, path and canonical body)
gets that answer again, without doing the work again; the same key with a
different body is a 422 problem on ``Idempotency-Key``. Error answers are not
recorded, so a corrected request may reuse its key. The record is committed
in the same transaction as the work it answers, so a replay never points at
work that was rolled back; a concurrent duplicate loses on the unique
(org_id, key) constraint and replays the winner's answer.
"""
from __future__ import annotations

import hashlib
import json
from typing import Any

from fastapi.encoders import jsonable_encoder
from fastapi.responses import JSONResponse
from sqlalchemy import select
from sqlalchemy.exc import IntegrityError
from sqlalchemy.orm import Session

from .core.models import IdempotencyRecord
from .problems import validation_problem

REPLAYED_HEADERS = ("Location",)


def request_hash(method: str, path: str, body: Any) -> str:
    """sha256 of the request; ``body`` is JSON-able data or bytes."""
    h = hashlib.sha256()
    h.update(method.upper().encode() + b" " + path.encode() + b"\n")
    if isinstance(body, (bytes, bytearray)):
        h.update(bytes(body))
    else:
        h.update(json.dumps(jsonable_encoder(body), sort_keys=True, separators=(",", ":")).encode())
    return h.hexdigest()


def _replay(record: IdempotencyRecord, req_hash: str) -> JSONResponse:
    if record.request_hash != req_hash:
        raise validation_problem(
            "Idempotency-Key", "was already used with a different request; use a new key for a new request"
        )
    headers = dict(record.headers or {})
    headers["Idempotent-Replayed"] = "true"
    return JSONResponse(record.response, status_code=record.status_code, headers=headers)


def lookup(session: Session, org_id: str, key: str | None, req_hash: str) -> JSONResponse | None:
    """The replayed answer when ``key`` was used before (422 problem if for another body), else None."""
    if not key:
        return None
    record = session.scalar(
        select(IdempotencyRecord).where(IdempotencyRecord.org_id == org_id, IdempotencyRecord.key == key)
    )
    return None if record is None else _replay(record, req_hash)


def commit_answer(
    session: Session,
    org_id: str,
    key: str | None,
    req_hash: str,
    status_code: int,
    body: Any,
    headers: dict[str, str] | None = None,
) -> tuple[JSONResponse, bool]:
    """Commit the session's work with the answer recorded under ``key``.

    Returns (response, fresh): ``fresh`` is False when a concurrent request with
    the same key won the race, the work was rolled back and its answer replayed.
    """
    content = jsonable_encoder(body)
    headers = dict(headers or {})
    if key:
        session.add(
            IdempotencyRecord(
                org_id=org_id,
                key=key,
                request_hash=req_hash,
                status_code=status_code,
                response=content,
                headers={k: v for k, v in headers.items() if k in REPLAYED_HEADERS},
            )
        )
    try:
        session.commit()
    except IntegrityError:
        session.rollback()
        replay = lookup(session, org_id, key, req_hash) if key else None
        if replay is None:
            raise
        return replay, False
    return JSONResponse(content, status_code=status_code, headers=headers), True

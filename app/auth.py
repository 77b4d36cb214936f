"""API keys: one organisation per key, stored hashed, shown once.

A key is ``fw_`` followed by 43 url-safe base64 characters (256 random bits).
Its first 12 characters are the ``prefix`` (stored in clear, unique, used to
find the row and to name the key in listings); the row holds the sha256 hex
of the whole key, compared in constant time (``hmac.compare_digest``). A
high-entropy key needs no slow hash: sha256 preimages are out of reach.

Requests carry the key in the ``X-API-Key`` header; a missing, unknown or
revoked key is a 401 problem.
"""
from __future__ import annotations

import hashlib
import hmac
import secrets
from dataclasses import dataclass
from typing import Any

from fastapi import Depends, Request
from fastapi.security import APIKeyHeader
from sqlalchemy import or_, select
from sqlalchemy.orm import Session
from starlette.concurrency import run_in_threadpool

from .core.models import ApiKey, Organisation, utcnow
from .problems import Problem

KEY_PREFIX = "fw_"
PREFIX_CHARS = 12
HEADER = "X-API-Key"

api_key_header = APIKeyHeader(name=HEADER, auto_error=False, description="An organisation's API key")


def hash_key(key: str) -> str:
    return hashlib.sha256(key.encode("utf-8")).hexdigest()


def generate_key() -> str:
    return KEY_PREFIX + secrets.token_urlsafe(32)


@dataclass(frozen=True)
class Principal:
    """Who is calling: the organisation and the key used."""

    org_id: str
    key_id: str


def create_key(session: Session, org_name: str) -> tuple[ApiKey, str]:
    """Create a key for organisation ``org_name`` (created if new). Returns (row, plaintext key).

    The plaintext key exists only in the return value: show it once.
    """
    org_name = org_name.strip()
    if not org_name:
        raise ValueError("org: must not be empty")
    org = session.scalar(select(Organisation).where(Organisation.name == org_name))
    if org is None:
        org = Organisation(name=org_name)
        session.add(org)
        session.flush()
    while True:
        key = generate_key()
        prefix = key[:PREFIX_CHARS]
        if session.scalar(select(ApiKey.id).where(ApiKey.prefix == prefix)) is None:
            break
    row = ApiKey(org_id=org.id, prefix=prefix, key_hash=hash_key(key))
    session.add(row)
    session.flush()
    return row, key


def revoke_key(session: Session, id_or_prefix: str) -> ApiKey | None:
    """Revoke the key with this id or prefix; None when there is none. Idempotent."""
    row = session.scalar(select(ApiKey).where(or_(ApiKey.id == id_or_prefix, ApiKey.prefix == id_or_prefix)))
    if row is not None and row.revoked_at is None:
        row.revoked_at = utcnow()
    return row


def _well_formed(key: str) -> bool:
    return key.startswith(KEY_PREFIX) and len(key) >= PREFIX_CHARS + 8


def _matches(key: str, key_hash: str | None, revoked_at) -> bool:
    """``key`` hashes to ``key_hash`` (constant-time compare) and is not revoked. ``key_hash`` None:
    no row has the key's prefix; the same work is done, so timing does not reveal which prefixes exist."""
    if key_hash is None:
        hmac.compare_digest(hash_key(key), "0" * 64)
        return False
    return hmac.compare_digest(hash_key(key), key_hash) and revoked_at is None


def verify_key(session: Session, key: str) -> ApiKey | None:
    """The valid (unrevoked) key row matching ``key``, or None."""
    if not _well_formed(key):
        return None
    row = session.scalar(select(ApiKey).where(ApiKey.prefix == key[:PREFIX_CHARS]))
    if row is None:
        _matches(key, None, None)
        return None
    return row if _matches(key, row.key_hash, row.revoked_at) else None


def _unauthorized(detail: str) -> Problem:
    return Problem(
        401,
        detail,
        errors=[{"field": HEADER, "rule": detail}],
        headers={"WWW-Authenticate": f'ApiKey header="{HEADER}"'},
    )


async def get_session(request: Request):
    """A database session for one request (closed afterwards, in the thread pool: closing returns
    the connection, a round trip on PostgreSQL).

    An ``async`` generator on purpose: a sync one costs two thread-pool hops per request (enter
    and exit), this one only the exit; creating a session does no I/O. The session is then used
    by the sync dependencies and routes one after another, never by two threads at once."""
    session = request.app.state.db.session()
    try:
        yield session
    finally:
        await run_in_threadpool(session.close)


def authenticate(session: Session, key: str | None) -> Principal:
    """The caller of a request carrying ``key`` (the header's value), else a 401 problem."""
    if not key:
        raise _unauthorized(f"the {HEADER} header is required")
    row = verify_key(session, key.strip())
    if row is None:
        raise _unauthorized("the API key is unknown or revoked")
    return Principal(org_id=row.org_id, key_id=row.id)


def authenticate_with(session: Session, key: str | None, entity, onclause, *options) -> tuple[Principal, Any]:
    """The caller and one row of ``entity`` (or None) in one statement, one database round trip:
    ``api_keys LEFT OUTER JOIN entity ON onclause WHERE api_keys.prefix = <the key's prefix>``.

    The key is checked as :func:`authenticate` checks it (sha256 compared in constant time, a revoked
    key refused) before the row is looked at, so an unknown or revoked key is a 401 whether or not the
    row exists. The check reads the key's row on every request (nothing cached), so a revocation takes
    effect at once in every API process. ``onclause`` must confine ``entity`` to the key's
    organisation (``entity.org_id == ApiKey.org_id``) and to one row; ``options`` are loader options
    for ``entity`` (e.g. ``joinedload`` of a collection, loaded by the same statement)."""
    if not key:
        raise _unauthorized(f"the {HEADER} header is required")
    key = key.strip()
    if not _well_formed(key):
        raise _unauthorized("the API key is unknown or revoked")
    stmt = (select(ApiKey.id, ApiKey.org_id, ApiKey.key_hash, ApiKey.revoked_at, entity)
            .outerjoin(entity, onclause).where(ApiKey.prefix == key[:PREFIX_CHARS]).options(*options))
    result = session.execute(stmt)
    row = (result.unique() if options else result).first()
    matched = _matches(key, None if row is None else row.key_hash, None if row is None else row.revoked_at)
    if not matched or row is None:  # matched is False when row is None (after the same hashing work)
        raise _unauthorized("the API key is unknown or revoked")
    return Principal(org_id=row.org_id, key_id=row.id), row[4]


def current_principal(
    key: str | None = Depends(api_key_header), session: Session = Depends(get_session)
) -> Principal:
    return authenticate(session, key)

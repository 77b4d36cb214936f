"""Keyset pagination, newest first, with an opaque page token.

A page is ordered by (created_at, id) descending; the token encodes the last
row's pair (url-safe base64 of a small JSON object). It carries no filter:
the client passes the same filters with it. A malformed token is a 422 on
``page_token``. A list that starts with named entries before its rows (the
vessel catalogue before an organisation's vessels) continues them with a name
token (:func:`encode_name_token`).
"""
from __future__ import annotations

import base64
import binascii
import json
from datetime import datetime

from sqlalchemy import Select, and_, or_

from solvers.errors import InputError


def _encode(data: dict) -> str:
    raw = json.dumps(data, separators=(",", ":")).encode()
    return base64.urlsafe_b64encode(raw).decode().rstrip("=")


def _decode(token: str) -> dict:
    try:
        data = json.loads(base64.urlsafe_b64decode(token + "=" * (-len(token) % 4)))
        if not isinstance(data, dict):
            raise ValueError("not an object")
        return data
    except (binascii.Error, ValueError, UnicodeDecodeError):
        raise InputError("page_token", "is not a token this service issued") from None


def encode_token(created_at: datetime, row_id: str) -> str:
    return _encode({"c": created_at.isoformat(), "i": row_id})


def encode_name_token(name: str) -> str:
    """The token after the named entry ``name``."""
    return _encode({"n": name})


def decode_name_token(token: str) -> str | None:
    """The name of a name token; None for a row token (422 for neither)."""
    data = _decode(token)
    if "n" in data:
        if not isinstance(data["n"], str):
            raise InputError("page_token", "is not a token this service issued")
        return data["n"]
    return None


def encode_index_token(key: str, index: int) -> str:
    """The token after the row of ``index`` in a list ordered by an integer index (a campaign's
    cells ``"k"``, a plan's departures ``"d"``)."""
    return _encode({key: int(index)})


def decode_index_token(key: str, token: str) -> int:
    """The index of an :func:`encode_index_token` token under ``key`` (422 on ``page_token`` otherwise)."""
    k = _decode(token).get(key)
    if not isinstance(k, int) or isinstance(k, bool) or k < 0:
        raise InputError("page_token", "is not a token this service issued")
    return k


def decode_token(token: str) -> tuple[datetime, str]:
    data = _decode(token)
    try:
        created_at = datetime.fromisoformat(data["c"])
        row_id = str(data["i"])
        if created_at.tzinfo is None:
            raise ValueError("naive")
    except (binascii.Error, ValueError, KeyError, TypeError, UnicodeDecodeError):
        raise InputError("page_token", "is not a token this service issued") from None
    return created_at, row_id


def paginate(query: Select, model, page_size: int, page_token: str | None) -> Select:
    """``query`` restricted to the page after ``page_token``, one extra row to detect a next page."""
    if page_token:
        created_at, row_id = decode_token(page_token)
        query = query.where(
            or_(model.created_at < created_at, and_(model.created_at == created_at, model.id < row_id))
        )
    return query.order_by(model.created_at.desc(), model.id.desc()).limit(page_size + 1)


def split_page(rows: list, page_size: int) -> tuple[list, str | None]:
    """(rows of this page, next token or None)."""
    if len(rows) <= page_size:
        return rows, None
    rows = rows[:page_size]
    last = rows[-1]
    return rows, encode_token(last.created_at, last.id)

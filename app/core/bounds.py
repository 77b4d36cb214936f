"""Bounds on the values inside free-form JSON bodies (vessel and campaign definitions).

The squat-study body is a pydantic model with a bound on every field; vessel
and campaign definitions are validated by the library, which checks meaning,
not size. Before that, every string (and object key) is at most
:data:`MAX_STRING_CHARS` characters, every integer within +-:data:`MAX_INTEGER`
(a 64-bit seed fits) and every number finite (Python's JSON reader accepts
``NaN`` and ``Infinity``), so no value is stored or echoed in an answer at any
size the body limit allows.
"""
from __future__ import annotations

import math
from typing import Any

from solvers.errors import InputError

MAX_STRING_CHARS = 2000
MAX_INTEGER = 2**64 - 1


def check_json_values(value: Any, field: str = "") -> None:
    """InputError (a 422) naming the dotted ``field`` of the first value out of bounds
    (iterative: no recursion limit)."""
    stack = [(field, value)]
    while stack:
        where, v = stack.pop()
        if isinstance(v, str):
            if len(v) > MAX_STRING_CHARS:
                raise InputError(where or "body", f"at most {MAX_STRING_CHARS} characters, got {len(v)}")
        elif isinstance(v, bool) or v is None:
            continue
        elif isinstance(v, int):
            if abs(v) > MAX_INTEGER:
                raise InputError(where or "body", f"integers are at most {MAX_INTEGER} in magnitude")
        elif isinstance(v, float):
            if not math.isfinite(v):
                raise InputError(where or "body", "must be a finite number")
        elif isinstance(v, dict):
            for k, item in v.items():
                key = str(k)
                if len(key) > MAX_STRING_CHARS:
                    raise InputError(where or "body", f"a key longer than {MAX_STRING_CHARS} characters")
                stack.append((f"{where}.{key}" if where else key, item))
        elif isinstance(v, list):
            stack.extend((f"{where}.{i}" if where else str(i), item) for i, item in enumerate(v))

"""Checks of loaded definitions (vessel, hull, arrangement and campaign files).

Bounded numbers, integers, lists and keys; each failure raises
:class:`~solvers.errors.InputError` naming the dotted field path (``prefix.key``,
``tables[2].name``). A number is a JSON number (int or float); a boolean, a
string or a non-finite value is refused. ``lenient`` takes anything float()
takes (numpy scalars, numeric strings), as :func:`solvers.errors.require_finite`
does for the arguments of library functions.
"""
from __future__ import annotations

import math

from .errors import InputError, require_finite


def _bounds(x: float, lo, hi, lo_open: bool, hi_open: bool) -> str | None:
    """The rule ``x`` breaks, None when it lies within the bounds."""
    low = lo is not None and (x <= lo if lo_open else x < lo)
    high = hi is not None and (x >= hi if hi_open else x > hi)
    if not (low or high):
        return None
    if lo is not None and hi is not None:
        return f"must lie in {'(' if lo_open else '['}{lo:g}, {hi:g}{')' if hi_open else ']'}, got {x:g}"
    if low:
        return f"must be {'>' if lo_open else '>='} {lo:g}, got {x:g}"
    return f"must be {'<' if hi_open else '<='} {hi:g}, got {x:g}"


def number(field: str, value, lo=None, hi=None, *, lo_open: bool = False, hi_open: bool = False,
           integer: bool = False, lenient: bool = False):
    """``value`` as float (int with ``integer``) if it is a finite number within [lo, hi]
    (either end open, either bound None for none)."""
    if lenient:
        x = require_finite(field, value)
    else:
        if isinstance(value, bool) or not isinstance(value, (int, float)):
            raise InputError(field, f"must be a number, got {value!r}")
        try:
            x = float(value)
        except OverflowError:
            raise InputError(field, "must be a finite number (too large for a float)") from None
        if not math.isfinite(x):
            raise InputError(field, "must be finite")
    if integer and x != int(x):
        raise InputError(field, f"must be an integer, got {value!r}")
    rule = _bounds(x, lo, hi, lo_open, hi_open)
    if rule:
        raise InputError(field, rule)
    return int(x) if integer else x


def number_at(d: dict, key: str, prefix: str, default=None, lo=None, hi=None, *, lo_open: bool = False,
              hi_open: bool = False, allow_none: bool = False):
    """:func:`number` of ``d[key]`` (field ``prefix.key``); a missing or null entry gives
    ``default`` (as float; None only with ``allow_none``), unchecked, or "is required"."""
    field = f"{prefix}.{key}" if prefix else key
    if key not in d or d[key] is None:
        if default is None:
            if allow_none:
                return None
            raise InputError(field, "is required")
        return float(default)
    return number(field, d[key], lo, hi, lo_open=lo_open, hi_open=hi_open)


def integer(field: str, value, lo: int, hi: int, *, int_only: bool = False) -> int:
    """``value`` as int if it is a whole number in [lo, hi]; with ``int_only`` a float
    (``12.0``) is refused too. A non-number, non-finite or fractional value is "not an integer"."""
    if (isinstance(value, bool) or not isinstance(value, int if int_only else (int, float))
            or not math.isfinite(value) or float(value) != int(value)):
        raise InputError(field, f"must be an integer, got {value!r}")
    v = int(value)
    if not lo <= v <= hi:
        raise InputError(field, f"must lie in [{lo}, {hi}], got {v}")
    return v


def non_empty_list(field: str, value, max_len: int) -> list:
    """``value`` if it is a list of 1 to ``max_len`` entries."""
    if not isinstance(value, list) or not value:
        raise InputError(field, "must be a non-empty list")
    if len(value) > max_len:
        raise InputError(field, f"at most {max_len} entries")
    return value


def known_keys(prefix: str, d, allowed, *, root: str = "definition") -> None:
    """``d`` is an object whose keys are all in ``allowed``; an unknown key is named as
    ``prefix.key`` (the first in sorted order; ``key`` alone at the top level, prefix ""),
    a non-object as ``prefix`` (``root`` at the top level)."""
    if not isinstance(d, dict):
        raise InputError(prefix or root, "must be an object")
    unknown = sorted(set(d) - set(allowed))
    if unknown:
        raise InputError(f"{prefix}.{unknown[0]}" if prefix else unknown[0],
                         f"unknown key; allowed: {', '.join(sorted(allowed))}")

"""The ``fairway`` command line.

Each sub-command group lives in its own module under ``app.cli`` and exposes
``register(subparsers)``, which adds its parsers and sets ``func`` on them.
Heavy imports (numerics, web stack) happen inside the handlers so that
``fairway --help`` stays fast.
"""
from __future__ import annotations

import argparse
import importlib
import re
import sys

# Sub-command modules, in the order they appear in --help.
COMMAND_MODULES: tuple[str, ...] = (
    "vessel",
    "squat",
    "transit",
    "seakeeping",
    "campaign",
    "service",
    "keys",
    "submit",
    "warm",
)


class CLIError(Exception):
    """An error meant for the user: printed without a traceback, exit code 2."""


# Top-level modules of the optional extras (pyproject.toml): a command run on an install
# without its extra names the extra to install rather than ending in a traceback.
EXTRA_OF_MODULE: dict[str, str] = {
    **dict.fromkeys(
        ("fastapi", "starlette", "uvicorn", "pydantic", "pydantic_settings", "sqlalchemy", "alembic",
         "celery", "kombu", "redis", "psycopg", "multipart", "httpx", "limits", "fastapi_offline"),
        "service",
    ),
    "matplotlib": "plots",
}


def build_parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(
        prog="fairway",
        description="Fairway: operational limits for ships (squat in canals, seakeeping and capsize).",
    )
    sub = parser.add_subparsers(dest="command", metavar="COMMAND")
    for name in COMMAND_MODULES:
        importlib.import_module(f"app.cli.{name}").register(sub)
    return parser


# A comma-separated list of numbers whose first is negative ("-0.92,0", "-1e3,5"): argparse
# takes it for an option (its own negative-number test accepts one number only).
_NEGATIVE_LIST = re.compile(r"-(\d+\.?\d*|\.\d+)([eE][-+]?\d+)?(,\s*[-+]?(\d+\.?\d*|\.\d+)([eE][-+]?\d+)?)*,?")


def attach_negative_lists(argv: list[str]) -> list[str]:
    """``--opt -0.92,0`` -> ``--opt=-0.92,0``, so a list value may start with a minus sign."""
    out: list[str] = []
    for arg in argv:
        prev = out[-1] if out else ""
        if _NEGATIVE_LIST.fullmatch(arg) and "," in arg and prev.startswith("--") and "=" not in prev:
            out[-1] = f"{prev}={arg}"
        else:
            out.append(arg)
    return out


def main(argv: list[str] | None = None) -> int:
    parser = build_parser()
    args = parser.parse_args(attach_negative_lists(sys.argv[1:] if argv is None else list(argv)))
    if not getattr(args, "func", None):
        parser.print_help()
        return 2
    try:
        rc = args.func(args)
    except CLIError as exc:
        print(f"fairway: error: {exc}", file=sys.stderr)
        return 2
    except ValueError as exc:  # library input errors name the field in the message
        print(f"fairway: error: {exc}", file=sys.stderr)
        return 2
    except ModuleNotFoundError as exc:
        extra = EXTRA_OF_MODULE.get((exc.name or "").partition(".")[0])
        if extra is None:
            raise
        print(
            f"fairway: error: `fairway {args.command}` needs the '{extra}' extra (no module {exc.name!r}): "
            f"pip install 'fairway[{extra}]' (from a checkout: pip install -e '.[{extra}]')",
            file=sys.stderr,
        )
        return 2
    return int(rc or 0)


if __name__ == "__main__":  # pragma: no cover
    sys.exit(main())

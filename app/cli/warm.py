"""``fairway warm``: compile the solver's kernels into numba's on-disk cache ahead of the first job.

For images (``RUN fairway warm`` in the Dockerfile) and CI (the README's test
command), and what ``fairway worker`` does itself when it starts (the squat
kernels before it takes jobs, the others in the background). See
:mod:`solvers.warmup` for what each group runs.
"""
from __future__ import annotations

import sys
import time

from solvers.warmup import GROUPS, warm

from . import CLIError


def register(subparsers) -> None:
    p = subparsers.add_parser(
        "warm", help="compile the solver's kernels into the on-disk cache (first study of a fresh install: "
        "minutes of compilation, then under a second)")
    p.add_argument("--only", default=",".join(GROUPS),
                   help=f"comma-separated groups among {', '.join(GROUPS)} (default: all)")
    p.add_argument("--jobs", type=int, default=2, help="processes compiling side by side (default 2)")
    p.set_defaults(func=cmd_warm)


def parse_groups(text: str) -> list[str]:
    groups = [g.strip() for g in text.split(",") if g.strip()]
    bad = [g for g in groups if g not in GROUPS]
    if bad or not groups:
        raise CLIError(f"--only: must be among {', '.join(GROUPS)}, got {text!r}")
    return groups


def cmd_warm(args) -> int:
    if args.jobs < 1:
        raise CLIError(f"--jobs: must be at least 1, got {args.jobs}")
    t = time.perf_counter()
    warm(parse_groups(args.only), jobs=args.jobs, log=lambda msg: print(msg, file=sys.stderr, flush=True))
    print(f"fairway warm: done in {time.perf_counter() - t:.1f} s")
    return 0

"""``fairway transit FILE.json [--json]``: a transit plan (probabilistic under-keel clearance, tidal windows).

The definition format is docs/transits.md; the numerics are
:func:`solvers.transit.plan_transit`. Every per-leg solve (squat per tide
level, hydrodynamics per depth) is cached under ``FAIRWAY_HOME/cache/transit``,
so a second plan with another window or tide within the solved range costs
no new solve. ``--json`` prints the whole answer as one JSON object (keys
``legs``, ``departures``, ``windows``, ``max_draught``, ...); without it a
summary. Progress (each solve) goes to stderr.
"""
from __future__ import annotations

import json
import os
import sys
import time
from pathlib import Path


def cache_dir() -> Path:
    home = Path(os.environ.get("FAIRWAY_HOME", Path.home() / ".fairway"))
    return home / "cache" / "transit"


def register(sub) -> None:
    p = sub.add_parser("transit", help="transit plan: probability of touch per departure, tidal windows, max draught")
    p.add_argument("file", metavar="FILE.json", help="transit definition (docs/transits.md)")
    p.add_argument("--json", action="store_true", help="print one JSON object")
    p.add_argument("--threads", type=int, default=None, help="Capytaine threads (default: its own)")
    p.add_argument("--no-cache", action="store_true", help="solve everything again, store nothing")
    p.set_defaults(func=_run)


def _run(args) -> int:
    from solvers.transit import plan_transit  # noqa: PLC0415 heavy (numba, numpy, scipy): kept out of `fairway --help`, which imports every command module

    t0 = time.monotonic()

    def progress(what: str) -> None:
        print(f"[{time.monotonic() - t0:7.1f} s] {what}", file=sys.stderr, flush=True)

    out = plan_transit(args.file, cache_dir=None if args.no_cache else cache_dir(), progress=progress,
                       n_threads=args.threads)
    if args.json:
        print(json.dumps(out))
        return 0
    c = out["criterion"]
    print(f"{out['transit']}: {out['vessel']} at T fore {out['draught_fore_m']:g} m, aft {out['draught_aft_m']:g} m; "
          f"{len(out['legs'])} legs, {out['transit_time_s'] / 3600:.2f} h; criterion p_touch <= {c['max_p_touch']:g}, "
          f"net UKC >= {c['min_net_ukc_m']:g} m")
    print(f"{'leg':<24} {'length[m]':>10} {'U[m/s]':>7} {'d_CD[m]':>8} {'smax[m]':>8} {'sigma[m]':>9}")
    for lg in out["legs"]:
        smax = [r["sinkage_max_m"] for r in lg["squat"]["results"] if "refused" not in r]
        wr = lg["wave_response"]
        sig = "-" if wr is None else f"{max(max(v) for v in wr['sigma_m'].values()):.3f}"
        print(f"{lg['name'][:24]:<24} {lg['length_m']:10.0f} {lg['speed_m_s']:7.2f} {lg['charted_depth_m']:8.2f} "
              f"{max(smax):8.3f} {sig:>9}")
    n_go = sum(d["go"] for d in out["departures"])
    print(f"{n_go} of {len(out['departures'])} departures go; windows:")
    for w in out["windows"]:
        print(f"  {w['open_utc']} .. {w['close_utc']}")
    md = out.get("max_draught")
    if md:
        if md.get("settled") is False:
            print(f"max draught at {md['departure_utc']}: did not settle in {md['resolves']} re-solves "
                  f"(see max_draught.tried in --json)")
        elif md["max_draught_fore_m"] is None:
            print(f"max draught at {md['departure_utc']}: none passes")
        else:
            print(f"max draught at {md['departure_utc']}: fore {md['max_draught_fore_m']:.3f} m, aft "
                  f"{md['max_draught_aft_m']:.3f} m ({md['hydrodynamics']})")
    return 0

"""``fairway seakeeping run|rao``: one realisation or the RAOs of a vessel.

Both draw a progress bar with time left on stderr (``app.cli.progress``):
``run`` in simulated seconds (after the model is built), ``rao`` in periods.
"""
from __future__ import annotations

import contextlib
import json
import math
import os
import sys
import time
from pathlib import Path

from app.cli.progress import ProgressBar
from solvers.errors import InputError

KNOT_M_S = 1852.0 / 3600.0


def _cache_dir() -> Path:
    home = Path(os.environ.get("FAIRWAY_HOME", Path.home() / ".fairway"))
    return home / "cache" / "hydrodb"


def register(sub) -> None:
    p = sub.add_parser("seakeeping", help="time-domain seakeeping: one realisation, or RAOs")
    s = p.add_subparsers(dest="seakeeping_command", metavar="ACTION")

    def common(q):
        q.add_argument("--vessel", required=True, help="catalogue name or vessel definition file")
        q.add_argument("--kg-m", type=float, required=True, help="centre of gravity above keel (m)")
        q.add_argument("--speed-kn", type=float, default=0.0, help="mean speed (kn)")
        q.add_argument("--hull-panels", type=int, default=1200, help="panels on the whole hull (pressure integration)")
        q.add_argument("--wetted-panels", type=int, default=500, help="panels on the wetted hull (Capytaine)")
        q.add_argument("--no-hydrodynamics", action="store_true",
                       help="skip radiation and diffraction (Froude-Krylov, hydrostatics and water on deck only)")
        q.add_argument("--json", action="store_true", help="print one JSON object")

    r = s.add_parser("run", help="one realisation of an irregular sea with its statistics block")
    common(r)
    r.add_argument("--hs-m", type=float, required=True)
    r.add_argument("--tz-s", type=float, required=True)
    r.add_argument("--heading-deg", type=float, required=True, help="0 following, 90 beam, 180 head seas")
    r.add_argument("--duration-s", type=float, default=1000.0)
    r.add_argument("--seed", type=int, required=True)
    r.add_argument("--dt-s", type=float, default=None, help="RK4 step (s; default the engine's, 0.125 s)")
    r.add_argument("--components", type=int, default=None,
                   help="wave components (default 200, random frequencies in their bands; at least 16)")
    r.add_argument("--timeseries", type=Path, help="write the time series to this CSV file")
    r.set_defaults(func=_run)

    a = s.add_parser("rao", help="response amplitude operators, time domain beside frequency domain")
    common(a)
    a.add_argument("--heading-deg", type=float, required=True)
    a.add_argument("--periods-s", required=True, help="comma-separated wave periods (s)")
    a.set_defaults(func=_rao)
    p.set_defaults(func=lambda args: (p.print_help(), 2)[1])


def _model(args, headings_rad=None):
    from solvers.seakeeping import build_model  # noqa: PLC0415 heavy (numba, numpy, scipy): kept out of `fairway --help`, which imports every command module

    # no bar inside the build (its parts report no progress): say what is being waited for
    hydro = "" if args.no_hydrodynamics else "; the hydrodynamic database takes minutes on first use, then is cached"
    print(f"seakeeping: building the model of {args.vessel}{hydro} ...", file=sys.stderr, flush=True)
    t0 = time.monotonic()
    # with --json nothing but the JSON may reach stdout: whatever the build prints goes to stderr
    with contextlib.redirect_stdout(sys.stderr) if args.json else contextlib.nullcontext():
        model = build_model(args.vessel, kg_m=args.kg_m, speed_m_s=args.speed_kn * KNOT_M_S,
                            hull_panels=args.hull_panels, wetted_panels=args.wetted_panels,
                            hydrodynamics=not args.no_hydrodynamics, headings_rad=headings_rad,
                            cache_dir=_cache_dir())
    print(f"seakeeping: model built in {time.monotonic() - t0:.1f} s", file=sys.stderr, flush=True)
    return model


def _run(args) -> int:
    from solvers.seakeeping.run import check_sea_state, run_realisation  # noqa: PLC0415 heavy (numba, numpy, scipy): kept out of `fairway --help`, which imports every command module

    check_sea_state(args.hs_m, args.tz_s)  # before the (possibly long) model build
    heading = math.radians(args.heading_deg)
    model = _model(args, headings_rad=[heading])
    bar = ProgressBar(args.duration_s) if args.duration_s > 0 else None  # a bad duration: the library says why

    def progress(t_s, duration_s):
        assert bar is not None  # the run is given progress only with a bar
        bar.show(t_s, f"seakeeping: simulated {t_s:.0f}/{duration_s:g} s")

    step = {} if args.dt_s is None else {"dt_s": args.dt_s}  # None: the engine's default step
    result, stats = run_realisation(model, hs_m=args.hs_m, tz_s=args.tz_s, heading_rad=heading,
                                    duration_s=args.duration_s, seed=args.seed,
                                    progress=progress if bar else None, n_components=args.components, **step)
    if bar:
        end = " (stopped: capsized)" if result.capsized else ""
        bar.show(bar.total, f"seakeeping: simulated {result.t_s[-1]:.0f}/{args.duration_s:g} s{end}")
    if args.timeseries:
        import numpy as np  # noqa: PLC0415 heavy (numpy): kept out of `fairway --help`, which imports every command module

        cols = ["t_s", "wave_elevation_m", "surge_m", "sway_m", "heave_m", "roll_rad", "pitch_rad", "yaw_rad",
                "zr_port_m", "zr_starboard_m", "deck_water_m3"]
        data = np.column_stack([result.t_s, result.wave_elevation_m, result.motions, result.relative_deck_m,
                                result.deck_water_m3])
        np.savetxt(args.timeseries, data, delimiter=",", header=",".join(cols), comments="", fmt="%.6g")
    out = {"vessel": args.vessel, "kg_m": args.kg_m, "speed_kn": args.speed_kn, "hs_m": args.hs_m,
           "tz_s": args.tz_s, "heading_deg": args.heading_deg, "duration_s": args.duration_s, "seed": args.seed,
           **stats}
    if args.json:
        json.dump(out, sys.stdout, indent=2)
        print()
    else:
        for k, v in out.items():
            print(f"{k:28s} {v}")
    return 0


def _rao(args) -> int:
    from solvers.seakeeping.rao import DOF_NAMES, frequency_domain_rao, time_domain_rao  # noqa: PLC0415 heavy (numba, numpy, scipy): kept out of `fairway --help`, which imports every command module

    try:
        periods = [float(x) for x in args.periods_s.split(",") if x.strip()]
    except ValueError:
        raise InputError("periods_s", "must be comma-separated numbers") from None
    if not periods or any(not (p > 0 and math.isfinite(p)) for p in periods):
        raise InputError("periods_s", "must be positive finite periods")
    if len(periods) > 20:
        raise InputError("periods_s", "at most 20 periods per call")
    if args.no_hydrodynamics:
        raise InputError("no_hydrodynamics", "an RAO comparison needs the hydrodynamic database")
    heading = math.radians(args.heading_deg)
    model = _model(args, headings_rad=[heading])
    bar = ProgressBar(len(periods))
    bar.show(0, f"seakeeping rao: period 0/{len(periods)}")
    raos = []
    for i, period in enumerate(periods):
        w = 2 * math.pi / period
        fd = frequency_domain_rao(model, w, heading)
        td = time_domain_rao(model, w, heading)
        for j, name in enumerate(DOF_NAMES):
            raos.append({"period_s": period, "dof": name, "time_domain": abs(td[j]), "frequency_domain": abs(fd[j])})
        bar.show(i + 1, f"seakeeping rao: period {i + 1}/{len(periods)}")
    out = {"vessel": args.vessel, "kg_m": args.kg_m, "speed_kn": args.speed_kn, "heading_deg": args.heading_deg,
           "units": "m/m for surge, sway, heave; rad/m for roll, pitch, yaw", "raos": raos}
    if args.json:
        json.dump(out, sys.stdout, indent=2)
        print()
    else:
        for row in raos:
            print(f"{row['period_s']:6.2f} s {row['dof']:6s} td {row['time_domain']:.4g}  "
                  f"fd {row['frequency_domain']:.4g}")
    return 0

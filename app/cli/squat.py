"""``fairway squat``: squat of a ship on off-centre tracks in a canal.

    fairway squat --vessel NAME|FILE (--canal-width-m W --depth-m H | --canal-section FILE.json)
                  --offsets-m 0,75,150,225 [--speed-m-s U] [--speeds-m-s 2,4,6] [--gm-m GM]
                  [--required-ukc-m K] [--mesh coarse|medium|fine] [--json]
                  [--method double_body|free_surface|lifting] [--free-surface-cells-per-lpp N]
                  [--free-surface-cells-per-beam N] [--free-surface-truncation-lpp X]
                  [--drift-deg D]

``--canal-width-m`` and ``--depth-m`` accept ``inf`` (open or deep water).
A section file is ``{"points_y_z_m": [[y, z], ...]}`` (or the bare list),
water frame, from one bank's waterline to the other's. ``--json`` prints
one JSON object, the answer of :func:`solvers.squat.run_squat_study`;
without it a table (and, with ``--speeds-m-s``, a second one per offset and
speed). ``--method free_surface`` solves the free surface at the speed itself
(slower: seconds to a minute an offset, and each of ``--speeds-m-s`` is
solved too, at most 10); the ``--free-surface-*`` options set its grid
(default the solver's) and are refused with the double body. ``--method
lifting`` adds a Kutta wake from the stern (rectangular canals; about 2.4 x
the double body's time) at ``--drift-deg`` (degrees, + bow to port, within
+-12; refused with the other methods); its forces are in the ship's axes and
its table adds Y', N' and the cross-flow drag apart and summed. A progress
bar (offsets done, time left) goes to stderr
for runs of several offsets.
"""
from __future__ import annotations

import json
import math
import time

from app.cli import CLIError
from app.cli.progress import ProgressBar

METHODS = ("double_body", "free_surface", "lifting")
#: (solver key, type, help) of the ``--free-surface-*`` options (``solvers.squat.shallow_water.ShallowWaterGrid``)
FREE_SURFACE_OPTIONS = (
    ("cells_per_lpp", int, "grid cells along the ship's length over the hull"),
    ("cells_per_beam", int, "grid cells across the beam"),
    ("truncation_lpp", float, "patch length ahead, astern (and abeam in open water), ship lengths"),
)


def _length(text: str) -> float:
    t = text.strip().lower()
    if t in ("inf", "infinity"):
        return math.inf
    return float(t)


def register(subparsers) -> None:
    p = subparsers.add_parser("squat", help="squat (sinkage, trim, heel, keel clearance) on canal tracks")
    p.add_argument("--vessel", required=True, metavar="NAME|FILE", help="catalogue name or vessel JSON file")
    p.add_argument("--canal-width-m", type=str, default=None, help="canal width, m, or inf")
    p.add_argument("--depth-m", type=str, default=None, help="water depth, m, or inf")
    p.add_argument("--canal-section", default=None, metavar="FILE.json", help="canal section polyline file")
    p.add_argument("--offsets-m", default="0", help="comma-separated track offsets from the centre line, m (+ to port)")
    p.add_argument("--speed-m-s", type=float, default=1.0, help="ship speed, m/s (default 1)")
    p.add_argument("--speeds-m-s", default=None, metavar="U1,U2,...",
                   help="comma-separated speeds, m/s: sinkage, trim, corners and keel clearance at each (same solve)")
    p.add_argument("--gm-m", type=float, default=None, help="metacentric height, m (default: the vessel's)")
    p.add_argument("--required-ukc-m", type=float, default=None,
                   help="minimum keel clearance, m: adds the allowable speed")
    p.add_argument("--mesh", choices=("coarse", "medium", "fine"), default="medium",
                   help="panel density (default medium)")
    p.add_argument("--allowable-curve", type=int, default=None, metavar="N",
                   help="with --required-ukc-m: allowable speed on N offsets from the centre line to the wall "
                        "clearance limit (hull side >= B/4 from the wall; replaces --offsets-m)")
    p.add_argument("--method", choices=METHODS, default="double_body",
                   help="double_body: rigid still-water plane, scaled by U^2 (default, fast); free_surface: "
                        "depth-averaged free surface solved at the speed, sinkage and trim fed back; lifting: "
                        "double body with a Kutta wake at --drift-deg, cross-flow drag apart (rectangular canals)")
    p.add_argument("--drift-deg", type=float, default=0.0,
                   help="with --method lifting: drift angle, degrees, + bow to port (default 0; within +-12)")
    for name, kind, what in FREE_SURFACE_OPTIONS:
        p.add_argument(f"--free-surface-{name.replace('_', '-')}", dest=f"fs_{name}", type=kind, default=None,
                       help=f"with --method free_surface: {what} (default the solver's)")
    p.add_argument("--json", action="store_true", help="print one JSON object")
    p.set_defaults(func=_run)


def free_surface_from_args(args) -> dict | None:
    """The ``free_surface`` grid of ``run_squat_study`` from the ``--free-surface-*`` options
    (None when none is given: the solver's default grid)."""
    grid = {name: getattr(args, f"fs_{name}") for name, _, _ in FREE_SURFACE_OPTIONS}
    grid = {k: v for k, v in grid.items() if v is not None}
    return grid or None


def canal_from_args(args) -> dict:
    if args.canal_section is not None:
        if args.canal_width_m is not None or args.depth_m is not None:
            raise CLIError("give --canal-section or --canal-width-m/--depth-m, not both")
        try:
            with open(args.canal_section) as fh:
                d = json.load(fh)
        except OSError as exc:
            raise CLIError(f"--canal-section: cannot read {args.canal_section}: {exc.strerror}") from None
        except ValueError as exc:
            raise CLIError(f"--canal-section: not JSON: {exc}") from None
        if isinstance(d, list):
            d = {"points_y_z_m": d}
        return d
    if args.canal_width_m is None or args.depth_m is None:
        raise CLIError("give --canal-width-m and --depth-m (either may be inf), or --canal-section FILE")
    try:
        return {"width_m": _length(args.canal_width_m), "depth_m": _length(args.depth_m)}
    except ValueError:
        raise CLIError("--canal-width-m and --depth-m must be numbers or inf") from None


def _numbers(text: str, option: str) -> list[float]:
    try:
        return [float(t) for t in text.split(",") if t.strip()]
    except ValueError:
        raise CLIError(f"{option} must be comma-separated numbers, got {text!r}") from None


def _run(args) -> int:
    from solvers.squat import run_squat_study  # noqa: PLC0415 heavy (numba, numpy, scipy): kept out of `fairway --help`, which imports every command module

    canal = canal_from_args(args)
    offsets = _numbers(args.offsets_m, "--offsets-m")
    speeds = None if args.speeds_m_s is None else _numbers(args.speeds_m_s, "--speeds-m-s")

    bars = {}
    t_start = time.monotonic()

    def progress(done, total):  # after each offset; a bar with time left for runs of several offsets
        if total > 1:
            if total not in bars:
                bars[total] = ProgressBar(total)
                bars[total].t0 = t_start  # the first offset's time (mesh, compilation) counts
            bars[total].show(done, f"squat: offset {done}/{total}")

    if args.allowable_curve is not None:
        from solvers.squat import allowable_speed_curve  # noqa: PLC0415 heavy (numba, numpy, scipy): kept out of `fairway --help`, which imports every command module

        if args.required_ukc_m is None:
            raise CLIError("--allowable-curve needs --required-ukc-m")
        if args.method != "double_body":
            raise CLIError("--allowable-curve is computed with the double body only; give the offsets with "
                           f"--offsets-m for --method {args.method}")
        out = allowable_speed_curve(args.vessel, canal, args.required_ukc_m, args.allowable_curve, gm_m=args.gm_m,
                                    mesh=args.mesh, progress=progress)
    else:
        out = run_squat_study(args.vessel, canal, offsets, speed_m_s=args.speed_m_s, gm_m=args.gm_m,
                              required_ukc_m=args.required_ukc_m, mesh=args.mesh, progress=progress,
                              method=args.method, free_surface=free_surface_from_args(args),
                              speeds_m_s=speeds, drift_deg=args.drift_deg)
    if args.json:
        print(json.dumps(out, default=float))
        return 0
    print(f"{out['vessel']} in canal {out['canal']} at {out['speed_m_s']:g} m/s "
          f"({out['n_panels']} panels, {out['timings_s']['total']:.1f} s); method: {out['method']} "
          f"({out['method_description']})")
    crit, limit = out.get("critical_speed_m_s"), out.get("speed_limit_m_s")
    if crit is not None:
        print(f"critical (Schijf) speed {crit:.3f} m/s, accepted up to {limit:.3f} m/s")
    lifting = out["method"] == "lifting"
    if lifting:
        print(f"drift {out['drift_deg']:g} deg (+ bow to port; forces in the ship's axes), wake "
              f"{out['n_wake_panels']} panels in {out['n_wake_strips']} strips over {out['wake_length_m']:.4g} m; "
              "cf: cross-flow drag (apart from the potential F2, F6, Y', N'), tot: their sum")
    cols = [("offset_m", "y [m]", 1, "8.1f"), ("F2_N", "F2 [kN]", 1e-3, "9.3f"), ("F3_N", "F3 [MN]", 1e-6, "8.4f"),
            ("F4_Nm", "F4 [MNm]", 1e-6, "9.4f"), ("F5_Nm", "F5 [MNm]", 1e-6, "9.3f"),
            ("F6_Nm", "F6 [MNm]", 1e-6, "9.3f"),
            ("sinkage_m", "s [mm]", 1e3, "8.2f"), ("trim_rad", "t [urad]", 1e6, "9.2f"),
            ("heel_rad", "phi[urad]", 1e6, "9.2f"), ("sinkage_max_m", "smax[mm]", 1e3, "9.2f"),
            ("keel_clearance_m", "K [m]", 1, "7.3f"), ("shallow_water_factor", "Tuck f", 1, "7.4f")]
    if args.required_ukc_m is not None:
        cols.append(("allowable_speed_m_s", "Uallow", 1, "7.3f"))
    if out["method"] == "free_surface":
        cols.append(("feedback_iterations", "iter", 1, "5.0f"))
    if lifting:
        cols += [("Y_prime", "Y'", 1, "9.5f"), ("N_prime", "N'", 1, "9.5f"),
                 ("F2_cross_flow_N", "F2cf [kN]", 1e-3, "9.3f"), ("F6_cross_flow_Nm", "F6cf[MNm]", 1e-6, "9.3f"),
                 ("Y_prime_cross_flow", "Y'cf", 1, "9.5f"), ("N_prime_cross_flow", "N'cf", 1, "9.5f"),
                 ("Y_prime_total", "Y'tot", 1, "9.5f"), ("N_prime_total", "N'tot", 1, "9.5f")]
    print(" ".join(f"{h:>{int(f.split('.')[0])}}" for _, h, _, f in cols))
    for r in out["results"]:
        print(" ".join(format(r[k] * s, f) for k, _, s, f in cols))
    if out.get("speeds_m_s"):
        _speed_table(out["results"])
    print("Signs: F3 + up, F4 + heel to starboard, F5 + bow up; s + down, t + by the head, phi + to starboard."
          + (" F2, Y' + to port, F6, N' + bow to port." if lifting else ""))
    return 0


def _speed_table(results) -> None:
    """Each offset at each of ``--speeds-m-s`` (the rows of ``at_speeds``)."""
    cols = [("speed_m_s", "U [m/s]", 1, "8.2f"), ("sinkage_m", "s [mm]", 1e3, "8.1f"),
            ("trim_rad", "t [urad]", 1e6, "9.1f"), ("sinkage_fore_m", "sF [mm]", 1e3, "8.1f"),
            ("sinkage_aft_m", "sA [mm]", 1e3, "8.1f"), ("sinkage_max_m", "smax[mm]", 1e3, "9.1f"),
            ("keel_clearance_m", "K [m]", 1, "7.3f"), ("keel_clearance_corrected_m", "Kcorr[m]", 1, "8.3f"),
            ("depth_froude", "F_nh", 1, "6.3f")]
    print()
    print(f"{'y [m]':>8} " + " ".join(f"{h:>{int(f.split('.')[0])}}" for _, h, _, f in cols))
    for r in results:
        for row in r["at_speeds"]:
            print(format(r["offset_m"], "8.1f") + " " + " ".join(
                "None".rjust(int(f.split(".")[0])) if row[k] is None else format(row[k] * sc, f)
                for k, _, sc, f in cols))

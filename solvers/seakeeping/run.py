"""One realisation end to end: sea state -> waves -> engine -> statistics block.

This is what the CLI's ``fairway seakeeping run`` and a campaign's
realisation task call.
"""
from __future__ import annotations

import math
import time

from ..errors import InputError, require_finite, require_positive_finite
from ..waves import ITTCSpectrum, realise
from .simulation import DEFAULT_DT_S, SimulationResult, simulate
from .statistics import record_statistics
from .water_on_deck import deck_capacity_m3

# Significant steepness Hs / (1.56 Tz^2) = Hs / lambda_z beyond which an
# irregular sea breaks: DNV-RP-C205 (2010) 3.5.5.4 limits the peak steepness
# 2 pi Hs / (g Tp^2) to 1/15; with Tp = 1.41 Tz (ITTC spectrum) that is
# Hs / lambda_z = 2/15. The paper's cases lie in 0.035..0.071.
MAX_STEEPNESS = 2.0 / 15.0
MAX_DURATION_S = 20_000.0


def check_sea_state(hs_m, tz_s) -> tuple[float, float]:
    hs = require_positive_finite("hs_m", hs_m)
    tz = require_positive_finite("tz_s", tz_s)
    tz2 = tz * tz  # not tz**2: that raises OverflowError for a huge Tz; a tiny one underflows to 0
    steep = hs / (1.56 * tz2) if tz2 > 0 else math.inf
    if steep > MAX_STEEPNESS:
        raise InputError("hs_m", f"sea state Hs {hs:g} m, Tz {tz:g} s has steepness Hs/(1.56 Tz^2) = {steep:.3f}, "
                                 f"beyond breaking ({MAX_STEEPNESS:.3f})")
    return hs, tz


def model_deck_capacity_m3(model) -> float | None:
    """The deck capacity (m^3) of an engine model at rest, upright
    (:func:`solvers.seakeeping.water_on_deck.deck_capacity_m3`), or None for
    a model without a water-on-deck model (a hull with no bulwark); with
    several wells the sum of their capacities (each well spills on its own)."""
    wells = getattr(model, "wells", ())
    return None if not wells else float(sum(deck_capacity_m3(w) for w in wells))


def run_realisation(model, *, hs_m: float, tz_s: float, heading_rad: float, duration_s: float, seed,
                    dt_s: float = DEFAULT_DT_S, ramp_s: float = 20.0, output_every: int = 1,
                    progress=None, n_components: int | None = None) -> tuple[SimulationResult, dict]:
    """Simulate one realisation of the ITTC two-parameter sea (Hs, Tz) on
    ``model`` and return (SimulationResult, statistics dict with
    ``realtime_factor``, ``n_wave_components``). ``progress(t_s, duration_s)``:
    see ``simulate``.

    The sea has random frequencies in its bands (it does not repeat) and
    ``n_components`` components, by default those of
    :func:`solvers.waves.realise` (200; :mod:`solvers.waves.realisation`
    says why). The statistics carry the model's ``deck_capacity_m3`` and
    ``vm_exceeds_deck_capacity`` (:func:`model_deck_capacity_m3`) and its
    ``roll_damping`` (when the model was built by ``build_model``)."""
    hs, tz = check_sea_state(hs_m, tz_s)
    beta = require_finite("heading_rad", heading_rad)
    dur = require_positive_finite("duration_s", duration_s)
    if dur > MAX_DURATION_S:
        raise InputError("duration_s", f"must not exceed {MAX_DURATION_S:g} s per realisation")
    if dur <= ramp_s + 10 * tz:
        raise InputError("duration_s", f"must exceed the {ramp_s:g} s ramp by at least ten wave periods")
    sea = realise(ITTCSpectrum(hs_m=hs, tz_s=tz), heading_rad=beta, duration_s=dur, seed=seed,
                  frame_speed_m_s=model.speed_m_s, n_components=n_components)
    t0 = time.perf_counter()
    result = simulate(model, sea, duration_s=dur, dt_s=dt_s, ramp_s=ramp_s, output_every=output_every,
                      progress=progress)
    wall = time.perf_counter() - t0
    stats = record_statistics(result, discard_s=ramp_s, deck_capacity_m3=model_deck_capacity_m3(model),
                              roll_damping=getattr(model, "roll_damping", None))
    stats["realtime_factor"] = float(result.t_s[-1] / wall) if wall > 0 else math.inf
    stats["n_wave_components"] = sea.n_components
    stats["hs_record_m"] = sea.hs_m
    return result, stats

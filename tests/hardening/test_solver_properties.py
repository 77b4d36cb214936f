"""Property-based tests of the library entry points: every input gives either an
``InputError`` naming a field or a finite result, never NaN, a hang or another
exception.

Covered: vessel definitions (``load_vessel`` on dicts mutated from the
mega-jumbo catalogue entry), canals (``make_canal``) and the squat study's
input checks (``solvers.squat.study.prepare``: no panelling), sea states
(``check_sea_state``, ITTC and JONSWAP spectra, ``spectral_moments``, a short
``realise``), and statistics (``ochi_extreme``, ``clopper_pearson``,
``count_upcrossings``), and seakeeping campaign definitions (``load_campaign`` on
the service tests' tiny campaign with 1-3 fields replaced). Bounded: ``max_examples`` 30-80 per test, a deadline
per example, derandomised (the same cases on every run). The entry points are imported at
module level so that an import's cost (scipy.stats takes seconds on a loaded machine) is not
charged to the first example's deadline.
"""
from __future__ import annotations

import copy
import json
from pathlib import Path

import numpy as np
import pytest
from hypothesis import HealthCheck, example, given, settings
from hypothesis import strategies as st

from solvers.errors import InputError
from solvers.hull.vessel import load_vessel
from solvers.seakeeping.campaign import load_campaign
from solvers.seakeeping.run import check_sea_state
from solvers.squat.canal import make_canal
from solvers.squat.study import prepare
from solvers.stats.extremes import count_upcrossings, ochi_extreme
from solvers.stats.intervals import clopper_pearson
from solvers.waves.realisation import realise
from solvers.waves.spectra import ITTCSpectrum, JonswapSpectrum, spectral_moments

pytestmark = pytest.mark.slow

FAST = settings(max_examples=80, deadline=2000, derandomize=True, database=None,
                suppress_health_check=[HealthCheck.too_slow])
SLOW = settings(max_examples=30, deadline=15000, derandomize=True, database=None,
                suppress_health_check=[HealthCheck.too_slow, HealthCheck.filter_too_much])

CATALOGUE = Path(__file__).resolve().parents[2] / "solvers" / "hull" / "catalogue"
MEGA_JUMBO = {k: v for k, v in json.loads((CATALOGUE / "mega-jumbo.json").read_text()).items()
              if k not in ("description", "notes", "published")}

# anything a JSON client could send where a number is expected
weird_numbers = st.one_of(
    st.floats(allow_nan=True, allow_infinity=True),
    st.floats(min_value=-1e6, max_value=1e6),
    st.integers(min_value=-10**30, max_value=10**30),
    st.sampled_from([0, -0.0, 1e-300, 1e300, "inf", "-inf", "nan", "5", "", None, True, [], {}]),
)
positive_numbers = st.floats(min_value=1e-3, max_value=1e4)


def assert_input_error(exc: InputError) -> None:
    assert isinstance(exc.field, str) and exc.field, exc
    assert isinstance(exc.rule, str) and exc.rule, exc


def assert_finite(*values) -> None:
    for v in values:
        arr = np.asarray(v, dtype=float)
        assert np.all(np.isfinite(arr)), values


def outcome(fn, *args, **kwargs):
    """``fn(...)``, or None after checking the InputError it raised; any other exception fails."""
    try:
        return fn(*args, **kwargs)
    except InputError as exc:
        assert_input_error(exc)
        return None


# --- vessel definitions ----------------------------------------------------------

PATHS = [("lpp_m",), ("beam_m",), ("draft_m",), ("depth_m",), ("gm_m",), ("kg_m",),
         ("hull", "block_coefficient"), ("hull", "waterplane_coefficient"), ("hull", "midship_coefficient"),
         ("hull", "lcb_m"), ("hull", "lcf_m"), ("hull", "if_m4"), ("hull", "flare_ratio"),
         ("hull", "bulb", "length_m"), ("hull", "transom", "immersion_ratio"), ("hull", "parametric"),
         ("name",), ("hull",), ("extra_key",), ("hull", "mesh")]


@st.composite
def vessel_definitions(draw):
    d = copy.deepcopy(MEGA_JUMBO)
    for _ in range(draw(st.integers(1, 3))):
        path = draw(st.sampled_from(PATHS))
        value = draw(st.one_of(weird_numbers, st.text(max_size=20)))
        target = d
        for key in path[:-1]:
            if not isinstance(target.get(key), dict):
                target[key] = {}
            target = target[key]
        if draw(st.booleans()) and path[-1] in target:
            del target[path[-1]]
        else:
            target[path[-1]] = value
    return d


@SLOW
@given(vessel_definitions())
@example(copy.deepcopy(MEGA_JUMBO))  # the success path is always exercised
def test_vessel_definition_is_loaded_finite_or_refused_naming_a_field(definition):
    v = outcome(load_vessel, definition)
    if definition == MEGA_JUMBO:
        assert v is not None
    if v is not None:
        assert_finite(v.lpp_m, v.beam_m, v.draft_m, v.hull.mesh.vertices)
        assert v.draft_m > 0 and v.beam_m > 0


# --- canals and the squat study's input checks --------------------------------------

canals = st.one_of(
    st.fixed_dictionaries({"width_m": weird_numbers, "depth_m": weird_numbers}),
    st.fixed_dictionaries({"width_m": positive_numbers, "depth_m": positive_numbers}),
    st.fixed_dictionaries({"points_y_z_m": st.lists(
        st.lists(st.one_of(st.floats(-1000, 1000), weird_numbers), min_size=0, max_size=3), max_size=12)}),
    st.fixed_dictionaries({"points_y_z_m": st.lists(
        st.tuples(st.floats(-500, 500), st.floats(-40, 5)), min_size=3, max_size=12)}),
    weird_numbers,
    st.dictionaries(st.text(max_size=8), weird_numbers, max_size=3),
)


@FAST
@given(canals)
def test_canal_is_made_or_refused_naming_a_field(spec):
    canal = outcome(make_canal, spec)
    if canal is not None and hasattr(canal, "points_y_z_m"):
        assert_finite(canal.points_y_z_m)


@pytest.fixture(scope="module")
def mega_jumbo():
    return load_vessel(copy.deepcopy(MEGA_JUMBO))


@settings(max_examples=60, deadline=3000, derandomize=True, database=None,
          suppress_health_check=[HealthCheck.too_slow, HealthCheck.function_scoped_fixture])
@given(
    canal=canals,
    offsets=st.one_of(st.lists(st.one_of(st.floats(-400, 400), weird_numbers), max_size=6), weird_numbers),
    speed=st.one_of(positive_numbers, weird_numbers),
    gm=st.one_of(st.none(), positive_numbers, weird_numbers),
    ukc=st.one_of(st.none(), positive_numbers, weird_numbers),
    mesh=st.sampled_from(["coarse", "medium", "fine", "ultra", "", None, 3]),
)
@example(canal={"width_m": 600, "depth_m": 20}, offsets=[0, 50], speed=1.0, gm=5.0, ukc=1.0, mesh="coarse")
@example(canal={"points_y_z_m": [[-300, 0], [-250, -20], [250, -20], [300, 0]]}, offsets=[0, 100], speed=2.0,
         gm=None, ukc=None, mesh="coarse")
def test_squat_inputs_are_accepted_finite_or_refused_naming_a_field(mega_jumbo, canal, offsets, speed, gm, ukc, mesh):
    out = outcome(prepare, mega_jumbo, canal, offsets, speed, gm, ukc, mesh)
    if mesh == "coarse" and offsets in ([0, 50], [0, 100]):
        assert out is not None  # the examples above are valid
    if out is not None:
        _, _, offs, ship, speed_m_s = out
        assert_finite(offs, speed_m_s, ship.displacement_m3, ship.waterplane_area_m2, ship.gm_m, ship.sf_m3)


# --- sea states, spectra, realisations ---------------------------------------------

@FAST
@given(hs=st.one_of(positive_numbers, weird_numbers), tz=st.one_of(positive_numbers, weird_numbers))
@example(hs=4.0, tz=8.0)
def test_sea_state_is_checked_finite_or_refused(hs, tz):
    out = outcome(check_sea_state, hs, tz)
    if out is not None:
        assert_finite(*out)
        assert out[0] > 0 and out[1] > 0


@FAST
@given(hs=st.one_of(positive_numbers, weird_numbers), t=st.one_of(positive_numbers, weird_numbers),
       gamma=st.one_of(st.floats(0.5, 25), weird_numbers), kind=st.sampled_from(["ittc", "jonswap"]))
def test_spectrum_moments_are_finite_or_refused(hs, t, gamma, kind):
    spec = outcome(ITTCSpectrum, hs, t) if kind == "ittc" else outcome(JonswapSpectrum, hs, t, gamma)
    if spec is not None:
        moments = outcome(spectral_moments, spec, (0, 1, 2))
        if moments is not None:
            assert_finite(*moments.values())
            assert moments[0] > 0
        assert_finite(spec.density_m2_s(np.array([0.0, 0.1, 1.0, 10.0])))


@SLOW
@given(hs=st.floats(0.1, 12), tz=st.floats(2, 20), duration=st.one_of(st.floats(1, 120), weird_numbers),
       heading=st.one_of(st.floats(-7, 7), weird_numbers), seed=st.integers(0, 2**32))
@example(hs=2.0, tz=6.0, duration=60.0, heading=0.5, seed=1)
def test_short_realisation_is_finite_or_refused(hs, tz, duration, heading, seed):
    r = outcome(realise, ITTCSpectrum(hs, tz), heading_rad=heading, duration_s=duration, seed=seed)
    if (hs, tz, duration, heading, seed) == (2.0, 6.0, 60.0, 0.5, 1):
        assert r is not None
    if r is not None:
        t = np.linspace(0.0, float(duration), 50)
        assert_finite(r.elevation_m(0.0, 0.0, t), r.variance_m2)


# --- statistics ------------------------------------------------------------------

@FAST
@given(m0=weird_numbers, n=weird_numbers, record=weird_numbers, exposure=weird_numbers,
       risk=st.one_of(st.floats(0, 1), weird_numbers))
def test_ochi_extreme_is_finite_or_refused(m0, n, record, exposure, risk):
    out = outcome(ochi_extreme, m0, n, record, exposure, risk)
    if out is not None:
        assert_finite(out)


@FAST
@given(k=st.one_of(st.integers(-5, 1000), weird_numbers), n=st.one_of(st.integers(-5, 1000), weird_numbers),
       confidence=st.one_of(st.floats(0, 1), weird_numbers))
def test_clopper_pearson_is_finite_or_refused(k, n, confidence):
    out = outcome(clopper_pearson, k, n, confidence)
    if out is not None:
        assert_finite(out.estimate, out.lower, out.upper)
        assert 0 <= out.lower <= out.estimate <= out.upper <= 1


@FAST
@given(x=st.one_of(st.lists(st.floats(allow_nan=True, allow_infinity=True), max_size=200),
                   st.lists(st.floats(-10, 10), max_size=200), weird_numbers),
       level=st.one_of(st.floats(-10, 10), weird_numbers))
def test_upcrossing_count_is_an_integer_or_refused(x, level):
    out = outcome(count_upcrossings, x, level)
    if out is not None:
        assert isinstance(out, (int, np.integer)) and out >= 0


# --- seakeeping campaign definitions ---------------------------------------------------

CAMPAIGN_PATHS = [("speed_kn",), ("loadings_kg_m",), ("loadings_kg_m", 0), ("sea_states",), ("sea_states", 0, "hs_m"),
                  ("sea_states", 1, "tz_s"), ("headings_deg",), ("headings_deg", 0), ("realisations_per_cell",),
                  ("duration_s",), ("seed",), ("options", "dt_s"), ("options", "hull_panels"),
                  ("options", "hydrodynamics"), ("criteria", "roll_limit_deg"),
                  ("criteria", "capsize_probability_limit"), ("vessel",), ("name",), ("unknown",)]


@pytest.fixture(scope="module")
def fishing_24_built():
    """The tiny campaign's vessel built once before the examples (seconds on a loaded machine, then
    kept per process by load_vessel), so the deadline measures each definition's own checks."""
    return load_vessel("fishing-24")


@st.composite
def campaign_definitions(draw):
    from tests.service.test_campaign_api import campaign

    d = campaign()
    for _ in range(draw(st.integers(1, 3))):
        path = draw(st.sampled_from(CAMPAIGN_PATHS))
        value = draw(st.one_of(weird_numbers, st.text(max_size=12), st.lists(weird_numbers, max_size=3)))
        target = d
        for key in path[:-1]:
            try:
                target = target[key]
            except (KeyError, IndexError, TypeError):
                target = None
                break
        if target is None:
            continue
        try:
            target[path[-1]] = value
        except (IndexError, TypeError):
            pass
    return d


@settings(max_examples=40, deadline=5000, derandomize=True, database=None,
          suppress_health_check=[HealthCheck.too_slow])
@given(campaign_definitions())
def test_campaign_definition_is_loaded_finite_or_refused_naming_a_field(fishing_24_built, definition):
    c = outcome(load_campaign, definition)
    if c is not None:
        assert c.cells and c.realisations_per_cell >= 1
        for cell in c.cells:
            assert_finite(*[v for v in vars(cell).values() if isinstance(v, float)])

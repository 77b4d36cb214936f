"""Empirical squat formulas: published numbers, limits, validity flags, bad input."""
from __future__ import annotations

import math

import pytest

from solvers.errors import InputError
from solvers.squat.empirical import (
    FORMULAS,
    FormNotAvailable,
    SquatCase,
    all_estimates,
    barrass,
    barrass_simplified,
    eryuzlu,
    huuska_blockage_factor,
    huuska_guliev,
    icorels,
    romisch,
    romisch_critical_speed_m_s,
    tuck,
    yoshimura,
)

# MEGA JUMBO of the squat paper (physics brief, Table 1)
MEGA = dict(lpp_m=364.9, beam_m=57.0, draft_m=17.0, block_coefficient=0.6870, depth_m=19.65, displacement_m3=242911.0)


def mega(speed_m_s=1.0, **kw):
    return SquatCase(speed_m_s=speed_m_s, **{**MEGA, **kw})


# --- worked numbers -------------------------------------------------------------------
def test_tuck_mega_jumbo_seed_number():
    """Physics brief: Tuck open water gives 13.8 mm at 1 m/s for the MEGA JUMBO.
    By hand: V/L^2 = 242911/364.9^2 = 1.8243 m, F_nh^2 = 1/(9.81*19.65) = 5.188e-3,
    1.46 * 1.8243 * 5.188e-3 / sqrt(1 - 5.188e-3) = 13.85 mm (the brief truncates)."""
    r = tuck(mega(1.0))
    assert r.where == "midship"
    assert r.valid and r.violations == []
    assert r.sinkage_max_m == pytest.approx(13.85e-3, rel=1e-3)
    assert r.sinkage_max_m == pytest.approx(13.8e-3, rel=5e-3)


def test_tuck_and_icorels_differ_only_by_coefficient():
    c = mega(3.0)
    assert icorels(c).sinkage_max_m / tuck(c).sinkage_max_m == pytest.approx(2.4 / 1.46, rel=1e-12)


def test_huuska_canal_reproduces_finnish_fairway_calculator():
    """Cross-implementation check: the Finnish Transport Infrastructure Agency's
    squat calculator (github.com/finnishtransportagency/dvk, squat/src/utils,
    calculations.test) gives 3.05 m for L 200, B 15, T 15, C_B 0.75, h 18 m,
    canal bottom width 30 m with slope 1:10 (A_c = W h + h^2/10), 15 kn, C_s 2.4,
    A_s = 0.98 B T, g = 9.80665. Far outside Huuska's ranges, which we flag."""
    c = SquatCase(lpp_m=200, beam_m=15, draft_m=15, block_coefficient=0.75, speed_m_s=15 * 1852 / 3600,
                  depth_m=18, channel_width_m=30, bank_slope=0.1, g_m_s2=9.80665)
    assert c.channel_kind == "C"
    r = huuska_guliev(c)
    assert round(r.sinkage_max_m, 2) == 3.05
    assert r.where == "bow"
    assert not r.valid
    joined = " ".join(r.violations)
    assert "B/T" in joined and "L/B" in joined and "S =" in joined


def test_finnish_calculator_aground_cases_are_input_errors():
    """The same test file's other cases have T = 20 m in h = 18 m: aground, not a squat case."""
    with pytest.raises(InputError) as e:
        SquatCase(lpp_m=200, beam_m=20, draft_m=20, block_coefficient=0.75, speed_m_s=7.7,
                  depth_m=18, channel_width_m=30, bank_slope=0.1)
    assert e.value.field == "depth_m"


def test_huuska_blockage_factor_by_hand():
    """Seed canal 600 m x 19.65 m: S = 0.98*57*17/(600*19.65) = 0.08054,
    K_s = 7.45 S + 0.76 = 1.3600; open water K_s = 1."""
    c = mega(1.0, channel_width_m=600.0)
    assert c.blockage == pytest.approx(0.98 * 57 * 17 / (600 * 19.65), rel=1e-12)
    ks, s1 = huuska_blockage_factor(c)
    assert s1 == pytest.approx(0.080545, rel=1e-4)
    assert ks == pytest.approx(1.36006, rel=1e-4)
    assert huuska_guliev(c).sinkage_max_m == pytest.approx(ks * icorels(mega(1.0)).sinkage_max_m, rel=1e-12)
    assert huuska_blockage_factor(mega(1.0)) == (1.0, 0.0)


def test_huuska_factor_threshold_at_s1_0_03():
    # W chosen so that S is just below / above 0.03
    a_s = 0.98 * 57 * 17
    w_lo = a_s / (0.0299 * 19.65)
    w_hi = a_s / (0.0301 * 19.65)
    assert huuska_blockage_factor(mega(1.0, channel_width_m=w_lo))[0] == 1.0
    assert huuska_blockage_factor(mega(1.0, channel_width_m=w_hi))[0] == pytest.approx(7.45 * 0.0301 + 0.76, rel=1e-9)


def test_huuska_restricted_uses_k1():
    c = mega(2.0, channel_width_m=300.0, trench_height_m=10.0)
    assert c.channel_kind == "R"
    ks, s1 = huuska_blockage_factor(c)
    assert s1 != pytest.approx(c.blockage)  # divided by K_1(S, h_T/h)
    assert ks == pytest.approx(7.45 * s1 + 0.76)
    assert huuska_guliev(c).valid  # h_T/h = 0.51 in 0.22-0.81, S = 0.16


def test_barrass_rule_of_thumb():
    """Barrass: open water C_B V_k^2/100, confined (S = 0.25) about twice that:
    C_B 0.8 at 10 kn gives 0.8 m and 1.6 m."""
    base = dict(lpp_m=200.0, beam_m=32.0, draft_m=12.0, block_coefficient=0.8, depth_m=15.0)
    open_ = SquatCase(speed_m_s=10 * 1852 / 3600, **base)
    assert barrass_simplified(open_).sinkage_max_m == pytest.approx(0.8, rel=1e-9)
    a_s = 0.98 * 32 * 12
    canal = SquatCase(speed_m_s=10 * 1852 / 3600, channel_width_m=a_s / (0.25 * 15.0), **base)
    assert canal.blockage == pytest.approx(0.25)
    assert barrass_simplified(canal).sinkage_max_m == pytest.approx(1.6, rel=2e-3)  # 5.74*0.25^0.76 = 2.001


def test_barrass_2004_by_hand_and_width_of_influence():
    """S_max = C_B (S/(1-S))^(2/3) V_k^2.08 / 30. Canal with S = 0.2 at 10 kn, C_B 0.8:
    0.8 * 0.25^(2/3) * 10^2.08 / 30 = 1.2723 m. A canal wider than F_B = 7.04 B/C_B^0.85
    behaves as open water."""
    base = dict(lpp_m=200.0, beam_m=32.0, draft_m=12.0, block_coefficient=0.8, depth_m=15.0)
    a_s = 0.98 * 32 * 12
    canal = SquatCase(speed_m_s=10 * 1852 / 3600, channel_width_m=a_s / (0.2 * 15.0), **base)
    r = barrass(canal)
    assert r.sinkage_max_m == pytest.approx(0.8 * 0.25 ** (2 / 3) * 10**2.08 / 30, rel=1e-9)
    assert r.sinkage_max_m == pytest.approx(1.2723, rel=1e-4)
    assert r.where == "bow" and r.valid
    f_b = 7.04 * 32 / 0.8**0.85
    wide = SquatCase(speed_m_s=10 * 1852 / 3600, channel_width_m=2 * f_b, **base)
    open_ = SquatCase(speed_m_s=10 * 1852 / 3600, **base)
    assert barrass(wide).sinkage_max_m == pytest.approx(barrass(open_).sinkage_max_m, rel=1e-12)


def test_romisch_canal_critical_speed_is_schijf_limit():
    """K_C = [2 sin(arcsin(1-S)/3)]^1.5 solves Schijf's 1 - S + F^2/2 - 1.5 F^(2/3) = 0."""
    c = mega(1.0, channel_width_m=600.0)
    s = c.blockage
    f = romisch_critical_speed_m_s(c) / math.sqrt(9.81 * 19.65)
    assert 1 - s + f**2 / 2 - 1.5 * f ** (2 / 3) == pytest.approx(0.0, abs=1e-12)
    # open water: 0.58 ((h/T)(L/B))^0.125 sqrt(g h)
    u = romisch_critical_speed_m_s(mega(1.0))
    assert u == pytest.approx(0.58 * ((19.65 / 17) * (364.9 / 57)) ** 0.125 * math.sqrt(9.81 * 19.65))


def test_romisch_bow_or_stern_by_form_factor():
    # C_F = (10 C_B B/L)^2: MEGA JUMBO 1.151 > 1 -> bow; a slender hull -> stern
    assert romisch(mega(2.0)).where == "bow"
    slim = SquatCase(lpp_m=200, beam_m=25, draft_m=10, block_coefficient=0.6, speed_m_s=3.0, depth_m=13.0)
    assert romisch(slim).where == "stern"


def test_eryuzlu_width_factor_continuous_at_9_61():
    b = 57.0
    just_below = eryuzlu(mega(2.0, channel_width_m=9.6099 * b)).sinkage_max_m
    open_ = eryuzlu(mega(2.0)).sinkage_max_m
    assert just_below == pytest.approx(open_, rel=1e-4)
    narrow = eryuzlu(mega(2.0, channel_width_m=4 * b)).sinkage_max_m
    assert narrow / open_ == pytest.approx(3.1 / 2.0, rel=1e-12)


def test_yoshimura_by_hand():
    """[(0.7 + 1.5 T/h) C_B B/L + 15 (T/h) (C_B B/L)^3] U^2/g for the MEGA JUMBO at 1 m/s."""
    q = 0.687 * 57 / 364.9
    th = 17 / 19.65
    expect = ((0.7 + 1.5 * th) * q + 15 * th * q**3) / 9.81
    assert yoshimura(mega(1.0)).sinkage_max_m == pytest.approx(expect, rel=1e-12)
    assert expect == pytest.approx(0.02349, rel=1e-3)


# --- limits ---------------------------------------------------------------------------
@pytest.mark.parametrize("name", list(FORMULAS))
def test_zero_speed_zero_squat(name):
    assert FORMULAS[name](mega(0.0)).sinkage_max_m == 0.0


@pytest.mark.parametrize("name", list(FORMULAS))
def test_speed_squared_growth_at_low_speed(name):
    """Doubling a small speed multiplies squat by about 4 (Barrass 2^2.08,
    Eryuzlu 2^2.289; Romisch's C_V -> (U/V_cr)^2 as U -> 0)."""
    s1 = FORMULAS[name](mega(0.05)).sinkage_max_m
    s2 = FORMULAS[name](mega(0.10)).sinkage_max_m
    ratio = s2 / s1
    expected = {"barrass": 2**2.08, "barrass_simplified": 4.0, "eryuzlu": 2**2.289}.get(name)
    if expected is not None:
        assert ratio == pytest.approx(expected, rel=1e-9)
    else:
        assert 3.85 < ratio < 4.1


def test_tuck_grows_faster_than_u_squared_in_shallow_water():
    s = [tuck(mega(u)).sinkage_max_m / u**2 for u in (1.0, 3.0, 5.0, 7.0)]
    assert all(b > a for a, b in zip(s, s[1:], strict=False))
    f = 7.0 / math.sqrt(9.81 * 19.65)
    assert s[-1] / s[0] == pytest.approx(math.sqrt(1 - (1 / math.sqrt(9.81 * 19.65)) ** 2) / math.sqrt(1 - f**2))


# --- validity flags -------------------------------------------------------------------
def test_icorels_flags_switch_with_block_coefficient_and_froude():
    ok = icorels(mega(1.0))
    assert ok.valid
    full = icorels(mega(1.0, block_coefficient=0.85, displacement_m3=None))
    assert not full.valid and any(v.startswith("C_B") for v in full.violations)
    fast = icorels(mega(0.71 * math.sqrt(9.81 * 19.65)))
    assert not fast.valid and any(v.startswith("F_nh") for v in fast.violations)
    just = icorels(mega(0.69 * math.sqrt(9.81 * 19.65)))
    assert just.valid


def test_channel_type_flags():
    canal = mega(1.0, channel_width_m=600.0)
    assert not icorels(canal).valid and "channel type C" in icorels(canal).violations[0]
    assert not tuck(canal).valid
    assert huuska_guliev(canal).valid
    assert barrass(canal).valid


def test_barrass_where_switches_at_cb_0_7():
    base = dict(lpp_m=200.0, beam_m=32.0, draft_m=12.0, depth_m=15.0, speed_m_s=4.0)
    assert barrass(SquatCase(block_coefficient=0.80, **base)).where == "bow"
    assert barrass(SquatCase(block_coefficient=0.60, **base)).where == "stern"
    assert barrass(SquatCase(block_coefficient=0.70, **base)).where == "midship"


def test_all_estimates_by_channel_type():
    names_u = [e.name for e in all_estimates(mega(1.0))]
    assert len(names_u) == len(FORMULAS)
    names_c = [e.name for e in all_estimates(mega(1.0, channel_width_m=600.0))]
    assert "Yoshimura (1986)" not in names_c and "Romisch (1989)" in names_c
    names_r = [e.name for e in all_estimates(mega(1.0, channel_width_m=300.0, trench_height_m=10.0))]
    assert "Romisch (1989)" not in names_r and "Huuska/Guliev (1976)" in names_r
    for e in all_estimates(mega(2.0)):
        assert e.where in ("bow", "stern", "midship")
        assert e.valid == (not e.violations)
        assert e.reference and e.sinkage_max_m > 0


def test_not_implemented_forms_raise_input_error_naming_channel():
    with pytest.raises(FormNotAvailable) as e:
        yoshimura(mega(1.0, channel_width_m=600.0))
    assert e.value.field == "channel_width_m"
    with pytest.raises(FormNotAvailable) as e:
        romisch(mega(1.0, channel_width_m=300.0, trench_height_m=10.0))
    assert e.value.field == "trench_height_m"


# --- bad input ------------------------------------------------------------------------
@pytest.mark.parametrize(
    "kw, field",
    [
        (dict(depth_m=17.0), "depth_m"),
        (dict(depth_m=-1.0), "depth_m"),
        (dict(block_coefficient=1.2, displacement_m3=None), "block_coefficient"),
        (dict(speed_m_s=-1.0), "speed_m_s"),
        (dict(speed_m_s=float("nan")), "speed_m_s"),
        (dict(speed_m_s=14.0), "speed_m_s"),  # F_nh > 1
        (dict(channel_width_m=50.0), "channel_width_m"),  # narrower than the beam
        (dict(trench_height_m=5.0), "trench_height_m"),  # trench in open water
        (dict(channel_width_m=300.0, trench_height_m=19.65), "trench_height_m"),
        (dict(displacement_m3=300000.0), "displacement_m3"),
        (dict(bank_slope=-0.5), "bank_slope"),
        (dict(beam_m=400.0), "beam_m"),
        (dict(lpp_m="long"), "lpp_m"),
    ],
)
def test_non_physical_input_names_the_field(kw, field):
    args = {**MEGA, "speed_m_s": 1.0, **kw}
    with pytest.raises(InputError) as e:
        SquatCase(**args)
    assert e.value.field == field

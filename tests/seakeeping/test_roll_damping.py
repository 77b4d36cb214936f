"""Roll damping by Ikeda's simplified method, measured decay coefficients and
the fraction-of-critical option (solvers/seakeeping/roll_damping.py), and
its use by build_model and in every record."""
import math

import numpy as np
import pytest

from solvers.errors import InputError
from solvers.hull.analytic import box_barge
from solvers.hull.vessel import load_vessel
from solvers.seakeeping.roll_damping import (
    IkedaHull,
    critical_fraction_damping,
    decay_damping,
    ikeda_roll_damping,
    midship_section_area_m2,
    parse_roll_damping,
    simplified_ikeda,
    validity_warnings,
)

# Kawahara, Maekawa & Ikeda (2009): the example ship of their figures, L/B 6, B/d 4, C_b 0.65, C_m 0.98,
# phi_a 10 deg, b_BK/B 0.025, l_BK/L 0.2, here at OG/d = -0.2, w_hat = 0.6, L = 300 m (g = 9.81 as the
# authors' program). B44_hat = 0.0101561 is their program's result for it (Fortran Roll_Damping.for,
# 2009-07-08, as transcribed independently in rolldecay-estimators' test_simplified_ikeda).
L, B = 300.0, 50.0
D = B / 4.0
EXAMPLE = IkedaHull(L, B, D, 0.65, 0.98, -0.2 * D, 0.2 * L, 0.025 * B)
W_EXAMPLE = 0.6 / math.sqrt(B / 2 / 9.81)
B44_HAT_EXAMPLE = 0.010156148773301035


def test_simplified_ikeda_reproduces_the_authors_example_within_10_percent():
    c = simplified_ikeda(EXAMPLE, math.radians(10.0), W_EXAMPLE, g_m_s2=9.81)
    assert c.total_hat == pytest.approx(B44_HAT_EXAMPLE, rel=0.10)
    assert c.total_hat == pytest.approx(B44_HAT_EXAMPLE, rel=1e-6)  # the same formula: it agrees far closer
    assert c.lift_hat == 0.0  # no lift at zero speed
    assert validity_warnings(EXAMPLE, W_EXAMPLE, 9.81) == []


def test_components_scale_as_the_physics_says():
    a, b = (simplified_ikeda(EXAMPLE, math.radians(p), W_EXAMPLE) for p in (10.0, 20.0))
    assert b.eddy_hat == pytest.approx(2 * a.eddy_hat, rel=1e-12)  # eddy: quadratic in the roll rate
    assert b.friction_hat == pytest.approx(a.friction_hat, rel=1e-12)  # friction: linear (Kato's laminar C_f)
    assert b.wave_hat == a.wave_hat
    assert 1.8 < b.bilge_keel_hat / a.bilge_keel_hat < 2.2  # bilge keels: nearly quadratic
    u = simplified_ikeda(EXAMPLE, math.radians(10.0), W_EXAMPLE, 7.0)
    assert u.lift_hat > 0 and u.friction_hat > a.friction_hat and u.eddy_hat < a.eddy_hat


def test_equivalent_linear_fit_is_exact_without_bilge_keels():
    hull = IkedaHull(L, B, D, 0.65, 0.98, -0.2 * D)
    d = ikeda_roll_damping(hull, W_EXAMPLE, include_wave=True)
    for phi_deg in (5.0, 25.0):
        c = simplified_ikeda(hull, math.radians(phi_deg), W_EXAMPLE)
        b_eq = d.linear_n_m_s + 8 / (3 * math.pi) * W_EXAMPLE * math.radians(phi_deg) * d.quadratic_n_m_s2
        assert b_eq == pytest.approx(c.total_hat * c.scale_n_m_s, rel=1e-9)
    no_wave = ikeda_roll_damping(hull, W_EXAMPLE)
    assert no_wave.linear_n_m_s < d.linear_n_m_s and no_wave.quadratic_n_m_s2 == pytest.approx(d.quadratic_n_m_s2)


def test_out_of_range_hulls_carry_a_warning_per_parameter():
    hull = IkedaHull(24.6, 6.57, 2.64, 0.55, 0.86, 0.4, 24.6 * 0.5, 6.57 * 0.005)
    text = " | ".join(validity_warnings(hull, 1.15))
    for name in ("B/d", "C_m", "l_BK/L", "b_BK/B"):
        assert name in text
    assert "C_b" not in text and "OG/d" not in text
    assert "w_hat" in " ".join(validity_warnings(hull, 3.0))


def test_midship_section_area_of_a_box_and_of_fishing_24():
    box = box_barge(20.0, 6.0, 4.0, 8, 4, 4)
    assert midship_section_area_m2(box, 2.5) == pytest.approx(6.0 * 2.5, rel=1e-9)
    assert midship_section_area_m2(box, 2.5, x_m=3.3) == pytest.approx(6.0 * 2.5, rel=1e-9)
    v = load_vessel("fishing-24")  # parametric midship coefficient 0.86
    assert midship_section_area_m2(v.hull.mesh, v.draft_m) / (v.beam_m * v.draft_m) == pytest.approx(0.86, abs=0.01)


def test_decay_and_critical_fraction_definitions():
    d = decay_damping(0.02, 0.3, 1e6, 4e6)
    assert d.linear_n_m_s == pytest.approx(4e4) and d.quadratic_n_m_s2 == pytest.approx(3e5)
    c = critical_fraction_damping(0.05, 1e6, 4e6)
    assert c.linear_n_m_s == pytest.approx(2 * 0.05 * 2e6) and c.ratio(c.linear_n_m_s) == pytest.approx(0.05)
    assert c.equivalent_linear_n_m_s(0.3) == c.linear_n_m_s


@pytest.mark.parametrize("raw,field", [
    ("five-percent", "roll_damping.method"),
    ({"method": "decay", "alpha_1_per_s": 0.02}, "roll_damping.beta_per_rad"),
    ({"method": "decay", "alpha_1_per_s": -1, "beta_per_rad": 0.1}, "roll_damping.alpha_1_per_s"),
    ({"method": "ikeda", "bilge_keels": {"length_m": 8.0}}, "roll_damping.bilge_keels"),
    ({"method": "ikeda", "bilge_keels": {"length_m": 8.0, "breadth_m": 0.0}}, "roll_damping.bilge_keels.breadth_m"),
    ({"method": "critical_fraction", "fraction": float("nan")}, "roll_damping.fraction"),
    ({"method": "critical_fraction", "alpha_1_per_s": 0.1}, "roll_damping.alpha_1_per_s"),
])
def test_bad_definitions_name_the_field(raw, field):
    with pytest.raises(InputError) as e:
        parse_roll_damping(raw)
    assert e.value.field == field


@pytest.mark.parametrize("roll_damping,field", [
    ({"method": "decay", "alpha_1_per_s": 0.1}, "roll_damping.beta_per_rad"),
    ({"method": "ikeda", "bilge_keels": {"length_m": 30.0, "breadth_m": 0.3}}, "roll_damping.bilge_keels.length_m"),
    ({"method": "ikeda", "bilge_keels": {"length_m": 8.0, "breadth_m": 2.0}}, "roll_damping.bilge_keels.breadth_m"),
])
def test_a_vessel_file_with_a_bad_roll_damping_is_refused(roll_damping, field):
    d = dict(load_vessel("fishing-24").definition, roll_damping=roll_damping)
    with pytest.raises(InputError) as e:
        load_vessel(d)
    assert e.value.field == field


@pytest.fixture(scope="module")
def models():
    from solvers.seakeeping.model import build_model

    v = load_vessel("fishing-24-open-well")  # the bare hull: no bilge keels
    decay = dict(v.definition, roll_damping={"method": "decay", "alpha_1_per_s": 0.03, "beta_per_rad": 0.2})
    common = {"kg_m": 2.24, "hydrodynamics": False, "hull_panels": 400}
    return {"ikeda": build_model(v, **common), "critical": build_model(v, roll_damping="critical_fraction", **common),
            "decay": build_model(decay, **common),
            "keels": build_model(v, roll_damping={"method": "ikeda",
                                                  "bilge_keels": {"length_m": 8.0, "breadth_m": 0.3}}, **common),
            "explicit": build_model(v, roll_damping_linear_n_m_s=1234.0, **common)}


def test_build_model_uses_ikeda_by_default_and_keeps_the_former_5_percent_as_an_option(models):
    m = models["ikeda"]
    rd = m.roll_damping
    assert rd.method == "ikeda" and rd.includes_wave  # no BEM: the formula's wave component is in B1
    assert m.roll_damping_linear_n_m_s == rd.linear_n_m_s > 0 and m.roll_damping_quadratic_n_m_s2 > 0
    assert any("B/d" in w for w in rd.warnings) and any("C_m" in w for w in rd.warnings)
    c = models["critical"]
    i44 = c.mass.inertia_kg_m2[0, 0] + c.added_mass_inf[3, 3]
    former = 2 * 0.05 * math.sqrt(i44 * c.mass.mass_kg * c.g_m_s2 * c.gm_m)  # SeakeepingModel's own default
    assert c.roll_damping_linear_n_m_s == pytest.approx(former, rel=1e-12) and c.roll_damping_quadratic_n_m_s2 == 0
    assert models["keels"].roll_damping_quadratic_n_m_s2 > 2 * m.roll_damping_quadratic_n_m_s2
    d = models["decay"]
    assert d.roll_damping.method == "decay"
    assert d.roll_damping_linear_n_m_s == pytest.approx(2 * 0.03 * d.roll_damping.roll_inertia_kg_m2)
    e = models["explicit"]
    assert e.roll_damping.method == "explicit" and e.roll_damping_linear_n_m_s == 1234.0


def test_every_record_carries_the_roll_damping_used(models):
    from solvers.seakeeping.run import run_realisation

    _, stats = run_realisation(models["ikeda"], hs_m=2.0, tz_s=6.0, heading_rad=math.pi / 2, duration_s=90.0,
                               seed=3, dt_s=0.125)
    rd = stats["roll_damping"]
    assert rd["method"] == "ikeda" and rd["quadratic_n_m_s2"] > 0 and rd["roll_rate_std_rad_s"] > 0
    assert rd["equivalent_linear_n_m_s"] > rd["linear_n_m_s"] and 0 < rd["equivalent_ratio"] < 1
    assert rd["warnings"] and any("roll damping" in n for n in stats["notes"])
    assert np.isfinite(rd["components_at_10deg"]["eddy_hat"])

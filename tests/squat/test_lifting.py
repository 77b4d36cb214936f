"""Lifting double-body flow: Kutta wake, drift, against closed-form answers."""
import math

import numpy as np
import pytest

from solvers.errors import InputError
from solvers.hull.analytic import box_barge, spheroid, wigley
from solvers.squat.canal import RectangularCanal
from solvers.squat.double_body import DoubleBodySolver
from solvers.squat.lifting import MAX_DRIFT_DEG, LiftingSolver, find_trailing_edge

L, B, T = 10.0, 1.0, 0.625


@pytest.fixture(scope="module")
def wig():
    return wigley(L, B, T, 1.0, 40, 8, below_waterline=True)


def test_trailing_edge_of_a_wigley_hull_is_its_sternpost(wig):
    te = find_trailing_edge(wig, "wigley")
    assert te.n_strips == 8
    assert np.allclose(te.a_m[:, 0], -L / 2) and np.allclose(te.b_m[:, 0], -L / 2)
    z = np.concatenate([te.a_m[:, 2], te.b_m[:, 2]])
    assert z.min() == pytest.approx(-T) and z.max() == pytest.approx(0.0, abs=1e-12)
    c = wig.centers
    assert np.all(c[te.port, 1] > 0) and np.all(c[te.starboard, 1] < 0)
    assert np.all(c[te.port, 0] < -0.45 * L)  # the panels at the stern, not elsewhere on the centre plane


def test_a_hull_without_trailing_edge_is_refused_by_name():
    box = box_barge(10.0, 2.0, 2.0, 10, 3, 2, below_waterline=True, draft_m=1.0)  # no panel edge on y = 0
    with pytest.raises(InputError) as e:
        LiftingSolver(box, None, drift_deg=2.0, hull_name="test-box")
    assert e.value.field == "vessel" and "test-box" in e.value.rule


@pytest.mark.parametrize("drift", [MAX_DRIFT_DEG + 1.0, -20.0, math.nan])
def test_drift_beyond_the_model_range_is_refused(wig, drift):
    with pytest.raises(InputError) as e:
        LiftingSolver(wig, None, drift_deg=drift)
    assert e.value.field == "drift_deg"


def test_zero_drift_on_the_centre_line_of_a_symmetric_canal_is_the_double_body(wig):
    canal = RectangularCanal(8.0, 1.0)
    plain = DoubleBodySolver(wig, canal).solve(0.0).forces(1000.0)
    sol = LiftingSolver(wig, canal).solve(0.0)
    scale = np.abs(plain).max()
    assert np.abs(sol.wake_jump_m2_s).max() < 1e-10
    assert np.allclose(sol.ship_forces(1000.0), plain, rtol=0, atol=1e-9 * scale)


@pytest.mark.parametrize("drift", [0.0, 6.0])
def test_off_centre_wake_solve_equals_the_dense_augmented_system(wig, drift):
    """GMRES preconditioned by the Woodbury-updated LU against a direct
    solve of D0 + Dw + W K (walls near: the lift is there)."""
    canal = RectangularCanal(4.0, 1.0)
    s = LiftingSolver(wig, canal, drift_deg=drift)
    y = 0.9
    sol = s.solve(y)
    db = s.double_body
    n = s.mesh.normals
    sigma = n[:, 0].copy()  # -(n . onset), onset (-1, 0, 0)
    S0, D = s.kutta_block().full()
    Sw, Dw = db.wall_matrices(y)
    Ww = s._wake_walls(y)
    def dense(m):
        return m.dense() if hasattr(m, "dense") else np.asarray(m)
    A = D + dense(Dw)
    np.add.at(A.T, s.trailing_edge.port, Ww.T)
    np.subtract.at(A.T, s.trailing_edge.starboard, Ww.T)
    phi = np.linalg.solve(A, S0 @ sigma + dense(Sw) @ sigma)
    assert np.abs(sol.phi_m2_s - phi).max() < 1e-7 * np.abs(phi).max()
    assert np.abs(sol.wake_jump_m2_s).max() > 1e-3 * np.abs(phi).max()  # beside a wall the wake carries a jump


def _spheroid_k(a, b):
    e = math.sqrt(1 - (b / a) ** 2)
    lg = math.log((1 + e) / (1 - e))
    alpha0 = 2 * (1 - e * e) / e**3 * (0.5 * lg - e)
    beta0 = 1 / e**2 - (1 - e * e) / (2 * e**3) * lg
    return alpha0 / (2 - alpha0), beta0 / (2 - beta0)


def test_munk_moment_recovered_with_the_wake_removed():
    """Deep open water, no circulation: no side force (d'Alembert) and the
    Munk moment N = (m22 - m11) U^2 sin(beta) cos(beta), bow further to port."""
    a, b, beta = 2.0, 1.0, 8.0
    k1, k2 = _spheroid_k(a, b)
    vol = 0.5 * 4 / 3 * math.pi * a * b * b
    sol = LiftingSolver(spheroid(a, b, 16, below_waterline=True), None, drift_deg=beta, wake=False).solve()
    f = sol.ship_forces(1000.0)
    munk = (k2 - k1) * 1000.0 * vol * math.sin(math.radians(beta)) * math.cos(math.radians(beta))
    assert f[5] == pytest.approx(munk, rel=0.02)
    assert abs(f[1]) < 0.02 * munk / a


def test_kutta_jump_at_the_stern_is_the_flat_plate_cross_flow(wig):
    """Slender-body theory: at a pointed full-draught stern the jump across
    the wake is that of a flat plate of half-span T in the cross-flow
    U sin(beta): 2 U sin(beta) sqrt(T^2 - z^2). The lift pushes the ship to
    port and takes some of the Munk moment away."""
    beta = 5.0
    sb = math.sin(math.radians(beta))
    s = LiftingSolver(wig, None, drift_deg=beta)
    sol = s.solve()
    te = s.trailing_edge
    zc = 0.5 * (te.a_m[:, 2] + te.b_m[:, 2])
    plate = 2 * sb * np.sqrt(T**2 - zc**2)
    mid = np.abs(zc) < 0.6 * T
    assert np.allclose(sol.wake_jump_m2_s[mid], plate[mid], rtol=0.05)
    f = sol.ship_forces(1000.0)
    f0 = LiftingSolver(wig, None, drift_deg=beta, wake=False).solve().ship_forces(1000.0)
    assert f[1] > 0.2 * 0.5 * 1000.0 * math.pi * T**2 * sb  # a fair part of the slender-body lift, to port
    assert 0 < f[5] < f0[5]


@pytest.fixture(scope="module")
def wigley_vessel():
    from solvers.hull.geometry import HullGeometry
    from solvers.hull.vessel import Vessel

    hull = HullGeometry(mesh=wigley(L, B, T, 1.0, 60, 12), lpp_m=L, beam_m=B, depth_m=1.0, design_draft_m=T,
                        name="wigley")
    return Vessel(name="wigley", lpp_m=L, beam_m=B, draft_m=T, depth_m=1.0, kg_m=None, gm_m=0.05, hull=hull,
                  definition={})


def test_lifting_study_reports_nondimensional_forces_and_keeps_the_double_body_at_zero_drift(wigley_vessel):
    from solvers.squat import run_squat_study
    from solvers.squat.study import run_lifting_study

    canal = {"width_m": 6.0, "depth_m": 1.0}
    plain = run_squat_study(wigley_vessel, canal, [0.0], speed_m_s=1.5, mesh="coarse")["results"][0]
    study = run_lifting_study(wigley_vessel, canal, [0.0, 1.2], 0.0, speed_m_s=1.5, mesh="coarse")
    r0, r1 = study["results"]
    for k in ("F1_N", "F3_N", "F5_Nm", "sinkage_m", "trim_rad", "keel_clearance_m"):
        assert r0[k] == pytest.approx(plain[k], rel=1e-9, abs=1e-12)
    assert abs(r0["F2_N"]) < 1e-9 * abs(r0["F3_N"]) and r0["wake_jump_max_m2_s"] < 1e-10
    q = 0.5 * study["rho_kg_m3"] * 1.5**2 * L * T
    for r in (r0, r1):
        assert r["Y_prime"] == pytest.approx(r["F2_N"] / q, rel=1e-12, abs=1e-15)
        assert r["N_prime"] == pytest.approx(r["F6_Nm"] / (q * L), rel=1e-12, abs=1e-15)
        assert r["drift_deg"] == 0.0
    assert r1["wake_jump_max_m2_s"] > 0 and study["n_wake_strips"] > 0 and study["n_wake_panels"] > 0


def test_lifting_study_refuses_drift_out_of_range_and_a_hull_turned_into_the_wall(wigley_vessel):
    from solvers.squat.study import run_lifting_study

    with pytest.raises(InputError) as e:
        run_lifting_study(wigley_vessel, {"width_m": 6.0, "depth_m": 1.0}, [0.0], 20.0, mesh="coarse")
    assert e.value.field == "drift_deg"
    with pytest.raises(InputError) as e:
        run_lifting_study(wigley_vessel, {"width_m": 6.0, "depth_m": 1.0}, [0.0], 2.0, mesh="coarse",
                          wake_length_lpp=1e6)
    assert e.value.field == "wake_length_lpp"
    with pytest.raises(InputError) as e:  # 10 deg turns the 10 m hull 0.87 m to each side
        run_lifting_study(wigley_vessel, {"width_m": 3.0, "depth_m": 1.0}, [0.6], 10.0, mesh="coarse")
    assert e.value.field == "offsets_m[0]"


def test_dtc_sternpost_sheds_behind_the_propeller_boss_not_through_it(hull_data_dir):
    from solvers.hull.panelling import panel_wetted_hull
    from solvers.hull.vessel import load_vessel
    from solvers.squat.lifting import BOSS_LENGTH_LPP

    v = load_vessel("dtc", hull_data_dir)
    wet = panel_wetted_hull(v.hull.mesh, v.draft_m, n_panels=1500)
    strict = find_trailing_edge(wet, "dtc")
    te = find_trailing_edge(wet, "dtc", BOSS_LENGTH_LPP * v.lpp_m)
    assert strict.strip_height_m.sum() < 0.35 * v.draft_m  # the skeg below the boss alone
    assert te.strip_height_m.sum() > 0.7 * v.draft_m
    V = wet.vertices
    centre = V[np.abs(V[:, 1]) < 1e-6 * v.lpp_m]
    for a, b in zip(te.a_m, te.b_m, strict=True):  # nothing of the centre-plane profile behind a strip's start
        z0, z1 = sorted((a[2], b[2]))
        at = centre[(centre[:, 2] > z0 + 1e-6) & (centre[:, 2] < z1 - 1e-6)]
        assert np.all(at[:, 0] >= min(a[0], b[0]) - 1e-6 * v.lpp_m)


def test_lifting_study_reports_the_cross_flow_drag_apart(wigley_vessel):
    from solvers.hull.panelling import MESH_DENSITIES, panel_wetted_hull
    from solvers.squat import run_squat_study
    from solvers.squat.cross_flow import LateralProfile, cross_flow_forces

    canal = {"width_m": 6.0, "depth_m": 1.0}
    study = run_squat_study(wigley_vessel, canal, [0.0], speed_m_s=1.5, mesh="coarse", method="lifting",
                            drift_deg=4.0, speeds_m_s=[1.5, 1.8])
    assert study["method"] == "lifting" and study["drift_deg"] == 4.0
    r = study["results"][0]
    assert r["method"] == "lifting"
    fast, slow = r["at_speeds"][1], r["at_speeds"][0]
    assert slow["sinkage_m"] == pytest.approx(r["sinkage_m"], rel=1e-12)
    assert fast["sinkage_m"] > slow["sinkage_m"]
    with pytest.raises(InputError) as e:
        run_squat_study(wigley_vessel, canal, [0.0], mesh="coarse", drift_deg=4.0)
    assert e.value.field == "drift_deg"
    wet = panel_wetted_hull(wigley_vessel.hull.mesh, wigley_vessel.draft_m, n_panels=MESH_DENSITIES["coarse"])
    y, n = cross_flow_forces(LateralProfile.of(wet), 1.5, 4.0, 1.0, study["rho_kg_m3"])
    assert r["F2_cross_flow_N"] == pytest.approx(y, rel=1e-12) and y > 0.0
    assert r["F6_cross_flow_Nm"] == pytest.approx(n, rel=1e-12, abs=1e-12 * y * L)
    assert r["F2_total_N"] == pytest.approx(r["F2_N"] + y, rel=1e-12)
    assert r["F6_total_Nm"] == pytest.approx(r["F6_Nm"] + n, rel=1e-12, abs=1e-12 * y * L)
    q = 0.5 * study["rho_kg_m3"] * 1.5**2 * L * T
    assert r["Y_prime_cross_flow"] == pytest.approx(y / q, rel=1e-12)
    assert r["Y_prime_total"] == pytest.approx(r["Y_prime"] + y / q, rel=1e-12)


def test_the_pre_solve_hull_check_finds_the_studys_trailing_edge(hull_data_dir):
    """check_lifting_hull (the service's check before queueing) finds the edge the study sheds its
    wake from, and refuses a hull without one naming the vessel."""
    from solvers.hull.vessel import load_vessel
    from solvers.squat import run_squat_study
    from solvers.squat.lifting import check_lifting_hull

    v = load_vessel("dtc", hull_data_dir)
    te = check_lifting_hull(v, "coarse")
    out = run_squat_study(v, {"width_m": 600.0, "depth_m": 19.65}, [0.0], gm_m=5.0, mesh="coarse",
                          method="lifting", drift_deg=3.0)
    assert te.n_strips == out["n_wake_strips"] > 0
    with pytest.raises(InputError) as e:
        check_lifting_hull(load_vessel("mega-jumbo", hull_data_dir), "coarse")
    assert e.value.field == "vessel" and "trailing edge" in e.value.rule


def test_pressure_lift_on_a_wigley_hull_carries_the_wake_circulation(wig):
    """The side force from the pressure integral is the lift that the wake's
    circulation carries, rho U sum(jump dz) (Kutta-Joukowski), already at
    640 panels: the surface velocity sees the flow round the keel, stem and
    sternpost and the jump across the wake's cut."""
    s = LiftingSolver(wig, None, drift_deg=2.0)
    sol = s.solve()
    circulation = sol.trefftz_side_force_n(s.trailing_edge.strip_height_m, 1000.0)
    assert circulation > 0  # to port, the water meeting the starboard bow
    assert sol.ship_forces(1000.0)[1] == pytest.approx(circulation, rel=0.03)


def test_munk_moment_of_a_wigley_hull_with_its_sharp_keel_and_ends():
    """No wake: no side force and the Munk moment (m22 - m11) U^2 sin cos
    from the added masses of the same panels, round a keel and a stem and
    sternpost where the cross-flow turns round sharp edges."""
    from solvers.squat.double_body import added_mass

    beta = 8.0
    for nx, nz in ((20, 4), (40, 8)):
        mesh = wigley(L, B, T, 1.0, nx, nz, below_waterline=True)
        m = added_mass(mesh, 1000.0)
        munk = (m[1, 1] - m[0, 0]) * math.sin(math.radians(beta)) * math.cos(math.radians(beta))
        f = LiftingSolver(mesh, None, drift_deg=beta, wake=False).solve().ship_forces(1000.0)
        assert f[5] == pytest.approx(munk, rel=0.03)
        assert abs(f[1]) < 1e-9 * munk / L


def test_dtc_double_body_at_drift_has_the_munk_moment_and_no_side_force(hull_data_dir):
    """The DTC (skeg, boss, counter) without the wake: the Munk moment of its
    own added masses and a side force small beside it (d'Alembert)."""
    from solvers.hull.panelling import MESH_DENSITIES, panel_wetted_hull
    from solvers.hull.vessel import load_vessel
    from solvers.squat.double_body import added_mass

    v = load_vessel("dtc", hull_data_dir)
    wet = panel_wetted_hull(v.hull.mesh, v.draft_m, n_panels=MESH_DENSITIES["medium"])
    beta = 8.0
    m = added_mass(wet, 1025.0)
    munk = (m[1, 1] - m[0, 0]) * math.sin(math.radians(beta)) * math.cos(math.radians(beta))
    f = LiftingSolver(wet, None, drift_deg=beta, wake=False).solve().ship_forces(1025.0)
    assert f[5] == pytest.approx(munk, rel=0.03)
    assert abs(f[1]) * v.lpp_m < 0.05 * munk


def test_edge_gradient_of_a_constant_is_zero_and_the_cut_keeps_its_jump(wig):
    from solvers.squat.lifting import EdgeGradient

    te = find_trailing_edge(wig, "wigley")
    g = EdgeGradient(wig, list(zip(te.port, te.starboard, strict=True)))
    assert np.abs(g.apply(np.full(wig.n_panels, 3.0))).max() < 1e-12
    # a potential odd across the centre plane: at the keel and stem the edge value is shared (zero), so the
    # panels there see the flow round the edge; across the cut each Kutta panel keeps its own value
    odd = np.sign(wig.centers[:, 1])
    v = g.apply(odd)
    h = wig.sizes
    keel = np.isin(np.arange(wig.n_panels), np.concatenate([te.port, te.starboard]), invert=True) & \
        (wig.centers[:, 2] < -T + T / 8)  # the row at the keel (8 rows)
    assert keel.sum() == 2 * 40 - 2 and np.all(np.linalg.norm(v[keel], axis=1) > 0.5 / h[keel])
    shared = EdgeGradient(wig).apply(odd)
    kp = te.port[len(te.port) // 2]  # a Kutta panel clear of the keel and the waterline
    assert abs(v[kp] @ np.array([1.0, 0.0, 0.0])) < 1e-9 < abs(shared[kp] @ np.array([1.0, 0.0, 0.0]))

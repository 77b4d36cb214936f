"""Free-surface squat (solvers.squat.free_surface, shallow_water, hydraulics): limits,
the zero-Froude and slender-body limits, the sinkage feedback, the study's answer and
its refusals. Coarse settings; the full-accuracy runs are docs/validation/squat_free_surface.py."""
import math

import numpy as np
import pytest

from solvers.errors import InputError
from solvers.hull.analytic import wigley
from solvers.hull.clip import clip_below
from solvers.hull.hydrostatics import to_water_frame
from solvers.hull.mesh import Mesh
from solvers.squat import run_squat_study
from solvers.squat.canal import RectangularCanal, SectionCanal
from solvers.squat.free_surface import FEEDBACK_RTOL, FreeSurfaceSquatSolver, midship_area_m2
from solvers.squat.hydraulics import one_dimensional_flow, schijf_critical_speed_m_s, schijf_froude_limit
from solvers.squat.shallow_water import ChokedFlowError, ShallowWaterGrid, ShallowWaterSolver
from solvers.squat.slender_body import sectional_curves, slender_body_squat
from solvers.squat.squat import ShipParticulars, sinkage_trim

G = 9.81
L, B, T = 100.0, 10.0, 6.25
H = 1.5 * T
GRID = ShallowWaterGrid(60, 8, 4.0)


@pytest.fixture(scope="module")
def hull():
    return wigley(L, B, T, 10.0, 40, 8)


@pytest.fixture(scope="module")
def ship():
    return ShipParticulars(L, B, T, 2 / 3 * L * B, 0.0, L**3 * B / 30, 4 / 9 * L * B * T, 1.0)


def _wetted(hull):
    return clip_below(Mesh(to_water_frame(hull.vertices, T, 0.0, 0.0), hull.faces), (0.0, 0.0, 1.0), 0.0).mesh


def _sinkage(f, ship):
    return sinkage_trim(f[2], f[4], ship.waterplane_area_m2, ship.sf_m3, ship.if_m4)[0]


def test_schijf_limit():
    assert schijf_froude_limit(0.0) == pytest.approx(1.0, abs=1e-12)
    A, b, As = 300.0, 30.0, 40.0
    ul = schijf_critical_speed_m_s(A, b, As)

    def most_flux(U):  # the largest flux past the ship any return flow can carry, less the flux to carry
        ur = np.linspace(0.0, 2.0 * U, 200001)
        return float(np.max((U + ur) * (A - As - b * (ur * U + 0.5 * ur * ur) / G)) - U * A)

    # the closed form is the speed at which continuity and Bernoulli stop having a solution
    assert most_flux(0.999 * ul) > 0.0 > most_flux(1.001 * ul)
    ur, dh = one_dimensional_flow(0.95 * ul, A, b, As)
    U = 0.95 * ul
    assert (U + ur) * (A - As - b * dh) == pytest.approx(U * A, rel=1e-9)  # continuity
    assert G * dh == pytest.approx(ur * U + 0.5 * ur * ur, rel=1e-9)  # Bernoulli
    with pytest.raises(InputError) as e:
        one_dimensional_flow(1.001 * ul, A, b, As)
    assert e.value.field == "speed_m_s"


def test_rigid_lid_is_linear_and_free_surface_tends_to_it(hull):
    sw = ShallowWaterSolver(_wetted(hull), lambda y: np.full_like(y, H), -5 * L, 5 * L, L, B, 0.0, GRID)
    u1 = math.sqrt(G * H)
    lid1 = sw.solve(0.1 * u1, free_surface=False)
    lid2 = sw.solve(0.2 * u1, free_surface=False)
    assert lid2.forces[2] / lid1.forces[2] == pytest.approx(4.0, rel=1e-8)
    slow = sw.solve(0.1 * u1, free_surface=True, phi0=lid1.phi_m2_s.ravel())
    assert slow.forces[2] / lid1.forces[2] - 1.0 == pytest.approx(0.005, abs=0.003)  # O(F^2 / 2)
    fast_lid = sw.solve(0.5 * u1, free_surface=False)
    fast = sw.solve(0.5 * u1, free_surface=True, phi0=fast_lid.phi_m2_s.ravel())
    # wide, low-blockage water: the free surface multiplies by about Tuck's 1/sqrt(1 - F^2)
    assert fast.forces[2] / fast_lid.forces[2] == pytest.approx(1.0 / math.sqrt(0.75), rel=0.03)
    assert fast.zeta_m.min() < 0.0  # the level drops alongside


def test_composite_agrees_with_slender_body_theory(hull, ship):
    W = 10 * L
    fs = FreeSurfaceSquatSolver(hull, T, ship, RectangularCanal(W, H), 600, GRID)
    curves = sectional_curves(hull, T, L)
    for fnh in (0.3, 0.6):
        U = fnh * math.sqrt(G * H)
        f, _, _, _ = fs.forces_at(0.0, U, 0.0, 0.0)
        tuck = slender_body_squat(curves, H, W, 0.0, U).sinkage_m
        assert _sinkage(f, ship) == pytest.approx(tuck, rel=0.05)


def test_double_body_recovered_as_froude_goes_to_zero(hull, ship):
    from solvers.hull.panelling import panel_wetted_hull
    from solvers.squat.double_body import DoubleBodySolver

    canal = RectangularCanal(6 * L, H)
    fs = FreeSurfaceSquatSolver(hull, T, ship, canal, 600, GRID)
    U = 0.05 * math.sqrt(G * H)
    r = fs.solve(0.0, U)
    db = DoubleBodySolver(panel_wetted_hull(hull, T, n_panels=600), canal).solve(0.0).forces() * U * U
    assert r.sinkage_m == pytest.approx(_sinkage(db, ship), rel=5e-3)
    assert abs(r.forces_free_surface[2]) < 5e-3 * abs(r.forces_double_body[2])


def test_feedback_converges_to_its_own_attitude(hull, ship):
    fs = FreeSurfaceSquatSolver(hull, T, ship, RectangularCanal(6 * L, H), 600, GRID)
    U = 0.5 * math.sqrt(G * H)
    r = fs.solve(0.0, U)
    assert r.iterations >= 2
    f, _, _, _ = fs.forces_at(0.0, U, r.sinkage_m, r.trim_rad)
    again = sinkage_trim(f[2], f[4], ship.waterplane_area_m2, ship.sf_m3, ship.if_m4)
    assert again[0] == pytest.approx(r.sinkage_m, rel=FEEDBACK_RTOL)
    rigid = _sinkage(fs.forces_at(0.0, U, 0.0, 0.0)[0], ship)
    assert r.sinkage_m > rigid  # a sunk hull narrows the gap under it: more suction


def test_model_chokes_at_the_one_dimensional_limit(hull):
    """A hull held at its attitude loses flow area to the drop only beside it
    (breadth W - B): the one-dimensional limit is then Schijf's with A / (W - B)
    for the mean depth; the 2-D model must choke there (measured: 1 % below)."""
    W = 3 * B
    ul = schijf_critical_speed_m_s(W * H, W - B, midship_area_m2(hull, T, L))
    sw = ShallowWaterSolver(_wetted(hull), lambda y: np.full_like(y, H), -W / 2, W / 2, L, B, 0.0,
                            ShallowWaterGrid(60, 8, 6.0))

    def subcritical(U):
        try:
            lid = sw.solve(U, free_surface=False)
            sw.solve(U, free_surface=True, phi0=lid.phi_m2_s.ravel())
            return True
        except ChokedFlowError:
            return False

    assert subcritical(0.96 * ul)
    assert not subcritical(1.03 * ul)


def test_bank_side_drop_and_suction(hull, ship):
    W = 6 * B
    fs = FreeSurfaceSquatSolver(hull, T, ship, RectangularCanal(W, H), 600, GRID)
    r = fs.solve(1.5 * B, 0.5 * math.sqrt(G * H))
    f = r.flow
    from solvers.squat.study import elevation_lines

    e = elevation_lines(f)
    assert min(e["port_m"]) < min(e["starboard_m"]) < 0.0  # port is the bank side
    assert r.forces[1] > 0.0  # pulled towards the near (port) wall
    assert r.forces_free_surface[1] > 0.0  # and more so with the free surface


def test_refusals(hull, ship):
    fs = FreeSurfaceSquatSolver(hull, T, ship, RectangularCanal(6 * L, H), 600, GRID)
    with pytest.raises(InputError) as e:
        fs.solve(0.0, fs.speed_limit_m_s)
    assert e.value.field == "speed_m_s" and f"{fs.speed_limit_m_s:.4g}" in e.value.rule
    with pytest.raises(InputError) as e:
        FreeSurfaceSquatSolver(hull, T, ship, RectangularCanal(6 * L, math.inf), 600, GRID)
    assert e.value.field == "canal.depth_m"
    short = FreeSurfaceSquatSolver(hull, T, ship, RectangularCanal(math.inf, H), 600, ShallowWaterGrid(60, 8, 1.0))
    with pytest.raises(InputError) as e:
        short.solve(0.0, 0.7 * math.sqrt(G * H))
    assert e.value.field == "free_surface.truncation_lpp"
    with pytest.raises(InputError) as e:
        ShallowWaterGrid(5, 8, 4.0)
    assert e.value.field == "free_surface.cells_per_lpp"
    with pytest.raises(InputError) as e:
        run_squat_study("mega-jumbo", {"width_m": 600, "depth_m": 19.65}, [0.0], method="free-surface")
    assert e.value.field == "method"
    with pytest.raises(InputError) as e:
        run_squat_study("mega-jumbo", {"width_m": 600, "depth_m": 19.65}, [0.0], method="free_surface",
                        free_surface={"cells": 3})
    assert e.value.field == "free_surface.cells"


@pytest.mark.slow
def test_study_answer_and_allowable_speed():
    grid = {"cells_per_lpp": 40, "cells_per_beam": 6, "truncation_lpp": 3.0}
    out = run_squat_study("mega-jumbo", {"width_m": 600, "depth_m": 19.65}, [150.0], speed_m_s=4.0,
                          required_ukc_m=1.0, mesh="coarse", method="free_surface", free_surface=grid)
    assert out["method"] == "free_surface" and out["speed_limit_m_s"] < out["critical_speed_m_s"]
    r = out["results"][0]
    for k in ("sinkage_m", "trim_rad", "heel_rad", "sinkage_max_m", "keel_clearance_m", "F3_N", "method",
              "critical_speed_m_s", "feedback_iterations", "allowable_speed_m_s", "allowable_speed_tolerance_m_s"):
        assert k in r
    assert r["shallow_water_factor"] == 1.0 and r["keel_clearance_corrected_m"] == r["keel_clearance_m"]
    assert r["feedback_iterations"] >= 2
    e = r["free_surface_elevation"]
    assert len(e["x_m"]) == len(e["port_m"]) == len(e["starboard_m"]) > 10
    u = r["allowable_speed_m_s"]
    assert r["allowable_speed_limited_by"] == "keel_clearance" and 0 < u < out["speed_limit_m_s"]
    # the bracket: clearance holds at u and fails one tolerance above it
    margin = 19.65 - 17.0 - 1.0
    at = run_squat_study("mega-jumbo", {"width_m": 600, "depth_m": 19.65}, [150.0], speed_m_s=u, mesh="coarse",
                         method="free_surface", free_surface=grid)["results"][0]
    above = run_squat_study("mega-jumbo", {"width_m": 600, "depth_m": 19.65}, [150.0],
                            speed_m_s=u + r["allowable_speed_tolerance_m_s"], mesh="coarse",
                            method="free_surface", free_surface=grid)["results"][0]
    assert at["sinkage_max_m"] <= margin * (1 + 2 * FEEDBACK_RTOL)
    assert above["sinkage_max_m"] > margin * (1 - 2 * FEEDBACK_RTOL)


def test_sloped_bank_section_solves(hull, ship):
    """A section with 1:4 banks: the shallow fringe at the waterline is locally
    supercritical at any speed and must not be mistaken for choking; the hull
    nearer the bank sinks more than on the centre line."""
    s = 4.0 * H
    section = SectionCanal([[-3 * B - s, 0.0], [-3 * B, -H], [3 * B, -H], [3 * B + s, 0.0]])
    fs = FreeSurfaceSquatSolver(hull, T, ship, section, 600, GRID)
    U = 0.4 * math.sqrt(G * H)
    centre = fs.solve(0.0, U)
    near = fs.solve(2.0 * B, U, start=(centre.sinkage_m, centre.trim_rad))
    assert 0.0 < centre.sinkage_m < near.sinkage_m
    assert near.forces[1] > 0.0  # drawn towards the near (port) bank


def test_local_choking_at_the_study_speed_is_a_stated_refusal(monkeypatch):
    """Flow that turns locally critical below the section's limit (beside a bank, say) is an
    InputError naming speed_m_s with the solver's reason, not an internal error."""
    from solvers.squat import free_surface

    def choke(self, offset_m, speed_m_s, start=(0.0, 0.0), **kw):
        raise ChokedFlowError(f"no subcritical free-surface flow at {speed_m_s:g} m/s")

    monkeypatch.setattr(free_surface.FreeSurfaceSquatSolver, "solve", choke)
    with pytest.raises(InputError) as e:
        run_squat_study("mega-jumbo", {"width_m": 600, "depth_m": 19.65}, [0.0], speed_m_s=4.0, mesh="coarse",
                        method="free_surface", free_surface={"cells_per_lpp": 40, "cells_per_beam": 6,
                                                             "truncation_lpp": 3.0})
    assert e.value.field == "speed_m_s" and "no subcritical" in e.value.rule

"""Cross-flow drag (solvers.squat.cross_flow): the strip sum against a box's
closed form, signs and symmetry, the shallow-water growth, zero at zero drift."""
import math

import numpy as np
import pytest

from solvers.hull.analytic import box_barge, wigley
from solvers.hull.clip import clip_below
from solvers.hull.hydrostatics import to_water_frame
from solvers.hull.mesh import Mesh
from solvers.squat.cross_flow import SHALLOW_CD, LateralProfile, cross_flow_forces, hoerner_cd, shallow_water_cd

RHO = 1025.0


def _wetted(mesh, draft):
    return clip_below(Mesh(to_water_frame(mesh.vertices, draft, 0.0, 0.0), mesh.faces), (0.0, 0.0, 1.0), 0.0).mesh


def test_box_equals_the_closed_form():
    L, B, T = 100.0, 16.0, 8.0  # B / 2T = 1
    prof = LateralProfile.of(_wetted(box_barge(L, B, 12.0, 20, 4, 6), T))
    assert prof.draft_m == pytest.approx(np.full_like(prof.draft_m, T), rel=1e-9)
    assert prof.beam_m == pytest.approx(np.full_like(prof.beam_m, B), rel=1e-9)
    U, beta = 2.0, 8.0
    y, n = cross_flow_forces(prof, U, beta, math.inf, RHO)
    v = U * math.sin(math.radians(beta))
    assert y == pytest.approx(0.5 * RHO * float(hoerner_cd(1.0)) * L * T * v * v, rel=1e-9)
    assert abs(n) < 1e-9 * abs(y) * L  # fore-aft symmetric: no moment about midship
    # shallow water: T/h = 0.8 takes the coefficient 64 % of the way to its limit
    ys, _ = cross_flow_forces(prof, U, beta, T / 0.8, RHO)
    cd = float(hoerner_cd(1.0))
    assert ys / y == pytest.approx((cd + (SHALLOW_CD - cd) * 0.64) / cd, rel=1e-9)


def test_signs_symmetry_and_scaling():
    L, B, T = 100.0, 10.0, 6.25
    prof = LateralProfile.of(_wetted(wigley(L, B, T, 10.0, 40, 8), T))
    assert cross_flow_forces(prof, 3.0, 0.0, 9.0, RHO) == (0.0, 0.0)
    y4, n4 = cross_flow_forces(prof, 3.0, 4.0, 9.0, RHO)
    y8, _ = cross_flow_forces(prof, 3.0, 8.0, 9.0, RHO)
    ym, nm = cross_flow_forces(prof, 3.0, -4.0, 9.0, RHO)
    assert y4 > 0.0  # bow to port: the ship slides to starboard, the drag pushes it to port
    assert (ym, nm) == pytest.approx((-y4, -n4), rel=1e-12)
    assert y8 / y4 == pytest.approx((math.sin(math.radians(8)) / math.sin(math.radians(4))) ** 2, rel=1e-12)
    assert cross_flow_forces(prof, 6.0, 4.0, 9.0, RHO)[0] / y4 == pytest.approx(4.0, rel=1e-12)


def test_coefficients():
    assert float(hoerner_cd(1.0)) == pytest.approx(0.83, abs=0.01)  # Hoerner's curve at B = 2T
    assert float(hoerner_cd(10.0)) == pytest.approx(0.559, abs=1e-3)  # held at the table's end
    assert float(shallow_water_cd(0.8, 5.0, math.inf)) == 0.8
    assert float(shallow_water_cd(0.8, 5.0, 5.0)) == pytest.approx(SHALLOW_CD)

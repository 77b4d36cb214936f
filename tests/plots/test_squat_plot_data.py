"""Image-free checks of the squat figures' data (app.plots.squat): values, units, labels, sources."""
from __future__ import annotations

import math
import subprocess
import sys

import pytest

from app.plots import render
from app.plots.figure import PlotUnavailable
from app.plots.squat import (
    FAIRWAY,
    SquatStudyView,
    allowable_speed_data,
    draw,
    side_force_data,
    sinkage_offset_data,
    sinkage_speed_data,
)
from solvers.errors import InputError
from solvers.squat import empirical
from tests.plots._study import CANAL, SHIP, study

G = 9.81
H = CANAL["depth_m"]
U_CAP = 0.7 * math.sqrt(G * H)


def by_label(panel, start):
    [s] = [s for s in panel.series if s.label.startswith(start)]
    return s


def test_allowable_speed_is_the_stored_one_sorted_by_offset():
    result, request = study()
    data = allowable_speed_data(result, request)
    [panel] = data.panels
    fw = by_label(panel, FAIRWAY)
    rows = sorted(result["offsets"], key=lambda r: r["offset_m"])
    assert fw.x == (0.0, 75.0, 150.0)
    assert fw.y == tuple(r["allowable_speed_m_s"] for r in rows)
    assert fw.source == FAIRWAY
    assert panel.x_axis == "track offset from the canal centre line (+ port) [m]"
    assert panel.y_axis == "allowable speed [m/s]" and panel.y_knots
    assert "1 m" in panel.title  # the required keel clearance
    # the suction grows with the offset in _study, so the allowable speed falls
    assert fw.y[0] > fw.y[1] > fw.y[2]


@pytest.mark.parametrize("formula, where, width", [
    (empirical.tuck, "midship", math.inf),
    (empirical.icorels, "bow", math.inf),
    (empirical.huuska_guliev, "bow", CANAL["width_m"]),
])
def test_empirical_allowable_speed_leaves_the_required_clearance(formula, where, width):
    result, request = study(required_ukc_m=1.0)
    [panel] = allowable_speed_data(result, request).panels
    name = formula.__name__
    label = {"tuck": "Tuck (1966)", "icorels": "ICORELS (1980)", "huuska_guliev": "Huuska/Guliev (1976)"}[name]
    line = by_label(panel, label)
    assert line.source == label and where in line.label
    u = line.y[0]
    assert line.y == (u, u) and line.x == (0.0, 150.0)  # offset-free: a horizontal line over the offsets
    cb = SHIP["displacement_m3"] / (SHIP["lpp_m"] * SHIP["beam_m"] * SHIP["draft_m"])
    case = empirical.SquatCase(lpp_m=SHIP["lpp_m"], beam_m=SHIP["beam_m"], draft_m=SHIP["draft_m"],
                               block_coefficient=cb, speed_m_s=u, depth_m=H, channel_width_m=width)
    assert 0 < u < U_CAP
    # the squat the formula predicts at that speed is what leaves 1 m under the keel
    assert formula(case).sinkage_max_m == pytest.approx(H - SHIP["draft_m"] - 1.0, abs=1e-6)


def test_allowable_speed_marks_the_model_limit_and_orders_the_formulas():
    result, request = study()
    [panel] = allowable_speed_data(result, request).panels
    cap = by_label(panel, "model limit F_nh = 0.7")
    assert cap.y[0] == pytest.approx(U_CAP)
    tuck, icorels = by_label(panel, "Tuck").y[0], by_label(panel, "ICORELS").y[0]
    assert icorels < tuck  # C_s 2.4 > C_z 1.46: more squat, lower speed


def test_a_larger_keel_clearance_lowers_every_allowable_speed():
    lo = allowable_speed_data(*study(required_ukc_m=0.5)).panels[0]
    hi = allowable_speed_data(*study(required_ukc_m=2.0)).panels[0]
    for a, b in zip(lo.series[:-1], hi.series[:-1], strict=True):
        assert all(x > y for x, y in zip(a.y, b.y, strict=False)), (a.label, a.y, b.y)


def test_allowable_speed_needs_a_required_keel_clearance():
    with pytest.raises(PlotUnavailable, match="required_ukc_m"):
        allowable_speed_data(*study(required_ukc_m=None))


def test_no_empirical_lines_in_a_section_canal():
    result, request = study()
    view = SquatStudyView.from_study(result, request)
    assert view.static_clearance_m == pytest.approx(H - SHIP["draft_m"])
    section = {"points_y_z_m": [[-300, 0], [-300, -H], [300, -H], [300, 0]]}
    result["canal"] = section
    [panel] = allowable_speed_data(result, request).panels
    assert [s.source for s in panel.series] == [FAIRWAY, "solvers.squat.MAX_DEPTH_FROUDE"]


@pytest.mark.parametrize("quantity, key", [("midship", "sinkage_m"), ("deepest", "sinkage_max_m")])
def test_sinkage_versus_speed_scales_with_u2_and_the_shallow_water_factor(quantity, key):
    result, request = study()
    data = sinkage_speed_data(result, request, quantity=quantity, n_speeds=11)
    linear, shallow = data.panels
    assert linear.invert_y and linear.y_unit == "m" and linear.x_unit == "m/s"
    assert "shallow-water factor" in shallow.title and "U^2" in linear.title
    rows = sorted(result["offsets"], key=lambda r: r["offset_m"])
    fw_lin = [s for s in linear.series if s.source == FAIRWAY]
    fw_sh = [s for s in shallow.series if s.source == FAIRWAY]
    assert [s.label for s in fw_lin] == [f"{FAIRWAY}, offset {r['offset_m']:g} m" for r in rows]
    for row, lin, sh in zip(rows, fw_lin, fw_sh, strict=True):
        assert lin.x[0] == 0 and lin.x[-1] < U_CAP and lin.x[-1] > 0.99 * U_CAP and len(lin.x) == 11
        for u, a, b in zip(lin.x, lin.y, sh.y, strict=True):
            assert a == pytest.approx(row[key] * u * u, rel=1e-12)
            assert b == pytest.approx(row[key] * u * u / math.sqrt(1 - u * u / (G * H)), rel=1e-12)
        assert lin.color == sh.color  # the same offset in the same colour
    margins = [s for s in linear.series if s.source == "request"]
    if quantity == "deepest":
        assert margins[0].y[0] == pytest.approx(H - SHIP["draft_m"] - 1.0)
    else:
        assert margins == []


def test_sinkage_versus_speed_refuses_an_unknown_quantity():
    with pytest.raises(InputError) as e:
        sinkage_speed_data(*study(), quantity="bow")
    assert e.value.field == "quantity"


def test_sinkage_versus_offset_at_a_speed():
    result, request = study()
    data = sinkage_offset_data(result, request, speed_m_s=5.0)
    mid, deep = data.panels
    assert "5.00 m/s" in data.title and "9.7 kn" in data.title
    rows = sorted(result["offsets"], key=lambda r: r["offset_m"])
    fac = 1 / math.sqrt(1 - 25 / (G * H))
    for panel, key in ((mid, "sinkage_m"), (deep, "sinkage_max_m")):
        lin, sh = panel.series
        assert lin.x == (0.0, 75.0, 150.0) and panel.invert_y
        assert lin.y == pytest.approx([r[key] * 25 for r in rows], rel=1e-12)
        assert sh.y == pytest.approx([r[key] * 25 * fac for r in rows], rel=1e-12)
        assert "linear" in lin.label and "shallow-water factor" in sh.label


def test_offset_figures_default_to_the_lowest_allowable_speed():
    result, request = study()
    low = min(r["allowable_speed_m_s"] for r in result["offsets"])
    assert f"{low:.2f} m/s" in sinkage_offset_data(result, request).title
    result, request = study(required_ukc_m=None)
    assert "5.00 m/s" in side_force_data(result, request).title


@pytest.mark.parametrize("speed", [0.7 * math.sqrt(G * H), 30.0, 0.0, -1.0, math.nan])
def test_offset_figures_refuse_speeds_outside_the_model(speed):
    with pytest.raises(InputError) as e:
        sinkage_offset_data(*study(), speed_m_s=speed)
    assert e.value.field == "speed_m_s"


def test_side_force_and_yaw_moment_in_kn_and_mn_m_with_their_signs():
    result, request = study()
    data = side_force_data(result, request, speed_m_s=4.0)
    f2, f6 = data.panels
    assert f2.y_unit == "kN" and "+ port" in f2.y_label and f6.y_unit == "MN m"
    rows = sorted(result["offsets"], key=lambda r: r["offset_m"])
    assert f2.series[0].y == pytest.approx([r["F2_N"] * 16 / 1e3 for r in rows], rel=1e-12)
    assert f6.series[0].y == pytest.approx([r["F6_Nm"] * 16 / 1e6 for r in rows], rel=1e-12)
    assert f2.series[0].y[-1] > 0 > f6.series[0].y[-1]  # pulled to the port wall, bow turned away


def test_the_solver_answer_works_too_and_every_series_names_its_source():
    result, request = study()
    solver_shape = {**{k: v for k, v in result.items() if k != "offsets"}, "results": result["offsets"]}
    for fn in (allowable_speed_data, sinkage_speed_data, sinkage_offset_data, side_force_data):
        a, b = fn(result, request), fn(solver_shape, request)
        assert a == b
        assert all(s.source and s.label for s in a.series())
        assert all("[" in p.x_axis and "[" in p.y_axis for p in a.panels)
        assert "mega-jumbo" in a.notes[0] and "588 panels" in a.notes[0]


def test_render_svg_and_png():
    fig = draw(allowable_speed_data(*study()))
    svg, png = render(fig, "svg"), render(fig, "png")
    assert b"<svg" in svg[:500] and svg.rstrip().endswith(b"</svg>")
    assert png[:8] == b"\x89PNG\r\n\x1a\n"
    with pytest.raises(ValueError):
        render(fig, "pdf")


def test_drawing_uses_no_pyplot():
    code = ("import sys; from tests.plots._study import study; from app.plots.squat import *; "
            "from app.plots import render; render(sinkage_speed_figure(*study()), 'png'); "
            "assert 'matplotlib.pyplot' not in sys.modules, 'pyplot imported'")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=120)
    assert out.returncode == 0, out.stderr[-2000:]


def test_deep_water_has_no_finite_allowable_speed_and_no_empirical_lines():
    result, request = study(canal={"width_m": "inf", "depth_m": "inf"})
    # the solver's answer: no finite allowable speed, reported as null (strict JSON)
    assert all(r["allowable_speed_m_s"] is None for r in result["offsets"])
    data = allowable_speed_data(result, request)
    [fw] = data.panels[0].series  # no formulas, no F_nh limit in deep water
    assert all(math.isnan(u) for u in fw.y)
    assert "without a finite allowable speed" in data.notes[-1]
    render(draw(data), "png")
    # sinkage still scales with U^2 (factor 1) up to the default range
    [lin, sh] = sinkage_speed_data(result, request).panels
    assert lin.series[0].y == sh.series[0].y


def test_a_result_without_ship_particulars_is_unavailable_not_an_error():
    result, request = study()
    del result["ship"]
    for fn in (allowable_speed_data, sinkage_speed_data, sinkage_offset_data, side_force_data):
        with pytest.raises(PlotUnavailable, match="ship particulars"):
            fn(result, request)

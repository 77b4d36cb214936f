"""The squat figures of a ``method: lifting`` study: the U^2 figures apply (the lifting solve is
linear in U), the side-force figure names the method and adds the cross-flow drag, and no
pressure or free-surface figure (a lifting study stores no panels and has no free surface)."""
from __future__ import annotations

import pytest

from app.plots.figure import PlotUnavailable
from app.plots.squat import (
    FAIRWAY_LIFTING,
    free_surface_data,
    pressure_data,
    side_force_data,
    sinkage_offset_data,
    sinkage_speed_data,
)
from tests.plots._study import lifting_study, study

OFFSETS = [150.0, 0.0, 75.0]


def test_side_force_adds_the_cross_flow_drag_scaled_by_u2():
    result, request = lifting_study(OFFSETS, drift_deg=5.0)
    data = side_force_data(result, request, speed_m_s=3.0)
    rows = sorted(result["offsets"], key=lambda r: r["offset_m"])
    for panel, key, total, div in zip(data.panels, ("F2_N", "F6_Nm"), ("F2_total_N", "F6_total_Nm"), (1e3, 1e6),
                                      strict=False):
        linear, _, with_cross_flow = panel.series
        assert FAIRWAY_LIFTING in linear.label and "cross-flow" in with_cross_flow.label
        assert linear.y == pytest.approx(tuple(9.0 * r[key] / div for r in rows))
        assert with_cross_flow.y == pytest.approx(tuple(9.0 * r[total] / div for r in rows))
    assert any("Drift 5 deg" in n for n in data.notes)
    # the double body's figure has no such series
    assert all(len(p.series) == 2 for p in side_force_data(*study(OFFSETS), speed_m_s=3.0).panels)


def test_linear_figures_name_the_method_and_the_offset_figures_are_unavailable():
    result, request = lifting_study(OFFSETS)
    for data in (sinkage_speed_data(result, request), sinkage_offset_data(result, request, speed_m_s=3.0)):
        assert any(FAIRWAY_LIFTING in n for n in data.notes)
    with pytest.raises(PlotUnavailable, match="lifting"):
        pressure_data(result, request, None, {})
    with pytest.raises(PlotUnavailable, match="lifting"):
        free_surface_data(result, request)

"""Transit plans at the API edge: the definition's documented example and the answers' shapes.

The definition is validated by the library (``solvers.transit.load_transit``;
fields and rules in ``docs/transits.md``), one set of rules for the CLI and
the API: the body is declared here as a JSON object with an example, not
re-modelled. SI units, the unit in every name; times ISO 8601 with a UTC
offset; probabilities per transit.
"""
from __future__ import annotations

from typing import Any

from pydantic import BaseModel, ConfigDict, Field

EXAMPLE_TRANSIT: dict[str, Any] = {
    "name": "inbound, two legs",
    "vessel": "mega-jumbo",
    "draught_fore_m": 16.8, "draught_aft_m": 17.2, "gm_m": 5.0,
    "squat": {"method": "double_body", "mesh": "coarse", "tide_step_m": 0.5},
    "tide": {"harmonic": {"mean_level_m": 2.0, "epoch_utc": "2027-03-01T00:00:00Z",
                          "constituents": [{"name": "M2", "amplitude_m": 1.6, "period_h": 12.4206,
                                            "phase_deg": 40.0}]}},
    "route": [
        {"name": "outer approach", "length_m": 15000, "speed_m_s": 6.0, "allowance_m": 0.5,
         "canal": {"width_m": 2000, "depth_m": 19.3},
         "waves": {"hs_m": 2.0, "tp_s": 11.0, "heading_deg": 165, "spreading_s": 10}},
        {"name": "inner channel", "length_m": 8000, "speed_m_s": 4.0, "offset_m": 20.0, "allowance_m": 0.3,
         "tide_lag_s": 1200,
         "canal": {"points_y_z_m": [[-200, 0], [-100, -18.2], [140, -18.2], [220, 0]]}},
    ],
    "departures": {"start_utc": "2027-03-01T00:00:00Z", "end_utc": "2027-03-02T00:00:00Z", "step_s": 600},
    "criterion": {"max_p_touch": 1e-4, "min_net_ukc_m": 0.5},
    "max_draught": {"departure_utc": "2027-03-01T06:00:00Z"},
}

TRANSIT_BODY_DOC = (
    "A transit definition (docs/transits.md): vessel (catalogue name or one of your vessel ids), "
    "draught_fore_m, draught_aft_m, gm_m, squat, hydrodynamics, tide (series or harmonic, levels above chart "
    "datum), route (legs: name, length_m, canal with depths to chart datum, offset_m, speed_m_s, allowance_m, "
    "tide_lag_s, waves), departures (start_utc, end_utc, step_s), criterion (max_p_touch, min_net_ukc_m), "
    "max_draught. Unknown keys are refused."
)


class TransitDepartureOut(BaseModel):
    """One departure of a plan (``solvers.transit.plan_transit(...)["departures"]``)."""

    model_config = ConfigDict(extra="allow")

    index: int = Field(description="Position in the departure window, from 0 at start_utc")
    departure_utc: str
    p_touch: float = Field(description="Probability of touching the bottom during the transit")
    expected_touches: float | None = Field(default=None, description="Expected number of touches (null: certain)")
    min_net_ukc_m: float | None = Field(
        default=None, description="Minimum static net under-keel clearance over the route, m (null: the squat is "
        "not solvable at that tide, counted as a touch)")
    limiting_leg: str
    limiting_keel_point: str = Field(description="bow, stern, bilge_port or bilge_starboard")
    limiting_time_utc: str
    touch_leg: str | None = Field(default=None, description="The leg with the most expected touches")
    go: bool


class TransitDeparturePage(BaseModel):
    items: list[TransitDepartureOut]
    next_page_token: str | None = Field(description="Pass as page_token for the next page; null on the last page")

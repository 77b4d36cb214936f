"""Squat study request: a vessel on track offsets in a canal section.

Units: metres (``*_m``). ``canal`` is either rectangular (``width_m``,
``depth_m``, either may be ``"inf"``) or an arbitrary section
(``points_y_z_m``: (y, z) points of the wetted section in the water frame, y
to port, z up from the still-water plane, so the bottom has z < 0).

Physical bounds (``solvers.squat.canal``; beyond them the numbers only
overflow): width and |offset| at most 100 km, depth and keel clearance at
most 11 km, GM at most :data:`MAX_GM_M`, speeds at most 50 m/s
(``solvers.squat.speeds.MAX_SPEED_M_S``).
"""
from __future__ import annotations

from typing import TYPE_CHECKING, Annotated, Literal

from pydantic import AliasChoices, ConfigDict, Field, ValidationInfo, field_validator, model_validator
from pydantic.config import JsonValue

from solvers.squat.canal import MAX_CANAL_DEPTH_M, MAX_CANAL_WIDTH_M, MAX_SECTION_POINTS
from solvers.squat.speeds import MAX_FREE_SURFACE_SPEEDS, MAX_SPEED_M_S, MAX_SPEEDS

from ..core.canal import canal_for_solver
from .common import MeshSize, StrictModel, finite_within, positive_or_inf_at_most

#: ``method`` of a squat study (``solvers.squat.study.METHODS``).
SquatMethod = Literal["double_body", "free_surface", "lifting"]
#: Largest |drift_deg| of a lifting study (``solvers.squat.lifting.MAX_DRIFT_DEG``).
MAX_DRIFT_DEG = 12.0

#: Hard caps independent of the settings (the settings may only lower them).
MAX_OFFSETS_HARD = 1000
#: Largest metacentric height, m: ten times the largest of ships in service (stiff bulk carriers, ~10 m).
MAX_GM_M = 100.0

if TYPE_CHECKING:  # mypy cannot call the factories: the value types (pydantic gets the constrained forms)
    SectionY = float
    SectionZ = float
    TrackOffset = float
    CanalWidth = float | str
    CanalDepth = float | str
else:
    SectionY = finite_within(-MAX_CANAL_WIDTH_M, MAX_CANAL_WIDTH_M)
    SectionZ = finite_within(-MAX_CANAL_DEPTH_M, MAX_CANAL_DEPTH_M)
    TrackOffset = finite_within(-MAX_CANAL_WIDTH_M, MAX_CANAL_WIDTH_M)
    CanalWidth = positive_or_inf_at_most(MAX_CANAL_WIDTH_M)
    CanalDepth = positive_or_inf_at_most(MAX_CANAL_DEPTH_M)
#: A ship speed, m/s: a number (not a string or a boolean) in (0, MAX_SPEED_M_S].
Speed = Annotated[float, Field(strict=True, gt=0, le=MAX_SPEED_M_S, allow_inf_nan=False)]
#: The old request name of ``required_ukc_m``, still accepted.
DEPRECATED_UKC_NAME = "required_keel_clearance_m"


class Canal(StrictModel):
    width_m: CanalWidth | None = Field(
        default=None, description='Width at the waterline, m, or "inf"')
    depth_m: CanalDepth | None = Field(
        default=None, description='Water depth, m, or "inf"')
    points_y_z_m: (
        Annotated[list[tuple[SectionY, SectionZ]], Field(min_length=3, max_length=MAX_SECTION_POINTS)] | None
    ) = Field(default=None, description="Section polyline [[y_m, z_m], ...], water frame")

    @model_validator(mode="after")
    def _one_form(self):
        rect = self.width_m is not None or self.depth_m is not None
        if rect and self.points_y_z_m is not None:
            raise ValueError("give either width_m and depth_m, or points_y_z_m, not both")
        if not rect and self.points_y_z_m is None:
            raise ValueError("give width_m and depth_m, or points_y_z_m")
        if rect and (self.width_m is None or self.depth_m is None):
            raise ValueError("a rectangular canal needs both width_m and depth_m")
        return self

    def for_solver(self) -> dict:
        """The canal with ``"inf"`` as ``float('inf')`` (not JSON-serialisable)."""
        return canal_for_solver(self.model_dump(mode="json"))


#: The OpenAPI examples of a squat-study body (schemathesis' examples phase sends them).
SQUAT_STUDY_EXAMPLES: list[JsonValue] = [
    {"vessel": "mega-jumbo", "canal": {"width_m": 600, "depth_m": 19.65}, "offsets_m": [0, 50, 100],
     "gm_m": 5.0, "required_ukc_m": 1.0, "mesh": "coarse", "speeds_m_s": [2.0, 4.0, 6.0]},
    {"vessel": "mega-jumbo", "canal": {"points_y_z_m": [[-160, 0], [-110, -19.65], [110, -19.65], [160, 0]]},
     "offsets_m": [0, 40], "required_ukc_m": 1.5},
]


class FreeSurfaceGrid(StrictModel):
    """Depth-averaged free-surface grid (``solvers.squat.shallow_water.ShallowWaterGrid``);
    the bounds are the solver's, so every accepted grid is one the solver takes."""

    cells_per_lpp: int = Field(default=100, ge=20, le=800, strict=True,
                               description="Cells along the ship's length over the hull")
    cells_per_beam: int = Field(default=12, ge=4, le=80, strict=True, description="Cells across the beam")
    truncation_lpp: float = Field(default=4.0, ge=1.0, le=20.0, strict=True, allow_inf_nan=False,
                                  description="Patch length ahead, astern (and abeam in open water), ship lengths")


class SquatStudyRequest(StrictModel):
    model_config = ConfigDict(json_schema_extra={"examples": SQUAT_STUDY_EXAMPLES})

    @model_validator(mode="before")
    @classmethod
    def _one_ukc_name(cls, data):
        if isinstance(data, dict) and "required_ukc_m" in data and DEPRECATED_UKC_NAME in data:
            raise ValueError(f"give required_ukc_m only ({DEPRECATED_UKC_NAME} is its deprecated name)")
        return data

    vessel: str = Field(min_length=1, max_length=200, description="Catalogue name (e.g. mega-jumbo) or vessel id")
    canal: Canal
    offsets_m: list[TrackOffset] = Field(
        min_length=1,
        max_length=MAX_OFFSETS_HARD,
        description="Track offsets from the canal centre line, m, y to port (limit: FAIRWAY_MAX_OFFSETS)",
    )
    gm_m: Annotated[float, Field(strict=True, gt=0, le=MAX_GM_M)] | None = Field(
        default=None, description="Metacentric height for heel, m")
    required_ukc_m: Annotated[float, Field(strict=True, ge=0, le=MAX_CANAL_DEPTH_M)] | None = Field(
        default=None,
        validation_alias=AliasChoices("required_ukc_m", DEPRECATED_UKC_NAME),
        description="Minimum keel clearance, m (the CLI's --required-ukc-m); when given each offset gets "
        f"allowable_speed_m_s. {DEPRECATED_UKC_NAME} is accepted as a deprecated name",
    )
    mesh: MeshSize = Field(default="medium", description="Hull panelling: coarse | medium (default, as the CLI) | fine")
    method: SquatMethod = Field(
        default="double_body",
        description="double_body: rigid still-water plane, scaled by U^2 (the fast screen); free_surface: "
                    "non-linear depth-averaged free surface with sinkage and trim fed back (slower); lifting: "
                    "the double body with a Kutta wake from the stern at drift_deg, cross-flow drag apart "
                    "(rectangular canals; about 2.4x the double body's time)",
    )
    free_surface: FreeSurfaceGrid | None = Field(
        default=None, description="Free-surface grid (method free_surface only; default the solver's)"
    )
    speeds_m_s: list[Speed] | None = Field(
        default=None,
        max_length=MAX_SPEEDS,
        description=f"Ship speeds, m/s: each offset's result gets at_speeds (sinkage, trim, heel, corners, keel "
        f"clearance at each), each below the section's speed limit (speed_limit_m_s). double_body and lifting: scaled "
        f"from the one solve by U^2 (depth Froude number below 0.7, up to {MAX_SPEEDS}); free_surface: each speed "
        f"solved (up to {MAX_FREE_SURFACE_SPEEDS}). The offset's own fields are at 1 m/s",
    )
    drift_deg: float = Field(
        default=0.0, ge=-MAX_DRIFT_DEG, le=MAX_DRIFT_DEG, strict=True, allow_inf_nan=False,
        description="Drift angle, degrees, positive bow to port (method lifting only; 0 otherwise); "
                    "the lifting study's forces are in the ship's axes",
    )

    @field_validator("free_surface")
    @classmethod
    def _grid_needs_free_surface(cls, grid, info: ValidationInfo):
        if grid is not None and info.data.get("method") != "free_surface":
            raise ValueError("applies to method free_surface only")
        return grid

    @field_validator("drift_deg")
    @classmethod
    def _drift_needs_lifting(cls, drift: float, info: ValidationInfo):
        if drift != 0.0 and info.data.get("method") != "lifting":
            raise ValueError("a drift angle needs method lifting (the other methods have no circulation)")
        return drift

    def solver_method(self) -> dict:
        """``method``, ``free_surface`` and ``drift_deg`` as ``run_squat_study`` takes them."""
        grid = None if self.free_surface is None else self.free_surface.model_dump()
        return {"method": self.method, "free_surface": grid, "drift_deg": self.drift_deg}

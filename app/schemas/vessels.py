"""Vessel answers: the stored definition and its hydrostatics (SI; names carry units)."""
from __future__ import annotations

from datetime import datetime
from typing import Any, Literal

from pydantic import BaseModel, Field


class VesselOut(BaseModel):
    id: str = Field(description="Vessel id, or the catalogue name for a built-in vessel")
    name: str
    source: Literal["organisation", "catalogue"]
    definition: dict[str, Any] = Field(description="Vessel definition (docs/vessel-format.md); an uploaded mesh "
                                                   "appears as hull.mesh = {sha256, ext}")
    hydrostatics: dict[str, Any] | None = Field(
        description="Hydrostatics at the design draught, as solvers.hull.hydrostatics returns them; null for a "
        "catalogue vessel that is not available on this server")
    available: bool = Field(
        default=True, description="False for a catalogue vessel whose hull data (FAIRWAY_HULL_DATA) this server "
        "does not have: studies on it answer 503 hull-data-missing")
    mesh_sha256: str | None = None
    created_at: datetime | None = None


class VesselPage(BaseModel):
    items: list[VesselOut]
    next_page_token: str | None


class CatalogueEntry(BaseModel):
    name: str
    href: str


class CatalogueList(BaseModel):
    items: list[CatalogueEntry]

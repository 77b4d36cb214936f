"""A squat study's canal as the solver takes it, from the request's JSON (the API's ``Canal`` model
and the workers' stored requests both go through :func:`canal_for_solver`)."""
from __future__ import annotations

from typing import Any


def canal_for_solver(canal: dict[str, Any]) -> dict[str, Any]:
    """The solver's canal from a request's canal (a ``Canal`` as JSON, as stored): a polyline section
    ``{points_y_z_m}``, else ``{width_m, depth_m}`` as floats (``"inf"`` is ``float('inf')``)."""
    if canal.get("points_y_z_m") is not None:
        return {"points_y_z_m": [[float(y), float(z)] for y, z in canal["points_y_z_m"]]}
    return {"width_m": float(canal["width_m"]), "depth_m": float(canal["depth_m"])}

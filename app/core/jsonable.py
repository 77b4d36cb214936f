"""Plain JSON data from solver output, and a loaded vessel's hydrostatics as such (the API's
vessel answers and the upload check's child process)."""
from __future__ import annotations

import math
from dataclasses import asdict, is_dataclass
from typing import Any


def jsonable(value: Any) -> Any:
    """Plain JSON data from solver output (dataclasses, numpy scalars/arrays); inf/NaN -> None."""
    if is_dataclass(value) and not isinstance(value, type):
        value = asdict(value)
    elif hasattr(value, "as_dict") and callable(value.as_dict):
        value = value.as_dict()
    elif hasattr(value, "to_dict") and callable(value.to_dict):
        value = value.to_dict()
    if isinstance(value, dict):
        return {str(k): jsonable(v) for k, v in value.items()}
    if isinstance(value, (list, tuple)):
        return [jsonable(v) for v in value]
    if hasattr(value, "tolist"):  # numpy
        return jsonable(value.tolist())
    if isinstance(value, float):
        return value if math.isfinite(value) else None
    if isinstance(value, (str, int, bool)) or value is None:
        return value
    return str(value)


def compute_hydrostatics(loaded) -> dict[str, Any]:
    """Hydrostatics of a loaded ``solvers.hull.vessel.Vessel`` upright at its design draught and KG,
    as JSON data (``solvers.hull.hydrostatics.Hydrostatics`` fields: SI, names carry units)."""
    return jsonable(loaded.hydrostatics())

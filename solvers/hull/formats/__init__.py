"""Mesh file import/export dispatched by extension.

=========  ======================================  ==========================
extension  format                                  module
=========  ======================================  ==========================
.stl       STL, ASCII or binary (detected)         :mod:`.stl`
.gdf       WAMIT GDF, ISX/ISY symmetry mirrored    :mod:`.gdf`
.csv       offsets table (station x, (y, z)...)    :mod:`.offsets`
=========  ======================================  ==========================

Any of them may be gzip-compressed (``hull.stl.gz``). Files are bounded:
more than :data:`MAX_FILE_BYTES` bytes (after decompression) or
:data:`MAX_FACETS` facets are refused before parsing.
"""
from __future__ import annotations

from pathlib import Path

from ...errors import InputError, require_positive_finite
from ..checks import MeshReport, clean_mesh
from ..mesh import Mesh
from ._io import MAX_FACETS, MAX_FILE_BYTES, UNITS_TO_M, base_suffix, read_bounded, unit_factor
from .gdf import parse_gdf, write_gdf
from .offsets import parse_offsets
from .stl import parse_stl, write_stl

PARSERS = {".stl": parse_stl, ".gdf": parse_gdf, ".csv": parse_offsets}
WRITERS = {".stl": write_stl, ".gdf": write_gdf}


def read_mesh(path, units: str = "m", scale: float = 1.0, *, expected_length_m: float | None = None,
              mirror_half: bool = True, field: str = "hull.mesh") -> tuple[Mesh, MeshReport]:
    """Read, check and repair a hull mesh file.

    ``units`` is the length unit of the file's numbers, ``scale`` a further
    factor (a model at 1:59.4 presented at full scale has ``scale=59.4``);
    the returned mesh is in metres = file value x unit factor x scale, in the
    file's own axes and origin. ``expected_length_m`` (e.g. Lpp) enables the
    unit-plausibility check against it; without it a length outside
    :data:`~solvers.hull.checks.PLAUSIBLE_LENGTH_M` is refused.
    Bad files raise ``InputError(field, ...)``.
    """
    factor = unit_factor(units) * require_positive_finite("hull.scale", scale)
    p = Path(path)
    suffix = base_suffix(p)
    if suffix not in PARSERS:
        raise InputError(field, f"{p.name}: unknown mesh format {suffix or '(no extension)'!r}; known: "
                                f"{', '.join(PARSERS)} (optionally .gz)")
    data = read_bounded(p, field)
    mesh = PARSERS[suffix](data, name=p.name, field=field)
    report = MeshReport(source=str(p), n_facets_read=mesh.n_panels, units=units, scale=float(scale))
    mesh = mesh.scaled(factor) if factor != 1.0 else mesh
    return clean_mesh(mesh, report, mirror_half=mirror_half, expected_length_m=expected_length_m, field=field)


def write_mesh(mesh: Mesh, path) -> Path:
    """Write ``mesh`` to ``path`` as STL (binary) or GDF by its extension."""
    p = Path(path)
    suffix = p.suffix.lower()
    if suffix not in WRITERS:
        raise InputError("export_mesh", f"{p.name}: can write {', '.join(WRITERS)} only")
    return WRITERS[suffix](mesh, p)


__all__ = ["read_mesh", "write_mesh", "parse_stl", "parse_gdf", "parse_offsets", "write_stl", "write_gdf",
           "MAX_FACETS", "MAX_FILE_BYTES", "UNITS_TO_M", "MeshReport"]

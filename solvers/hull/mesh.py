"""Panel meshes: the one geometric object every solver works on.

A :class:`Mesh` is a set of flat (or nearly flat) panels given by vertex
indices. Quadrilaterals and triangles share one array: a triangle repeats its
last vertex (``[a, b, c, c]``). Units are metres.

Frames (stated once, used everywhere; see ``docs/conventions.md``):

* **ship frame**: x forward from midship (Lpp/2), y to port, z up from the
  keel (baseline). Hull geometry is stored in this frame.
* **water frame**: same x and y, z up from the still-water plane (z = 0 at
  the waterline, negative below). Solvers (squat, seakeeping) receive
  wetted meshes in this frame.

Normals point out of the body into the fluid.
"""
from __future__ import annotations

from dataclasses import dataclass, field
from functools import cached_property

import numpy as np


@dataclass(frozen=True, eq=False)
class Mesh:
    """Panels on a surface.

    Parameters
    ----------
    vertices : (n_vertices, 3) float array, metres.
    faces : (n_faces, 4) int array of vertex indices, counter-clockwise seen
        from the fluid (so the right-hand normal points into the fluid).
        Triangles repeat their last vertex.
    name : label carried into reports.
    """

    vertices: np.ndarray
    faces: np.ndarray
    name: str = "mesh"
    meta: dict = field(default_factory=dict)

    def __post_init__(self):
        v = np.ascontiguousarray(self.vertices, dtype=float)
        f = np.asarray(self.faces, dtype=np.int64)
        if v.ndim != 2 or v.shape[1] != 3:
            raise ValueError(f"vertices must have shape (n, 3), got {v.shape}")
        if f.ndim != 2 or f.shape[1] not in (3, 4):
            raise ValueError(f"faces must have shape (n, 3) or (n, 4), got {f.shape}")
        if f.shape[1] == 3:
            f = np.column_stack([f, f[:, 2]])
        if f.size and (f.min() < 0 or f.max() >= len(v)):
            raise ValueError("faces refer to vertices that do not exist")
        if not np.all(np.isfinite(v)):
            raise ValueError("vertices contain NaN or infinite coordinates")
        object.__setattr__(self, "vertices", v)
        object.__setattr__(self, "faces", np.ascontiguousarray(f))

    # --- basic panel properties -------------------------------------------------
    @property
    def n_panels(self) -> int:
        return len(self.faces)

    @cached_property
    def is_triangle(self) -> np.ndarray:
        """True where a panel is a triangle (last index repeated)."""
        return self.faces[:, 3] == self.faces[:, 2]

    @cached_property
    def _corners(self) -> np.ndarray:
        return self.vertices[self.faces]  # (n, 4, 3)

    @cached_property
    def area_vectors(self) -> np.ndarray:
        """Vector area of each panel, (n, 3) m^2: half the cross product of the
        diagonals, exact for planar quads and triangles, the best plane for
        slightly warped quads."""
        c = self._corners
        return 0.5 * np.cross(c[:, 2] - c[:, 0], c[:, 3] - c[:, 1])

    @cached_property
    def areas(self) -> np.ndarray:
        """Panel areas, m^2."""
        return np.linalg.norm(self.area_vectors, axis=1)

    @cached_property
    def normals(self) -> np.ndarray:
        """Unit normals (into the fluid); zero for degenerate panels."""
        a = self.areas
        with np.errstate(invalid="ignore", divide="ignore"):
            n = self.area_vectors / a[:, None]
        n[a == 0] = 0.0
        return n

    @cached_property
    def centers(self) -> np.ndarray:
        """Area-weighted centroids of the panels, (n, 3) m.

        A quad's centroid is the mean of the centroids of its two
        triangulations (diagonal 0-2 and diagonal 1-3): identical for a planar
        quad, and independent of where the vertex list starts for a warped
        one (so a mirrored mesh has mirrored centres)."""
        c = self._corners

        def split(a, b, cc, d):
            t1 = 0.5 * np.linalg.norm(np.cross(b - a, cc - a), axis=1)
            t2 = 0.5 * np.linalg.norm(np.cross(cc - a, d - a), axis=1)
            g1 = (a + b + cc) / 3.0
            g2 = (a + cc + d) / 3.0
            tot = t1 + t2
            safe = np.where(tot > 0, tot, 1.0)
            g = (g1 * t1[:, None] + g2 * t2[:, None]) / safe[:, None]
            return np.where((tot > 0)[:, None], g, c.mean(axis=1))

        g02 = split(c[:, 0], c[:, 1], c[:, 2], c[:, 3])
        g13 = split(c[:, 1], c[:, 2], c[:, 3], c[:, 0])
        return np.where(self.is_triangle[:, None], g02, 0.5 * (g02 + g13))

    @cached_property
    def sizes(self) -> np.ndarray:
        """Panel size: the largest vertex distance from the centroid times two, m."""
        d = np.linalg.norm(self._corners - self.centers[:, None, :], axis=2)
        return 2.0 * d.max(axis=1)

    # --- integral properties (closed surfaces) -----------------------------------
    @property
    def surface_area(self) -> float:
        return float(self.areas.sum())

    @property
    def volume(self) -> float:
        """Enclosed volume by the divergence theorem, m^3 (meaningful only for a
        closed surface with outward normals)."""
        return float(np.sum(self.area_vectors * self.centers) / 3.0)

    # --- transformations ----------------------------------------------------------
    def translated(self, dx: float = 0.0, dy: float = 0.0, dz: float = 0.0) -> Mesh:
        return Mesh(self.vertices + np.array([dx, dy, dz]), self.faces, self.name, dict(self.meta))

    def scaled(self, factor: float) -> Mesh:
        return Mesh(self.vertices * float(factor), self.faces, self.name, dict(self.meta))

    def rotated(self, matrix: np.ndarray, about=(0.0, 0.0, 0.0)) -> Mesh:
        """Rotate by a 3x3 matrix about a point."""
        p = np.asarray(about, dtype=float)
        v = (self.vertices - p) @ np.asarray(matrix, dtype=float).T + p
        return Mesh(v, self.faces, self.name, dict(self.meta))

    def flipped(self) -> Mesh:
        """Reverse every panel's orientation (normals to the other side)."""
        f = self.faces
        tri = self.is_triangle
        nf = f[:, ::-1].copy()  # [d, c, b, a]
        # keep triangles in the [a, b, c, c] form
        nf[tri] = np.column_stack([f[tri, 2], f[tri, 1], f[tri, 0], f[tri, 0]])
        return Mesh(self.vertices, nf, self.name, dict(self.meta))

    def mirrored(self, axis: int = 1) -> Mesh:
        """The mirror image through the plane x_axis = 0, orientation kept outward."""
        v = self.vertices.copy()
        v[:, axis] *= -1.0
        return Mesh(v, self.faces, self.name, dict(self.meta)).flipped()

    def __add__(self, other: Mesh) -> Mesh:
        return Mesh(
            np.vstack([self.vertices, other.vertices]),
            np.vstack([self.faces, other.faces + len(self.vertices)]),
            self.name,
            dict(self.meta),
        )

    def extract(self, mask: np.ndarray) -> Mesh:
        """Panels where ``mask`` is true (vertices kept; unused ones harmless)."""
        return Mesh(self.vertices, self.faces[np.asarray(mask)], self.name, dict(self.meta))

    def __repr__(self) -> str:  # pragma: no cover - cosmetic
        return f"Mesh({self.name!r}, {self.n_panels} panels, {len(self.vertices)} vertices)"

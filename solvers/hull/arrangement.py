"""Deck arrangement of a vessel: forecastle, deckhouses, wells (docs/vessel-format.md, "Deck arrangement").

``parse_arrangement(raw, hull, draft_m) -> Arrangement`` checks the vessel
file's ``arrangement`` object against the hull it stands on and builds:

* the forecastle (from ``x_aft_m`` to the stem, ``height_m`` above the deck
  at side) and the deckhouses (rectangular footprints ``x_aft_m..x_fore_m``
  by ``breadth_m`` about ``y_centre_m``, ``height_m`` above their base, on the
  main deck or on the forecastle deck) as closed panel blocks standing on the
  deck, ship frame;
* the wells: a stretch of main deck ``x_aft_m..x_fore_m`` with its own
  bulwark (``bulwark_height_m`` above the deck at side) and freeing ports (a
  layout from the rule, as the parametric fishing hull's, or a list).

What counts where: a closed forecastle and the weathertight deckhouses are
the weathertight volumes (IS Code 2008 Part A 2.3 and the Torremolinos
Protocol reg. III/2: superstructures and deckhouses closed weathertight may
be taken into account in the righting levers); they are added to the hull
for the GZ curve (:attr:`Arrangement.stability_mesh`) and their sides and
top to the seakeeping engine's Froude-Krylov shell, and the deck under them
is no part of any well (green water cannot be there). A forecastle open aft
and a deckhouse not weathertight count in neither; a well may run under an
open forecastle, but the forecastle's side plating closes the well's side
there (no bulwark-top inflow, no ports): what comes over the bow falls on the
forecastle deck, not in the well. Water enters a well only over its own
bulwark and through its own ports; the wells' ends are taken as tight
(transverse bulkheads, the forecastle break, the transom bulwark).
"""
from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from ..errors import InputError
from ..validate import known_keys, number_at
from .geometry import Bulwark
from .mesh import Mesh

FIELD = "arrangement"
TOP_KEYS = {"forecastle", "deckhouses", "wells"}
FORECASTLE_KEYS = {"x_aft_m", "height_m", "aft_end"}
DECKHOUSE_KEYS = {"name", "x_aft_m", "x_fore_m", "y_centre_m", "breadth_m", "height_m", "on", "weathertight"}
WELL_KEYS = {"name", "x_aft_m", "x_fore_m", "bulwark_height_m", "freeing_port_rule", "freeing_ports"}
BLOCK_PANEL_SIZE_M = 0.5


@dataclass(frozen=True)
class Forecastle:
    """Raised deck from ``x_aft_m`` to the stem, ``height_m`` above the deck at side; ``aft_end`` closed or open."""

    x_aft_m: float
    x_fore_m: float
    height_m: float
    aft_end: str

    @property
    def weathertight(self) -> bool:
        return self.aft_end == "closed"


@dataclass(frozen=True)
class Deckhouse:
    """A rectangular deckhouse or wheelhouse block (ship frame, m)."""

    name: str
    x_aft_m: float
    x_fore_m: float
    y_centre_m: float
    breadth_m: float
    height_m: float
    on: str
    weathertight: bool


@dataclass(frozen=True)
class Well:
    """A well on the main deck: its extent, bulwark and freeing ports (both sides)."""

    name: str
    x_aft_m: float
    x_fore_m: float
    bulwark: Bulwark
    freeing_ports: list
    required_port_area_per_side_m2: float | None
    rule: str | None
    closed_x_m: tuple = ()  # (x_aft, x_fore) spans of the side closed by an open forecastle


@dataclass
class Arrangement:
    forecastle: Forecastle | None
    deckhouses: list
    wells: list
    blocks: list = field(default_factory=list)  # (name, Mesh, weathertight) closed blocks, ship frame
    hull_mesh: Mesh | None = None

    _geometry: tuple | None = field(default=None, repr=False)

    @property
    def weathertight_blocks(self) -> list:
        """Blocks that count in the GZ curve: a closed forecastle and the weathertight deckhouses on the
        main deck (IS Code 2008 Part B 3.6.2.1, 3.6.2.3; deckhouses on decks above it do not, 3.6.2.6)."""
        return [m for _, m, counts in self.blocks if counts]

    def build_blocks(self, panel_size_m: float) -> list:
        """(name, closed Mesh, counts in the GZ curve) of the forecastle and deckhouses, panels about
        ``panel_size_m``; each block's ``meta["bottom_panels"]`` are the panels on the deck under it."""
        half_breadth, side_z, surface = self._geometry
        size = panel_size_m
        out = []
        fc = self.forecastle
        if fc is not None:
            xs = np.linspace(fc.x_aft_m, fc.x_fore_m, max(2, int(math.ceil((fc.x_fore_m - fc.x_aft_m) / size))) + 1)
            ny = max(2, int(math.ceil(2 * half_breadth(fc.x_aft_m) / size)))
            nz = max(1, int(math.ceil(fc.height_m / size)))
            m = block_mesh(xs, lambda x: -half_breadth(x), half_breadth, surface,
                           lambda X, Y: side_z(X) + fc.height_m, ny, nz, "forecastle")
            out.append(("forecastle", m, fc.weathertight))
        for h in self.deckhouses:
            xs = np.linspace(h.x_aft_m, h.x_fore_m, max(1, int(math.ceil((h.x_fore_m - h.x_aft_m) / size))) + 1)
            ny = max(1, int(math.ceil(h.breadth_m / size)))
            nz = max(1, int(math.ceil(h.height_m / size)))
            if h.on == "forecastle":
                def base(X, Y, fc=fc):
                    return side_z(X) + fc.height_m
            else:
                base = surface
            m = block_mesh(xs, lambda x, h=h: h.y_centre_m - 0.5 * h.breadth_m,
                           lambda x, h=h: h.y_centre_m + 0.5 * h.breadth_m, base,
                           lambda X, Y, h=h, base=base: np.max(base(X, Y)) + h.height_m + 0.0 * X, ny, nz, h.name)
            out.append((h.name, m, h.weathertight and h.on == "deck"))
        return out

    @property
    def stability_mesh(self) -> Mesh:
        """The hull plus the weathertight volumes: the surface the GZ curve is computed on."""
        out = self.hull_mesh
        for m in self.weathertight_blocks:
            out = out + m
        return out

    def covered(self, x, y) -> np.ndarray:
        """True where deck points (x, y) lie under a closed forecastle or a weathertight deckhouse on the deck."""
        x = np.asarray(x, float)
        y = np.asarray(y, float)
        out = np.zeros(x.shape, bool)
        fc = self.forecastle
        if fc is not None and fc.weathertight:
            out |= x >= fc.x_aft_m
        for h in self.deckhouses:
            if h.weathertight and h.on == "deck":
                out |= ((x >= h.x_aft_m) & (x <= h.x_fore_m) & (np.abs(y - h.y_centre_m) <= 0.5 * h.breadth_m))
        return out

    def summary(self) -> dict:
        return {
            "forecastle": None if self.forecastle is None else vars(self.forecastle) | {},
            "deckhouses": [vars(h) | {} for h in self.deckhouses],
            "wells": [{"name": w.name, "x_aft_m": w.x_aft_m, "x_fore_m": w.x_fore_m,
                       "bulwark_height_m": w.bulwark.height_m, "ports_per_side": len(w.freeing_ports) // 2,
                       "port_area_per_side_m2": sum(p.area_m2 for p in w.freeing_ports if p.side == "port"),
                       "required_port_area_per_side_m2": w.required_port_area_per_side_m2} for w in self.wells],
            "weathertight_volume_m3": float(sum(m.volume for m in self.weathertight_blocks)),
        }


def deck_edge_from_mesh(mesh: Mesh, draft_m: float, n_stations: int = 60) -> np.ndarray:
    """Port deck edge (x, y, z) aft to fore of a closed hull mesh: per station
    the outermost vertex of the panels that face up above the waterline (the
    deck)."""
    deck = (mesh.normals[:, 2] > 0.7) & (mesh.centers[:, 2] > draft_m)
    if not np.any(deck):
        raise InputError(FIELD, "the hull has no deck (no upward-facing panels above the waterline)")
    v = mesh.vertices[np.unique(mesh.faces[deck])]
    x0, x1 = float(v[:, 0].min()), float(v[:, 0].max())
    edges = np.linspace(x0, x1, n_stations + 1)
    out = []
    for a, b in zip(edges[:-1], edges[1:], strict=True):
        sel = v[(v[:, 0] >= a) & (v[:, 0] <= b)]
        if len(sel):
            k = int(np.argmax(np.abs(sel[:, 1])))
            out.append([0.5 * (a + b), abs(sel[k, 1]), sel[k, 2]])
    out = np.array(out)
    out[0, 0], out[-1, 0] = x0, x1  # the deck's ends
    return out


class _DeckSurface:
    """z of the deck at (x, y): linear on the deck panels' vertices, the deck at side outside them."""

    def __init__(self, mesh: Mesh, draft_m: float, deck_edge: np.ndarray):
        from scipy.interpolate import LinearNDInterpolator  # noqa: PLC0415 scipy.interpolate adds 0.1-0.15 s to every `import solvers.hull`; only the deck surface needs it

        deck = (mesh.normals[:, 2] > 0.7) & (mesh.centers[:, 2] > draft_m)
        v = mesh.vertices[np.unique(mesh.faces[deck])]
        self.edge = deck_edge
        self._f = LinearNDInterpolator(v[:, :2], v[:, 2]) if len(v) >= 3 else None

    def __call__(self, x, y):
        x = np.asarray(x, float)
        z = np.full(x.shape, np.nan) if self._f is None else self._f(x, y)
        side = np.interp(x, self.edge[:, 0], self.edge[:, 2])
        return np.where(np.isfinite(z), z, side)


def block_mesh(xs: np.ndarray, y_lo, y_hi, z_bottom, z_top, ny: int, nz: int, name: str) -> Mesh:
    """A closed block over stations ``xs``: at each station y from ``y_lo(x)``
    to ``y_hi(x)`` (``ny`` panels), the bottom at ``z_bottom(x, y)``, the top
    at ``z_top(x, y)``, ``nz`` panels up the walls; normals outward."""
    nx = len(xs) - 1
    s = np.linspace(0.0, 1.0, ny + 1)
    X = np.repeat(xs[:, None], ny + 1, axis=1)
    lo = np.array([y_lo(x) for x in xs])
    hi = np.array([y_hi(x) for x in xs])
    Y = lo[:, None] + s[None, :] * (hi - lo)[:, None]
    Zb = z_bottom(X, Y)
    Zt = z_top(X, Y)
    verts = [np.column_stack([X.ravel(), Y.ravel(), Zb.ravel()]), np.column_stack([X.ravel(), Y.ravel(), Zt.ravel()])]
    nb = (nx + 1) * (ny + 1)

    def bid(i, j):
        return i * (ny + 1) + j

    faces = []
    for i in range(nx):
        for j in range(ny):
            a, b, c, d = bid(i, j), bid(i, j + 1), bid(i + 1, j + 1), bid(i + 1, j)
            faces.append([a, b, c, d])  # normal down
            faces.append([nb + a, nb + d, nb + c, nb + b])  # normal up
    # boundary loop counter-clockwise seen from above
    loop = ([(i, 0) for i in range(nx)] + [(nx, j) for j in range(ny)] + [(i, ny) for i in range(nx, 0, -1)]
            + [(0, j) for j in range(ny, 0, -1)])
    m = len(loop)
    base = 2 * nb
    levels = []  # vertex ids of the loop points at each level
    for lev in range(nz + 1):
        if lev == 0:
            levels.append([bid(i, j) for i, j in loop])
        elif lev == nz:
            levels.append([nb + bid(i, j) for i, j in loop])
        else:
            t = lev / nz
            pts = np.array([[X[i, j], Y[i, j], Zb[i, j] + t * (Zt[i, j] - Zb[i, j])] for i, j in loop])
            verts.append(pts)
            levels.append(list(range(base, base + m)))
            base += m
    for lev in range(nz):
        for k in range(m):
            k1 = (k + 1) % m
            faces.append([levels[lev][k], levels[lev][k1], levels[lev + 1][k1], levels[lev + 1][k]])
    mesh = Mesh(np.vstack(verts), np.array(faces), name)
    keep = mesh.areas > 1e-12 * max(1.0, float(np.ptp(mesh.vertices, axis=0).max())) ** 2
    mesh = mesh.extract(keep)
    mesh.meta["bottom_panels"] = np.nonzero(np.isclose(mesh.normals[:, 2], -1.0, atol=0.3) &
                                            (mesh.centers[:, 2] <= np.min(Zt) - 1e-9))[0]
    return mesh


# ---------------------------------------------------------------------------- the arrangement


def parse_arrangement(raw, hull, draft_m: float, lpp_m: float) -> Arrangement:
    """Check ``raw`` (the vessel file's ``arrangement``) against ``hull`` (a
    :class:`~solvers.hull.geometry.HullGeometry`; its deck edge, or one taken
    from the mesh) and build the :class:`Arrangement`. Every rule broken is an
    :class:`InputError` naming the field."""
    from .parametric.fishing import explicit_ports, layout_ports, required_freeing_port_area_m2  # noqa: PLC0415 the parametric hull builders load scipy.optimize (0.1 s on every `import solvers.hull`); only freeing-port layout needs them

    known_keys(FIELD, raw, TOP_KEYS)
    edge = hull.deck_edge_m if hull.deck_edge_m is not None else deck_edge_from_mesh(hull.mesh, draft_m)
    edge = np.asarray(edge, float)
    x_min, x_max = float(edge[0, 0]), float(edge[-1, 0])
    surface = _DeckSurface(hull.mesh, draft_m, edge)

    def half_breadth(x):
        return float(np.interp(x, edge[:, 0], edge[:, 1]))

    def side_z(x):
        return np.interp(x, edge[:, 0], edge[:, 2])

    def x_in_deck(f, x):
        if x < x_min - 1e-9 or x > x_max + 1e-9:
            raise InputError(f, f"{x:g} m is off the deck (the deck runs from x = {x_min:.3f} to {x_max:.3f} m)")

    # forecastle
    fc = None
    if raw.get("forecastle") is not None:
        p = f"{FIELD}.forecastle"
        d = raw["forecastle"]
        known_keys(p, d, FORECASTLE_KEYS)
        if hull.meta.get("params", {}).get("forecastle_length_m", 0.0):
            raise InputError(p, "the hull already has a forecastle (hull.forecastle_length_m): give one or the other")
        xa = number_at(d, "x_aft_m", p)
        x_in_deck(f"{p}.x_aft_m", xa)
        if x_max - xa < 0.02 * lpp_m:
            raise InputError(f"{p}.x_aft_m", "leaves less than 2 % of Lpp to the stem: no forecastle")
        h = number_at(d, "height_m", p, lo=0.0, hi=6.0, lo_open=True)
        aft = d.get("aft_end", "closed")
        if aft not in ("closed", "open"):
            raise InputError(f"{p}.aft_end", f"must be 'closed' or 'open', got {aft!r}")
        fc = Forecastle(xa, x_max, h, aft)

    # deckhouses
    houses = []
    raw_h = raw.get("deckhouses") or []
    if not isinstance(raw_h, list):
        raise InputError(f"{FIELD}.deckhouses", "must be a list")
    for i, d in enumerate(raw_h):
        p = f"{FIELD}.deckhouses[{i}]"
        known_keys(p, d, DECKHOUSE_KEYS)
        xa = number_at(d, "x_aft_m", p)
        xf = number_at(d, "x_fore_m", p)
        if xf <= xa:
            raise InputError(f"{p}.x_fore_m", "must be forward of x_aft_m")
        x_in_deck(f"{p}.x_aft_m", xa)
        x_in_deck(f"{p}.x_fore_m", xf)
        yc = number_at(d, "y_centre_m", p, default=0.0)
        b = number_at(d, "breadth_m", p, lo=0.0, lo_open=True)
        h = number_at(d, "height_m", p, lo=0.0, hi=6.0, lo_open=True)
        on = d.get("on", "deck")
        if on not in ("deck", "forecastle"):
            raise InputError(f"{p}.on", f"must be 'deck' or 'forecastle', got {on!r}")
        wt = d.get("weathertight", True)
        if not isinstance(wt, bool):
            raise InputError(f"{p}.weathertight", "must be true or false")
        xs = np.linspace(xa, xf, 21)
        room = min(half_breadth(x) for x in xs)
        if abs(yc) + 0.5 * b > room + 1e-9:
            raise InputError(f"{p}.breadth_m", f"the deckhouse reaches {abs(yc) + 0.5 * b:.3f} m from the centreline, "
                                               f"beyond the deck edge ({room:.3f} m at its narrowest)")
        if on == "forecastle":
            if fc is None:
                raise InputError(f"{p}.on", "there is no forecastle to stand on")
            if xa < fc.x_aft_m - 1e-9:
                raise InputError(f"{p}.x_aft_m", f"aft of the forecastle's aft end ({fc.x_aft_m:g} m)")
        elif fc is not None and fc.weathertight and xf > fc.x_aft_m + 1e-9:
            raise InputError(f"{p}.x_fore_m", f"runs into the closed forecastle (from {fc.x_aft_m:g} m); "
                                              "put it on the forecastle ('on': 'forecastle')")
        houses.append(Deckhouse(str(d.get("name", f"deckhouse {i}")), xa, xf, yc, b, h, on, wt))
    for i, a in enumerate(houses):
        for j in range(i):
            b = houses[j]
            if (a.on == b.on and a.x_aft_m < b.x_fore_m and b.x_aft_m < a.x_fore_m
                    and abs(a.y_centre_m - b.y_centre_m) < 0.5 * (a.breadth_m + b.breadth_m)):
                raise InputError(f"{FIELD}.deckhouses[{i}].x_aft_m", f"overlaps deckhouses[{j}]")

    # wells
    wells = []
    raw_w = raw.get("wells") or []
    if not isinstance(raw_w, list):
        raise InputError(f"{FIELD}.wells", "must be a list")
    for i, d in enumerate(raw_w):
        p = f"{FIELD}.wells[{i}]"
        known_keys(p, d, WELL_KEYS)
        xa = number_at(d, "x_aft_m", p)
        xf = number_at(d, "x_fore_m", p)
        x_in_deck(f"{p}.x_aft_m", xa)
        x_in_deck(f"{p}.x_fore_m", xf)
        if xf - xa < 0.02 * lpp_m:
            raise InputError(f"{p}.x_fore_m", "must be at least 2 % of Lpp forward of x_aft_m")
        for j, w in enumerate(wells):
            if xa < w.x_fore_m - 1e-9 and w.x_aft_m < xf - 1e-9:
                raise InputError(f"{p}.x_aft_m", f"the well [{xa:g}, {xf:g}] m overlaps wells[{j}] "
                                                 f"[{w.x_aft_m:g}, {w.x_fore_m:g}] m")
        closed = ()
        if fc is not None and xf > fc.x_aft_m + 1e-9:
            if fc.weathertight:
                raise InputError(f"{p}.x_fore_m", f"runs under the closed forecastle (from {fc.x_aft_m:g} m)")
            closed = ((max(xa, fc.x_aft_m), xf),)
        bh = number_at(d, "bulwark_height_m", p, default=1.0, lo=0.0, hi=3.0)
        sel = (edge[:, 0] >= xa - 1e-9) & (edge[:, 0] <= xf + 1e-9)
        xs = np.unique(np.concatenate([edge[sel, 0], [xa, xf]]))
        top = np.column_stack([xs, np.interp(xs, edge[:, 0], edge[:, 1]), np.interp(xs, edge[:, 0], edge[:, 2]) + bh])
        bulwark = Bulwark(height_m=bh, x_aft_m=xa, x_fore_m=xf, top_m=top)
        rule = d.get("freeing_port_rule", "fishing")
        required = None
        ports_raw = d.get("freeing_ports", {})
        if ports_raw is None:
            ports_raw = {}
        open_length = (xf - xa) - sum(b - a for a, b in closed)
        if bh > 0:
            if rule not in ("fishing", "load_line"):
                raise InputError(f"{p}.freeing_port_rule", f"must be 'fishing' or 'load_line', got {rule!r}")
            required = required_freeing_port_area_m2(xf - xa, lpp_m, bh, rule)
            if isinstance(ports_raw, list):
                ports = explicit_ports(ports_raw, xa, xf, bh, f"{p}.freeing_ports")
            elif isinstance(ports_raw, dict):
                ports = layout_ports(ports_raw, xa, min(xf, closed[0][0]) if closed else xf, bh, edge, required,
                                     f"{p}.freeing_ports", length_m=xf - xa)
            else:
                raise InputError(f"{p}.freeing_ports", "must be a layout object or a list of ports")
            for q in ports:
                if any(a - 1e-9 < q.x_m < b + 1e-9 for a, b in closed):
                    raise InputError(f"{p}.freeing_ports", f"a port at x = {q.x_m:g} m is under the forecastle")
        else:
            ports = []
            if isinstance(ports_raw, list) and ports_raw:
                raise InputError(f"{p}.freeing_ports", "freeing ports need a bulwark (bulwark_height_m > 0)")
        if open_length <= 0:
            raise InputError(f"{p}.x_aft_m", "the well lies wholly under the forecastle: it has no open side")
        wells.append(Well(str(d.get("name", f"well {i}")), xa, xf, bulwark, ports, required,
                          rule if bh > 0 else None, closed))

    arr = Arrangement(fc, houses, wells, hull_mesh=hull.mesh)
    arr._geometry = (half_breadth, side_z, surface)
    arr.blocks = arr.build_blocks(BLOCK_PANEL_SIZE_M)
    return arr

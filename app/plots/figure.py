"""Plot data (:class:`PlotData`) and its drawing (:func:`draw`, :func:`render`).

Matplotlib's object API only (``matplotlib.figure.Figure`` with an Agg
canvas): no ``pyplot``, no global figure registry, nothing to close, so
figures can be drawn concurrently in the server's thread pool.
"""
from __future__ import annotations

import io
import math
from dataclasses import dataclass, field
from typing import TypedDict

import numpy as np
from matplotlib.axes import Axes
from matplotlib.backends.backend_agg import FigureCanvasAgg
from matplotlib.collections import PolyCollection
from matplotlib.colors import TwoSlopeNorm
from matplotlib.figure import Figure
from matplotlib.layout_engine import ConstrainedLayoutEngine
from matplotlib.patches import Patch

FORMATS = ("svg", "png")
MEDIA_TYPES = {"svg": "image/svg+xml", "png": "image/png"}
KNOT_M_S = 1852.0 / 3600.0


class LineStyle(TypedDict, total=False):
    """Matplotlib artist properties of a series' style."""

    linestyle: str
    marker: str | None
    markersize: float
    color: str


#: line styles a series may ask for
STYLES: dict[str, LineStyle] = {
    "solid": {"linestyle": "-", "marker": None},
    "dashed": {"linestyle": "--", "marker": None},
    "dotted": {"linestyle": ":", "marker": None},
    "markers": {"linestyle": "-", "marker": "o", "markersize": 5},
    "bars": {},  # x bin centres, y heights, Series.widths the bin widths
}
#: colours of the categorical (polar) and heat-map figures
SAFE_COLOR = "tab:green"


class PlotUnavailable(ValueError):
    """The result holds nothing this figure could show (e.g. no required keel clearance given)."""


@dataclass(frozen=True)
class Series:
    """One curve: ``x`` and ``y`` in the panel's units (a None in ``y``: no value, a gap); ``label`` is the legend
    entry (it names the source); ``source`` the method or reference alone;
    ``style`` a key of :data:`STYLES`; ``color`` an optional matplotlib colour
    (curves of the same offset share it across panels)."""

    label: str
    x: tuple[float, ...]
    y: tuple[float | None, ...]
    source: str
    style: str = "solid"
    color: str | None = None
    widths: tuple[float, ...] | None = None

    def __post_init__(self):
        if len(self.x) != len(self.y):
            raise ValueError(f"series {self.label!r}: {len(self.x)} x values but {len(self.y)} y values")
        if self.style not in STYLES:
            raise ValueError(f"series {self.label!r}: unknown style {self.style!r}")
        if (self.style == "bars") != (self.widths is not None) or (self.widths and len(self.widths) != len(self.x)):
            raise ValueError(f"series {self.label!r}: bars need one width per x value (and only bars have widths)")


@dataclass(frozen=True)
class Patches:
    """Polygons coloured by a value (e.g. hull panels by Cp): ``polygons`` each a tuple of (x, y)
    corners in the panel's units, ``values`` one per polygon, shown by a colour bar
    ``value_label [value_unit]`` from ``vmin`` to ``vmax``; ``source`` the method."""

    polygons: tuple[tuple[tuple[float, float], ...], ...]
    values: tuple[float, ...]
    value_label: str
    value_unit: str
    source: str
    vmin: float
    vmax: float
    cmap: str = "coolwarm"

    def __post_init__(self):
        if len(self.polygons) != len(self.values):
            raise ValueError(f"{len(self.polygons)} polygons but {len(self.values)} values")

    @property
    def value_axis(self) -> str:
        return f"{self.value_label} [{self.value_unit}]" if self.value_unit else self.value_label


@dataclass(frozen=True)
class Grid:
    """A heat map: ``values[row][column]`` (None: no value, drawn blank) with ``texts`` of the
    same shape written in the cells ("cap" for a capsized cell), ``rows``/``columns`` their tick
    labels, colour bar ``value_label [value_unit]``; ``source`` the method."""

    rows: tuple[str, ...]
    columns: tuple[str, ...]
    values: tuple[tuple[float | None, ...], ...]
    texts: tuple[tuple[str, ...], ...]
    value_label: str
    value_unit: str
    source: str
    cmap: str = "viridis"

    def __post_init__(self):
        shape = (len(self.rows), len(self.columns))
        for name, m in (("values", self.values), ("texts", self.texts)):
            if len(m) != shape[0] or any(len(r) != shape[1] for r in m):
                raise ValueError(f"grid {name} must be {shape[0]} x {shape[1]}")

    @property
    def value_axis(self) -> str:
        return f"{self.value_label} [{self.value_unit}]"


@dataclass(frozen=True)
class Mesh:
    """A heat map on a numeric plane: ``values[row][column]`` (None: no value, drawn in
    ``missing_color``) between ``x_edges`` (columns + 1) and ``y_edges`` (rows + 1), colour bar
    ``value_label [value_unit]``; with ``center`` a diverging map whose middle colour sits at that
    value (e.g. a criterion: red below, green above); ``source`` the method."""

    x_edges: tuple[float, ...]
    y_edges: tuple[float, ...]
    values: tuple[tuple[float | None, ...], ...]
    value_label: str
    value_unit: str
    source: str
    cmap: str = "viridis"
    center: float | None = None
    missing_color: str = "0.15"
    y_ticks: tuple[tuple[float, str], ...] = ()

    def __post_init__(self):
        n_rows, n_cols = len(self.y_edges) - 1, len(self.x_edges) - 1
        if n_rows < 1 or n_cols < 1 or len(self.values) != n_rows or any(len(r) != n_cols for r in self.values):
            raise ValueError(f"mesh values must be {n_rows} x {n_cols} (edges minus one)")

    @property
    def value_axis(self) -> str:
        return f"{self.value_label} [{self.value_unit}]"


@dataclass(frozen=True)
class Sectors:
    """A polar diagram of categories: ``angles_deg`` the sector centres (each sector
    ``width_deg`` wide), ``rings`` the labels from the centre out, ``categories[ring][angle]`` a
    key of ``colors`` (None: no value, blank); ``angle_label`` names the angle's meaning."""

    angles_deg: tuple[float, ...]
    width_deg: float
    rings: tuple[str, ...]
    categories: tuple[tuple[str | None, ...], ...]
    colors: dict[str, str]
    angle_label: str
    source: str

    def __post_init__(self):
        if len(self.categories) != len(self.rings) or any(len(r) != len(self.angles_deg) for r in self.categories):
            raise ValueError("sector categories must be rings x angles")
        unknown = {c for r in self.categories for c in r if c is not None} - set(self.colors)
        if unknown:
            raise ValueError(f"sector categories without a colour: {sorted(unknown)}")


@dataclass(frozen=True)
class Panel:
    """One set of axes. ``x_label``/``y_label`` are quantities without unit;
    ``x_unit``/``y_unit`` the units (shown as ``label [unit]``). ``invert_y``
    draws y growing downwards (sinkage, positive down). ``y_knots`` adds a
    right-hand axis in knots to a y axis in m/s."""

    title: str
    x_label: str
    x_unit: str
    y_label: str
    y_unit: str
    series: tuple[Series, ...]
    invert_y: bool = False
    y_knots: bool = False
    patches: Patches | None = None
    grid: Grid | None = None
    sectors: Sectors | None = None
    equal_aspect: bool = False
    #: vertical marker lines: (x, label), e.g. the time of capsize
    x_marks: tuple[tuple[float, str], ...] = ()
    #: top of the y axis (None: matplotlib's choice), e.g. to keep a pdf infinite at 0 from flattening bars
    y_max: float | None = None
    mesh: Mesh | None = None
    #: a logarithmic y axis (values <= 0 are not drawn)
    y_log: bool = False
    #: horizontal marker lines: (y, label), e.g. a criterion
    y_marks: tuple[tuple[float, str], ...] = ()
    #: shaded x intervals: (x0, x1); ``x_spans_label`` names them once in the legend
    x_spans: tuple[tuple[float, float], ...] = ()
    x_spans_label: str = ""

    @property
    def x_axis(self) -> str:
        return f"{self.x_label} [{self.x_unit}]"

    @property
    def y_axis(self) -> str:
        return f"{self.y_label} [{self.y_unit}]"


@dataclass(frozen=True)
class PlotData:
    """A figure: a title, its panels (side by side) and notes printed under it."""

    title: str
    panels: tuple[Panel, ...]
    notes: tuple[str, ...] = field(default_factory=tuple)
    #: panels per row (default all in one row); ``share_x`` one x axis for a column of panels
    n_cols: int | None = None
    share_x: bool = False
    #: figure width (inches) when the figure needs more than the default
    width_in: float | None = None

    def series(self) -> list[Series]:
        return [s for p in self.panels for s in p.series]

    def to_dict(self) -> dict:
        """JSON-able form (for the dashboard or a notebook)."""
        return {
            "title": self.title,
            "notes": list(self.notes),
            "panels": [
                {"title": p.title, "x_axis": p.x_axis, "y_axis": p.y_axis,
                 "series": [{"label": s.label, "source": s.source, "x": list(s.x), "y": list(s.y)} for s in p.series],
                 **_extras(p)}
                for p in self.panels
            ],
        }


def _extras(p: Panel) -> dict:
    out: dict[str, object] = {}
    if p.patches:
        out["patches"] = {"value_axis": p.patches.value_axis, "source": p.patches.source,
                          "polygons": [list(map(list, poly)) for poly in p.patches.polygons],
                          "values": list(p.patches.values)}
    if p.grid:
        g = p.grid
        out["grid"] = {"value_axis": g.value_axis, "source": g.source, "rows": list(g.rows),
                       "columns": list(g.columns), "values": [list(r) for r in g.values],
                       "texts": [list(r) for r in g.texts]}
    if p.sectors:
        c = p.sectors
        out["sectors"] = {"angle_label": c.angle_label, "source": c.source, "angles_deg": list(c.angles_deg),
                          "rings": list(c.rings), "categories": [list(r) for r in c.categories]}
    if p.x_marks:
        out["x_marks"] = [{"x": x, "label": label} for x, label in p.x_marks]
    if p.mesh:
        m = p.mesh
        out["mesh"] = {"value_axis": m.value_axis, "source": m.source, "x_edges": list(m.x_edges),
                       "y_edges": list(m.y_edges), "values": [list(r) for r in m.values], "center": m.center}
    if p.y_marks:
        out["y_marks"] = [{"y": y, "label": label} for y, label in p.y_marks]
    if p.x_spans:
        out["x_spans"] = {"label": p.x_spans_label, "spans": [list(s) for s in p.x_spans]}
    if p.y_log:
        out["y_log"] = True
    return out


def draw(data: PlotData, *, width_in: float | None = None, height_in: float = 4.6) -> Figure:
    """The figure of ``data``: its panels on a grid of ``data.n_cols`` columns (default one row),
    legends under each panel's curves, colour bars beside heat maps and coloured polygons."""
    n = len(data.panels)
    n_cols = max(1, min(data.n_cols or n, n))
    n_rows = math.ceil(n / n_cols)
    width_in = width_in or data.width_in or (7.2 if n_cols == 1 else 5.6 * n_cols)
    if n_rows > 1:
        height_in = max(height_in, (2.0 if data.share_x else 3.6) * n_rows)
    n_notes = len(data.notes)
    fig = Figure(figsize=(width_in, height_in + 0.22 * n_notes), layout="constrained")
    FigureCanvasAgg(fig)
    fig.suptitle(data.title, fontsize=11)
    axes: list[Axes] = []
    for i, panel in enumerate(data.panels):
        kw: dict[str, object] = {"projection": "polar"} if panel.sectors else {}
        if data.share_x and axes and not panel.sectors:
            kw["sharex"] = axes[0]
        axes.append(fig.add_subplot(n_rows, n_cols, i + 1, **kw))
    for i, (ax, panel) in enumerate(zip(axes, data.panels, strict=True)):
        last_row = i >= n - n_cols
        if panel.sectors:
            _draw_sectors(fig, ax, panel.sectors, panel.title)
            continue
        if panel.patches:
            _draw_patches(fig, ax, panel.patches)
        if panel.grid:
            _draw_grid(fig, ax, panel.grid)
        if panel.mesh:
            _draw_mesh(fig, ax, panel.mesh)
        for k, (x0, x1) in enumerate(panel.x_spans):
            ax.axvspan(x0, x1, color=SAFE_COLOR, alpha=0.18, linewidth=0,
                       label=panel.x_spans_label if k == 0 and panel.x_spans_label else None)
        if panel.y_log:
            ax.set_yscale("log")
        for s in panel.series:
            ys = [math.nan if v is None else v for v in s.y]
            style = STYLES[s.style].copy()
            if s.color:
                style["color"] = s.color
            if s.style == "bars":
                assert s.widths is not None  # Series.__post_init__: bars have one width per x value
                ax.bar(s.x, ys, width=s.widths, label=s.label, alpha=0.45, edgecolor="0.3", linewidth=0.6, **style)
            else:
                ax.plot(s.x, ys, label=s.label, linewidth=1.6 if len(s.x) < 500 else 0.9, **style)
        for x, label in panel.x_marks:
            ax.axvline(x, color="tab:red", linestyle="--", linewidth=1.0, label=label)
        for y, label in panel.y_marks:
            ax.axhline(y, color="tab:red", linestyle="--", linewidth=1.0, label=label)
        if panel.title:
            ax.set_title(panel.title, fontsize=9.5)
        if not data.share_x or last_row:
            ax.set_xlabel(panel.x_axis)
        ax.set_ylabel(panel.y_axis)
        if not panel.grid and not panel.mesh:
            ax.grid(True, alpha=0.3)
        if panel.equal_aspect:
            ax.set_aspect("equal", adjustable="datalim")
        if panel.y_max is not None:
            ax.set_ylim(top=panel.y_max)
        if panel.invert_y:
            ax.invert_yaxis()
        if panel.y_knots:
            sec = ax.secondary_yaxis("right", functions=(lambda v: np.divide(v, KNOT_M_S),
                                                            lambda v: np.multiply(v, KNOT_M_S)))
            sec.set_ylabel("speed [kn]")
        if panel.series or panel.x_marks or panel.y_marks or panel.x_spans_label:
            if data.share_x and n_rows > 1:  # stacked histories: the legend inside, top right,
                # in head room added above the curves (one legend row is about 12 % of a panel)
                lo, hi = ax.get_ylim()
                n_entries = min(4, len(panel.series) + len(panel.x_marks))
                if not panel.invert_y and panel.y_max is None and hi > lo:
                    ax.set_ylim(lo, hi + 0.14 * n_entries * (hi - lo) / (1.0 - 0.14 * n_entries))
                ax.legend(fontsize=7, loc="upper right", frameon=True, framealpha=0.7)
            else:  # under the axes: never over a curve
                ax.legend(fontsize=7.5, loc="upper center", bbox_to_anchor=(0.5, -0.16), frameon=False)
    if data.notes:
        fig.text(0.01, 0.005, "\n".join(data.notes), fontsize=7, color="0.3", ha="left", va="bottom")
        layout = fig.get_layout_engine()
        assert isinstance(layout, ConstrainedLayoutEngine)  # the figure's layout="constrained"
        layout.set(rect=(0, 0.03 * n_notes + 0.01, 1, 1 - 0.03 * n_notes - 0.01))
    return fig


def _draw_patches(fig: Figure, ax, p: Patches) -> None:
    coll = PolyCollection([list(poly) for poly in p.polygons], array=list(p.values), cmap=p.cmap,
                          edgecolors="0.35", linewidths=0.15)
    coll.set_clim(p.vmin, p.vmax)
    ax.add_collection(coll)
    ax.autoscale_view()
    fig.colorbar(coll, ax=ax, label=p.value_axis, shrink=0.9)


def _draw_grid(fig: Figure, ax, g: Grid) -> None:
    vals = np.array([[math.nan if v is None else float(v) for v in row] for row in g.values])
    img = ax.imshow(np.ma.masked_invalid(vals), cmap=g.cmap, aspect="auto", origin="upper")
    ax.set_xticks(range(len(g.columns)), g.columns, fontsize=8)
    ax.set_yticks(range(len(g.rows)), g.rows, fontsize=8)
    finite = vals[np.isfinite(vals)]
    mid = float(np.mean([finite.min(), finite.max()])) if finite.size else 0.0
    for r, row in enumerate(g.texts):
        for c, text in enumerate(row):
            if text:
                v = vals[r, c]
                dark = math.isfinite(v) and v < mid  # viridis: light text on the dark end
                ax.text(c, r, text, ha="center", va="center", fontsize=7.5,
                        color="white" if dark else "black", fontweight="bold" if text == "cap" else "normal")
    fig.colorbar(img, ax=ax, label=g.value_axis, shrink=0.9)


def _draw_mesh(fig: Figure, ax, m: Mesh) -> None:
    vals = np.array([[math.nan if v is None else float(v) for v in row] for row in m.values])
    finite = vals[np.isfinite(vals)]
    norm = None
    if m.center is not None and finite.size:
        span = max(float(np.max(np.abs(finite - m.center))), 1e-6)
        norm = TwoSlopeNorm(vcenter=m.center, vmin=m.center - span, vmax=m.center + span)
    ax.set_facecolor(m.missing_color)
    img = ax.pcolormesh(np.asarray(m.x_edges), np.asarray(m.y_edges), np.ma.masked_invalid(vals), cmap=m.cmap,
                        norm=norm, shading="flat")
    if m.y_ticks:
        ax.set_yticks([y for y, _ in m.y_ticks], [t for _, t in m.y_ticks], fontsize=7.5)
    fig.colorbar(img, ax=ax, label=m.value_axis, shrink=0.9)


def _draw_sectors(fig: Figure, ax, c: Sectors, title: str) -> None:
    width = math.radians(c.width_deg)
    for r, row in enumerate(c.categories):
        for a, cat in zip(c.angles_deg, row, strict=False):
            if cat is None:
                continue
            ax.bar(math.radians(a), 1.0, width=width, bottom=r + 1, color=c.colors[cat], edgecolor="white",
                   linewidth=0.8, align="center")
    ax.set_theta_zero_location("S")  # 0 = following seas at the bottom, 180 = head seas on top
    ax.set_theta_direction(1)  # counter-clockwise from the bottom: 90 (waves from starboard) on the right
    lo = min(c.angles_deg) - c.width_deg / 2
    hi = max(c.angles_deg) + c.width_deg / 2
    if min(c.angles_deg) >= 0 and max(c.angles_deg) <= 180:  # headings of one side: the half disc
        lo, hi = 0.0, 180.0
    ax.set_thetamin(lo)
    ax.set_thetamax(hi)
    ax.set_xticks([math.radians(a) for a in c.angles_deg], [f"{a:g}°" for a in c.angles_deg], fontsize=8)
    ax.set_ylim(0, len(c.rings) + 1)
    ax.set_yticks([r + 1.5 for r in range(len(c.rings))], list(c.rings))
    ax.tick_params(axis="y", labelsize=6.5)
    ax.set_rlabel_position(0.0)
    ax.grid(True, alpha=0.3)
    ax.set_title(f"{title}\n{c.angle_label}" if title else c.angle_label, fontsize=8.5)
    used = [k for k in c.colors if any(k in row for row in c.categories)]
    ax.legend(handles=[Patch(color=c.colors[k], label=k) for k in used], fontsize=7.5, loc="upper center",
              bbox_to_anchor=(0.5, -0.04), frameon=False, ncol=2)


def render(fig: Figure, fmt: str, *, dpi: int = 110) -> bytes:
    """PNG or SVG bytes of ``fig`` (``fmt`` in :data:`FORMATS`). PNG bytes repeat for the same
    figure; SVG ones do not quite (matplotlib salts its clip-path ids), though no date is written."""
    if fmt not in FORMATS:
        raise ValueError(f"format must be one of {', '.join(FORMATS)}, got {fmt!r}")
    buf = io.BytesIO()
    metadata = {"Date": None} if fmt == "svg" else {"Software": "Fairway (matplotlib)"}
    fig.savefig(buf, format=fmt, dpi=dpi, metadata=metadata)
    return buf.getvalue()

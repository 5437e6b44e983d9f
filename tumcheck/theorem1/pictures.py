"""Pictures of labelled oriented triangles: the rebuilt Fig. 4 and the smallest non-TU sub-dictionaries.

:func:`draw_triangles` draws with matplotlib's Agg canvas (no display
needed), labels pushed apart so that coinciding triangles stay readable;
:func:`draw_configuration` draws a :class:`~tumcheck.theorem1.fig4.Fig4Configuration`.
"""

from __future__ import annotations

import textwrap
from collections.abc import Iterable

import numpy as np

from tumcheck.files import atomic_path
from tumcheck.lattice import TriangleSpace
from tumcheck.theorem1.fig4 import Fig4Configuration, _label_number

_FAN_COLOURS = {"T1": "#d62728", "T5": "#1f77b4", "T9": "#2ca02c"}
_EDGE_COLOURS = {"e1": "#9467bd", "e2": "#ff7f0e", "e3": "#17becf"}


def draw_triangles(
    space: TriangleSpace,
    labels: dict[int, str],
    path: str,
    *,
    edge_labels: dict[int, str] | None = None,
    title: str = "",
    highlight: Iterable[int] = (),
) -> str:
    """A matplotlib 3D picture (Agg canvas, no display needed) of labelled oriented triangles.

    Each triangle is drawn translucent with its label placed off its centroid
    along its normal, with a short arrow for the normal, so a triangle and its
    reverse (which coincide as sets) show as two labels on opposite sides.
    ``edge_labels`` names edges drawn thick; ``highlight`` triangles are drawn
    more opaque.  Returns ``path``.
    """
    from matplotlib.backends.backend_agg import FigureCanvasAgg
    from matplotlib.figure import Figure
    from mpl_toolkits.mplot3d.art3d import Poly3DCollection

    edge_labels = edge_labels or {}
    highlight = set(highlight)
    fig = Figure(figsize=(8, 7))
    FigureCanvasAgg(fig)
    ax = fig.add_subplot(projection="3d")
    fig.subplots_adjust(left=0.0, right=0.97, bottom=0.02, top=0.9)  # less blank margin (saved uncropped)
    pts = space.points.astype(float)
    ax.scatter(pts[:, 0], pts[:, 1], pts[:, 2], s=8, c="#999999", depthshade=False)
    ids = sorted(labels, key=lambda t: _label_number(labels[t]) if labels[t][1:].isdigit() else 0)
    scale = max(1.0, float(max(space.shape)))
    anchors: list[tuple[np.ndarray, str, str, int]] = []  # (3D point, text, colour, font size)
    # Flat configurations: lift the reverse copies slightly so both show.
    for t in ids:
        verts = space.oriented_vertices(t)
        xyz = pts[verts]
        normal = space.integer_normals(np.array([t]))[0].astype(float)
        unit = normal / np.linalg.norm(normal)
        label = labels[t]
        colour = _FAN_COLOURS.get(label, "#7f7f7f")
        alpha = 0.45 if (label in _FAN_COLOURS or t in highlight) else 0.18
        ax.add_collection3d(Poly3DCollection([xyz], facecolors=colour, edgecolors="#333333", linewidths=0.6,
                                             alpha=alpha))  # fmt: skip
        centre = xyz.mean(axis=0)
        tip = centre + 0.12 * scale * unit
        ax.quiver(*centre, *(0.1 * scale * unit), color=colour, linewidth=1.2, arrow_length_ratio=0.35)
        anchors.append((tip, label, colour if colour != "#7f7f7f" else "#222222", 10))
    for edge, name in edge_labels.items():
        u, v = space.edges[edge]
        seg = pts[[u, v]]
        colour = _EDGE_COLOURS.get(name, "#444444")
        ax.plot(seg[:, 0], seg[:, 1], seg[:, 2], color=colour, linewidth=3.2 if name in _EDGE_COLOURS else 1.8,
                linestyle="-" if name in _EDGE_COLOURS else "--")  # fmt: skip
        anchors.append((0.62 * seg[0] + 0.38 * seg[1], name, colour, 11))
    nx, ny, nz = space.shape
    ax.set_xlim(-0.1, nx + 0.1)
    ax.set_ylim(-0.1, ny + 0.1)
    ax.set_zlim(-0.1, max(nz, 1) + 0.1)
    ax.set_box_aspect((max(nx, 0.5), max(ny, 0.5), max(nz, 0.5)))
    ax.set_xlabel("x")
    ax.set_ylabel("y")
    ax.set_zlabel("z")
    ax.view_init(elev=28 if nz else 55, azim=-58)
    if title:
        ax.set_title(textwrap.fill(title, 80), fontsize=10)
    _place_labels(fig, ax, anchors)
    with atomic_path(path) as partial:
        fig.savefig(partial, dpi=110)
    return str(path)


def _place_labels(fig, ax, anchors: list[tuple[np.ndarray, str, str, int]], *, rounds: int = 300) -> None:
    """Draw each label near its 3D anchor, pushed apart in screen space so that no two overlap.

    Labels of triangles that coincide (a flat configuration, a triangle and
    its reverse) would otherwise print on top of each other.  Each label
    starts at the projection of its anchor; overlapping boxes repel each other
    along the line between their centres (or sideways when they coincide), and
    a thin leader joins a moved label to its anchor.
    """
    from matplotlib.text import Annotation
    from mpl_toolkits.mplot3d import proj3d

    if not anchors:
        return
    fig.canvas.draw()  # fixes the projection and the axes' place on the canvas
    xyz = np.array([a[0] for a in anchors], dtype=float)
    px, py, _ = proj3d.proj_transform(xyz[:, 0], xyz[:, 1], xyz[:, 2], ax.get_proj())
    start = ax.transData.transform(np.column_stack([px, py]))
    # Half box sizes in points with a margin (bold glyphs are about 0.7 em wide), then in pixels.
    half = np.array([[0.5 * (0.75 * size * len(text) + 10), 0.5 * (1.4 * size + 8)] for _, text, _, size in anchors])
    half *= fig.dpi / 72.0
    pos = start.copy()
    n = len(anchors)
    sideways = np.column_stack([np.cos(np.arange(n) * 2.4), np.sin(np.arange(n) * 2.4)])
    for _ in range(rounds):
        delta = pos[:, None, :] - pos[None, :, :]
        overlap = (half[:, None, :] + half[None, :, :]) - np.abs(delta)
        clash = (overlap > 0).all(axis=2) & ~np.eye(n, dtype=bool)
        if not clash.any():
            break
        distance = np.linalg.norm(delta, axis=2)
        unit = delta / np.maximum(distance, 1e-6)[..., None]
        direction = np.where(distance[..., None] > 1e-6, unit, sideways[:, None])
        push = np.where(clash[..., None], direction * overlap.min(axis=2)[..., None] * 0.5 + direction, 0.0)
        pos += push.sum(axis=1)
    # On the figure, above the 3D axes (whose depth sort draws translucent faces over any label inside it), in
    # figure fractions so that saving at another dpi keeps them in place (the picture is saved without cropping).
    to_figure = fig.transFigure.inverted()
    for (_, text, colour, size), xy, xytext in zip(anchors, to_figure.transform(start), to_figure.transform(pos),
                                                   strict=True):  # fmt: skip
        fig.add_artist(Annotation(
            text, xy=xy, xytext=xytext, xycoords="figure fraction", color=colour, fontsize=size,
            fontweight="bold", ha="center", va="center",
            bbox={"facecolor": "white", "alpha": 0.8, "edgecolor": "none", "pad": 1},
            arrowprops={"arrowstyle": "-", "color": colour, "linewidth": 0.6} if np.any(xytext != xy) else None,
        ))  # fmt: skip


def draw_configuration(config: Fig4Configuration, path: str) -> str:
    """Picture of a rebuilt Fig. 4 configuration: T1, T5, T9 in colour, the edges e1, e2, e3 thick."""
    title = (
        f"{config.space}, drop_flat_folds={config.drop_flat_folds}: "
        f"{config.size} x {config.size} Eulerian submatrix, sum {config.entry_sum}, "
        f"det {config.certificate.determinant}"
    )
    return draw_triangles(config.space, config.labels, path, edge_labels=config.edge_labels, title=title)

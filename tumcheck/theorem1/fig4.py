"""Fig. 4 / Table 1 rebuilt: the paper's fan T1, T5, T9 inside a real triangle space, and its verdicts.

:func:`fans` lists the fans of a space, :func:`reconstruct_fig4` finds the
smallest odd hole of D through one in the paper's pattern (a
:class:`Fig4Configuration`, labelled in the paper's scheme) and
:func:`smallest_embedding` the smallest space that holds one.
:func:`configuration_verdict` is the NOT TU verdict it backs;
:func:`fan_configuration_verdict` asks CMR about the paper's literal
configuration, which the fan lemma says is TU (``proofs/theorem-1.md``).
"""

from __future__ import annotations

from collections.abc import Iterable
from dataclasses import dataclass, field

import numpy as np

from tumcheck.lattice import TriangleSpace
from tumcheck.matrices import constraint_matrix_d, subdictionary_d
from tumcheck.verdict import Submatrix, TUVerdict
from tumcheck.walks import (
    Deadline,
    DHole,
    WalkGraph,
    general_lower_bound,
    odd_hole_search,
    smallest_hole_from,
)


def fans(space: TriangleSpace) -> list[tuple[int, int, int, int]]:
    """Every fan of the space: ``(v, t1, t5, t9)``, three unoriented triangles pairwise sharing distinct edges.

    Three distinct triangles pairwise sharing three distinct edges are the
    three faces of a (possibly flat) tetrahedron ``v a b c`` around the common
    vertex ``v``: ``t1 = vab``, ``t5 = vac``, ``t9 = vbc`` with ``e1 = va``,
    ``e2 = vb``, ``e3 = vc`` (the paper's T1, T5, T9; ``a < b < c``).

    >>> len(fans(TriangleSpace((1, 1, 0), 2)))
    4
    """
    tri = space.triangles
    keys = {tuple(t): i for i, t in enumerate(tri.tolist())}
    found = []
    for v in range(space.n_points):
        around = [t for t in tri[np.any(tri == v, axis=1)].tolist()]
        others = sorted({p for t in around for p in t if p != v})
        pairs = {tuple(sorted(p for p in t if p != v)) for t in around}
        for a, b, c in _triples(others):
            if (a, b) in pairs and (a, c) in pairs and (b, c) in pairs:
                key = lambda *p: keys[tuple(sorted(p))]  # noqa: E731
                found.append((v, key(v, a, b), key(v, a, c), key(v, b, c)))
    return found


def _triples(items: list[int]):
    for i in range(len(items)):
        for j in range(i + 1, len(items)):
            for k in range(j + 1, len(items)):
                yield items[i], items[j], items[k]


def _side(space: TriangleSpace, triangle: int, edge: int) -> int:
    return int(np.flatnonzero(space.triangle_edges[triangle] == edge)[0])


@dataclass
class Fig4Configuration:
    """The Fig. 4 / Table 1 configuration rebuilt in a triangle space.

    ``fan`` holds the oriented triangles named T1, T5, T9 by the paper and
    ``fan_edges`` the edges e1 = T1 n T5, e2 = T1 n T9, e3 = T5 n T9; ``hole``
    is the odd hole of D through them (walk ``T5 -e3- T9 -e2- T1 ~~> T5``,
    re-entering T5 through e1), ``labels`` names every oriented triangle it
    uses (T1 ... Tn) and ``edge_labels`` every edge it crosses.
    """

    space: TriangleSpace
    drop_flat_folds: bool
    hole: DHole
    fan: tuple[int, int, int]
    fan_edges: tuple[int, int, int]
    labels: dict[int, str]
    edge_labels: dict[int, str]
    certificate: Submatrix = field(default=None)

    def __post_init__(self):
        if self.certificate is None:
            self.certificate = self.hole.submatrix()

    @property
    def size(self) -> int:
        return self.hole.size

    @property
    def entry_sum(self) -> int:
        return self.certificate.total

    def row_name(self, flag: int) -> str:
        t, k = divmod(int(flag), 3)
        edge = int(self.space.triangle_edges[t // 2, k])
        return f"({self.labels[t]}, {self.edge_labels[edge]})"

    def col_name(self, col: int) -> str:
        n = self.space.n_oriented
        if col < n:
            return self.labels[int(col)]
        quads = self.space.quadrangles(drop_flat_folds=self.drop_flat_folds)
        q = int(col) - n
        pair = sorted((self.labels[int(quads.plus[q])], self.labels[int(quads.minus[q])]), key=_label_number)
        return "T" + ",".join(p[1:] for p in pair)

    def describe_triangle(self, oriented: int) -> str:
        verts = self.space.oriented_vertices(int(oriented))
        return " -> ".join(self.space.describe_point(v) for v in verts)


def _label_number(label: str) -> int:
    return int(label[1:])


def _name_configuration(space: TriangleSpace, hole: DHole, fan, fan_edges) -> tuple[dict, dict]:
    """Labels in the paper's scheme: T1, T5, T9 for the fan; T2..T8 around e1, T10..T13 around e2,
    T14..T17 around e3 (as in Table 1), then T18, T19, ... for triangles meeting none of them."""
    te = space.triangle_edges
    e1, e2, e3 = fan_edges
    labels = {fan[0]: "T1", fan[1]: "T5", fan[2]: "T9"}
    pools = {e1: [2, 3, 4, 6, 7, 8], e2: [10, 11, 12, 13], e3: [14, 15, 16, 17]}
    spare = iter(range(18, 10_000))
    met: dict[int, list[int]] = {}
    for t, a, b in hole.walk:
        met.setdefault(t, []).extend([int(te[t // 2, a]), int(te[t // 2, b])])
    for path in hole.connectors:
        edge = int(te[path[0] // 6, path[0] % 3])
        for f in path[1:-1]:
            met.setdefault(f // 3, []).append(edge)
    for t in [t for t, _, _ in hole.walk] + hole.connector_triangles:
        if t in labels:
            continue
        number = None
        for edge in (e1, e2, e3):
            if edge in met[t] and pools[edge]:
                number = pools[edge].pop(0)
                break
        labels[t] = f"T{number if number is not None else next(spare)}"
    edge_labels = {e1: "e1", e2: "e2", e3: "e3"}
    others = 0
    for t, a, b in hole.walk:
        for side in (a, b):
            edge = int(te[t // 2, side])
            if edge not in edge_labels:
                others += 1
                edge_labels[edge] = f"f{others}"
    return labels, edge_labels


def reconstruct_fig4(
    space: TriangleSpace, *, drop_flat_folds: bool = False, max_size: int | None = None, time_limit: float | None = None
) -> Fig4Configuration | None:
    """Rebuild Fig. 4 in ``space``: the smallest odd hole of D through a fan in the paper's pattern.

    The paper's configuration is a fan T1, T5, T9 with chains of quadrangles
    around e1, e2, e3, and only T1, T5, T9 as triangle columns.  That cannot
    violate Camion's criterion (the *fan lemma*, ``proofs/theorem-1.md``: the
    walk T1 -e1- T5 -e3- T9 -e2- T1 is never twisted), so the reconstruction
    keeps the paper's quadrangle chains T5 -e3- T9 and T9 -e2- T1 and replaces
    the e1 chain from T1 to T5 by the cheapest route that re-enters T5
    through e1 and twists the walk.  Returns the smallest such hole (ties:
    the first in the canonical order of fans), or ``None`` if there is none
    of size <= ``max_size``.

    >>> c = reconstruct_fig4(TriangleSpace((1, 1, 0), 2))
    >>> c.size, c.entry_sum % 4, abs(c.certificate.determinant)
    (9, 2, 2)
    """
    sub = subdictionary_d(space, None, drop_flat_folds)
    graph = WalkGraph.build(sub)
    if not graph.has_odd_closed_walk():
        return None
    deadline = Deadline(time_limit)
    te = space.triangle_edges
    patterns = []
    for _, t1, t5, t9 in fans(space):
        e1, e2, e3 = (int(np.intersect1d(te[x], te[y])[0]) for x, y in ((t1, t5), (t1, t9), (t5, t9)))
        for roles in ((t1, t5, t9, e1, e2, e3), (t1, t9, t5, e2, e1, e3), (t5, t1, t9, e1, e3, e2),
                      (t5, t9, t1, e3, e1, e2), (t9, t1, t5, e2, e3, e1), (t9, t5, t1, e3, e2, e1)):  # fmt: skip
            u1, u5, u9, f1, f2, f3 = roles  # T1, T5, T9 and e1 (T1 n T5), e2 (T1 n T9), e3 (T5 n T9)
            for orient in range(8):
                o1, o5, o9 = (2 * u1 + (orient & 1), 2 * u5 + (orient >> 1 & 1), 2 * u9 + (orient >> 2 & 1))
                for out1 in range(3):
                    if out1 == _side(space, u1, f2):
                        continue
                    prefix = [
                        (o5, _side(space, u5, f1), _side(space, u5, f3)),
                        (o9, _side(space, u9, f3), _side(space, u9, f2)),
                        (o1, _side(space, u1, f2), out1),
                    ]
                    patterns.append(((o1, o5, o9), (f1, f2, f3), prefix))
    largest = min(sub.matrix.shape)
    ceiling = largest if max_size is None else min(max_size, largest)
    bound = general_lower_bound(drop_flat_folds)
    while bound <= ceiling:
        for fan, fan_edges, prefix in patterns:
            start = 3 * prefix[0][0] + prefix[0][1]
            hole = smallest_hole_from(graph, start, bound, deadline, prefix=prefix, canonical=False)
            if hole is not None:
                labels, edge_labels = _name_configuration(space, hole, fan, fan_edges)
                return Fig4Configuration(space, drop_flat_folds, hole, fan, fan_edges, labels, edge_labels)
            if deadline.expired:
                return None
        bound += 2
    return None


def smallest_embedding(
    *,
    drop_flat_folds: bool = False,
    max_points: int = 12,
    max_edge_sq: Iterable[int] = (1, 2, 3, 4, 5),
    time_limit: float | None = None,
) -> tuple[Fig4Configuration | None, list[dict]]:
    """The smallest triangle space in which :func:`reconstruct_fig4` succeeds, and the log of spaces tried.

    Spaces are boxes ``nx >= ny >= nz`` (the others are congruent) ordered by
    the number of lattice points, then ``max_edge_sq``; within the first class
    that holds the configuration every shape is tried and the smallest
    configuration kept (the first shape on ties).  Every smaller candidate is
    shown not to hold one (each log entry says why).
    """
    candidates = []
    for nx in range(max_points):
        for ny in range(nx + 1):
            for nz in range(ny + 1):
                points = (nx + 1) * (ny + 1) * (nz + 1)
                if points <= max_points:
                    candidates.extend((points, k, (nx, ny, nz)) for k in max_edge_sq)
    log = []
    best = None
    for points, k, shape in sorted(candidates):
        if best is not None and (points, k) != best[0]:
            break  # the rest of the best (points, max_edge_sq) class has been tried too
        space = TriangleSpace(shape, k)
        entry = {"shape": list(shape), "max_edge_sq": k, "points": points, "triangles": space.n_triangles}
        if space.n_triangles == 0:
            log.append(entry | {"result": "no triangles"})
            continue
        config = reconstruct_fig4(space, drop_flat_folds=drop_flat_folds, time_limit=time_limit)
        if config is None:
            tu = odd_hole_search(space, drop_flat_folds=drop_flat_folds, time_limit=time_limit)
            log.append(entry | {"result": f"no configuration; D is {tu.verdict} ({tu.message})"})
            continue
        log.append(entry | {"result": f"configuration with a {config.size} x {config.size} odd hole"})
        if best is None or config.size < best[1].size:
            best = ((points, k), config)
    return (best[1] if best else None), log


def fan_configuration_verdict(config: Fig4Configuration, *, time_limit: float | None = 60) -> TUVerdict:
    """TU verdict (CMR) for the paper's literal configuration in ``config``'s space.

    The matrix: rows all flags on e1, e2, e3; columns T1, T5, T9 and every
    quadrangle of the space on e1, e2 or e3 -- the three triangle columns
    with the complete quadrangle chains around the three edges.  The fan lemma
    says it is TU; CMR confirms it with a decomposition.
    """
    from tumcheck.cmr import cmr_tu

    space, drop = config.space, config.drop_flat_folds
    d = constraint_matrix_d(space, drop_flat_folds=drop)
    quads = d.quadrangles
    edges = np.asarray(config.fan_edges)
    flag_edge = space.triangle_edges[np.arange(3 * space.n_oriented) // 6, np.arange(3 * space.n_oriented) % 3]
    rows = np.flatnonzero(np.isin(flag_edge, edges))
    cols = np.concatenate([np.asarray(config.fan), space.n_oriented + np.flatnonzero(np.isin(quads.edge, edges))])
    return cmr_tu(d.matrix[rows][:, cols], time_limit=time_limit)


def configuration_verdict(config: Fig4Configuration) -> TUVerdict:
    """The NOT TU verdict backed by a rebuilt configuration (method ``"walks"``)."""
    cert = config.certificate
    return TUVerdict(
        "NOT TU",
        "walks",
        certificate=cert,
        stats={
            "configuration": "Fig. 4 / Table 1, rebuilt",
            "labels": {str(t): name for t, name in config.labels.items()},
            "edge_labels": {str(e): name for e, name in config.edge_labels.items()},
            "row_names": [config.row_name(r) for r in cert.rows],
            "column_names": [config.col_name(c) for c in cert.cols],
            "walk": [list(w) for w in config.hole.walk],
            "connectors": config.hole.connectors,
            "entry_sum": cert.total,
        },
        message=(
            f"NOT TU: {cert.size} x {cert.size} Eulerian submatrix of D with entry sum {cert.total} "
            f"(= {cert.total % 4} mod 4) and determinant {cert.determinant}"
        ),
    )

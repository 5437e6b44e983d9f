"""Fig. 5 of the paper: LP relaxations at increasing richness, and the hunt for fractional optima.

The paper (Section 4.3, Fig. 5) solved the relaxation (9) for a few boundary
constraints at low resolution and found integral optima, then a fractional
one ("two nested semi-spheres") in a richer triangle space; the copy states
neither the resolutions nor the curves.  This module

* runs a **series** (:data:`FIG5_CASES`, :func:`fig5_series`): for each case
  the sizes, build and solve times, objective, the exact integrality report
  (:func:`tumcheck.solve.check_integrality`), mesh statistics and a picture;
  where the LP optimum is fractional the ILP is solved too (integrality gap);
* **hunts** for fractional optima (:func:`hunt_task`, one LP per spec, plain
  data in and out so a sweep runner can map it): over boundaries (planar
  rectangles and circles, two loops, non-planar "saddle" loops), conormals,
  dictionary richness and seeded cost perturbations (:func:`hunt_cost`);
* **certifies** a fractional optimum (:func:`certify_fractional`,
  :func:`verify_fractional_certificate`): the instance, the exact cost vector,
  the HiGHS basis, the exact rational vertex, and an exact rational dual
  solution recomputed from the basis whose Lagrangian bound equals the
  vertex's objective -- a proof of optimality by weak duality.

Costs of the hunt are rationals with a fixed denominator (``denominator``,
default ``10**6``), so that the LP HiGHS solves and the LP the certificate
speaks about are the same up to the float rounding of those rationals, and
the certificate's claims are exact.

>>> spec = {"shape": [1, 1, 1], "max_edge_sq": 2, "boundary": "rect:1x1", "conormal": "up", "seed": 0}
>>> result = hunt_task(spec)
>>> result["status"], result["integral"], result["vertex_proved"], result["n_cols"]
('optimal', True, True, 448)
"""

from __future__ import annotations

import json
import time
from collections.abc import Iterable, Sequence
from dataclasses import dataclass, field
from fractions import Fraction
from pathlib import Path
from typing import Any

import numpy as np

from tumcheck.errors import InputError
from tumcheck.faces import reduced_costs  # the one exact reduced-cost routine
from tumcheck.files import write_text
from tumcheck.instances import (  # the spec helpers live there; the public names stay importable from here
    energy_instance,
    face_model,
    hunt_boundary,
    hunt_cost,
    hunt_model,
    instance_mismatches,
    matrix_digest,
    space_of,
)
from tumcheck.lattice import TriangleSpace
from tumcheck.optimality import describe, optimality_certificate, write_optimality_certificate
from tumcheck.solve import (
    Model,
    build_model,
    exact_duals,
    integrality_gap,
    solve_lp,
)

__all__ = [
    "FIG5_CASES",
    "fig5_case",
    "fig5_series",
    "hunt_boundary",
    "hunt_cost",
    "hunt_task",
    "hunt_specs",
    "run_hunt",
    "certify_fractional",
    "verify_fractional_certificate",
    "FractionalCheck",
    "write_series_markdown",
    "write_fractional_certificate",
    "reproduce_fig5",
    "face_model",
    "face_task",
    "face_specs",
    "vertex_result",
    "face_hunt_data",
    "face_hunt_table",
    "draw_face_pair",
]

HUNT_TIME_LIMIT = 120.0

# The series, in increasing richness of the triangle space.
FIG5_CASES: list[dict[str, Any]] = [
    {"name": "flat-2x2", "shape": [2, 2, 1], "max_edge_sq": 2, "boundary": "rect:2x2", "conormal": "inward"},
    {"name": "cup-2x2", "shape": [2, 2, 1], "max_edge_sq": 2, "boundary": "rect:2x2", "conormal": "up"},
    {"name": "cup-2x2-rich", "shape": [2, 2, 2], "max_edge_sq": 3, "boundary": "rect:2x2", "conormal": "up"},
    {"name": "tube-2x2", "shape": [2, 2, 2], "max_edge_sq": 3, "boundary": "loops:2x2@0:2", "conormal": "toward"},
    {"name": "saddle-2", "shape": [2, 2, 2], "max_edge_sq": 3, "boundary": "saddle:2", "conormal": "centroid"},
    {"name": "dome-circle", "shape": [4, 4, 2], "max_edge_sq": 5, "boundary": "circle:2", "conormal": "up"},
    {"name": "cup-4x4", "shape": [4, 4, 2], "max_edge_sq": 9, "boundary": "rect:4x4", "conormal": "up"},
    # The face hunt's tie (proofs/tie-outward-square-331-k6-*.json): unperturbed Willmore energy, fractional
    # optimal vertices (halves) on the optimal face beside integral ones of the same exact value.
    {
        "name": "tie-outward-square",
        "shape": [3, 3, 1],
        "max_edge_sq": 6,
        "boundary": "rect:1x1+1+1@0",
        "conormal": "outward",
    },
    # What the hunt found (proofs/fractional-halves-circle-332.json, proofs/fractional-halves-saddle-222.json):
    # not the Willmore energy but its weights times seeded factors in [0.8, 1.2] and [0, 2].
    {
        "name": "dome-perturbed",
        "shape": [3, 3, 2],
        "max_edge_sq": 5,
        "boundary": "circle:1.5+1.5+1.5",
        "conormal": "up",
        "perturbation": {"kind": "relative", "scale": 0.2},
        "seed": 3,
    },
    {
        "name": "saddle-perturbed",
        "shape": [2, 2, 2],
        "max_edge_sq": 3,
        "boundary": "saddle:2",
        "conormal": "above",
        "perturbation": {"kind": "relative", "scale": 1.0},
        "seed": 3,
    },
]


# ==================================================================== hunt
def hunt_task(spec: dict) -> dict:
    """Solve one LP of the hunt and report its integrality (plain data, for a sweep runner).

    ``spec``: ``shape``, ``max_edge_sq``, ``boundary`` (a spec for
    :func:`hunt_boundary`), ``conormal``, optional ``energy`` (default
    ``"willmore"``), ``drop_flat_folds``, ``perturbation``
    (:func:`hunt_cost`), ``seed``, ``denominator``, ``time_limit`` (seconds
    for the LP, default :data:`HUNT_TIME_LIMIT`: a few perturbed LPs make the
    dual simplex crawl).  A boundary that cannot be built is reported with
    status ``"bad_input"``, an LP out of time with ``"time_limit"``.
    """
    start = time.perf_counter()
    base = {"spec": {k: spec[k] for k in ("shape", "max_edge_sq", "boundary", "conormal") if k in spec}}
    try:
        model, _, _ = hunt_model(spec)
    except InputError as exc:
        return {**base, "status": "bad_input", "message": str(exc), "seconds": time.perf_counter() - start}
    result = solve_lp(model, time_limit=spec.get("time_limit", HUNT_TIME_LIMIT))
    report = result.integrality
    out = {
        **base,
        "status": result.status,
        "message": result.message,
        "objective": result.objective,
        "n_rows": model.n_rows,
        "n_cols": model.n_cols,
        "integral": bool(report and report.integral),
        "vertex_proved": bool(report and report.vertex_proved),
        "n_fractional": len(report.exact_values) if report else None,
        "fractional_values": [str(v) for v in report.distinct_values] if report else [],
        "fractional_labels": [label for _, _, label in report.fractional[:12]] if report else [],
        "check": report.message if report else None,
        "build_seconds": model.timings.get("build", 0.0),
        "solve_seconds": result.timings.get("solve", 0.0),
        "seconds": time.perf_counter() - start,
    }
    return out


def face_task(spec: dict) -> dict:
    """Solve one LP of the face hunt, explore its optimal face (:func:`tumcheck.faces.explore_face`), plain data out.

    ``spec`` as for :func:`face_model`, plus ``directions`` (random
    directions, default 20), ``time_limit`` (LP seconds, default
    :data:`HUNT_TIME_LIMIT`) and ``face_time_limit`` (direction LPs, default
    60 s).  Records columns, solve time, the face's free columns, support,
    dimension bound, vertices found, fractional vertices with denominators,
    and whether the face was enumerated completely or sampled.
    """
    return _explore_spec(spec)[3]


def _explore_spec(spec: dict):
    """``(model, lp, face, plain record)`` of :func:`face_task` (``lp``/``face`` ``None`` when not reached)."""
    from tumcheck.faces import explore_face

    start = time.perf_counter()
    keys = ("shape", "max_edge_sq", "boundary", "conormal", "energy", "area_weight")
    base = {"spec": {k: spec[k] for k in keys if k in spec}}
    if spec.get("method") == "colgen":
        return _explore_colgen_spec(spec, base, start)
    try:
        model, cost = face_model(spec)
    except InputError as exc:
        return (
            None,
            None,
            None,
            {**base, "status": "bad_input", "message": str(exc), "seconds": time.perf_counter() - start},
        )
    lp = solve_lp(model, keep_basis=True, time_limit=spec.get("time_limit", HUNT_TIME_LIMIT))
    out: dict[str, Any] = {
        **base,
        "status": lp.status,
        "message": lp.message,
        "objective": lp.objective,
        "n_rows": model.n_rows,
        "n_cols": model.n_cols,
        "returned_integral": bool(lp.integrality and lp.integrality.integral),
        "build_seconds": model.timings.get("build", 0.0),
        "solve_seconds": lp.timings.get("solve", 0.0),
    }
    face = None
    if lp.status == "optimal":
        face = explore_face(
            lp,
            cost=cost,
            directions=int(spec.get("directions", 20)),
            seed=int(spec.get("seed", 0)),
            time_limit=float(spec.get("face_time_limit", 60.0)),
        )
        out["face"] = face.as_dict()
        out["face_seconds"] = face.timings.get("total", 0.0)
        out["fractional"] = _fractional_records(model, face)
    out["seconds"] = time.perf_counter() - start
    return model, lp, face, out


def _fractional_records(model, face) -> list[dict]:
    return [
        {
            "entries": len(v.fractional),
            "denominators": v.denominators,
            "values": [str(q) for q in v.values[:8]],
            "labels": [model.col_label(j) for j in sorted(v.fractional)[:12]],
        }
        for v in face.fractional_vertices[:5]
    ]


def _explore_colgen_spec(spec: dict, base: dict, start: float):
    """:func:`_explore_spec` through column generation (:func:`tumcheck.colgen.face.explore_colgen_face`)."""
    from tumcheck.colgen.face import explore_colgen_face

    base["spec"]["method"] = "colgen"
    try:
        if (spec.get("perturbation") or {}).get("kind", "none") != "none":
            raise InputError("the column generation face hunt takes the unperturbed energies only")
        space, boundary, energy, weight, drop_flat_folds = energy_instance(spec)
        found = explore_colgen_face(
            space,
            boundary,
            energy,
            area_weight=weight,
            drop_flat_folds=drop_flat_folds,
            directions=int(spec.get("directions", 20)),
            seed=int(spec.get("seed", 0)),
            time_limit=spec.get("time_limit", 1800.0),
            face_time_limit=float(spec.get("face_time_limit", 60.0)),
            flat_depth=int(spec.get("flat_depth", 6)),
            partners_per_leak=int(spec.get("partners_per_leak", 2)),
        )
    except InputError as exc:
        return (
            None,
            None,
            None,
            {**base, "status": "bad_input", "message": str(exc), "seconds": time.perf_counter() - start},
        )
    lp, face = found.lp, found.face
    model = None if lp is None else lp.model
    out: dict[str, Any] = {
        **base,
        "status": found.colgen.status if lp is None else lp.status,
        "message": found.message,
        "objective": found.colgen.objective if lp is None else lp.objective,
        "n_rows": None if model is None else model.n_rows,
        "n_cols": found.dictionary_columns,
        "returned_integral": bool(found.colgen.integrality and found.colgen.integrality.integral),
        "build_seconds": 0.0,
        "solve_seconds": found.timings.get("colgen", 0.0) + found.timings.get("restricted_lp", 0.0),
        "colgen": found.as_dict(),
        "face_of_full_polytope": found.certified,
    }
    if face is not None:
        out["face"] = face.as_dict()
        out["face_seconds"] = found.timings.get("face", 0.0)
        out["fractional"] = _fractional_records(model, face)
    if not found.certified and face is not None:
        out["status"] = "uncertified"  # nothing is claimed for the whole dictionary
    out["seconds"] = time.perf_counter() - start
    return model, lp, face, out


def vertex_result(lp, vertex):
    """``lp`` with its point replaced by a face vertex (:class:`tumcheck.faces.FaceVertex`), checked exactly."""
    from dataclasses import replace

    from tumcheck.solve import check_integrality

    model = lp.model
    x = vertex.as_array(model.n_cols)
    n_tri = model.n_triangle_columns
    selected = x > 1e-9
    return replace(
        lp,
        x=x,
        objective=float(vertex.objective),
        integrality=check_integrality(model, x),
        triangles=np.flatnonzero(selected[:n_tri]),
        quadrangles=np.flatnonzero(selected[n_tri:]),
    )


def draw_face_pair(lp, face, out: Path, name: str) -> list[str]:
    """Pictures of two optimal vertices of one face: a fractional one beside an integral one when there is one,
    else two distinct integral ones.  Returns the file names (``[]`` with fewer than two vertices)."""
    from tumcheck.surface import SurfaceMesh, render_png

    pair = []
    if face.fractional_vertices and face.integral_vertices:
        pair = [face.fractional_vertices[0], face.integral_vertices[0]]
    elif len(face.vertices) >= 2:
        pair = face.vertices[:2]
    names = []
    for k, vertex in enumerate(pair):
        kind = f"fractional (denominators {vertex.denominators})" if vertex.fractional else "integral"
        title = f"{name}: optimal vertex {k + 1} of its face, {kind}\nobjective {vertex.objective} (exact)"
        if len(title) > 160:
            title = f"{name}: optimal vertex {k + 1} of its face, {kind}\nobjective {float(vertex.objective):.12g}"
        mesh = SurfaceMesh.from_result(vertex_result(lp, vertex))
        names.append(render_png(mesh, out / f"{name}-face-vertex-{k + 1}.png", title=title).name)
    return names


def face_specs(level: str = "small") -> list[dict]:
    """The face hunt's grid on the unperturbed energies (see ``proofs/fig5-unperturbed.md``).

    A box ``(w + 2) x (w + 2) x h`` holds, one unit in from its sides, a
    ``w x w`` square (at ``z = 0`` with conormal ``up``, at ``z = h`` with
    ``down``, at ``z = h // 2`` with ``inward`` and ``outward``), a circle
    around the box's middle (radius ``w / 2 + 1/2``, same conormals) and two
    ``w x w`` loops at heights ``0`` and ``h`` (``toward``, ``inward``).
    Energies: Willmore, and Willmore plus area at weights 0.1 and 1.  The
    levels choose ``(w, h, max_edge_sq)``: ``small`` boxes of up to ~50k
    columns, ``default`` up to ~300k, ``large`` up to ~800k, and ``huge`` the
    12.6 M-column dictionary of ``(4, 4, 2)`` with ``max_edge_sq`` 24, Willmore
    energy only, solved by column generation (``"method": "colgen"``: the face
    explored is that of the restricted model, priced exactly against the rest
    of the dictionary).
    """
    spaces = {
        "small": [(1, 1, 3), (1, 2, 3), (1, 3, 3), (1, 1, 5), (2, 1, 3), (2, 2, 3)],
        "default": [(1, 2, 5), (1, 1, 6), (1, 1, 9), (2, 3, 3), (2, 1, 5), (1, 3, 5), (1, 1, 13), (3, 2, 3)],
        "large": [(2, 2, 5), (1, 2, 6), (3, 3, 3), (2, 4, 3), (1, 2, 9)],
        # through column generation: the 12.6 M-column dictionary of (4, 4, 2), max_edge_sq 24
        "huge": [(2, 2, 24)],
    }
    if level not in spaces:
        raise InputError(f"unknown face hunt level {level!r}: expected small, default, large, huge")
    energies = [("willmore", None), ("willmore+area", 0.1), ("willmore+area", 1.0)]
    if level == "huge":
        energies = energies[:1]  # the paper's energy; each point is a column generation solve and a large face
    specs = []
    # Energies outermost: a sweep cut short by its time limit has covered every space with Willmore first.
    for energy, weight in energies:
        for w, h, max_edge_sq in spaces[level]:
            radius = w / 2 + 0.5
            boundaries = [(f"rect:{w}x{w}+1+1@{z}", c) for z, c in ((0, "up"), (h, "down"))]
            boundaries += [(f"rect:{w}x{w}+1+1@{h // 2}", c) for c in ("inward", "outward")]
            boundaries += [(f"circle:{radius:g}@{z}", c) for z, c in ((0, "up"), (h, "down"))]
            boundaries += [(f"circle:{radius:g}@{h // 2}", c) for c in ("inward", "outward")]
            boundaries += [(f"loops:{w}x{w}+1+1@0:{h}", c) for c in ("toward", "inward")]
            for boundary, conormal in boundaries:
                spec = {
                    "shape": [w + 2, w + 2, h],
                    "max_edge_sq": max_edge_sq,
                    "boundary": boundary,
                    "conormal": conormal,
                    "energy": energy,
                }
                if weight is not None:
                    spec["area_weight"] = weight
                if level == "huge":
                    # the growth for boxes wider than the surface (tumcheck.colgen.region): 180 s instead of > 17 min
                    spec.update(method="colgen", flat_depth=0, partners_per_leak=4)
                specs.append(spec)
    return specs


def hunt_specs(
    level: str = "default",
    *,
    seeds: Iterable[int] = range(4),
    scales: Sequence[float] = (0.0, 0.01, 0.05, 0.2, 1.0),
) -> list[dict]:
    """The search grid of the hunt: spaces x boundaries x conormals x perturbations x seeds.

    ``level`` ``"small"`` keeps spaces below ~20k columns, ``"default"`` goes
    to ~300k, ``"large"`` adds the ~1.8M-column space of the benchmark.
    Scale 0 is the unperturbed Willmore energy (one seed only).
    """
    spaces = {
        "small": [([2, 2, 1], 2), ([2, 2, 1], 3), ([2, 2, 2], 2), ([2, 2, 2], 3), ([3, 3, 1], 3)],
        "default": [([2, 2, 2], 3), ([3, 3, 1], 3), ([3, 3, 2], 3), ([2, 2, 2], 5), ([3, 3, 2], 5), ([3, 3, 3], 5)],
        "large": [([3, 3, 2], 5), ([4, 4, 2], 5), ([4, 4, 3], 5), ([4, 4, 2], 9)],
    }
    if level not in spaces:
        raise InputError(f"unknown hunt level {level!r}: expected small, default, large")
    boundaries = [
        ("rect:2x2", "up"),
        ("rect:2x2", "inward"),
        ("rect:1x1+1+1", "up"),
        ("loops:2x2@0:1", "toward"),
        ("loops:2x2@0:2", "toward"),
        ("loops:2x2@0:2", "away"),
        ("loops:2x2@0:2", "inward"),
        ("saddle:2", "centroid"),
        ("saddle:2", "above"),
        ("circle:1.5+1.5+1.5", "up"),
    ]
    seeds = list(seeds)
    specs = []
    for shape, max_edge_sq in spaces[level]:
        for boundary, conormal in boundaries:
            for kind in ("additive", "relative"):
                for scale in scales:
                    if scale == 0 and kind != "additive":
                        continue
                    for seed in seeds if scale else seeds[:1]:
                        specs.append(
                            {
                                "shape": shape,
                                "max_edge_sq": max_edge_sq,
                                "boundary": boundary,
                                "conormal": conormal,
                                "perturbation": {"kind": "none" if scale == 0 else kind, "scale": scale},
                                "seed": int(seed),
                            }
                        )
    return specs


@dataclass
class HuntSummary:
    """What a hunt searched and found."""

    lps_solved: int = 0
    bad_input: int = 0
    infeasible: int = 0
    time_limit: int = 0
    fractional: list[dict] = field(default_factory=list)
    largest_n_cols: int = 0
    largest_space: str = ""
    seconds: float = 0.0

    def __str__(self) -> str:
        return (
            f"{self.lps_solved} LPs solved ({self.infeasible} infeasible, {self.time_limit} out of time, "
            f"{self.bad_input} specs without a boundary), "
            f"{len(self.fractional)} fractional optima; largest space searched {self.largest_space} "
            f"({self.largest_n_cols} columns); {self.seconds:.1f} s"
        )


def run_hunt(specs: Iterable[dict], out: str | Path | None = None, *, progress: bool = False) -> HuntSummary:
    """Run :func:`hunt_task` on each spec in turn; append each result to ``out/hunt.jsonl`` if given."""
    specs = list(specs)
    summary = HuntSummary()
    start = time.perf_counter()
    store = None
    if out is not None:
        Path(out).mkdir(parents=True, exist_ok=True)
        store = open(Path(out) / "hunt.jsonl", "a")  # noqa: SIM115 -- closed below
    iterator = specs
    if progress:
        from tqdm import tqdm

        iterator = tqdm(specs, desc="hunt", unit="LP", leave=False)
    try:
        for spec in iterator:
            result = hunt_task(spec)
            if store is not None:
                store.write(json.dumps({"spec": spec, "result": result}) + "\n")
                store.flush()
            if result["status"] == "bad_input":
                summary.bad_input += 1
                continue
            summary.lps_solved += 1
            summary.infeasible += result["status"] == "infeasible"
            summary.time_limit += result["status"] == "time_limit"
            if result.get("n_cols", 0) > summary.largest_n_cols:
                summary.largest_n_cols = result["n_cols"]
                summary.largest_space = f"shape {tuple(spec['shape'])}, max_edge_sq {spec['max_edge_sq']}"
            if result["status"] == "optimal" and not result["integral"]:
                summary.fractional.append({"spec": spec, "result": result})
    finally:
        if store is not None:
            store.close()
    summary.seconds = time.perf_counter() - start
    return summary


# =========================================================== certificates
def certify_fractional(spec: dict, *, ilp_time_limit: float | None = 600.0) -> dict:
    """Solve a hunt spec, and certify its fractional optimum exactly; returns the certificate dict.

    Steps: exact cost ``N / denominator``; HiGHS dual simplex with the basis
    kept; the exact vertex from the fractional support
    (:func:`~tumcheck.solve.check_integrality`); exact duals ``y`` from the
    basis (:func:`~tumcheck.solve.exact_duals`); the Lagrangian bound
    ``y.r' + sum_j min(d_j l_j, d_j u_j)`` with ``d = c - D^T y`` must equal
    ``c.x*``.  The ILP optimum (HiGHS, floating point) is recorded for the
    integrality gap.  Raises ``ValueError`` if the LP optimum is integral or a
    check fails.
    """
    from tumcheck import __version__

    model, numerators, denominator = hunt_model(spec)
    lp = solve_lp(model, keep_basis=True)
    if lp.status != "optimal":
        raise ValueError(f"LP status {lp.status}: {lp.message}")
    report = lp.integrality
    if report.integral or not report.vertex_proved:
        raise ValueError(f"nothing to certify: {report.message}")
    cost = [Fraction(int(n), denominator) for n in numerators]
    y = exact_duals(model, lp.basis, cost)
    vertex = report.exact_vector(lp.x)
    check = _check_optimality(model, cost, vertex, y)
    if not check.ok:
        raise ValueError("exact optimality check failed: " + "; ".join(check.reasons))
    gap, ilp = integrality_gap(model, lp, time_limit=ilp_time_limit)
    col_status, row_status = lp.basis
    boundary = model.boundary
    return {
        "kind": "tumcheck fractional LP optimum",
        "version": __version__,
        "statement": (
            "x is a vertex of P = {D x = r', x_J = 1, 0 <= x <= 1} with fractional entries, and it minimizes "
            "cost.x over P: y is a dual solution whose Lagrangian bound y.r' + sum_j min(d_j l_j, d_j u_j), "
            "d = cost - D^T y, equals cost.x"
        ),
        "spec": spec,
        "instance": {
            "shape": list(model.space.shape),
            "max_edge_sq": model.space.max_edge_sq,
            "boundary": boundary.name,
            "drop_flat_folds": bool(spec.get("drop_flat_folds", False)),
            "n_rows": model.n_rows,
            "n_cols": model.n_cols,
            "nnz": int(model.matrix.matrix.nnz),
            "matrix_sha256": matrix_digest(model),
            "rhs_rows": np.flatnonzero(model.rhs).tolist(),
            "fixed_columns": model.fixed.tolist(),
        },
        "cost": {"denominator": denominator, "numerators": numerators.tolist()},
        "vertex": {str(j): str(v) for j, v in vertex.items()},
        "fractional": {
            str(j): {"value": str(v), "label": model.col_label(j)} for j, v in sorted(report.exact_values.items())
        },
        "basis": {
            "columns": np.flatnonzero(col_status == 1).tolist(),
            "rows": np.flatnonzero(row_status == 1).tolist(),
        },
        "dual": {str(i): str(v) for i, v in enumerate(y) if v != 0},
        "objective": str(check.objective),
        "objective_float": float(check.objective),
        "ilp": {**gap.as_dict(), "note": "ILP solved by HiGHS branch and cut in floating point (not certified)"},
        "ilp_solution_triangles": ilp.triangles.tolist() if ilp.x is not None else None,
    }


@dataclass
class FractionalCheck:
    """Outcome of :func:`verify_fractional_certificate`: ``ok`` and the reasons it failed (if any)."""

    ok: bool
    reasons: list[str]
    objective: Fraction | None = None
    n_fractional: int = 0
    support_rank: int | None = None


def _check_optimality(
    model: Model, cost: Sequence[Fraction], vertex: dict[int, Fraction], y: Sequence[Fraction]
) -> FractionalCheck:
    """Exact primal feasibility of ``vertex`` and equality of ``cost.x`` with the Lagrangian bound of ``y``."""
    reasons = []
    lower, upper = model.lower, model.upper
    x = [Fraction(0)] * model.n_cols
    for j, v in vertex.items():
        x[j] = v
    bad = [j for j in range(model.n_cols) if not lower[j] <= x[j] <= upper[j]]
    if bad:
        reasons.append(f"x[{bad[0]}] = {x[bad[0]]} is outside its bounds ({len(bad)} columns)")
    A = model.matrix.matrix.tocsr()
    for i in range(model.n_rows):
        lo, hi = A.indptr[i], A.indptr[i + 1]
        activity = sum((int(a) * x[j] for j, a in zip(A.indices[lo:hi], A.data[lo:hi], strict=True)), Fraction(0))
        if activity != int(model.rhs[i]):
            reasons.append(f"row {model.row_label(i)}: D x = {activity}, r' = {int(model.rhs[i])}")
            break
    d = reduced_costs(model, cost, y)
    bound = sum((y[i] * int(model.rhs[i]) for i in np.flatnonzero(model.rhs)), Fraction(0))
    bound += sum((min(dj * int(lower[j]), dj * int(upper[j])) for j, dj in enumerate(d) if dj), Fraction(0))
    objective = sum((cost[j] * v for j, v in vertex.items()), Fraction(0))
    if bound != objective:
        reasons.append(f"Lagrangian bound {bound} differs from cost.x = {objective} (difference {objective - bound})")
    n_fractional = sum(1 for v in vertex.values() if 0 < v < 1)
    return FractionalCheck(not reasons, reasons, objective, n_fractional)


def verify_fractional_certificate(certificate: dict | str | Path) -> FractionalCheck:
    """Re-check a fractional-optimum certificate from scratch, exactly.

    Rebuilds D, r' and J from the instance (lattice, matrices, boundary) and
    checks: the matrix digest and the recorded r', J; the cost is the stored
    exact rational vector; the vertex satisfies ``D x = r'``, ``x_J = 1``,
    ``0 <= x <= 1`` exactly and has fractional entries; the fractional support
    columns are linearly independent (exact rank with sympy), so it is a
    vertex; the stored dual ``y`` satisfies the basis equations (basic
    columns have zero reduced cost, basic rows zero dual) and its Lagrangian
    bound equals ``cost.x``, so the vertex is optimal.

    >>> spec = {"shape": [2, 2, 1], "max_edge_sq": 3, "boundary": "rect:1x1+1+1", "conormal": "up",
    ...         "perturbation": {"kind": "relative", "scale": 1.0}, "seed": 0}
    >>> check = verify_fractional_certificate(certify_fractional(spec))
    >>> check.ok, check.n_fractional, check.support_rank, check.objective
    (True, 45, 45, Fraction(9035893, 1000000))
    """
    from sympy import ZZ
    from sympy.polys.matrices import DomainMatrix

    if not isinstance(certificate, dict):
        certificate = json.loads(Path(certificate).read_text())
    reasons: list[str] = []
    spec = certificate["spec"]
    instance = certificate["instance"]
    space = TriangleSpace(tuple(instance["shape"]), int(instance["max_edge_sq"]))
    boundary = hunt_boundary(space, spec["boundary"], spec.get("conormal", "inward"))
    model = build_model(space, boundary, spec.get("energy", "willmore"), "D", bool(instance["drop_flat_folds"]))
    reasons.extend(instance_mismatches(model, instance))
    if reasons:
        return FractionalCheck(False, reasons)
    denominator = int(certificate["cost"]["denominator"])
    numerators = certificate["cost"]["numerators"]
    if len(numerators) != model.n_cols:
        return FractionalCheck(False, [f"cost has {len(numerators)} entries for {model.n_cols} columns"])
    cost = [Fraction(int(n), denominator) for n in numerators]
    vertex = {int(j): Fraction(v) for j, v in certificate["vertex"].items()}
    y = [Fraction(0)] * model.n_rows
    for i, v in certificate["dual"].items():
        y[int(i)] = Fraction(v)
    check = _check_optimality(model, cost, vertex, y)
    reasons.extend(check.reasons)
    if check.objective is not None and str(check.objective) != certificate["objective"]:
        reasons.append(f"objective {check.objective} differs from the recorded {certificate['objective']}")
    support = sorted(j for j, v in vertex.items() if 0 < v < 1)
    if not support:
        reasons.append("the vertex has no fractional entry")
    if sorted(int(j) for j in certificate["fractional"]) != support:
        reasons.append("the listed fractional entries differ from the vertex's")
    A = model.matrix.matrix
    rank = None
    if support:
        sub = A[:, support].tocsc()
        rows = np.unique(sub.indices)
        dense = sub[rows].toarray().astype(np.int64)
        rank = DomainMatrix.from_list(dense.tolist(), ZZ).convert_to(ZZ).rank()
        if rank != len(support):
            reasons.append(f"fractional support columns have rank {rank} < {len(support)}: not a vertex")
    basic_cols = certificate["basis"]["columns"]
    basic_rows = certificate["basis"]["rows"]
    if len(basic_cols) + len(basic_rows) != model.n_rows:
        reasons.append(f"basis has {len(basic_cols)} + {len(basic_rows)} members for {model.n_rows} rows")
    if not set(support) <= set(basic_cols):
        reasons.append("a fractional entry is not basic")
    if any(y[i] != 0 for i in basic_rows):
        reasons.append("a basic row has a nonzero dual")
    d = reduced_costs(model, cost, y)
    nonzero_basic = [j for j in basic_cols if d[j] != 0]
    if nonzero_basic:
        reasons.append(f"basic column {nonzero_basic[0]} has reduced cost {d[nonzero_basic[0]]} != 0")
    return FractionalCheck(not reasons, reasons, check.objective, len(support), rank)


# ================================================================== series
def fig5_case(
    case: dict,
    out: str | Path,
    *,
    time_limit: float | None = None,
    ilp_time_limit: float | None = 300.0,
    progress: bool = False,
) -> dict:
    """Solve one case of the series and write its picture, mesh and statistics into ``out``.

    Returns plain data: sizes, times, objective, the integrality report (how
    many fractional entries, which exact values), mesh statistics, file names,
    the optimality certificate written to ``out/certificates/NAME.json``
    (:mod:`tumcheck.optimality`) and, when fractional, the ILP comparison.  A case with a ``perturbation``
    (and ``seed``) uses the hunt's exact cost (:func:`hunt_model`).
    """
    from tumcheck.surface import SurfaceMesh, mesh_statistics, render_png, write_mesh

    out = Path(out)
    out.mkdir(parents=True, exist_ok=True)
    if "perturbation" in case:
        model, _, _ = hunt_model(case)
        space, boundary = model.space, model.boundary
    else:
        space = space_of(case)
        boundary = hunt_boundary(space, case["boundary"], case.get("conormal", "inward"))
        model = build_model(space, boundary, case.get("energy", "willmore"), progress=progress)
    lp = solve_lp(model, time_limit=time_limit, progress=progress)
    report = lp.integrality
    row: dict[str, Any] = {
        "name": case["name"],
        "shape": list(space.shape),
        "max_edge_sq": space.max_edge_sq,
        "boundary": boundary.name,
        "conormal": case.get("conormal", "inward"),
        "energy": model.energy if "perturbation" not in case else f"{model.energy}, perturbed {case['perturbation']}",
        "n_rows": model.n_rows,
        "n_cols": model.n_cols,
        "n_triangle_columns": model.n_triangle_columns,
        "n_quadrangle_columns": model.n_cols - model.n_triangle_columns,
        "build_seconds": model.timings["build"],
        "solve_seconds": lp.timings.get("solve", 0.0),
        "status": lp.status,
        "message": lp.message,
        "objective": lp.objective,
        "integral": bool(report and report.integral),
        "vertex_proved": bool(report and report.vertex_proved),
        "n_fractional": len(report.exact_values) if report else None,
        "fractional_values": [str(v) for v in report.distinct_values] if report else [],
        "check": report.message if report else None,
    }
    if lp.x is not None:
        mesh = SurfaceMesh.from_result(lp)
        stats = mesh_statistics(mesh)
        row["mesh"] = stats.as_dict()
        row["mesh_summary"] = str(stats)
        verdict = "integral" if row["integral"] else f"{row['n_fractional']} fractional entries (red)"
        title = f"{case['name']}: {boundary.name}, {space}\nobjective {lp.objective:.4f}, {verdict}"
        row["picture"] = render_png(mesh, out / f"{case['name']}.png", title=title).name
        row["obj"] = write_mesh(mesh, out / f"{case['name']}.obj").name
        row["ply"] = write_mesh(mesh, out / f"{case['name']}.ply").name
    if lp.status == "optimal" and lp.dual is not None and report is not None:
        # The LP optimum's certificate (point checked in integers, exact dual bound), re-checked by the report.
        certificate = optimality_certificate(lp, {k: v for k, v in case.items() if k != "name"})
        path = write_optimality_certificate(certificate, out / "certificates" / f"{case['name']}.json")
        row["certificate"] = str(path.relative_to(out))
        row["certified"] = describe(certificate)
    if lp.status == "optimal" and report is not None and not report.integral:
        gap, _ = integrality_gap(model, lp, time_limit=ilp_time_limit, progress=progress)
        row["gap"] = gap.as_dict()
    return row


def _result_text(row: dict) -> str:
    if row["status"] != "optimal":
        return row["status"]
    if row["integral"]:
        return "integral"
    return f"FRACTIONAL: {row['n_fractional']} entries, values {', '.join(row['fractional_values'])}"


def write_series_markdown(rows: list[dict], path: str | Path) -> Path:
    """The series as a Markdown table plus one line of detail per case."""
    lines = [
        "# Fig. 5 series: LP relaxation (9) at increasing richness",
        "",
        "| case | space | boundary | energy | rows x cols | build s | solve s | objective | result | mesh |",
        "|---|---|---|---|---|---|---|---|---|---|",
    ]
    for r in rows:
        objective = "-" if r["objective"] is None else f"{r['objective']:.6g}"
        result = _result_text(r)
        mesh = r.get("mesh", {})
        mesh_text = (
            f"chi={mesh.get('euler_characteristic')}, {mesh.get('components')} comp., "
            f"{mesh.get('self_intersections')} self-int."
            if mesh
            else "-"
        )
        lines.append(
            f"| {r['name']} | {tuple(r['shape'])}, max_edge_sq {r['max_edge_sq']} | {r['boundary']} ({r['conormal']}) "
            f"| {r['energy']} "
            f"| {r['n_rows']} x {r['n_cols']} | {r['build_seconds']:.2f} | {r['solve_seconds']:.2f} | {objective} "
            f"| {result} | {mesh_text} |"
        )
    lines.append("")
    for r in rows:
        lines.append(f"- **{r['name']}**: {r['check']}.")
        if "certified" in r:
            lines.append(f"  Certified ([{r['certificate']}]({r['certificate']})): {r['certified']}.")
        if "picture" in r:
            lines.append(f"  Mesh: {r.get('mesh_summary')}.")
        if "gap" in r:
            g = r["gap"]
            lines.append(f"  Integrality gap: {_gap_text(g)}.")
    # Pictures in blocks of their own (the report shows each as a captioned figure).
    pictures = [r for r in rows if "picture" in r]
    if pictures:
        lines += ["", "### Pictures", ""]
        for r in pictures:
            objective = "infeasible" if r.get("objective") is None else f"objective {r['objective']:.6g}"
            lines += [f"![{r['name']}: {objective}, {_result_text(r)}]({r['picture']})", ""]
    path = Path(path)
    path.write_text("\n".join(lines) + "\n")
    return path


def fig5_series(
    out: str | Path,
    cases: Sequence[dict] | None = None,
    *,
    time_limit: float | None = None,
    ilp_time_limit: float | None = 300.0,
    progress: bool = False,
) -> list[dict]:
    """Run the series (default :data:`FIG5_CASES`) into ``out``: pictures, meshes, ``fig5.json``, ``fig5.md``.

    >>> import tempfile
    >>> with tempfile.TemporaryDirectory() as out:
    ...     rows = fig5_series(out, FIG5_CASES[:1])
    ...     files = sorted(p.name for p in Path(out).iterdir())
    >>> rows[0]["integral"], rows[0]["objective"], rows[0]["certificate"], files[:4]
    (True, 0.0, 'certificates/flat-2x2.json', ['certificates', 'fig5.json', 'fig5.md', 'flat-2x2.obj'])
    """
    out = Path(out)
    out.mkdir(parents=True, exist_ok=True)
    from tqdm import tqdm

    rows = []
    bar = tqdm(cases or FIG5_CASES, desc="fig5 series", unit="case", disable=not progress, leave=False)
    for case in bar:
        bar.set_postfix_str(case["name"])
        rows.append(fig5_case(case, out, time_limit=time_limit, ilp_time_limit=ilp_time_limit, progress=False))
    (out / "fig5.json").write_text(json.dumps(rows, indent=1, default=str))
    write_series_markdown(rows, out / "fig5.md")
    return rows


def write_fractional_certificate(spec: dict, path: str | Path, *, ilp_time_limit: float | None = 600.0) -> Path:
    """Certify the fractional optimum of ``spec`` (:func:`certify_fractional`), re-verify it, write JSON."""
    certificate = certify_fractional(spec, ilp_time_limit=ilp_time_limit)
    check = verify_fractional_certificate(certificate)
    if not check.ok:
        raise ValueError("certificate failed its own re-check: " + "; ".join(check.reasons))
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    write_text(path, json.dumps(certificate, indent=None, separators=(",", ":")) + "\n")
    return path


def _gap_text(gap: dict) -> str:
    """One line for a :class:`GapReport` dict: values to 7 digits, the gap absolute and relative to the ILP."""
    lp, ilp = gap["lp_objective"], gap["ilp_objective"]
    if lp is None or ilp is None:
        return f"LP {lp}, ILP {ilp} ({gap['ilp_status']})"
    relative = gap.get("relative_gap")
    relative_text = "" if relative is None else f", {100 * relative:.2f} % of the ILP value"
    return (
        f"LP {lp:.7g}, ILP {ilp:.7g} ({gap['ilp_status']}), gap {gap['gap']:.4g} absolute{relative_text}; "
        f"LP {gap['lp_time']:.2f} s, ILP {gap['ilp_time']:.2f} s"
    )


def face_hunt_data(records: Iterable[dict]) -> dict:
    """Compact data of a face hunt (sweep records ``{"spec", "result"}`` of :func:`face_task`), and its totals.

    Per instance: the spec, columns, LP status and optimum, solve and face
    seconds, free columns, dimension bound, support, vertices found (integral,
    fractional, denominators), complete or sampled, and ``ilp_equals_lp``: an
    integral vertex of exact objective ``L(y)`` was found, which proves the ILP
    optimum equal to the LP optimum exactly.
    """
    instances = []
    for record in records:
        result = record["result"]
        timing = {**record.get("timing", {}).get("fields", {}), **result}  # a sweep store keeps timings apart
        row = {"spec": record["spec"], "status": result["status"], "n_cols": result.get("n_cols")}
        if result["status"] == "bad_input":
            row["message"] = result["message"]
        face = result.get("face")
        if face:
            row.update(
                objective=face["objective"],
                objective_float=face["objective_float"],
                solve_seconds=round(timing["solve_seconds"], 3),
                face_seconds=round(timing["face_seconds"], 3),
                returned_integral=result["returned_integral"],
                face={k: face[k] for k in face if k not in ("timings",)},
                ilp_equals_lp=bool(
                    face["success"] and face["integral_vertices"] > 0 and result.get("face_of_full_polytope", True)
                ),
                fractional=result.get("fractional", []),
            )
        if result.get("colgen"):
            # the face of a restricted model: a face of the whole LP's optimal face only when certified
            colgen = result["colgen"]
            row.update(
                method="colgen",
                certified=bool(result.get("face_of_full_polytope")),
                restricted_columns=colgen.get("restricted_columns"),
                certify_rounds=colgen.get("certify_rounds"),
                outside_pricing=colgen.get("outside_pricing"),
                colgen_seconds=round(colgen.get("timings", {}).get("colgen", 0.0), 3),
            )
        instances.append(row)
    explored = [r for r in instances if r.get("face")]

    def determined(r: dict) -> bool:
        # a restricted face (column generation) says nothing about the whole LP until it is certified
        return bool(r["face"]["success"] and r.get("certified", True))

    totals = {
        "instances": len(instances),
        "bad_input": sum(r["status"] == "bad_input" for r in instances),
        "lp_optimal": sum(r["status"] == "optimal" for r in instances),
        "faces_explored": len(explored),
        "complete": sum(r["face"]["complete"] and determined(r) for r in explored),
        "sampled": sum(not r["face"]["complete"] and determined(r) for r in explored),
        "not_determined": sum(not determined(r) for r in explored),
        "with_fractional_vertex": sum(r["face"]["fractional_vertices"] > 0 for r in explored),
        "ilp_equals_lp_proved": sum(r["ilp_equals_lp"] for r in explored),
        "largest_n_cols": max((r["n_cols"] for r in explored), default=0),
        "colgen": sum(r.get("method") == "colgen" for r in explored),
        "colgen_certified": sum(bool(r.get("certified")) for r in explored),
        "vertices_checked": sum(r["face"]["vertices"] for r in explored),
    }
    return {"totals": totals, "instances": instances}


def face_hunt_table(data: dict) -> str:
    """Markdown: one row per (space, boundary, conormal) with the energies' faces, from :func:`face_hunt_data`."""
    lines = [
        "| space | boundary (conormal) | energy | columns | free | dim <= | vertices | fractional | how | ILP = LP |",
        "|---|---|---|---|---|---|---|---|---|---|",
    ]
    for r in data["instances"]:
        spec = r["spec"]
        energy = spec.get("energy", "willmore") + (f" {spec['area_weight']:g}" if "area_weight" in spec else "")
        where = f"{tuple(spec['shape'])} k={spec['max_edge_sq']}"
        if not r.get("face"):
            why = "no boundary" if r["status"] == "bad_input" else r["status"]
            lines.append(
                f"| {where} | {spec['boundary']} ({spec['conormal']}) | {energy} | - | - | - | - | - | {why} | - |"
            )
            continue
        f = r["face"]
        how = "complete" if f["complete"] else f"sampled, {f['n_lps']} LPs"
        if not f["success"]:
            how = "not determined"
        elif r.get("method") == "colgen":
            how += ", colgen " + ("certified" if r.get("certified") else "NOT certified: restricted face only")
        lines.append(
            f"| {where} | {spec['boundary']} ({spec['conormal']}) | {energy} | {r['n_cols']} | {f['n_free']} "
            f"| {f['dimension_bound']} | {f['vertices']} | {f['fractional_vertices']} | {how} "
            f"| {'yes (exact)' if r['ilp_equals_lp'] else '-'} |"
        )
    return "\n".join(lines) + "\n"


def _series_faces(cases: Sequence[dict], rows: list[dict], out: Path, max_columns: int, progress: bool) -> list[dict]:
    """The optimal face of each unperturbed series case (:func:`face_task`), appended to ``fig5.md``."""
    results = []
    for case, row in zip(cases, rows, strict=True):
        if "perturbation" in case:
            continue
        if row["n_cols"] > max_columns:
            results.append({"name": case["name"], "explored": False, "n_cols": row["n_cols"]})
            continue
        if progress:
            print(f"fig5: optimal face of {case['name']} ...", flush=True)
        _, lp, face, task = _explore_spec({k: v for k, v in case.items() if k != "name"})
        task["pictures"] = draw_face_pair(lp, face, out, case["name"]) if face is not None and face.success else []
        results.append({"name": case["name"], "explored": "face" in task, **task})
    lines = [
        "",
        "## Optimal faces (unperturbed energy)",
        "",
        "Exact duals from the optimal basis, the face's free columns, and its vertices "
        "(`tumcheck.faces.explore_face`; every vertex checked exactly).",
        "",
        "| case | columns | LP optimum | free columns | dim <= | vertices | fractional | denominators | how |",
        "|---|---|---|---|---|---|---|---|---|",
    ]
    for r in results:
        if not r["explored"]:
            lines.append(
                f"| {r['name']} | {r['n_cols']} | - | - | - | - | - | - | not explored (> {max_columns} columns) |"
            )
            continue
        f = r["face"]
        how = "complete enumeration" if f["complete"] else f"sampled ({f['n_lps']} LPs)"
        if not f["success"]:
            how = f["message"]
        lines.append(
            f"| {r['name']} | {r['n_cols']} | {f['objective_float']} | {f['n_free']} | {f['dimension_bound']} "
            f"| {f['vertices']} | {f['fractional_vertices']} | {f['denominators'] or '-'} | {how} |"
        )
    pictured = [r for r in results if r.get("pictures")]
    if pictured:
        r = next((r for r in pictured if r["face"]["fractional_vertices"]), pictured[0])
        fractional = r["face"]["fractional_vertices"]
        lines += [
            "",
            f"Two optimal vertices of the face of **{r['name']}**, same exact objective {r['face']['objective']}: "
            + (
                "a fractional one beside an integral one."
                if fractional
                else "no fractional vertex was found on "
                "any face explored, so these are two distinct integral optima (a tie between surfaces)."
            ),
            "",
        ]
        for k, picture in enumerate(r["pictures"]):
            kind = "fractional" if fractional and k == 0 else "integral"
            caption = f"{r['name']}: {kind} optimal vertex, objective {r['face']['objective_float']:.12g}"
            lines += [f"![{caption}]({picture})", ""]  # a paragraph each: a captioned figure in the report
    with open(out / "fig5.md", "a") as md:
        md.write("\n".join(lines) + "\n")
    (out / "faces.json").write_text(json.dumps(results, indent=1, default=str))
    return results


def reproduce_fig5(
    out: str | Path,
    *,
    cases: Sequence[str] | None = None,
    hunt: str | None = None,
    seeds: int = 4,
    certify: int = 0,
    time_limit: float | None = None,
    progress: bool = True,
    faces: bool = True,
    face_max_columns: int = 200_000,
) -> dict:
    """``tumcheck reproduce fig5``: the series, optionally a hunt, optionally certificates of what it found.

    ``cases`` selects cases of :data:`FIG5_CASES` by name; ``hunt`` is a
    :func:`hunt_specs` level (``None``: no hunt); ``certify`` certificates are
    written to ``out/proofs/`` for the smallest fractional optima found.
    With ``faces`` the optimal face of each unperturbed case of up to
    ``face_max_columns`` columns is explored (:func:`face_task`) and tabled
    in ``fig5.md`` under "Optimal faces"; larger cases are listed as not explored.
    """
    out = Path(out)
    chosen = list(FIG5_CASES)
    if cases:
        names = {c["name"]: c for c in FIG5_CASES}
        unknown = [n for n in cases if n not in names]
        if unknown:
            raise InputError(f"unknown fig5 case {unknown[0]!r}: expected one of {', '.join(names)}")
        chosen = [names[n] for n in cases]
    rows = fig5_series(out, chosen, time_limit=time_limit, progress=progress)
    summary: dict[str, Any] = {"series": rows, "markdown": str(out / "fig5.md")}
    if faces:
        summary["faces"] = _series_faces(chosen, rows, out, face_max_columns, progress)
    if hunt:
        found = run_hunt(hunt_specs(hunt, seeds=range(seeds)), out / "hunt", progress=progress)
        summary["hunt"] = {
            "level": hunt,
            "text": str(found),
            "lps_solved": found.lps_solved,
            "fractional": [f["spec"] for f in found.fractional],
            "largest_space": found.largest_space,
            "largest_n_cols": found.largest_n_cols,
        }
        certificates = []
        smallest = sorted(found.fractional, key=lambda f: (f["result"]["n_cols"], f["result"]["n_fractional"]))
        for k, item in enumerate(smallest[:certify]):
            path = write_fractional_certificate(item["spec"], out / "proofs" / f"fractional-{k}.json")
            certificates.append(str(path))
        summary["certificates"] = certificates
        with open(out / "fig5.md", "a") as md:
            md.write(f"\n## Hunt ({hunt})\n\n{found}\n\n")
            for f in found.fractional:
                s, r = f["spec"], f["result"]
                md.write(
                    f"- shape {tuple(s['shape'])}, max_edge_sq {s['max_edge_sq']}, {s['boundary']} ({s['conormal']}), "
                    f"perturbation {s['perturbation']}, seed {s['seed']}: {r['n_fractional']} fractional entries, "
                    f"values {', '.join(r['fractional_values'][:8])}\n"
                )
            for path in certificates:
                link = Path(path).resolve().relative_to(out.resolve()).as_posix()
                md.write(f"- certificate: [{link}]({link}) (check it with `tumcheck verify {path}`)\n")
    return summary

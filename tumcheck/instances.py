"""Instances from plain specs: the dict that names a triangle space, a boundary, an energy, and the model.

A *spec* is plain data (JSON-ready), so that a sweep can map it and a
certificate can carry it: ``shape`` and ``max_edge_sq`` (the
:class:`~tumcheck.lattice.TriangleSpace`), ``boundary`` (anything
:func:`tumcheck.boundary.parse_boundary` reads) and ``conormal``, optionally
``energy`` (``"willmore"``, ``"area"``, ``"willmore+area"``) with
``area_weight``, ``drop_flat_folds``, a hunt's seeded ``perturbation``
(:func:`hunt_cost`) with ``seed`` and ``denominator``, and for column
generation ``"method": "colgen"`` (or the streamed orbit LP's ``"orbits"``,
:data:`RESTRICTED_METHODS`) with the ``quadrangle_ids`` of its restricted
model.  The Fig. 5 hunts (:mod:`tumcheck.fig5`) and the certificates
(:mod:`tumcheck.ties`, :mod:`tumcheck.optimality`) rebuild their models here;
:func:`matrix_digest` pins the matrix a spec gave.

>>> model, cost = face_model({"shape": [1, 1, 1], "max_edge_sq": 2, "boundary": "rect:1x1", "conormal": "up"})
>>> model.n_cols, len(cost), len(matrix_digest(model))
(448, 448, 64)
"""

from __future__ import annotations

import hashlib
from fractions import Fraction

import numpy as np

from tumcheck.errors import InputError
from tumcheck.lattice import TriangleSpace
from tumcheck.solve import Model, build_model

__all__ = [
    "DEFAULT_DENOMINATOR",
    "RESTRICTED_METHODS",
    "hunt_boundary",
    "hunt_cost",
    "space_of",
    "hunt_model",
    "energy_instance",
    "colgen_restricted_model",
    "face_model",
    "matrix_digest",
    "cost_digest",
    "instance_mismatches",
]

DEFAULT_DENOMINATOR = 10**6


#: Methods whose answers live on a restricted model (every triangle, ``spec["quadrangle_ids"]``): their
#: certificates price every other quadrangle of the dictionary exactly.
RESTRICTED_METHODS = ("colgen", "orbits")


def hunt_boundary(space: TriangleSpace, boundary: str, conormal: str):
    """A boundary from a spec: anything :func:`tumcheck.boundary.parse_boundary` reads (``saddle:W[@Z]`` too).

    >>> b = hunt_boundary(TriangleSpace((2, 2, 1), 2), "saddle:2", "centroid")
    >>> b.n_segments, b.conormal
    (8, 'given')
    """
    from tumcheck.boundary import parse_boundary

    return parse_boundary(space, boundary, conormal)


def hunt_cost(model: Model, perturbation: dict | None, seed: int, denominator: int = DEFAULT_DENOMINATOR) -> np.ndarray:
    """Integer numerators ``N`` of the hunt's exact cost ``N / denominator`` (seeded, reproducible).

    ``perturbation`` ``{"kind": ..., "scale": s}`` with ``w`` the model's
    energy, ``m`` the mean of its positive entries and ``u ~ U[0, 1)`` drawn
    from ``numpy.random.default_rng(seed)``, one per column:

    * ``"none"``: ``w``;
    * ``"additive"``: ``w + s * m * u`` (all columns, ties broken; stays >= 0);
    * ``"relative"``: ``w * (1 + s * (2u - 1))`` (zero weights stay 0);
    * ``"random"``: ``s * m * u``, ignoring ``w`` -- a control that probes the
      polytope itself.

    >>> from tumcheck.lattice import TriangleSpace
    >>> from tumcheck.boundary import rectangle
    >>> space = TriangleSpace((1, 1, 1), 2)
    >>> model = build_model(space, rectangle(space, 1, 1, conormal="up"))
    >>> hunt_cost(model, {"kind": "additive", "scale": 0.1}, seed=1)[:3].tolist()
    [131566, 244321, 37057]
    """
    w = np.asarray(model.cost, dtype=np.float64)
    kind = (perturbation or {}).get("kind", "none")
    scale = float((perturbation or {}).get("scale", 0.0))
    if scale < 0 or not np.isfinite(scale):
        raise InputError(f"perturbation scale {scale!r} must be a finite non-negative number")
    rng = np.random.default_rng(seed)
    u = rng.random(model.n_cols)
    positive = w[w > 0]
    mean = float(positive.mean()) if positive.size else 1.0
    if kind == "none":
        cost = w
    elif kind == "additive":
        cost = w + scale * mean * u
    elif kind == "relative":
        cost = w * (1.0 + scale * (2.0 * u - 1.0))
    elif kind == "random":
        cost = scale * mean * u
    else:
        raise InputError(f"unknown perturbation kind {kind!r}: expected none, additive, relative, random")
    return np.round(cost * denominator).astype(np.int64)


def space_of(spec: dict) -> TriangleSpace:
    try:
        return TriangleSpace(tuple(spec["shape"]), int(spec["max_edge_sq"]))
    except KeyError as exc:
        raise InputError(f"hunt spec lacks {exc.args[0]!r}") from None


def hunt_model(spec: dict) -> tuple[Model, np.ndarray, int]:
    """The model of a hunt spec with its exact cost: ``(model with float cost, numerators, denominator)``."""
    space = space_of(spec)
    boundary = hunt_boundary(space, spec["boundary"], spec.get("conormal", "inward"))
    model = build_model(space, boundary, spec.get("energy", "willmore"), "D", bool(spec.get("drop_flat_folds", False)))
    denominator = int(spec.get("denominator", DEFAULT_DENOMINATOR))
    numerators = hunt_cost(model, spec.get("perturbation"), int(spec.get("seed", 0)), denominator)
    return model.with_cost(numerators / denominator), numerators, denominator


def energy_instance(spec: dict):
    """``(space, boundary, energy, area_weight, drop_flat_folds)`` of an unperturbed face-hunt spec."""
    space = space_of(spec)
    boundary = hunt_boundary(space, spec["boundary"], spec.get("conormal", "inward"))
    weight = spec.get("area_weight")
    weight = None if weight is None else float(weight)
    return space, boundary, spec.get("energy", "willmore"), weight, bool(spec.get("drop_flat_folds", False))


def colgen_restricted_model(spec: dict):
    """``(model, fans, costs, ids)``: the restricted model of a column generation spec (every triangle and the
    quadrangles ``spec["quadrangle_ids"]``, :func:`tumcheck.colgen.certificates.restricted_model`)."""
    from tumcheck.colgen.certificates import restricted_model
    from tumcheck.colgen.costs import QuadrangleCosts
    from tumcheck.colgen.fans import EdgeFans

    space, boundary, energy, weight, drop_flat_folds = energy_instance(spec)
    fans = EdgeFans(space, drop_flat_folds)
    costs = QuadrangleCosts(fans, energy, area_weight=weight)
    ids = np.unique(np.asarray(spec["quadrangle_ids"], dtype=np.int64))
    if ids.size and (ids[0] < 0 or ids[-1] >= fans.n_quadrangles):
        raise InputError(f"quadrangle id outside 0..{fans.n_quadrangles - 1} in the spec")
    return restricted_model(fans, costs, boundary, ids, boundary.name), fans, costs, ids


def face_model(spec: dict) -> tuple[Model, list[Fraction]]:
    """The model of a face-hunt spec and its exact cost vector.

    A column generation spec (``"method": "colgen"`` with ``quadrangle_ids``)
    gives its restricted model (:func:`colgen_restricted_model`).
    Unperturbed specs (no ``perturbation`` or kind ``"none"``) take the
    energy (``energy``, ``area_weight``) as built, with the costs as the exact
    rationals of their float64 values; perturbed ones take the hunt's
    rational costs ``N / denominator`` (:func:`hunt_model`).
    """
    kind = (spec.get("perturbation") or {}).get("kind", "none")
    if spec.get("method") in RESTRICTED_METHODS and "quadrangle_ids" in spec:
        model = colgen_restricted_model(spec)[0]
        return model, [Fraction(float(c)) for c in model.cost]
    if kind != "none":
        model, numerators, denominator = hunt_model(spec)
        return model, [Fraction(int(n), denominator) for n in numerators]
    space, boundary, energy, weight, drop_flat_folds = energy_instance(spec)
    model = build_model(space, boundary, energy, "D", drop_flat_folds, area_weight=weight)
    return model, [Fraction(float(c)) for c in model.cost]


def matrix_digest(model: Model) -> str:
    """SHA-256 of D's CSC arrays (int64 indptr and indices, int8 data): pins the generator's output."""
    A = model.matrix.matrix
    h = hashlib.sha256()
    for array, dtype in ((A.indptr, np.int64), (A.indices, np.int64), (A.data, np.int8)):
        h.update(np.ascontiguousarray(array, dtype=dtype).tobytes())
    return h.hexdigest()


def cost_digest(cost: np.ndarray) -> str:
    """SHA-256 of a cost vector's float64 values (little-endian): pins the exact rationals a certificate uses."""
    return hashlib.sha256(np.ascontiguousarray(cost, dtype="<f8").tobytes()).hexdigest()


def instance_mismatches(model: Model, record: dict, cost_sha256: str | None = None) -> list[str]:
    """How a rebuilt ``model`` differs from a certificate's record of its instance: the digest of its matrix
    (``matrix_sha256``), the rows with ``r' != 0`` (``rhs_rows``), the fixed columns J (``fixed_columns``) and,
    when given, the costs' digest; ``[]`` when it is the same.

    >>> spec = {"shape": [1, 1, 1], "max_edge_sq": 2, "boundary": "rect:1x1", "conormal": "up"}
    >>> model, _ = face_model(spec)
    >>> record = {"matrix_sha256": matrix_digest(model), "rhs_rows": [], "fixed_columns": model.fixed.tolist()}
    >>> instance_mismatches(model, record)
    ["the rebuilt r' differs from the certified one"]
    """
    reasons = []
    if matrix_digest(model) != record["matrix_sha256"]:
        reasons.append("the rebuilt D differs from the certified one (matrix_sha256)")
    if np.flatnonzero(model.rhs).tolist() != record["rhs_rows"]:
        reasons.append("the rebuilt r' differs from the certified one")
    if model.fixed.tolist() != record["fixed_columns"]:
        reasons.append("the rebuilt conormal triangles J differ from the certified ones")
    if cost_sha256 is not None and cost_digest(model.cost) != cost_sha256:
        reasons.append("the rebuilt float64 costs differ from the certified ones (cost sha256)")
    return reasons

"""The optimal face through column generation: a restricted face, certified against the whole dictionary.

Column generation (:func:`tumcheck.colgen.solve_colgen`) ends on a restricted
model ``R`` of (9): every triangle and the generated quadrangles.  If the
restricted optimum ``z_R`` equals the optimum of the whole dictionary, the
restricted optimal face

    F_R = {x in P_R : c.x = z_R} = F ∩ {x_q = 0 for every q outside R}

is a face of the full optimal face ``F`` (an intersection of faces of the full
polytope), so its vertices are optimal vertices of the full LP.
:func:`explore_colgen_face` proves ``z_R`` optimal for the whole dictionary
exactly: :func:`tumcheck.faces.explore_face` gives an exact dual ``y`` with
``c.x* = L_R(y)`` in rationals, and
:func:`~tumcheck.colgen.certificates.exact_outside_pricing` checks, in
rationals, that no quadrangle outside ``R`` has a negative reduced cost for
that ``y`` (then ``L(y)`` over the whole dictionary equals ``L_R(y)``).  An
optimal LP is degenerate, and the dual of the restricted model's basis need
not price the rest of the dictionary: the negative columns are then added to
``R`` and the restricted LP re-solved, until the exact pricing finds none (the
optimum does not change; only the dual does).

>>> from tumcheck.boundary import parse_boundary
>>> from tumcheck.lattice import TriangleSpace
>>> space = TriangleSpace((3, 3, 1), max_edge_sq=3)
>>> found = explore_colgen_face(space, parse_boundary(space, "rect:1x1+1+1@0", "up"))
>>> found.certified, found.face.objective, len(found.face.vertices), found.pricing.negative
(True, Fraction(12, 1), 2, 0)
"""

from __future__ import annotations

import time
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from tumcheck.colgen.certificates import OutsidePricing, exact_outside_pricing, restricted_model
from tumcheck.colgen.costs import QuadrangleCosts
from tumcheck.colgen.fans import EdgeFans
from tumcheck.colgen.lp import solve_colgen
from tumcheck.colgen.region import DEFAULT_FLAT_DEPTH, DEFAULT_PARTNERS_PER_LEAK
from tumcheck.errors import InputError
from tumcheck.faces import FaceResult, explore_face
from tumcheck.lattice import TriangleSpace
from tumcheck.solve import BASIS_LOWER, SolveResult, solve_lp

__all__ = ["ColgenFace", "explore_colgen_face", "MAX_CERTIFY_ROUNDS"]

#: Rounds of "add the negative columns, re-solve, re-explore" before giving up on the certificate.
MAX_CERTIFY_ROUNDS = 60


@dataclass
class ColgenFace:
    """The restricted face and its certificate (see the module docstring).

    ``certified``: the restricted optimum is proved optimal for the whole
    dictionary (``face`` is then a face of the full optimal face); ``face`` the
    :class:`~tumcheck.faces.FaceResult` of the last restricted model;
    ``pricing`` its exact outside pricing; ``lp`` the last restricted LP;
    ``rounds`` of certification (1 when the first dual prices everything);
    ``added`` quadrangles added by them; ``colgen``: the column generation
    result; ``dictionary_columns``; ``quadrangle_ids`` the canonical ids of the
    certified restricted model's quadrangles.
    """

    certified: bool
    message: str
    face: FaceResult | None
    pricing: OutsidePricing | None
    lp: SolveResult | None
    colgen: SolveResult
    dictionary_columns: int
    rounds: int = 0
    added: int = 0
    timings: dict[str, float] = field(default_factory=dict)
    quadrangle_ids: np.ndarray = field(default_factory=lambda: np.zeros(0, dtype=np.int64))

    def as_dict(self) -> dict[str, Any]:
        return {
            "certified": self.certified,
            "message": self.message,
            "dictionary_columns": self.dictionary_columns,
            "restricted_columns": None if self.lp is None else int(self.lp.model.n_cols),
            "certify_rounds": self.rounds,
            "added_quadrangles": self.added,
            "colgen_rounds": self.colgen.details.get("rounds") if hasattr(self.colgen, "details") else None,
            "outside_pricing": None if self.pricing is None else self.pricing.as_dict(),
            "timings": dict(self.timings),
        }


def explore_colgen_face(
    space: TriangleSpace,
    boundary,
    energy: str = "willmore",
    *,
    area_weight: float | None = None,
    drop_flat_folds: bool = False,
    directions: int = 20,
    seed: int = 0,
    time_limit: float | None = None,
    face_time_limit: float | None = 60.0,
    progress: bool = False,
    max_rounds: int = MAX_CERTIFY_ROUNDS,
    colgen_result: SolveResult | None = None,
    flat_depth: int = DEFAULT_FLAT_DEPTH,
    partners_per_leak: int = DEFAULT_PARTNERS_PER_LEAK,
) -> ColgenFace:
    """Column generation, then the restricted optimal face, certified against the whole dictionary exactly.

    ``directions``, ``seed``, ``face_time_limit`` go to
    :func:`tumcheck.faces.explore_face`; ``time_limit`` bounds the column
    generation.  The costs are the exact rationals of their float64 values.
    ``colgen_result``: an optimal :func:`~tumcheck.colgen.solve_colgen` answer
    for the same arguments, used instead of solving again; ``flat_depth`` and
    ``partners_per_leak`` steer its growth (they change the path, not the answer).
    """
    timings: dict[str, float] = {}
    t0 = time.perf_counter()
    fans = EdgeFans(space, drop_flat_folds)
    costs = QuadrangleCosts(fans, energy, area_weight=area_weight)
    colgen = colgen_result
    if colgen is None:
        colgen = solve_colgen(
            space,
            boundary,
            energy,
            area_weight=area_weight,
            fans=fans,
            time_limit=time_limit,
            progress=progress,
            flat_depth=flat_depth,
            partners_per_leak=partners_per_leak,
        )
    timings["colgen"] = time.perf_counter() - t0
    dictionary_columns = int(space.n_oriented + fans.n_quadrangles)
    if colgen.status != "optimal":
        return ColgenFace(False, colgen.message, None, None, None, colgen, dictionary_columns, timings=timings)
    if costs.lower_bound < 0:
        raise InputError("explore_colgen_face takes non-negative costs (the energies)")
    ids = np.asarray(colgen.details["quadrangle_ids"], dtype=np.int64)
    model, added = colgen.model, 0
    dual = pricing = lp = None
    # Certify first (exact dual and exact pricing only), then explore the face of the certified model once.
    warm = None
    bar = None
    if progress:
        from tqdm import tqdm

        bar = tqdm(desc="certifying the restricted face (exact dual, exact pricing)", unit="round", leave=False)
    try:
        for rounds in range(1, max_rounds + 1):
            if bar is not None:
                bar.set_postfix_str(f"{added} quadrangles added", refresh=False)
                bar.update(1)
            t0 = time.perf_counter()
            lp = solve_lp(model, keep_basis=True, start_basis=warm)
            timings["restricted_lp"] = timings.get("restricted_lp", 0.0) + time.perf_counter() - t0
            if lp.status != "optimal":
                message = f"restricted LP: {lp.message}"
                return ColgenFace(False, message, None, None, lp, colgen, dictionary_columns, rounds, added, timings)
            t0 = time.perf_counter()
            dual = explore_face(lp, dual_only=True)
            timings["exact_dual"] = timings.get("exact_dual", 0.0) + time.perf_counter() - t0
            if dual.objective is None:
                message = f"restricted face: {dual.message}"
                return ColgenFace(False, message, dual, None, lp, colgen, dictionary_columns, rounds, added, timings)
            t0 = time.perf_counter()
            # the edges where d_q = c_q >= 0 cannot hold a negative column: counted only once, at the end
            pricing = exact_outside_pricing(fans, costs, dual.dual, ids, settled_edges=False)
            if pricing.proves_optimal:
                pricing = exact_outside_pricing(fans, costs, dual.dual, ids)
            timings["exact_pricing"] = timings.get("exact_pricing", 0.0) + time.perf_counter() - t0
            if pricing.proves_optimal:
                break
            grown = np.union1d(ids, pricing.negative_ids)
            added += int(pricing.negative_ids.size)
            # Warm start: the old basis, the new columns nonbasic at 0 (it stays primal feasible).
            col_status = np.full(space.n_oriented + grown.size, BASIS_LOWER, dtype=np.int8)
            col_status[: space.n_oriented] = lp.basis[0][: space.n_oriented]
            col_status[space.n_oriented + np.searchsorted(grown, ids)] = lp.basis[0][space.n_oriented :]
            warm = (col_status, lp.basis[1])
            ids = grown
            model = restricted_model(fans, costs, boundary, ids, boundary.name)
        else:
            message = f"not certified after {max_rounds} rounds: {pricing.summary() if pricing else ''}"
            return ColgenFace(False, message, dual, pricing, lp, colgen, dictionary_columns, max_rounds, added, timings)
    finally:
        if bar is not None:
            bar.close()
    t0 = time.perf_counter()
    face = explore_face(lp, directions=directions, seed=seed, time_limit=face_time_limit, progress=progress)
    timings["face"] = time.perf_counter() - t0
    if face.objective != dual.objective:
        message = f"restricted face: {face.message}"
        return ColgenFace(False, message, face, pricing, lp, colgen, dictionary_columns, rounds, added, timings)
    message = (
        f"restricted face certified: {pricing.summary()}; its {len(face.vertices)} vertices found are "
        "optimal vertices of the whole dictionary's LP"
    )
    return ColgenFace(True, message, face, pricing, lp, colgen, dictionary_columns, rounds, added, timings, ids)

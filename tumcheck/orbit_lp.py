"""The orbit LP of (9) built from the lattice, one representative quadrangle per orbit, never the full model.

:mod:`tumcheck.symmetry` solves the LP relaxation (9) on the orbits of the
box's lattice symmetries, but builds and keeps the full model first, so its
memory grows with the whole dictionary.  Here the same orbit LP (Bödi, Herr
and Joswig, *Math. Program.* 137, 2013, Sec. 2; the notation of
:mod:`tumcheck.symmetry`) is built as column generation builds its pricing,
edge block by edge block from the :class:`~tumcheck.lattice.TriangleSpace`
(:class:`~tumcheck.colgen.fans.EdgeFans`, :class:`~tumcheck.colgen.costs.QuadrangleCosts`):

* **the group** -- each lattice map of the box that keeps the vertical (a
  reflection composed with the reversal of orientations) is kept when it maps
  every triangle into the dictionary and keeps the right-hand side, the fixed
  triangles and the triangle costs bit for bit; the quadrangle costs are
  compared bit for bit under every kept generator while streaming (a map that
  fails is dropped and the stream starts again);
* **the orbits** -- a quadrangle ``q`` (flags ``a``, ``b`` on one edge) maps to
  the quadrangle on the image flags ``(g a, g b)``; ``q`` represents its orbit
  when its canonical id is the least of its images, and the orbit has
  ``|G| / |stab q|`` members (the images equal to ``q``);
* **the coefficients** -- with ``O`` the orbit of a representative column
  ``j`` and ``R`` a row orbit, ``a_RO = sum_(j' in O) A[i_R, j'] = (|O| / |R|)
  sum_(i in R) A[i, j]`` (count the entries of ``A`` on ``R x O`` both ways),
  so each representative alone gives its column; ``c_O = |O| c_j``.

The orbit LP's dual ``y_R`` spread as ``y_i = y_R / |R|`` is then priced over
the whole dictionary (:func:`tumcheck.colgen.pricing.price_dictionary`): the
columns of reduced cost at most :data:`~tumcheck.symmetry.FACE_TOLERANCE` hold
the optimal face.  The LP on every triangle and the face's quadrangles (the
other triangles at 0) is a face of ``P`` whose vertices are vertices of
``P``: its optimal vertex is checked exactly (:func:`tumcheck.solve.check_integrality`)
on that restricted model (:func:`tumcheck.colgen.certificates.restricted_model`),
and the symmetric dual proves it optimal for all of (9) as a column
generation answer is proven: the certificate prices every quadrangle outside
the restricted model exactly (:mod:`tumcheck.optimality`).  Nothing of the
reduction is trusted; a map that were no symmetry would only leave a gap that
the certificate reports.

Memory grows with the orbits, not the dictionary
(:func:`estimate_orbit_memory`); time with the dictionary, streamed once for
the orbits and once for the face.

**Sifting** (``sifting=F``; Bixby, Gregory, Lustig, Marsten and Shanno,
*Oper. Res.* 40, 1992: sifting, for LPs with far more columns than rows)
holds back all but the cheapest fraction ``F`` of the orbit columns (those on
a flag of a fixed triangle always stay in).  Most quadrangles bend sharply
and cost more than an optimal dual lets them pay (at ``circle:3`` with
``max_edge_sq`` 9, 46 % cost more than 2 and 12 of those price negative under
the orbit LP's optimal dual), so the LP on the cheap ones reaches the same
optimum once every held-back orbit prices out: each round prices the whole
dictionary with the symmetric dual (the same streamed pricing) and lets in
the orbits below ``-SIFT_TOLERANCE``; an infeasible start takes twice the
columns.  Only the held-back representatives (ids, flags, costs) are kept.
The proof does not depend on any of this: the face and the certificate
come from the final dual as above.

>>> from tumcheck.boundary import parse_boundary
>>> from tumcheck.lattice import TriangleSpace
>>> space = TriangleSpace((4, 4, 2), 5)
>>> result = solve_orbit_lp(space, parse_boundary(space, "circle:2", "up"))
>>> result.status, round(result.objective, 9), result.integrality.integral
('optimal', 38.0, True)
>>> result.details["symmetries"], result.details["column_orbits"]
(['rotate 90', 'rotate 180', 'rotate 270'], 75583)
"""

from __future__ import annotations

import time
from dataclasses import dataclass, field, replace

import numpy as np
import scipy.sparse as sp

from tumcheck.colgen.certificates import restricted_model
from tumcheck.colgen.costs import QuadrangleCosts
from tumcheck.colgen.fans import DEFAULT_BLOCK_PAIRS, EdgeFans
from tumcheck.colgen.orbits import image_pairs, instance_group
from tumcheck.colgen.pricing import price_dictionary
from tumcheck.errors import InputError
from tumcheck.lattice import TriangleSpace
from tumcheck.lattice_maps import largest_group_order, lattice_maps, permutation_orbits
from tumcheck.solve import (
    DEFAULT_TOLERANCE,
    GapReport,
    MemoryEstimate,
    SolveResult,
    check_integrality,
    check_memory,
    estimate_memory,
    resolve_with_columns,
    solve_arrays,
)
from tumcheck.symmetry import FACE_TOLERANCE

__all__ = ["DEFAULT_SIFTING", "OrbitLPResult", "check_sifting", "estimate_orbit_memory", "solve_orbit_lp"]

# Per orbit column: the representatives' arrays, the orbit matrix and HiGHS on the orbit LP; per flag of the
# whole space: the fans, the flag orbits and the spread dual; per orbit row, HiGHS's 2,500 B of symmetry.py.
# Measured peaks (GB of 1e9 bytes, order 4): 1.85 at circle:3 with max_edge_sq 9 (2.47 M orbit columns),
# 5.05 at circle:4 with 9 (7.20 M); 620 B per orbit column puts the estimate 11 % above both.  The face LP
# (every triangle, the face's quadrangles) is assumed no larger than the orbit LP.
_ORBIT_BASE = 150e6
_ORBIT_PER_COLUMN = 620.0
_ORBIT_PER_FLAG = 300.0
_ORBIT_PER_ROW = 2500.0
# A representative held back by sifting: its id, flags, cost and orbit size (34 B) and their share of the stream.
_ORBIT_PER_WAITING_COLUMN = 40.0
# An orbit column held back by sifting enters the LP when it prices below -SIFT_TOLERANCE.
SIFT_TOLERANCE = 1e-9
# The fraction ``--sift`` starts from: 0.3 left the coarse hemispheres (max_edge_sq 5) without their optimum.
DEFAULT_SIFTING = 0.5


def check_sifting(sifting: float | None) -> None:
    """``InputError`` (one line) unless ``sifting`` is ``None`` or a fraction in ``(0, 1]``."""
    if sifting is not None and not 0.0 < sifting <= 1.0:
        raise InputError(f"sifting {sifting!r}: the fraction of orbit columns to start from must be in (0, 1]")


def estimate_orbit_memory(
    space: TriangleSpace, order: int | None = None, sifting: float | None = None
) -> MemoryEstimate:
    """Expected peak memory of :func:`solve_orbit_lp` in ``space``, for a group of ``order`` maps.

    ``order`` defaults to the largest the box allows
    (:func:`tumcheck.lattice_maps.largest_group_order`): the least memory the
    method can be expected to need.  With ``sifting`` (the fraction of orbit
    columns the LP starts from) the others cost only their stored
    representatives.  Nothing is built: the counts are
    :func:`tumcheck.solve.estimate_memory`'s.

    >>> print(estimate_orbit_memory(TriangleSpace((8, 8, 4), 13)))
    2919288 rows x 108759828 columns, nnz 218492752: about 10.37 GB
    >>> print(estimate_orbit_memory(TriangleSpace((8, 8, 4), 13), sifting=0.3))
    2919288 rows x 108759828 columns, nnz 218492752: about 4.85 GB
    """
    order = largest_group_order(space) if order is None else max(int(order), 1)
    fraction = 1.0 if sifting is None else float(sifting)
    full = estimate_memory(space)
    per_column = _ORBIT_PER_COLUMN * fraction + _ORBIT_PER_WAITING_COLUMN * (1.0 - fraction)
    size = (
        _ORBIT_BASE
        + per_column * full.n_cols / order
        + _ORBIT_PER_FLAG * full.n_rows
        + _ORBIT_PER_ROW * full.n_rows / order
    )
    return MemoryEstimate(full.n_rows, full.n_cols, full.nnz, int(size))


@dataclass
class OrbitLPResult(SolveResult):
    """A :class:`~tumcheck.solve.SolveResult` on the face's restricted model, the reduction's numbers in ``details``."""

    details: dict = field(default_factory=dict)


@dataclass
class _Representatives:
    ids: np.ndarray
    sizes: np.ndarray
    plus_flag: np.ndarray
    minus_flag: np.ndarray
    cost: np.ndarray

    def subset(self, mask: np.ndarray) -> _Representatives:
        return _Representatives(
            self.ids[mask], self.sizes[mask], self.plus_flag[mask], self.minus_flag[mask], self.cost[mask]
        )


def _held_back(reps: _Representatives, sifting: float, fixed: np.ndarray, n_oriented: int) -> np.ndarray:
    """The representatives sifting holds back: all but the cheapest ``sifting`` fraction (ties at the cut kept)
    and those on a flag of a fixed triangle (the conormal junctions, which every surface uses)."""
    n = reps.cost.size
    if sifting >= 1.0 or n == 0:
        return np.zeros(n, dtype=bool)
    k = min(max(int(np.ceil(sifting * n)) - 1, 0), n - 1)
    cut = np.partition(reps.cost, k)[k]
    at_fixed = np.zeros(n_oriented, dtype=bool)
    at_fixed[fixed] = True
    return (reps.cost > cut) & ~at_fixed[reps.plus_flag // 3] & ~at_fixed[reps.minus_flag // 3]


def _quadrangle_entries(reps: _Representatives, row_orbit: np.ndarray, row_sizes: np.ndarray, first_column: int):
    """The orbit LP's entries of the quadrangle orbit columns of ``reps``, numbered from ``first_column``: ``-|O| /
    |R|`` on the row orbits of the representative's two flags (module docstring; duplicates are added later)."""
    rows = row_orbit[np.stack([reps.plus_flag, reps.minus_flag], axis=1).ravel()]
    # |O| / |R| are quotients of divisors of the group's order: powers of two here, exact in float64.
    values = -np.repeat(reps.sizes.astype(np.float64), 2) / row_sizes[rows]
    return rows, first_column + np.repeat(np.arange(reps.ids.size), 2), values


def _representatives(fans, costs, elements, block_pairs, bar) -> _Representatives | tuple[str, str]:
    """One quadrangle per orbit, streamed; or the first map that fails on a quadrangle, and why."""
    order = len(elements) + 1
    parts: list[tuple[np.ndarray, ...]] = []
    for block in fans.blocks(block_pairs):
        cost = costs.pair_costs(block)
        least = np.ones(block.size, dtype=bool)
        stabilizer = np.ones(block.size, dtype=np.int64)
        for element in elements:
            image, valid = image_pairs(fans, block, element.flag_map)
            if not valid:
                return element.name, "a quadrangle's image is not a quadrangle"
            if element.checked and not np.array_equal(costs.pair_costs(image), cost):
                return element.name, "a quadrangle's cost is not invariant"
            least &= block.ids <= image.ids
            stabilizer += image.ids == block.ids
        keep = np.flatnonzero(least)
        parts.append(
            (
                block.ids[keep],
                (order // stabilizer[keep]).astype(np.int16),
                block.plus_flag[keep],
                block.minus_flag[keep],
                cost[keep],
            )
        )
        if bar is not None:
            bar.update(block.size)
    if not parts:
        empty = np.zeros(0, dtype=np.int64)
        return _Representatives(empty, empty.astype(np.int16), empty, empty, np.zeros(0))
    return _Representatives(*(np.concatenate(column) for column in zip(*parts, strict=True)))


def _orbit_matrix(space, elements, reps: _Representatives, rhs, fixed, triangle_cost):
    """The orbit LP's arrays (module docstring) and the row orbits of the flags."""
    n_flags = 3 * space.n_oriented
    row_orbit = permutation_orbits([e.flag_map for e in elements], n_flags)
    row_sizes = np.bincount(row_orbit)
    triangle_orbit = permutation_orbits([e.triangle_map for e in elements], space.n_oriented)
    triangle_sizes = np.bincount(triangle_orbit)
    triangle_rep = np.unique(triangle_orbit, return_index=True)[1]
    n_tri_orbits = len(triangle_rep)
    # Triangle orbit columns: +1 on the representative's three flags; quadrangle orbits: -1 on its two.
    tri_rows = row_orbit[(3 * triangle_rep[:, None] + np.arange(3)).ravel()]
    tri_cols = np.repeat(np.arange(n_tri_orbits), 3)
    tri_values = np.repeat(triangle_sizes, 3) / row_sizes[tri_rows]
    quad_rows, quad_cols, quad_values = _quadrangle_entries(reps, row_orbit, row_sizes, n_tri_orbits)
    rows = np.concatenate([tri_rows, quad_rows])
    values = np.concatenate([tri_values, quad_values])
    n_cols = n_tri_orbits + len(reps.ids)
    matrix = sp.csc_array((values, (rows, np.concatenate([tri_cols, quad_cols]))), shape=(len(row_sizes), n_cols))
    matrix.sum_duplicates()
    representative_row = np.unique(row_orbit, return_index=True)[1]
    is_fixed = np.zeros(space.n_oriented, dtype=bool)
    is_fixed[fixed] = True
    lower = np.concatenate([is_fixed[triangle_rep].astype(np.float64), np.zeros(len(reps.ids))])
    cost = np.concatenate([triangle_sizes * triangle_cost[triangle_rep], reps.sizes * reps.cost])
    return matrix, rhs[representative_row].astype(np.float64), cost, lower, np.ones(n_cols), row_orbit, row_sizes


def _sift(
    highs, waiting, state, row_orbit, row_sizes, fans, costs, rhs, fixed, remaining, block_pairs, progress, check
):
    """Sifting (:func:`solve_orbit_lp`): price the held-back orbits in until none prices below ``-SIFT_TOLERANCE``.

    An infeasible start takes the cheapest held-back orbits, as many as the LP
    holds, and again until it is feasible or nothing is held back;
    ``check(fraction)`` refuses (``InputError``) a fraction of the orbit
    columns that would not fit.  Returns the LP's last ``(status, message,
    objective, orbit dual)``, the simplex iterations of the re-solves and the
    rounds' record.
    """
    status, message, objective, y_orbit = state
    in_lp = highs.getNumCol()
    total = in_lp + waiting.ids.size
    record = {"rounds": 0, "entered": 0, "iterations": 0, "pricing_seconds": 0.0, "infeasible_rounds": 0}
    while waiting.ids.size and status in ("optimal", "infeasible"):
        if status == "infeasible":
            # The cheap columns span no surface (yet): double them, the cheapest held-back orbits first.
            take = min(in_lp, waiting.ids.size)
            check((in_lp + take) / total)
            entering = np.zeros(waiting.ids.size, dtype=bool)
            entering[np.argpartition(waiting.cost, take - 1)[:take]] = True
            record["infeasible_rounds"] += 1
        else:
            t0 = time.perf_counter()
            dual = (y_orbit / row_sizes)[row_orbit]
            priced = price_dictionary(
                fans,
                costs,
                dual,
                rhs,
                fixed,
                threshold=-SIFT_TOLERANCE,
                mode="exact",
                limit=None,
                block_pairs=block_pairs,
            )
            # The dual is constant on orbits and the costs invariant: a negative orbit's representative is listed.
            entering = np.isin(waiting.ids, priced.negative_quadrangles)
            record["pricing_seconds"] += time.perf_counter() - t0
            if not entering.any():
                break
        in_lp += int(entering.sum())
        enter, waiting = waiting.subset(entering), waiting.subset(~entering)
        rows, cols, values = _quadrangle_entries(enter, row_orbit, row_sizes, 0)
        columns = sp.csc_array((values, (rows, cols)), shape=(len(row_sizes), enter.ids.size))
        columns.sum_duplicates()
        record["rounds"] += 1
        record["entered"] += int(enter.ids.size)
        status, message, objective, _, y_orbit, iterations, _ = resolve_with_columns(
            highs,
            columns,
            enter.sizes * enter.cost,
            np.zeros(enter.ids.size),
            np.ones(enter.ids.size),
            time_limit=remaining(),
            label=f"HiGHS dual simplex, sifting round {record['rounds']}: {enter.ids.size:,} orbit columns priced in",
            progress=progress,
        )
        record["iterations"] += iterations
    return status, message, objective, y_orbit, record["iterations"], record


def solve_orbit_lp(
    space: TriangleSpace,
    boundary,
    energy: str = "willmore",
    *,
    area_weight: float | None = None,
    drop_flat_folds: bool = False,
    ilp: bool = False,
    time_limit: float | None = None,
    progress: bool = False,
    verbose: bool = False,
    tol: float = DEFAULT_TOLERANCE,
    max_memory: float | None = None,
    block_pairs: int = DEFAULT_BLOCK_PAIRS,
    sifting: float | None = None,
) -> OrbitLPResult:
    """The LP relaxation (9) through its orbit LP built from the lattice, then its optimal face (module docstring).

    Returns a result on the restricted model of the face (every triangle, the
    face's quadrangles: ``details["quadrangle_ids"]``), with the exact
    integrality and vertex check there and the symmetric dual over every flag
    (``dual``), which :func:`tumcheck.optimality.optimality_certificate`
    certifies with the exact pricing of every other quadrangle.  With ``ilp``
    an integral vertex is the ILP's optimum (``mip["nodes"]`` 0); a fractional
    one is returned as the LP's answer (the method does not branch; the message
    says so).  A time limit returns the orbit LP's symmetric dual (a bound) with
    status ``"time_limit"``.  ``max_memory`` (GB) refuses, with
    :func:`estimate_orbit_memory`'s estimate, a space that would not fit.

    ``sifting`` (a fraction in ``(0, 1]``) starts the orbit LP from the
    cheapest of the orbit columns (that fraction of them, and every one on a
    flag of a fixed triangle) and holds the others back: each round prices the
    whole dictionary with the LP's symmetric dual, and the held-back orbits
    priced below ``-SIFT_TOLERANCE`` enter (all of them if the start is
    infeasible), until none does.  The LP is then the full orbit LP's optimum
    (every held-back column prices out), and the face and its certificate are
    what they are without sifting: nothing of the proof depends on it.
    """
    from tumcheck.boundary import rhs_d

    if boundary.space != space:
        raise InputError(f"boundary {boundary.name!r} belongs to {boundary.space}, not to {space}")
    check_sifting(sifting)
    check_memory(estimate_orbit_memory(space, sifting=sifting), max_memory)
    start = time.perf_counter()

    def remaining() -> float | None:
        return None if time_limit is None else time_limit - (time.perf_counter() - start)

    timings: dict[str, float] = {}
    fans = EdgeFans(space, drop_flat_folds)
    costs = QuadrangleCosts(fans, energy, area_weight=area_weight)
    rhs = rhs_d(boundary)
    fixed = np.asarray(boundary.fixed_triangles, dtype=np.int64)
    dropped: dict[str, str] = {}
    while True:
        elements, rejected = instance_group(space, rhs, fixed, costs.triangle, dropped)
        # The stream below can only drop maps: the group kept by the triangle data bounds the memory from below
        # already, so a space too large for it is refused before the stream, not after it.
        check_memory(estimate_orbit_memory(space, len(elements) + 1, sifting), max_memory)
        bar = None
        if progress:
            from tqdm import tqdm

            bar = tqdm(
                total=fans.n_quadrangles,
                desc=f"orbits of {len(elements) + 1} lattice maps",
                unit="quadrangle",
                unit_scale=True,
            )
        try:
            reps = _representatives(fans, costs, elements, block_pairs, bar)
        finally:
            if bar is not None:
                bar.close()
        if isinstance(reps, _Representatives):
            break
        name, reason = reps
        # A generator that fails is dropped and the stream starts again without it.  A composed map can fail
        # first only if one of its generators fails elsewhere, which one is not known: then no map is kept.
        if next(e for e in elements if e.name == name).checked:
            dropped[name] = reason
        else:
            dropped.update(dict.fromkeys(lattice_maps(space), f"{name}: {reason}"))
    order = len(elements) + 1
    held = _held_back(reps, 1.0 if sifting is None else sifting, fixed, space.n_oriented)
    waiting = reps.subset(held)
    if held.any():
        reps = reps.subset(~held)
    del held
    matrix, orbit_rhs, orbit_cost, lower, upper, row_orbit, row_sizes = _orbit_matrix(
        space, elements, reps, rhs, fixed, costs.triangle
    )
    n_column_orbits = int(matrix.shape[1] + waiting.ids.size)
    timings["orbits"] = time.perf_counter() - start
    names = [e.name for e in elements]
    details: dict = {
        "symmetries": names,
        "rejected_symmetries": rejected,
        "row_orbits": int(len(row_sizes)),
        "column_orbits": n_column_orbits,
        "dictionary_quadrangles": int(fans.n_quadrangles),
    }
    method = (
        f"HiGHS dual simplex on the orbit LP of {order} lattice symmetries built from the lattice, then on its face"
    )
    t0 = time.perf_counter()
    status, message, objective, _, y_orbit, iterations, orbit_highs = solve_arrays(
        matrix,
        orbit_rhs,
        orbit_cost,
        lower,
        upper,
        time_limit=remaining(),
        verbose=verbose,
        label=f"HiGHS dual simplex, orbit LP of {matrix.shape[1]:,} columns",
        progress=progress,
    )
    start_columns = int(matrix.shape[1])
    del matrix, reps, _, orbit_cost, lower, upper  # HiGHS holds its own copy
    if sifting is not None:
        sifted = {"fraction": float(sifting), "start_columns": start_columns, "held_back": int(waiting.ids.size)}
        status, message, objective, y_orbit, sifted_iterations, sifted_rounds = _sift(
            orbit_highs,
            waiting,
            (status, message, objective, y_orbit),
            row_orbit,
            row_sizes,
            fans,
            costs,
            rhs,
            fixed,
            remaining,
            block_pairs,
            progress,
            lambda fraction: check_memory(estimate_orbit_memory(space, order, fraction), max_memory),
        )
        iterations += sifted_iterations
        details["sifting"] = {**sifted, **sifted_rounds}
    timings["orbit_lp"] = time.perf_counter() - t0
    details.update(orbit_objective=objective, orbit_iterations=iterations)
    # HiGHS's orbit LP is the largest thing held: free it before the face is priced and solved.
    del orbit_highs, waiting
    dual = None if y_orbit is None else (y_orbit / row_sizes)[row_orbit]
    if status != "optimal":
        empty = np.zeros(0, dtype=np.int64)
        model = restricted_model(fans, costs, boundary, empty, boundary.name)
        if status == "time_limit":
            message = f"time limit of {time_limit:g} s reached in the orbit LP"
        elif status == "infeasible":
            dual = None
            message = (
                f"no surface in the dictionary spans boundary {boundary.name!r} with the prescribed conormal "
                "triangles: the LP relaxation is infeasible (its orbit LP is, reported by HiGHS)"
            )
        result = OrbitLPResult(status, message, None, None, empty, empty, None, timings, method, model, iterations)
        result.dual = dual
        result.details = {**details, "quadrangle_ids": empty}
        if status == "infeasible":
            result.infeasibility = message
        return result
    # The optimal face: every column of reduced cost at most FACE_TOLERANCE under the symmetric dual.
    t0 = time.perf_counter()
    face = price_dictionary(
        fans, costs, dual, rhs, fixed, threshold=FACE_TOLERANCE, mode="exact", limit=None, block_pairs=block_pairs
    )
    ids = np.sort(face.negative_quadrangles)
    model = restricted_model(fans, costs, boundary, ids, boundary.name)
    triangle_reduced = costs.triangle - dual.reshape(-1, 3).sum(axis=1)
    off_face = np.flatnonzero(triangle_reduced > FACE_TOLERANCE)
    upper_face = model.upper.copy()
    upper_face[off_face] = np.minimum(upper_face[off_face], model.lower[off_face])
    timings["face"] = time.perf_counter() - t0
    details.update(face_quadrangles=int(ids.size), quadrangle_ids=ids, generated_quadrangles=int(ids.size))
    t0 = time.perf_counter()
    status, message, face_objective, x, _, face_iterations, _ = solve_arrays(
        sp.csc_array(model.matrix.matrix, dtype=np.float64),
        model.rhs.astype(np.float64),
        model.cost,
        model.lower,
        upper_face,
        time_limit=remaining(),
        verbose=verbose,
        label=f"HiGHS dual simplex, optimal face of {ids.size:,} quadrangles",
        progress=progress,
    )
    timings["face_lp"] = time.perf_counter() - t0
    details.update(face_objective=face_objective, face_iterations=face_iterations)
    empty = np.zeros(0, dtype=np.int64)
    result = OrbitLPResult(
        status, message, None, None, empty, empty, None, timings, method, model, iterations + face_iterations
    )
    result.dual = dual
    result.details = details
    if status != "optimal":
        result.message = f"the face LP: {message}"
        if status == "time_limit":
            result.message = f"time limit of {time_limit:g} s reached in the face LP"
        return result
    t0 = time.perf_counter()
    # The point is checked on the restricted model itself (its bounds, not the face's).
    result.x = x
    result.objective = float(model.cost @ x)
    result.integrality = check_integrality(model, x, tol=tol)
    n_tri = model.n_triangle_columns
    result.triangles = np.flatnonzero(x[:n_tri] > tol)
    result.quadrangles = np.flatnonzero(x[n_tri:] > tol)
    timings["check"] = time.perf_counter() - t0
    timings["total"] = time.perf_counter() - start
    result.message = (
        f"optimal: orbit LP {objective:.12g} ({details['column_orbits']} of {space.n_oriented + fans.n_quadrangles} "
        f"columns, {details['row_orbits']} of {3 * space.n_oriented} rows), face LP {face_objective:.12g} on "
        f"{ids.size} quadrangles"
    )
    if ilp and result.integrality.integral:
        integer = replace(
            result,
            method=f"{method}; LP optimum integral",
            message="optimal ILP: the LP optimum is integral (exact check), so it solves the ILP; " + result.message,
            mip={"gap": 0.0, "dual_bound": result.objective, "nodes": 0},
        )
        seconds = timings["orbit_lp"] + timings["face_lp"]
        integer.gap = GapReport(result.objective, result.objective, "optimal", "optimal", seconds, 0.0, 0, 0, True)
        return integer
    if ilp:
        result.message += "; the LP optimum is fractional and this method does not branch: the ILP is not solved"
    return result

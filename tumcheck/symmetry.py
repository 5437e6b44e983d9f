"""Lattice symmetries of an instance, and the LP relaxation (9) solved on their orbits.

A *symmetry* of the LP ``min c.x  s.t.  A x = r,  l <= x <= u`` is a pair of
permutations, ``sigma`` of the rows and ``tau`` of the columns, with
``A[sigma i, tau j] = A[i, j]``, ``r[sigma i] = r[i]``, ``c[tau j] = c[j]``
and ``l``, ``u`` invariant.  The group ``G`` they generate maps ``P`` onto
itself and keeps the cost, so the average of an optimal point over ``G`` is an
optimal point that is constant on every column orbit.  Hence the LP optimum is
that of the smaller **orbit LP** (Bödi, Herr and Joswig, "Algorithms for
highly symmetric linear and integer programs", *Math. Program.* 137, 2013,
Sec. 2): one variable ``z_O`` per column orbit ``O`` and one row per row orbit
``R`` (a representative row ``i_R``),

    ``min sum_O c_O z_O  s.t.  sum_O a_RO z_O = r_(i_R),  l_O <= z_O <= u_O``,

with ``c_O = sum_(j in O) c_j`` and ``a_RO = sum_(j in O) A[i_R, j]``.  Its
dual ``y_R`` gives the symmetric dual ``y_i = y_R / |R|`` of the full LP,
whose reduced costs are ``d_j = d_O / |O|``, so that the Lagrangian bound of
:mod:`tumcheck.optimality` is the orbit LP's own: ``L(y) = sum_R y_R r_R +
sum_O min(d_O l_O, d_O u_O)``.

The orbit point, spread over its orbits, is optimal but in general not a
vertex (an average of optimal vertices).  The columns of (near) zero reduced
cost under ``y`` hold the optimal face; the LP on them alone (every row, the
other columns at 0: a face of ``P``, whose vertices are vertices of ``P``)
gives an optimal vertex of the full LP.  :func:`solve_symmetric` returns that
vertex with the symmetric dual, so that its optimality certificate is the
ordinary one, checked on the full model: nothing of this reduction is
trusted.  When the vertex is integral it solves the ILP (8) too.

The symmetries tried are the lattice maps of the box onto itself that keep
the vertical: the eight of a square footprint (four of a rectangle) acting on
``(x, y)``.  A reflection reverses orientations, so it is composed with the
reversal of every oriented triangle (which keeps up-facing triangles facing
up).  Each candidate's permutations are built from the triangle space, and
it is kept only if the model is exactly invariant under it (matrix entries,
right-hand side, fixed columns, bounds, costs bit for bit):
:func:`model_symmetries`.

Limits: the full model is built, checked and kept (the face LP prices every
column of it), so memory grows with the whole dictionary and only HiGHS's
part shrinks with the group (:func:`estimate_symmetric_memory`).
:mod:`tumcheck.orbit_lp` builds the same orbit LP from one representative
quadrangle per orbit, edge block by edge block, and prices the face in the
same streamed way, without the full model (``--method orbits``).

>>> from tumcheck.boundary import parse_boundary
>>> from tumcheck.lattice import TriangleSpace
>>> from tumcheck.solve import build_model
>>> space = TriangleSpace((4, 4, 2), 5)
>>> model = build_model(space, parse_boundary(space, "circle:2", "up"))
>>> group = model_symmetries(model)
>>> print(group, "of", model.n_cols)
3 lattice symmetries (rotate 90, rotate 180, rotate 270): 8256 row orbits, 75583 column orbits of 302240
>>> group.rejected["mirror x"]  # the conormal triangles of a curve lean along its direction
'the right-hand side is not invariant'
>>> result = solve_symmetric(model)
>>> result.status, round(result.objective, 9), result.integrality.integral
('optimal', 38.0, True)
"""

from __future__ import annotations

import time
from dataclasses import dataclass, field, replace

import numpy as np
import scipy.sparse as sp

from tumcheck.errors import InputError
from tumcheck.lattice import TriangleSpace
from tumcheck.lattice_maps import (
    flag_map,
    group_closure,
    largest_group_order,
    lattice_maps,
    permutation_orbits,
    triangle_map,
)
from tumcheck.solve import (
    DEFAULT_TOLERANCE,
    GapReport,
    MemoryEstimate,
    Model,
    SolveResult,
    check_integrality,
    check_memory,
    estimate_memory,
    integrality_gap,
    solve_arrays,
)

__all__ = [
    "FACE_TOLERANCE",
    "OrbitModel",
    "SymmetricResult",
    "Symmetries",
    "estimate_symmetric_memory",
    "lattice_maps",
    "largest_group_order",
    "model_symmetries",
    "orbit_model",
    "solve_symmetric",
]

#: A column joins the face LP when its reduced cost under the symmetric dual is at most this.
FACE_TOLERANCE = 1e-7


# Fitted to the peak RSS of `tumcheck solve --method symmetric --ilp --out` and bench_symmetry.py on
# hemispheres (4 rotations): 0.65 GB at 1.25 M columns, 1.49 GB at 3.26 M, 2.91 GB at 6.70 M,
# 3.45 GB at 9.87 M, 8.95 GB at 28.8 M, 9.55 GB at 33.1 M; a least-squares fit (0.15 GB + 217 B per
# column + 2,160 B per row, within 5 %) with 15 % added.  The 28.8 M and 33.1 M figures read KiB as kB:
# measured again in GB of 1e9 bytes they are 9.12 and 9.77 GB, and 63.2 M takes 18.99 GB; the estimate
# is 12-19 % above all three and the runs at 3.26 M and 6.70 M (1.45 and 2.79 GB).
# Per column, the full model's part is what stays at any order; HiGHS's part (the rest of
# solve.estimate_memory's 600 B) shrinks with it.
_SYMMETRIC_BASE = 150e6
_SYMMETRIC_MODEL_PER_COLUMN = 133.0
_SYMMETRIC_LP_PER_COLUMN = 467.0
_SYMMETRIC_PER_ROW = 2500.0


def estimate_symmetric_memory(space: TriangleSpace, order: int | None = None) -> MemoryEstimate:
    """Expected peak memory of :func:`solve_symmetric` on a model of ``space`` (formulation D).

    The full model is built and kept (its matrix, costs and the face LP's
    reduced costs); HiGHS solves the orbit LP, about ``n_cols / order``
    columns.  ``order`` is the group's; by default the largest the box allows
    (:func:`largest_group_order`), so that the estimate is the least memory
    the method can be expected to need (the fit is 15 % above the runs measured).
    Every count comes from :func:`tumcheck.solve.estimate_memory`, so nothing is built.

    >>> space = TriangleSpace((8, 8, 4), 9)
    >>> print(estimate_symmetric_memory(space, order=4))
    1223448 rows x 28807816 columns, nnz 58023448: about 10.40 GB
    >>> estimate_symmetric_memory(space, order=1).gigabytes > estimate_memory(space).gigabytes
    True
    """
    order = largest_group_order(space) if order is None else max(int(order), 1)
    full = estimate_memory(space)
    per_column = _SYMMETRIC_MODEL_PER_COLUMN + _SYMMETRIC_LP_PER_COLUMN / order
    size = _SYMMETRIC_BASE + per_column * full.n_cols + _SYMMETRIC_PER_ROW * full.n_rows
    return MemoryEstimate(full.n_rows, full.n_cols, full.nnz, int(size))


def _column_keys(A: sp.csc_array, row_map: np.ndarray, n_rows: int) -> np.ndarray:
    """One integer per column: its (mapped) row set, sorted; D's columns have at most 3 rows."""
    counts = np.diff(A.indptr)
    if counts.max(initial=0) > 3:
        raise InputError("symmetry detection expects at most 3 nonzeros per column (D)")
    n = A.shape[1]
    rows = np.full((n, 3), -1, dtype=np.int64)
    position = np.arange(A.nnz) - np.repeat(A.indptr[:-1], counts)
    rows[np.repeat(np.arange(n), counts), position] = row_map[A.indices]
    rows = np.sort(rows, axis=1) + 1
    base = n_rows + 1
    return (rows[:, 0] * base + rows[:, 1]) * base + rows[:, 2]


@dataclass
class Symmetries:
    """The symmetries of a model that passed the exact check, and the orbits of the group they generate.

    ``names``: the symmetries found; ``row_maps`` / ``column_maps``: the
    permutations of those that were checked (the others compose them);
    ``row_orbit`` / ``column_orbit``: orbit index of each row and column;
    ``rejected``: the candidates that failed, with the first reason.
    """

    names: list[str]
    row_maps: list[np.ndarray]
    column_maps: list[np.ndarray]
    row_orbit: np.ndarray
    column_orbit: np.ndarray
    rejected: dict[str, str] = field(default_factory=dict)

    @property
    def order(self) -> int:
        """The number of maps found, the identity included (the group's order when they form a group)."""
        return len(self.names) + 1

    @property
    def n_row_orbits(self) -> int:
        return int(self.row_orbit.max(initial=-1)) + 1

    @property
    def n_column_orbits(self) -> int:
        return int(self.column_orbit.max(initial=-1)) + 1

    def __str__(self) -> str:
        found = ", ".join(self.names) if self.names else "none"
        return (
            f"{len(self.names)} lattice symmetries ({found}): {self.n_row_orbits} row orbits, "
            f"{self.n_column_orbits} column orbits"
        )


def _invariance_failure(model: Model, coo: sp.coo_array, row_map: np.ndarray, column_map: np.ndarray) -> str:
    """Why ``(row_map, column_map)`` is not a symmetry of ``model`` (cheapest test first), or ``""``."""
    if not np.all(np.bincount(column_map, minlength=model.n_cols) == 1):
        return "the column map is not a permutation"
    if not np.array_equal(model.rhs[row_map], model.rhs):
        return "the right-hand side is not invariant"
    if not np.array_equal(model.lower[column_map], model.lower):
        return "the fixed columns are not invariant"
    if not np.array_equal(model.upper[column_map], model.upper):
        return "the upper bounds are not invariant"
    if not np.array_equal(model.cost[column_map], model.cost):
        return "the costs are not invariant"
    # Entry by entry: A[row_map i, column_map j] = A[i, j] (the maps are permutations, so nothing is left over).
    n_rows = np.int64(model.n_rows)
    keys = coo.col.astype(np.int64) * n_rows + coo.row
    image_keys = column_map[coo.col] * n_rows + row_map[coo.row]
    order, image_order = np.argsort(keys, kind="stable"), np.argsort(image_keys, kind="stable")
    if not (
        np.array_equal(keys[order], image_keys[image_order]) and np.array_equal(coo.data[order], coo.data[image_order])
    ):
        return "the matrix is not invariant"
    return ""


def model_symmetries(model: Model, progress: bool = False) -> Symmetries:
    """The lattice symmetries under which ``model`` (formulation D) is exactly invariant, and their orbits.

    Each candidate of :func:`lattice_maps` (a reflection composed with the
    reversal of orientations) is turned into a row permutation (flags) and a
    column permutation (triangles, and quadrangles by their two flags), then
    checked: every entry of ``A`` maps onto an equal entry, and ``r``, the
    fixed columns, the bounds and the float64 costs are invariant.  A candidate
    that composes symmetries already found is one, and is listed without a
    check (the orbits come from the checked ones).  ``progress`` shows a bar
    over the candidates.
    """
    if model.formulation != "D":
        raise InputError("symmetry reduction is implemented for the D formulation (eqs. 8-10)")
    space = model.space
    A = sp.csc_array(model.matrix.matrix)
    identity_keys = _column_keys(A, np.arange(model.n_rows), model.n_rows)
    order = np.argsort(identity_keys, kind="stable")
    sorted_keys = identity_keys[order]
    names, row_maps, column_maps, rejected = [], [], [], {}
    coo = A.tocoo()
    candidates = lattice_maps(space).items()
    if progress:
        from tqdm import tqdm

        candidates = tqdm(candidates, desc="lattice symmetries", unit="map", total=len(candidates))
    accepted: list[tuple[np.ndarray, bool]] = []  # the group found so far: (point map, reverses orientation)
    for name, point_map in candidates:
        reverse = name.startswith("mirror")
        if any(reverse == r and np.array_equal(point_map, p) for p, r in accepted):
            names.append(name)  # a composition of symmetries already checked is one: no check, no new orbits
            continue
        triangle_perm = triangle_map(space, point_map, reverse)
        if (triangle_perm < 0).any():
            rejected[name] = "a triangle's image is not in the dictionary"
            continue
        row_map = flag_map(space, point_map, triangle_perm)
        # The cheap tests first: the right-hand side and the fixed triangles need no column map.
        if not np.array_equal(model.rhs[row_map], model.rhs):
            rejected[name] = "the right-hand side is not invariant"
            continue
        if not np.array_equal(np.sort(triangle_perm[model.fixed]), np.sort(model.fixed)):
            rejected[name] = "the fixed columns are not invariant"
            continue
        keys = _column_keys(A, row_map, model.n_rows)
        position = np.minimum(np.searchsorted(sorted_keys, keys), len(keys) - 1)
        if not np.array_equal(sorted_keys[position], keys):
            rejected[name] = "a column's image is not a column of the model"
            continue
        column_map = order[position]
        reason = _invariance_failure(model, coo, row_map, column_map)
        if reason:
            rejected[name] = reason
            continue
        names.append(name)
        row_maps.append(row_map)
        column_maps.append(column_map)
        accepted = group_closure(accepted + [(point_map, reverse)])
    return Symmetries(
        names,
        row_maps,
        column_maps,
        permutation_orbits(row_maps, model.n_rows),
        permutation_orbits(column_maps, model.n_cols),
        rejected,
    )


@dataclass
class SymmetricResult(SolveResult):
    """A :class:`~tumcheck.solve.SolveResult` with the reduction's numbers in ``details``."""

    details: dict = field(default_factory=dict)


@dataclass
class OrbitModel:
    """The orbit LP of :func:`orbit_model` (plain arrays, HiGHS's currency)."""

    matrix: sp.csc_array
    rhs: np.ndarray
    cost: np.ndarray
    lower: np.ndarray
    upper: np.ndarray
    row_sizes: np.ndarray
    column_sizes: np.ndarray


def orbit_model(model: Model, group: Symmetries) -> OrbitModel:
    """The orbit LP of ``model`` under ``group`` (module docstring): representative rows, summed columns."""
    A = sp.csc_array(model.matrix.matrix, dtype=np.float64)
    n_orbits = group.n_column_orbits
    summing = sp.csc_array(
        (np.ones(model.n_cols), (np.arange(model.n_cols), group.column_orbit)), shape=(model.n_cols, n_orbits)
    )
    representative = np.unique(group.row_orbit, return_index=True)[1]
    column_rep = np.unique(group.column_orbit, return_index=True)[1]
    matrix = sp.csc_array(sp.csr_array(A)[representative] @ summing)
    return OrbitModel(
        matrix,
        model.rhs[representative].astype(np.float64),
        summing.T @ model.cost,
        model.lower[column_rep],
        model.upper[column_rep],
        np.bincount(group.row_orbit),
        np.bincount(group.column_orbit),
    )


def _infeasibility(model: Model, group: Symmetries, reduced: OrbitModel, highs) -> str:
    """The reason, with the orbit LP's dual ray spread over the orbits and checked on the full model (Farkas)."""
    from tumcheck.solve.highs import _farkas_check

    reason = (
        f"no surface in the dictionary spans boundary {model.name or '(unnamed)'} with the prescribed conormal "
        "triangles: the LP relaxation is infeasible (its orbit LP is, reported by HiGHS)"
    )
    try:
        _, has_ray, ray = highs.getDualRay()
    except Exception:  # older highspy without the numpy overload
        has_ray, ray = False, np.zeros(0)
    if has_ray and len(ray) == group.n_row_orbits:
        spread = (np.asarray(ray, dtype=np.float64) / reduced.row_sizes)[group.row_orbit]
        if _farkas_check(model, spread):
            return (
                reason + ", so the ILP is too (Farkas certificate from its dual ray verified exactly on the full model)"
            )
    return reason + ", so the ILP is too"


def solve_symmetric(
    model: Model,
    *,
    ilp: bool = False,
    gap: bool = True,
    time_limit: float | None = None,
    progress: bool = False,
    verbose: bool = False,
    tol: float = DEFAULT_TOLERANCE,
    group: Symmetries | None = None,
    max_memory: float | None = None,
) -> SolveResult:
    """The LP relaxation of ``model`` through its orbit LP, then its optimal face (module docstring).

    Returns a :class:`~tumcheck.solve.SolveResult` on the full model: an
    optimal vertex (exact integrality and vertex check) and the symmetric dual
    (``dual``), whose certificate :mod:`tumcheck.optimality` writes as for any
    other method.  ``details`` holds the group (``symmetries``), the orbit
    counts, the orbit LP's objective and iterations, and the face LP's columns.
    With ``ilp`` an integral vertex is the ILP's optimum (``mip["nodes"]`` 0);
    a fractional one goes on to HiGHS's branch and cut on the full model, as
    :func:`tumcheck.solve.solve` does, which also sets ``gap`` with ``gap``.
    A time limit in the orbit LP returns its symmetric dual (a bound).
    With ``max_memory`` (GB), once the group is known, the orbit LP is refused
    (``InputError`` with :func:`estimate_symmetric_memory`'s estimate) when it
    does not fit, and so is branch and cut on the full model, for ``ilp``, when
    the optimal vertex is fractional (:func:`tumcheck.solve.estimate_memory`).
    """
    start = time.perf_counter()

    def remaining() -> float | None:
        return None if time_limit is None else time_limit - (time.perf_counter() - start)

    timings: dict[str, float] = dict(model.timings)
    group = model_symmetries(model, progress) if group is None else group
    check_memory(estimate_symmetric_memory(model.space, group.order), max_memory)
    reduced = orbit_model(model, group)
    timings["symmetries"] = time.perf_counter() - start
    details = {
        "symmetries": group.names,
        "rejected_symmetries": group.rejected,
        "row_orbits": group.n_row_orbits,
        "column_orbits": group.n_column_orbits,
    }
    empty = np.zeros(0, dtype=np.int64)
    method = f"HiGHS dual simplex on the orbit LP of {group.order} lattice symmetries, then on its optimal face"
    t0 = time.perf_counter()
    status, message, objective, z, y_orbit, iterations, highs = solve_arrays(
        reduced.matrix,
        reduced.rhs,
        reduced.cost,
        reduced.lower,
        reduced.upper,
        time_limit=remaining(),
        verbose=verbose,
        label=f"HiGHS dual simplex, orbit LP of {group.n_column_orbits:,} columns",
        progress=progress,
    )
    timings["orbit_lp"] = time.perf_counter() - t0
    details.update(orbit_objective=objective, orbit_iterations=iterations)
    dual = None if y_orbit is None else (y_orbit / reduced.row_sizes)[group.row_orbit]
    result = SymmetricResult(status, message, None, None, empty, empty, None, timings, method, model, iterations)
    result.details = details
    result.dual = dual
    if status != "optimal":
        if status == "time_limit":
            result.message = f"time limit of {time_limit:g} s reached in the orbit LP"
        if status == "infeasible":
            result.dual = None
            result.infeasibility = result.message = _infeasibility(model, group, reduced, highs)
        return result
    # The optimal face: the columns of (near) zero reduced cost under the symmetric dual.
    A = sp.csc_array(model.matrix.matrix)
    reduced_cost = model.cost - A.T @ dual
    face = np.flatnonzero((reduced_cost <= FACE_TOLERANCE) | (model.lower > 0))
    details["face_columns"] = int(face.size)
    t0 = time.perf_counter()
    sub = sp.csc_array(A[:, face], dtype=np.float64)
    status, message, face_objective, x_face, _, face_iterations, _ = solve_arrays(
        sub,
        model.rhs.astype(np.float64),
        model.cost[face],
        model.lower[face],
        model.upper[face],
        time_limit=remaining(),
        verbose=verbose,
        label=f"HiGHS dual simplex, optimal face of {face.size:,} columns",
        progress=progress,
    )
    timings["face_lp"] = time.perf_counter() - t0
    result.simplex_iterations = iterations + face_iterations
    details.update(face_objective=face_objective, face_iterations=face_iterations)
    if status != "optimal":
        result.status, result.message = status, f"the face LP: {message}"
        if status == "time_limit":
            result.message = f"time limit of {time_limit:g} s reached in the face LP"
        return result
    x = np.zeros(model.n_cols)
    x[face] = x_face
    t0 = time.perf_counter()
    result.x = x
    result.objective = float(model.cost @ x)
    result.integrality = check_integrality(model, x, tol=tol)
    timings["check"] = time.perf_counter() - t0
    n_tri = model.n_triangle_columns
    result.triangles = np.flatnonzero(x[:n_tri] > tol)
    result.quadrangles = np.flatnonzero(x[n_tri:] > tol)
    result.message = (
        f"optimal: orbit LP {objective:.12g} ({group.n_column_orbits} of {model.n_cols} columns, "
        f"{group.n_row_orbits} of {model.n_rows} rows), face LP {face_objective:.12g} on {face.size} columns"
    )
    timings["total"] = time.perf_counter() - start
    integral = result.integrality.integral
    if ilp and integral:
        seconds = timings["orbit_lp"] + timings["face_lp"]
        integer = replace(
            result,
            method=f"{method}; LP optimum integral",
            message="optimal ILP: the LP optimum is integral (exact check), so it solves the ILP; " + result.message,
            mip={"gap": 0.0, "dual_bound": result.objective, "nodes": 0},
        )
        integer.gap = GapReport(result.objective, result.objective, "optimal", "optimal", seconds, 0.0, 0, 0, True)
        return integer
    if not (ilp or (gap and not integral)):
        return result
    if remaining() is not None and remaining() <= 0:
        result.message += "; no time left for the ILP"
        return result
    if ilp:
        check_memory(estimate_memory(model.space, ilp=True), max_memory)
    report, integer = integrality_gap(model, result, time_limit=remaining(), progress=progress, verbose=verbose)
    integer.dual = result.dual
    target = integer if ilp else result
    target.gap = report
    return target

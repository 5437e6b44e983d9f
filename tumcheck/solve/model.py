"""The model ``min c.x  s.t.  A x = rhs,  lower <= x <= upper`` and its build for a boundary.

:class:`Model` holds the matrix (D of eqs. 8-10 or B of Section 2.2) with its right-hand side, costs and fixed
columns; :func:`model_from_matrix` validates one, :func:`build_model` builds one for a boundary stage by stage,
after the memory check of :mod:`tumcheck.solve.memory`.  A basis of a model is a status code per column and row,
``BASIS_*``.
"""

from __future__ import annotations

import time
from collections.abc import Sequence
from dataclasses import dataclass, field, replace
from functools import cached_property
from typing import Any, Literal

import numpy as np

from tumcheck.errors import InputError
from tumcheck.lattice import Quadrangles, TriangleSpace
from tumcheck.matrices import LabelledMatrix, constraint_matrix_b, constraint_matrix_d
from tumcheck.solve.memory import check_memory, estimate_memory

# Basis status codes, as in HiGHS's HighsBasisStatus.
BASIS_LOWER, BASIS_BASIC, BASIS_UPPER, BASIS_ZERO, BASIS_NONBASIC = 0, 1, 2, 3, 4


@dataclass
class Model:
    """``min cost.x  s.t.  matrix x = rhs,  lower <= x <= upper`` (see :mod:`tumcheck.solve`).

    ``fixed`` are the columns with ``lower = upper = 1`` (the conormal
    triangles J).  ``formulation`` is ``"D"`` (eqs. 8-10) or ``"B"``
    (Section 2.2); ``energy`` names the objective.  Column ``j`` of a D model
    is the oriented triangle ``j`` for ``j < space.n_oriented`` and the
    quadrangle ``j - space.n_oriented`` of ``matrix.quadrangles`` after that.
    """

    matrix: LabelledMatrix
    rhs: np.ndarray
    cost: np.ndarray
    fixed: np.ndarray
    formulation: str = "D"
    energy: str = "custom"
    boundary: Any = None
    timings: dict[str, float] = field(default_factory=dict)
    name: str = ""

    @property
    def space(self) -> TriangleSpace:
        return self.matrix.space

    @property
    def quadrangles(self) -> Quadrangles | None:
        return self.matrix.quadrangles

    @property
    def n_rows(self) -> int:
        return int(self.matrix.shape[0])

    @property
    def n_cols(self) -> int:
        return int(self.matrix.shape[1])

    @property
    def n_triangle_columns(self) -> int:
        return self.space.n_oriented

    @cached_property
    def max_column_weight(self) -> int:
        """The largest ``sum_i |a_ij|`` over the columns: it bounds ``|A^T k|`` by ``max |k|`` times it."""
        return int(abs(self.matrix.matrix).sum(axis=0).max(initial=1))

    @property
    def lower(self) -> np.ndarray:
        lower = np.zeros(self.n_cols)
        lower[self.fixed] = 1.0
        return lower

    @property
    def upper(self) -> np.ndarray:
        return np.ones(self.n_cols)

    def col_label(self, col: int) -> str:
        return self.matrix.col_label(int(col))

    def row_label(self, row: int) -> str:
        return self.matrix.row_label(int(row))

    def with_cost(self, cost: np.ndarray, energy: str | None = None) -> Model:
        """The same model with another objective (length ``n_cols``)."""
        cost = np.asarray(cost, dtype=np.float64)
        if cost.shape != (self.n_cols,):
            raise InputError(f"cost vector has shape {cost.shape}, the model has {self.n_cols} columns")
        return replace(self, cost=cost, energy=energy or self.energy)

    def __str__(self) -> str:
        return (
            f"{self.formulation}-model of {self.space} ({self.name or 'no boundary name'}, energy {self.energy}): "
            f"{self.n_rows} rows x {self.n_cols} columns, nnz {self.matrix.matrix.nnz}, {len(self.fixed)} fixed"
        )


def model_from_matrix(
    matrix: LabelledMatrix,
    rhs: np.ndarray | Sequence[int],
    cost: np.ndarray | Sequence[float],
    fixed: np.ndarray | Sequence[int] = (),
    *,
    energy: str = "custom",
    boundary: Any = None,
    name: str = "",
) -> Model:
    """A :class:`Model` from a D or B :class:`~tumcheck.matrices.LabelledMatrix`, a right-hand side and costs.

    ``rhs`` must be integer (r or r'), ``fixed`` the columns fixed to 1 (J).
    Raises :class:`~tumcheck.errors.InputError` naming the first problem.

    >>> from tumcheck.lattice import TriangleSpace
    >>> from tumcheck.matrices import constraint_matrix_b
    >>> B = constraint_matrix_b(TriangleSpace((1, 1, 0), 2))
    >>> model_from_matrix(B, [0] * 5, [1.0] * 8)
    Traceback (most recent call last):
    ...
    tumcheck.errors.InputError: right-hand side has length 5, the matrix has 6 rows
    """
    n_rows, n_cols = matrix.shape
    rhs_array = np.asarray(rhs)
    if rhs_array.shape != (n_rows,):
        raise InputError(f"right-hand side has length {rhs_array.size}, the matrix has {n_rows} rows")
    if rhs_array.size and not np.all(rhs_array == np.round(rhs_array)):
        bad = int(np.flatnonzero(rhs_array != np.round(rhs_array))[0])
        raise InputError(f"right-hand side entry {bad} = {rhs_array[bad]} is not an integer")
    cost_array = np.asarray(cost, dtype=np.float64)
    if cost_array.shape != (n_cols,):
        raise InputError(f"cost vector has length {cost_array.size}, the matrix has {n_cols} columns")
    if not np.all(np.isfinite(cost_array)):
        bad = int(np.flatnonzero(~np.isfinite(cost_array))[0])
        raise InputError(f"cost of column {bad} ({matrix.col_label(bad)}) is {cost_array[bad]!r}")
    fixed_array = np.unique(np.asarray(fixed, dtype=np.int64))
    if fixed_array.size and (fixed_array[0] < 0 or fixed_array[-1] >= n_cols):
        raise InputError(
            f"fixed column {int(fixed_array[-1] if fixed_array[-1] >= n_cols else fixed_array[0])} is out of range"
        )
    kind = "D" if matrix.kind == "D" else "B"
    return Model(matrix, rhs_array.astype(np.int64), cost_array, fixed_array, kind, energy, boundary, name=name)


class _Stages:
    """Time named stages; with ``progress``, show them on a tqdm bar."""

    def __init__(self, names: Sequence[str], progress: bool, desc: str) -> None:
        self.timings: dict[str, float] = {}
        self._bar = None
        if progress:
            from tqdm import tqdm

            self._bar = tqdm(total=len(names), desc=desc, unit="stage", leave=True)

    def run(self, name: str, function, *args, **kwargs):
        if self._bar is not None:
            self._bar.set_postfix_str(name)
        start = time.perf_counter()
        value = function(*args, **kwargs)
        self.timings[name] = time.perf_counter() - start
        if self._bar is not None:
            self._bar.update(1)
        return value

    def close(self) -> None:
        if self._bar is not None:
            self._bar.close()


def build_model(
    space: TriangleSpace,
    boundary,
    energy: str = "willmore",
    formulation: Literal["D", "B"] = "D",
    drop_flat_folds: bool = False,
    *,
    area_weight: float | None = None,
    fix_conormal: bool = True,
    max_memory: float | None = None,
    progress: bool = False,
) -> Model:
    """Build eq. (8)-(10) (``"D"``) or the Section 2.2 LP (``"B"``) for ``boundary`` in ``space``.

    ``energy`` is passed to :func:`tumcheck.energy.objective` for D; the B
    formulation has only triangle columns and takes ``energy="area"``.
    ``fix_conormal`` (B only) fixes the conormal triangles J as in eq. (2);
    without it B x = r is eq. (1) alone.  With ``max_memory`` (GB) the build
    is refused early, with the estimate, when :func:`estimate_memory` exceeds it.

    >>> from tumcheck.boundary import rectangle
    >>> space = TriangleSpace((2, 2, 1), 2)
    >>> model = build_model(space, rectangle(space, 2, 2, conormal="up"))
    >>> model.n_rows, model.n_cols, model.fixed.size
    (672, 1840, 8)
    >>> build_model(space, rectangle(space, 2, 2), max_memory=0.01)  # doctest: +ELLIPSIS
    Traceback (most recent call last):
    ...
    tumcheck.errors.InputError: refusing to build: estimated 672 rows x 1840 columns, ... above the limit of 0.01 GB ...
    """
    from tumcheck.boundary import rhs_b, rhs_d
    from tumcheck.energy import area_weights, objective

    if formulation not in ("D", "B"):
        raise InputError(f"unknown formulation {formulation!r}: expected 'D' or 'B'")
    if formulation == "B" and energy != "area":
        raise InputError(f"the B formulation (Section 2.2) has no quadrangles and takes energy 'area', not {energy!r}")
    if boundary.space != space:
        raise InputError(f"boundary {boundary.name!r} belongs to {boundary.space}, not to {space}")
    estimate = estimate_memory(space, formulation)
    check_memory(estimate, max_memory)
    names = ["matrix", "right-hand side", "weights"]
    # The bar names the size; the memory estimate is the caller's (a method solves more or less than this model).
    size = f"{estimate.n_rows} rows x {estimate.n_cols} columns, nnz {estimate.nnz}"
    stages = _Stages(names, progress, desc=f"build {formulation} ({size})")
    try:
        if formulation == "D":
            matrix = stages.run("matrix", constraint_matrix_d, space, drop_flat_folds=drop_flat_folds)
            rhs = stages.run("right-hand side", rhs_d, boundary)
            kwargs = {} if area_weight is None else {"area_weight": area_weight}
            cost = stages.run("weights", objective, space, matrix.quadrangles, energy=energy, **kwargs)
            fixed = boundary.fixed_triangles
        else:
            matrix = stages.run("matrix", constraint_matrix_b, space)
            rhs = stages.run("right-hand side", rhs_b, boundary)
            cost = stages.run("weights", area_weights, space)
            fixed = boundary.fixed_triangles if fix_conormal else np.zeros(0, dtype=np.int64)
    finally:
        stages.close()
    model = model_from_matrix(matrix, rhs, cost, fixed, energy=energy, boundary=boundary, name=boundary.name)
    model.timings.update({f"build {k}": v for k, v in stages.timings.items()})
    model.timings["build"] = sum(stages.timings.values())
    return model

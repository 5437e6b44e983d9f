"""The LP relaxation / ILP solver, its exact integrality and vertex checks, and its limits."""

from fractions import Fraction

import numpy as np
import pytest
import scipy.sparse as sp
import sympy
from hypothesis import given, settings
from hypothesis import strategies as st

from tumcheck.boundary import parse_boundary, rectangle, rhs_b, rhs_d
from tumcheck.errors import InputError
from tumcheck.lattice import TriangleSpace
from tumcheck.matrices import LabelledMatrix, constraint_matrix_d
from tumcheck.solve import (
    build_model,
    check_integrality,
    check_memory,
    estimate_memory,
    exact_duals,
    exact_solve,
    integrality_gap,
    model_from_matrix,
    solve,
    solve_ilp,
    solve_lp,
)


def _independent_feasibility(model, x_int):
    """D x = r' recomputed from the definition of D (Section 4.1), not from the matrix; J at 1, x binary."""
    n_or = model.space.n_oriented
    quads = model.quadrangles
    activity = np.repeat(x_int[:n_or], 3)  # triangle T is +1 in its flags 3T, 3T+1, 3T+2
    np.subtract.at(activity, quads.plus_flag, x_int[n_or:])  # quadrangle {T, S} on e: -1 in (T, e) and (S, e)
    np.subtract.at(activity, quads.minus_flag, x_int[n_or:])
    return (
        np.array_equal(activity, model.rhs)
        and set(np.unique(x_int)) <= {0, 1}
        and bool(np.all(x_int[model.fixed] == 1))
    )


# ------------------------------------------------------------- flat square
@pytest.mark.parametrize("shape, max_edge_sq", [((4, 4, 1), 2), ((4, 4, 1), 3), ((2, 2, 2), 5)])
def test_flat_rectangle_inward_has_integral_optimum_zero(shape, max_edge_sq):
    space = TriangleSpace(shape, max_edge_sq)
    width = min(shape[0], shape[1])
    boundary = rectangle(space, width, width, conormal="inward")
    model = build_model(space, boundary, "willmore")
    result = solve_lp(model)
    assert result.status == "optimal"
    assert abs(result.objective) < 1e-9
    report = result.integrality
    assert report.integral and report.vertex_proved and report.feasible
    assert not report.fractional
    x_int = np.round(result.x).astype(np.int64)
    assert np.max(np.abs(result.x - x_int)) <= 1e-6
    assert _independent_feasibility(model, x_int)
    # Objective recomputed from the rounded point; every selected triangle lies in z = 0 and the
    # triangles cover the square's area exactly once (sum of signed z-normals = 2 * area).
    assert abs(float(model.cost @ x_int)) < 1e-9
    z = space.points[space.oriented_vertices(result.triangles)][..., 2]
    assert np.all(z == 0)
    normals = space.integer_normals(result.triangles)
    assert int(normals[:, 2].sum()) == 2 * width * width
    assert "integral" in result.summary()


def test_cup_is_integral_and_its_boundary_matches():
    space = TriangleSpace((2, 2, 2), 3)
    model = build_model(space, rectangle(space, 2, 2, conormal="up"))
    result = solve_lp(model)
    assert result.status == "optimal" and result.integrality.integral
    x_int = np.round(result.x).astype(np.int64)
    assert _independent_feasibility(model, x_int)
    # The chain boundary B x of the triangle part is the prescribed curve r (eq. 1).
    from tumcheck.matrices import constraint_matrix_b

    B = constraint_matrix_b(space).matrix.toarray().astype(np.int64)
    assert np.array_equal(B @ x_int[: space.n_oriented], rhs_b(model.boundary))


def test_ipm_with_crossover_gives_the_same_vertex_objective():
    space = TriangleSpace((2, 2, 1), 3)
    model = build_model(space, rectangle(space, 2, 2, conormal="up"))
    simplex, ipm = solve_lp(model), solve_lp(model, method="ipm")
    assert simplex.status == ipm.status == "optimal"
    assert abs(simplex.objective - ipm.objective) < 1e-7
    assert ipm.integrality.vertex_proved


def test_minimal_surface_lp_of_section_2_2():
    space = TriangleSpace((2, 2, 1), 2)
    boundary = rectangle(space, 2, 2, conormal="inward")
    model = build_model(space, boundary, "area", formulation="B")
    assert model.matrix.kind == "B" and model.n_cols == space.n_oriented
    result = solve_lp(model)
    assert result.status == "optimal" and result.integrality.integral
    assert abs(result.objective - 4.0) < 1e-9  # the flat 2 x 2 square
    without_conormal = solve_lp(build_model(space, boundary, "area", formulation="B", fix_conormal=False))
    assert abs(without_conormal.objective - 4.0) < 1e-9
    with pytest.raises(InputError, match="energy 'area'"):
        build_model(space, boundary, "willmore", formulation="B")


# ------------------------------------------------------------ infeasible
def test_unspannable_boundary_is_reported_infeasible_with_a_reason():
    # Conormal triangles outside a loop in a plane: no planar chain has this boundary
    # (flat folds dropped, so the outside triangle cannot be cancelled by its reverse).
    space = TriangleSpace((4, 4, 0), 2)
    boundary = parse_boundary(space, "rect:2x2+1+1", "outward")
    model = build_model(space, boundary, "willmore", drop_flat_folds=True)
    lp = solve_lp(model)
    assert lp.status == "infeasible" and lp.x is None
    assert "no surface in the dictionary spans" in lp.message
    assert "Farkas certificate" in lp.message and "verified exactly" in lp.message
    ilp = solve_ilp(model)
    assert ilp.status == "infeasible" and "ILP" in ilp.message
    # With flat folds the outside triangle can be folded back: feasible again.
    assert solve_lp(build_model(space, boundary, "willmore")).status == "optimal"


# ------------------------------------------------------- vertex checking
def _custom_model(columns, rhs, cost, fixed=()):
    """A model on an arbitrary small integer matrix (labels from a dummy space)."""
    matrix = sp.csc_array(np.array(columns, dtype=np.int64).T)
    n_cols = matrix.shape[1]
    space = TriangleSpace((2, 2, 0), 2)
    assert n_cols <= space.n_oriented
    labelled = LabelledMatrix(matrix.astype(np.int8), "B", space)
    return model_from_matrix(labelled, rhs, cost, fixed)


def test_exact_vertex_proof_on_an_odd_cycle():
    # x0 + x1 = x1 + x2 = x0 + x2 = 1 forces x = (1/2, 1/2, 1/2): the textbook fractional vertex.
    model = _custom_model([[1, 0, 1], [1, 1, 0], [0, 1, 1], [1, 0, 0]], [1, 1, 1], [1.0, 1.0, 1.0, 5.0])
    result = solve_lp(model)
    assert result.status == "optimal"
    report = result.integrality
    assert not report.integral and report.vertex_proved and report.feasible
    assert report.exact_values == {0: Fraction(1, 2), 1: Fraction(1, 2), 2: Fraction(1, 2)}
    assert report.support_rank == 3
    assert "FRACTIONAL vertex" in report.message
    text = result.summary()
    assert "x[0] = 1/2" in text and "integral:" not in text
    # The only integer point is x = (0, 0, 1, 1), of cost 6 against the LP's 3/2.
    gap, ilp = integrality_gap(model, result)
    assert ilp.status == "optimal" and ilp.integrality.integral
    assert np.array_equal(np.round(ilp.x), [0, 0, 1, 1])
    assert abs(gap.lp_objective - 1.5) < 1e-9 and abs(gap.ilp_objective - 6.0) < 1e-9 and gap.proven
    assert gap.lp_fractional == 3 and "LP 1.5 (" in str(gap) and ", 3 fractional entries)" in str(gap)


def test_a_gap_report_without_an_lp_point_says_what_stopped_and_invents_no_counts():
    from tumcheck.solve.result import GapReport

    stopped = GapReport(None, None, "time_limit", "time_limit", 60.5, 60.5, None, None, False)
    text = str(stopped)
    assert text.startswith("integrality gap: LP time_limit (60.50 s), ILP time_limit (60.50 s, not proven)")
    assert "fractional" not in text and "nodes" not in text and "None" not in text and text.endswith("gap n/a")


def test_non_vertex_point_is_not_called_a_vertex():
    # Columns 0 and 3 are equal: the point (1/4, 1/2, 1/2, 1/4) is feasible but not a vertex.
    model = _custom_model([[1, 0, 1], [1, 1, 0], [0, 1, 1], [1, 0, 1]], [1, 1, 1], [1.0] * 4)
    report = check_integrality(model, np.array([0.25, 0.5, 0.5, 0.25]))
    assert not report.vertex_proved and not report.integral
    assert "dependent" in report.message and report.support_rank == 3


def test_rounded_point_violating_rows_is_not_integral():
    model = _custom_model([[1, 0, 1], [1, 1, 0], [0, 1, 1]], [1, 1, 1], [1.0] * 3)
    report = check_integrality(model, np.array([1.0, 0.0, 0.0]))
    assert not report.integral and not report.feasible
    assert "violates" in report.message


def test_near_integral_entries_are_recomputed_exactly():
    # x = (1 - 1e-9, 1e-9) rounds; a genuinely fractional pair must come out exact.
    model = _custom_model([[1, 1], [1, -1]], [1, 0], [1.0, 1.0])
    report = check_integrality(model, np.array([0.5 + 1e-9, 0.5 - 1e-9]))
    assert report.vertex_proved and report.exact_values == {0: Fraction(1, 2), 1: Fraction(1, 2)}
    assert report.max_deviation < 1e-8


@settings(max_examples=40, deadline=None)
@given(
    st.integers(1, 6).flatmap(
        lambda n: st.tuples(
            st.lists(st.lists(st.integers(-2, 2), min_size=n, max_size=n), min_size=1, max_size=7),
            st.lists(st.integers(-3, 3), min_size=7, max_size=7),
        )
    )
)
def test_exact_solve_agrees_with_sympy(data):
    rows, rhs_all = data
    matrix = sympy.Matrix(rows)
    rhs = rhs_all[: len(rows)]
    result = exact_solve(np.array(rows), rhs)
    assert result.rank == matrix.rank()
    augmented = matrix.row_join(sympy.Matrix(rhs))
    assert result.consistent == (augmented.rank() == matrix.rank())
    if result.solution is not None:
        assert matrix * sympy.Matrix([sympy.Rational(v.numerator, v.denominator) for v in result.solution]) == (
            sympy.Matrix(rhs)
        )
    else:
        assert not result.consistent or result.rank < matrix.cols


def test_exact_duals_prove_optimality_of_an_integral_optimum():
    space = TriangleSpace((2, 2, 1), 3)
    model = build_model(space, rectangle(space, 2, 2, conormal="up"))
    cost = [Fraction(round(c * 1000), 1000) for c in model.cost]
    model = model.with_cost(np.array([float(c) for c in cost]))
    result = solve_lp(model, keep_basis=True)
    y = exact_duals(model, result.basis, cost)
    A = model.matrix.matrix.toarray().astype(np.int64)
    x = np.round(result.x).astype(np.int64)
    reduced = [cost[j] - sum(int(A[i, j]) * y[i] for i in np.flatnonzero(A[:, j])) for j in range(model.n_cols)]
    fixed = set(model.fixed.tolist())
    # Dual feasibility for the rounded primal vertex (the optimality conditions), exactly.
    assert all(d >= 0 for j, d in enumerate(reduced) if x[j] == 0 and j not in fixed)
    assert all(d <= 0 for j, d in enumerate(reduced) if x[j] == 1 and j not in fixed)
    primal = sum(cost[j] for j in np.flatnonzero(x))
    dual = sum(y[i] * int(model.rhs[i]) for i in range(model.n_rows)) + sum(
        d for j, d in enumerate(reduced) if x[j] == 1
    )
    assert primal == dual


# ----------------------------------------------------------- LP vs ILP
@pytest.mark.parametrize(
    "shape, max_edge_sq, spec, conormal",
    [((2, 2, 1), 2, "rect:2x2", "up"), ((2, 2, 2), 3, "loops:2x2@0:2", "toward"), ((2, 2, 1), 3, "rect:1x1+1+1", "up")],
)
def test_ilp_and_lp_agree_on_small_integral_cases(shape, max_edge_sq, spec, conormal):
    space = TriangleSpace(shape, max_edge_sq)
    model = build_model(space, parse_boundary(space, spec, conormal))
    lp = solve_lp(model)
    gap, ilp = integrality_gap(model, lp)
    assert lp.status == ilp.status == "optimal"
    assert ilp.integrality.integral and _independent_feasibility(model, np.round(ilp.x).astype(np.int64))
    assert lp.objective <= ilp.objective + 1e-7
    assert lp.integrality.integral
    assert abs(gap.absolute) < 1e-7 and gap.proven
    assert ilp.mip["nodes"] >= 0 and ilp.mip["gap"] <= 1e-9


def test_integrality_gap_on_a_fractional_instance():
    """A seeded cost on (2,2,1), max_edge_sq 3 whose LP optimum is half-integral: the ILP is strictly worse."""
    from tumcheck.fig5 import hunt_model

    spec = {
        "shape": [2, 2, 1],
        "max_edge_sq": 3,
        "boundary": "rect:1x1+1+1",
        "conormal": "up",
        "perturbation": {"kind": "relative", "scale": 1.0},
        "seed": 0,
    }
    model, _, _ = hunt_model(spec)
    lp = solve_lp(model)
    assert lp.status == "optimal" and not lp.integrality.integral and lp.integrality.vertex_proved
    assert lp.integrality.distinct_values == [Fraction(1, 2)]
    gap, ilp = integrality_gap(model, lp)
    assert ilp.status == "optimal" and ilp.integrality.integral
    assert gap.absolute > 1e-6 and gap.proven


# ---------------------------------------------------------------- limits
def test_memory_estimate_counts_and_refusal():
    space = TriangleSpace((2, 2, 1), 3)
    estimate = estimate_memory(space)
    D = constraint_matrix_d(space)
    assert (estimate.n_rows, estimate.n_cols, estimate.nnz) == (*D.shape, D.matrix.nnz)
    assert estimate_memory(space, ilp=True).bytes > estimate.bytes
    big = estimate_memory(TriangleSpace((6, 6, 3), 9))
    assert big.n_cols > 9_000_000 and big.gigabytes > 4
    with pytest.raises(InputError, match="refusing to build: estimated .* above the limit of 1 GB"):
        check_memory(big, 1.0)
    check_memory(estimate, 1.0)
    boundary = rectangle(space, 2, 2, conormal="up")
    with pytest.raises(InputError, match="refusing"):
        build_model(space, boundary, max_memory=1e-6)


def test_time_limits_are_reported_not_raised():
    from tumcheck.fig5 import hunt_model

    spec = {"shape": [3, 3, 2], "max_edge_sq": 3, "boundary": "rect:2x2", "conormal": "up", "seed": 0}
    model, _, _ = hunt_model(spec)
    lp = solve_lp(model, time_limit=0.0)
    assert lp.status == "time_limit" and "time limit of 0 s" in lp.message and lp.objective is None
    ilp = solve_ilp(model, time_limit=0.0)
    assert ilp.status == "time_limit" and "time limit" in ilp.message
    space = model.space
    result = solve(space, model.boundary, time_limit=1e-9)
    assert result.status == "time_limit"


def test_solve_reports_a_gap_only_when_fractional_and_ilp_on_request():
    space = TriangleSpace((2, 2, 1), 2)
    boundary = rectangle(space, 2, 2, conormal="up")
    lp = solve(space, boundary)
    assert lp.status == "optimal" and lp.gap is None and lp.method == "HiGHS dual simplex"
    ilp = solve(space, boundary, ilp=True)
    assert ilp.gap is not None and ilp.gap.proven and ilp.gap.absolute == 0.0
    assert abs(ilp.objective - lp.objective) < 1e-7
    assert "build" in ilp.timings and "solve" in ilp.timings


def test_an_integral_lp_optimum_solves_the_ilp_without_branch_and_cut():
    space = TriangleSpace((2, 2, 1), 3)
    boundary = rectangle(space, 2, 2, conormal="up")
    ilp = solve(space, boundary, ilp=True)
    assert ilp.status == "optimal" and ilp.integrality.integral
    assert ilp.method == "HiGHS dual simplex; LP optimum integral" and ilp.mip["nodes"] == 0
    assert ilp.message == "optimal ILP: the LP optimum is integral (exact check), so it solves the ILP"
    # HiGHS's own branch and cut on the same model agrees.
    branch_and_cut = solve_ilp(ilp.model, mip_gap=0.0)
    assert branch_and_cut.method == "HiGHS branch and cut"
    assert ilp.objective == pytest.approx(branch_and_cut.objective, rel=1e-9)


def test_bad_model_input_is_named():
    space = TriangleSpace((1, 1, 0), 2)
    D = constraint_matrix_d(space)
    with pytest.raises(InputError, match="cost vector has length 3"):
        model_from_matrix(D, np.zeros(D.shape[0]), [1.0, 2.0, 3.0])
    with pytest.raises(InputError, match="right-hand side entry 0 = 0.5"):
        model_from_matrix(D, np.full(D.shape[0], 0.5), np.zeros(D.shape[1]))
    with pytest.raises(InputError, match="fixed column"):
        model_from_matrix(D, np.zeros(D.shape[0]), np.zeros(D.shape[1]), fixed=[10**6])
    with pytest.raises(InputError, match="unknown LP method"):
        solve_lp(model_from_matrix(D, np.zeros(D.shape[0]), np.zeros(D.shape[1])), method="barrier")
    other = TriangleSpace((2, 2, 0), 2)
    with pytest.raises(InputError, match="belongs to"):
        build_model(space, rectangle(other, 1, 1))


def test_rhs_helpers_agree_with_the_model():
    space = TriangleSpace((2, 2, 1), 2)
    boundary = rectangle(space, 2, 2, conormal="up")
    model = build_model(space, boundary)
    assert np.array_equal(model.rhs, rhs_d(boundary))
    assert np.array_equal(model.fixed, boundary.fixed_triangles)
    assert np.all(model.lower[model.fixed] == 1) and model.lower.sum() == len(model.fixed)


def test_solve_builds_the_full_model_only():
    """Column generation is dispatched by tumcheck.methods, which imports both solvers; solve() refuses it."""
    space = TriangleSpace((2, 2, 1), 3)
    boundary = rectangle(space, 2, 2, conormal="up")
    with pytest.raises(InputError, match="solve_by_method"):
        solve(space, boundary, method="colgen")


def test_no_highs_banner_on_stdout():
    """tumcheck's solves keep stdout to their own output, whatever HiGHS prints at its first Highs()."""
    import subprocess
    import sys

    script = (
        "from tumcheck.lattice import TriangleSpace\n"
        "from tumcheck.boundary import rectangle\n"
        "from tumcheck.solve import build_model, solve_lp\n"
        "space = TriangleSpace((1, 1, 1), 2)\n"
        "result = solve_lp(build_model(space, rectangle(space, 1, 1, conormal='up')))\n"
        "print(result.status)\n"
    )
    done = subprocess.run([sys.executable, "-c", script], capture_output=True, text=True, check=True)
    assert done.stdout == "optimal\n"


def test_progress_shows_what_highs_runs(capsys):
    # A solve has no known total: with progress, a spinner on stderr names the solver and the model's size.
    space = TriangleSpace((2, 2, 1), 2)
    model = build_model(space, rectangle(space, 2, 2, conormal="up"))
    assert solve_lp(model, progress=True).status == "optimal"
    assert f"HiGHS dual simplex, {model.n_cols:,} columns: running" in capsys.readouterr().err
    assert solve_ilp(model, progress=True).status == "optimal"
    assert f"HiGHS branch and cut, {model.n_cols:,} columns: running" in capsys.readouterr().err
    solve_lp(model)
    assert "running" not in capsys.readouterr().err


def test_the_solve_spinner_counts_the_simplex_iterations_highs_reports():
    from tumcheck.solve import load_model, new_highs, run_interruptibly

    space = TriangleSpace((4, 4, 2), 5)
    model = build_model(space, parse_boundary(space, "circle:2", "up"))
    runs = []
    for label in ("HiGHS dual simplex, test", None, "HiGHS dual simplex, again"):
        highs = new_highs()
        load_model(highs, model)
        highs.setOptionValue("presolve", "off")
        seen = run_interruptibly(highs, label)
        runs.append((seen, highs.getInfo().simplex_iteration_count, highs.getInfo().objective_function_value))
    (seen, total, objective), (none, _, again), (seen_again, _, _) = runs
    assert none is None and 0 < seen <= total and seen_again == seen  # the callback left no trace on later runs
    assert objective == pytest.approx(38.0) and again == pytest.approx(38.0)

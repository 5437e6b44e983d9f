"""Solution methods for the LP relaxation (9) and the ILP (8): one dispatch above both solvers.

``"highs"`` builds the full model and hands it to HiGHS
(:func:`tumcheck.solve.solve`); ``"colgen"`` never builds it and solves by
row and column generation (:func:`tumcheck.colgen.solve_colgen`, and for the
ILP :func:`tumcheck.colgen.solve_ilp_colgen`); ``"symmetric"`` builds it and
solves the LP on the orbits of its lattice symmetries, then on the optimal
face (:func:`tumcheck.symmetry.solve_symmetric`); ``"orbits"`` builds the
same orbit LP from the lattice, one quadrangle per orbit, and never the full
model (:func:`tumcheck.orbit_lp.solve_orbit_lp`).  All return a
:class:`~tumcheck.solve.SolveResult` with the same exact integrality check,
and, when the LP optimum is fractional and ``gap`` is set, the comparison
with the ILP as ``result.gap``.  The dependency runs one way:
this module imports the solvers, :mod:`tumcheck.colgen` and
:mod:`tumcheck.symmetry` import :mod:`tumcheck.solve`, and
:mod:`tumcheck.solve` imports none of them.

>>> from tumcheck.boundary import rectangle
>>> from tumcheck.lattice import TriangleSpace
>>> space = TriangleSpace((2, 2, 1), 3)
>>> boundary = rectangle(space, 2, 2, conormal="up")
>>> [round(solve_by_method(space, boundary, method=m).objective, 9) for m in METHODS]
[18.0, 18.0, 18.0, 18.0]
"""

from __future__ import annotations

from typing import Literal

from tumcheck.errors import InputError
from tumcheck.lattice import TriangleSpace
from tumcheck.solve import GapReport, SolveResult, build_model, solve

__all__ = ["METHODS", "check_method_options", "solve_by_method"]

METHODS = ("highs", "colgen", "symmetric", "orbits")


def check_method_options(
    method: str,
    *,
    formulation: str = "D",
    lp_method: str = "simplex",
    keep_basis: bool = False,
    colgen_options: dict | None = None,
    sifting: float | None = None,
) -> None:
    """``InputError`` (one line) when ``method`` cannot honour the other options; nothing is built.

    Only the full model in HiGHS solves formulation B, by interior point, or
    keeps its basis; the growth options steer column generation alone.  The CLI
    calls this before it prints its plan, :func:`solve_by_method` before it solves.

    >>> check_method_options("orbits", formulation="B")
    Traceback (most recent call last):
    ...
    tumcheck.errors.InputError: method 'orbits' solves the D formulation (eqs. 8-10) with the dual simplex only
    """
    if method not in METHODS:
        raise InputError(f"unknown method {method!r}: expected one of {', '.join(repr(m) for m in METHODS)}")
    if sifting is not None and method != "orbits":
        raise InputError(
            "sifting starts the orbit LP built from the lattice from its cheapest columns: use it with method 'orbits'"
        )
    if sifting is not None:
        from tumcheck.orbit_lp import check_sifting

        check_sifting(sifting)
    if method != "colgen" and colgen_options:
        option = next(iter(colgen_options))
        raise InputError(f"{option} steers column generation: use it with method 'colgen'")
    if method != "highs" and (formulation != "D" or lp_method != "simplex"):
        raise InputError(f"method {method!r} solves the D formulation (eqs. 8-10) with the dual simplex only")
    if method in ("symmetric", "orbits") and keep_basis:
        raise InputError(f"method {method!r} keeps no basis of the full model (a face exploration needs one)")


def solve_by_method(
    space: TriangleSpace,
    boundary,
    energy: str = "willmore",
    *,
    method: Literal["highs", "colgen", "symmetric", "orbits"] = "highs",
    ilp: bool = False,
    formulation: Literal["D", "B"] = "D",
    drop_flat_folds: bool = False,
    lp_method: Literal["simplex", "ipm"] = "simplex",
    time_limit: float | None = None,
    gap: bool = True,
    max_memory: float | None = None,
    progress: bool = False,
    verbose: bool = False,
    keep_basis: bool = False,
    sifting: float | None = None,
    **colgen_options,
) -> SolveResult:
    """The LP (and with ``ilp`` the ILP) by ``method``; the other arguments as in :func:`tumcheck.solve.solve`.

    ``colgen_options`` (e.g. ``flat_depth``, ``partners_per_leak``) go to
    :func:`tumcheck.colgen.solve_colgen`; they are refused with ``"highs"``.
    ``max_memory`` bounds the full model's build (with ``"symmetric"``, the
    build and the orbit LP: :func:`tumcheck.symmetry.estimate_symmetric_memory`;
    with ``"orbits"``, :func:`tumcheck.orbit_lp.estimate_orbit_memory`);
    column generation builds only its region and ignores it.  ``verbose`` shows HiGHS's log on the full model.
    ``keep_basis`` keeps the full model's optimal basis on the LP result (for
    :func:`tumcheck.faces.explore_face`).  ``sifting`` goes to
    :func:`tumcheck.orbit_lp.solve_orbit_lp` (``"orbits"`` only).
    """
    check_method_options(
        method,
        formulation=formulation,
        lp_method=lp_method,
        keep_basis=keep_basis,
        colgen_options=colgen_options,
        sifting=sifting,
    )
    if method == "orbits":
        from tumcheck.orbit_lp import solve_orbit_lp

        options = dict(drop_flat_folds=drop_flat_folds, time_limit=time_limit, max_memory=max_memory, sifting=sifting)
        return solve_orbit_lp(space, boundary, energy, ilp=ilp, progress=progress, verbose=verbose, **options)
    if method in ("highs", "symmetric"):
        full_model = _solve_symmetric if method == "symmetric" else solve
        return full_model(
            space,
            boundary,
            energy,
            ilp=ilp,
            formulation=formulation,
            drop_flat_folds=drop_flat_folds,
            lp_method=lp_method,
            time_limit=time_limit,
            gap=gap,
            max_memory=max_memory,
            progress=progress,
            verbose=verbose,
            keep_basis=keep_basis,
        )
    from tumcheck.colgen import solve_colgen, solve_ilp_colgen

    options = dict(drop_flat_folds=drop_flat_folds, time_limit=time_limit, progress=progress, **colgen_options)
    lp = None if ilp else solve_colgen(space, boundary, energy, **options)
    if lp is not None and not (gap and lp.status == "optimal" and not lp.integrality.integral):
        return lp
    integer = solve_ilp_colgen(space, boundary, energy, **options)
    details = integer.details
    integer.gap = GapReport(
        details.get("lp_objective"),
        integer.objective,
        "optimal" if details.get("lp_objective") is not None else integer.status,
        integer.status,
        integer.timings.get("lp", integer.timings.get("total", 0.0)),
        integer.timings.get("total", 0.0),
        len(lp.integrality.fractional) if lp is not None and lp.integrality else details.get("lp_fractional"),
        integer.mip["nodes"] if integer.mip else None,
        integer.status == "optimal" and bool(integer.integrality and integer.integrality.integral),
    )
    if lp is None:
        return integer
    lp.gap = integer.gap
    return lp


def _solve_symmetric(
    space,
    boundary,
    energy,
    *,
    ilp,
    formulation,
    drop_flat_folds,
    lp_method,
    time_limit,
    gap,
    max_memory,
    progress,
    verbose,
    keep_basis,
) -> SolveResult:
    """``method="symmetric"``: the full model, solved through its orbit LP (:mod:`tumcheck.symmetry`)."""
    import time

    from tumcheck.solve import check_memory
    from tumcheck.symmetry import estimate_symmetric_memory, solve_symmetric

    # The largest group the box allows gives the least memory the method can need; once the group is
    # known, solve_symmetric checks again with its order.
    check_memory(estimate_symmetric_memory(space), max_memory)
    start = time.perf_counter()
    model = build_model(space, boundary, energy, formulation, drop_flat_folds, progress=progress)
    left = None if time_limit is None else time_limit - (time.perf_counter() - start)
    return solve_symmetric(
        model, ilp=ilp, gap=gap, time_limit=left, progress=progress, verbose=verbose, max_memory=max_memory
    )

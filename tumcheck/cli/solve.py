"""``tumcheck solve``: the LP relaxation (9) (and the ILP (8)) for a boundary, checked exactly.

Every option is checked before anything is printed; the answer is certified (:func:`_certify_solution`), its
optimal face optionally explored (:func:`_explore_face`), and with ``--out`` written with its mesh and picture.
"""

from __future__ import annotations

import argparse
from pathlib import Path

import numpy as np

from tumcheck.cli.common import _add_memory_option, _add_space_options, _memory_limit
from tumcheck.instances import RESTRICTED_METHODS
from tumcheck.orbit_lp import DEFAULT_SIFTING

_AUTO_PROGRESS_COLUMNS = 200_000


_BOUNDARY_EXAMPLE = (
    'a JSON file holds {"name": "unit square", "curves": [[[0,0,0],[1,0,0],[1,1,0],[0,1,0],[0,0,0]]], '
    '"conormal": "inward"} (closed curves of lattice points, last point = first; instead of "conormal" a file may '
    'list "conormal_triangles"; the format is documented in tumcheck.boundary)'
)


def _add_solve(sub) -> None:
    from tumcheck.boundary import CONORMAL_HELP, SPEC_HELP

    p = sub.add_parser(
        "solve",
        help="solve the LP relaxation (9) (and the ILP (8)) for a boundary; check integrality",
        description="Build the model of a triangle space and a boundary, solve its LP relaxation (9) with HiGHS "
        "(or by column generation) and check the answer exactly: integral, or a vertex with fractional entries.",
        epilog="examples:\n"
        "  tumcheck solve --shape 2 2 1 --max-edge-sq 2 --boundary rect:2x2 --conormal up\n"
        "  tumcheck solve --shape 4 4 2 --max-edge-sq 9 --boundary circle:2 --conormal up --ilp --out result/\n"
        "  tumcheck solve --shape 8 8 2 --max-edge-sq 9 --boundary rect:4x4+2+2 --conormal up --method colgen",
        formatter_class=argparse.RawDescriptionHelpFormatter,
    )
    _add_space_options(p)
    p.add_argument("--boundary", required=True, metavar="SPEC", help=f"{SPEC_HELP}; {_BOUNDARY_EXAMPLE}")
    p.add_argument(
        "--conormal", default=None, metavar="KEYWORD", help=f"{CONORMAL_HELP} (default: inward; saddle: centroid)"
    )
    p.add_argument(
        "--energy",
        choices=["willmore", "area", "willmore+area"],
        default="willmore",
        help="column costs: the discrete Willmore energy of eq. (5) on the quadrangles (default), the triangle "
        "areas, or their sum",
    )
    p.add_argument("--formulation", choices=["D", "B"], default="D", help="D: eqs. (8)-(10); B: Section 2.2 (area)")
    p.add_argument(
        "--ilp", action="store_true", help="also solve the ILP (8): an integral LP optimum solves it, else HiGHS MIP"
    )
    p.add_argument(
        "--method",
        choices=["highs", "colgen", "symmetric", "orbits"],
        default="highs",
        help="the full model in HiGHS; column generation; the full model solved on the orbits of its lattice "
        "symmetries, then on its optimal face (same certificate); or 'orbits': the same orbit LP built from the "
        "lattice, one quadrangle per orbit, never the full model (certified like column generation)",
    )
    p.add_argument(
        "--lp-method", choices=["simplex", "ipm"], default="simplex", help="dual simplex, or IPM + crossover"
    )
    p.add_argument(
        "--flat-depth",
        type=int,
        metavar="N",
        help="colgen: when the restricted LP needs a triangle outside the region built so far (a 'leak': the "
        "boundary's flow of flags escapes through an edge whose other triangles are not in it), also add N steps "
        "of nearly flat continuation beyond it (default 0)",
    )
    p.add_argument(
        "--partners-per-leak",
        type=int,
        metavar="N",
        help="colgen: at each leak (see --flat-depth), add the N cheapest outside triangles on the leaking edge, "
        "1-8 (default 4)",
    )
    p.add_argument(
        "--no-symmetry",
        action="store_true",
        help="colgen: the plain master, not the master on the orbits of the instance's lattice symmetries",
    )
    p.add_argument(
        "--sift",
        type=float,
        nargs="?",
        const=DEFAULT_SIFTING,
        metavar="F",
        help="orbits: start the orbit LP from the cheapest fraction F (0 < F <= 1; default "
        f"{DEFAULT_SIFTING:g}) of its orbit columns and price the others in as its dual asks for them (sifting: "
        "less memory, the same proof; default: every column from the start)",
    )
    p.add_argument(
        "--time-limit",
        type=float,
        metavar="S",
        help="seconds for the build and the solves (the exact certificate of their answer or bound comes after)",
    )
    _add_memory_option(p)
    p.add_argument("--no-gap", action="store_true", help="do not solve the ILP when the LP optimum is fractional")
    p.add_argument(
        "--out",
        metavar="DIR",
        help="write surface.obj, surface.ply, surface.png, result.json and certificate.json (tumcheck verify "
        "re-checks it) here",
    )
    p.add_argument(
        "--explore-face",
        type=int,
        nargs="?",
        const=50,
        metavar="N",
        help="explore the LP's optimal face with exact duals and N random directions (default 50) besides +-e_j; "
        "with --out, a certificate for each fractional optimal vertex",
    )
    shown = p.add_mutually_exclusive_group()
    shown.add_argument("--progress", action="store_true", help="always show the build stages")
    shown.add_argument(
        "--quiet", action="store_true", help=f"no progress (default: shown above {_AUTO_PROGRESS_COLUMNS} columns)"
    )
    p.set_defaults(run=_run_solve)


def _run_solve(args) -> int:
    import json
    from pathlib import Path

    from tumcheck.colgen import MAX_PARTNERS_PER_LEAK
    from tumcheck.errors import InputError
    from tumcheck.fig5 import hunt_boundary
    from tumcheck.files import write_text
    from tumcheck.lattice import TriangleSpace
    from tumcheck.methods import check_method_options, solve_by_method
    from tumcheck.solve import check_memory, estimate_memory

    space = TriangleSpace(tuple(args.shape), args.max_edge_sq)
    check_method_options(args.method, sifting=args.sift)
    if args.method == "symmetric":
        from tumcheck.symmetry import estimate_symmetric_memory

        # The build and the orbit LP; checked again once the group is known.
        estimate = estimate_symmetric_memory(space)
    elif args.method == "orbits":
        from tumcheck.orbit_lp import estimate_orbit_memory

        estimate = estimate_orbit_memory(space, sifting=args.sift)  # checked again once the group is known
    else:
        estimate = estimate_memory(space, args.formulation, ilp=args.ilp)
    max_memory = _memory_limit(args)
    if args.method != "colgen":
        check_memory(estimate, max_memory)
    # Read the boundary and check every option before printing anything, so that bad input is one line.
    boundary = hunt_boundary(space, args.boundary, args.conormal)
    progress = args.progress or (not args.quiet and estimate.n_cols > _AUTO_PROGRESS_COLUMNS)
    energy = "area" if args.formulation == "B" else args.energy
    growth = {
        name: value
        for name, value in (
            ("flat_depth", args.flat_depth),
            ("partners_per_leak", args.partners_per_leak),
            ("symmetry", False if args.no_symmetry else None),
        )
        if value is not None
    }
    if growth and args.method != "colgen":
        option = {"symmetry": "--no-symmetry"}.get(next(iter(growth)), "--" + next(iter(growth)).replace("_", "-"))
        raise InputError(f"{option} steers column generation: use it with --method colgen")
    if args.time_limit is not None and not args.time_limit > 0:
        raise InputError(f"--time-limit must be positive, got {args.time_limit}")
    if args.flat_depth is not None and args.flat_depth < 0:
        raise InputError(f"--flat-depth {args.flat_depth}: must be 0 or more")
    if args.partners_per_leak is not None and not 1 <= args.partners_per_leak <= MAX_PARTNERS_PER_LEAK:
        raise InputError(f"--partners-per-leak {args.partners_per_leak}: must be from 1 to {MAX_PARTNERS_PER_LEAK}")
    if args.explore_face is not None and (args.ilp or args.formulation != "D" or args.explore_face < 0):
        raise InputError("--explore-face N (N >= 0) explores the LP relaxation's face: without --ilp, formulation D")
    if args.explore_face is not None and args.method != "colgen":
        growth["keep_basis"] = True  # the full model's basis, for the face (column generation keeps its own)
    check_method_options(
        args.method, formulation=args.formulation, lp_method=args.lp_method, keep_basis=growth.get("keep_basis", False)
    )
    # Every option is checked: now the plan is printed.
    if args.method == "colgen":
        print(f"{space}: the full model would need {estimate}; column generation builds only its region")
    elif args.method in ("symmetric", "orbits"):
        print(f"{space}: expected {estimate} with the largest group the box allows")
    else:
        print(f"{space}: expected {estimate}")
    print(boundary)
    result = solve_by_method(
        space,
        boundary,
        energy,
        ilp=args.ilp,
        method=args.method,
        formulation=args.formulation,
        drop_flat_folds=args.drop_flat_folds,
        lp_method=args.lp_method,
        time_limit=args.time_limit,
        gap=not args.no_gap,
        max_memory=max_memory,
        progress=progress,
        sifting=args.sift,
        **growth,
    )
    print(result.summary())
    certificate = _certify_solution(args, space, result)
    if args.explore_face is not None and result.status == "optimal":
        _explore_face(args, space, result, progress)
    if args.out and result.x is not None:
        from tumcheck.surface import SurfaceMesh, mesh_statistics, render_png, write_mesh

        out = Path(args.out)
        out.mkdir(parents=True, exist_ok=True)
        mesh = SurfaceMesh.from_result(result)
        stats = mesh_statistics(mesh)
        print(f"mesh: {stats}")
        written = [write_mesh(mesh, out / "surface.obj"), write_mesh(mesh, out / "surface.ply")]
        written.append(render_png(mesh, out / "surface.png", title=f"{boundary.name}, {space}"))
        report = result.integrality
        data = {
            "status": result.status,
            "message": result.message,
            "method": result.method,
            "objective": result.objective,
            "model": str(result.model),
            "timings": result.timings,
            "mip": result.mip,
            "integral": bool(report and report.integral),
            "vertex_proved": bool(report and report.vertex_proved),
            "check": report.message if report else None,
            "fractional": [
                {"column": c, "value": v, "exact": str(report.exact_values.get(c)), "label": label}
                for c, v, label in (report.fractional if report else [])
            ],
            "triangles": result.triangles.tolist(),
            "quadrangles": result.quadrangles.tolist(),
            "gap": result.gap.as_dict() if result.gap else None,
            "mesh": stats.as_dict(),
        }
        written.append(out / "result.json")
        write_text(out / "result.json", json.dumps(data, indent=1))
        if certificate is not None:
            from tumcheck.optimality import write_optimality_certificate

            written.append(write_optimality_certificate(certificate, out / "certificate.json"))
        print("wrote " + ", ".join(str(p) for p in written))
    elif args.out and certificate is not None:
        from tumcheck.optimality import write_optimality_certificate

        print(f"wrote {write_optimality_certificate(certificate, Path(args.out) / 'certificate.json')}")
    return 0 if result.status == "optimal" else 1


def _solve_spec(args, space) -> dict:
    """The parameters that rebuild ``tumcheck solve``'s model (certificates carry them)."""
    boundary = args.boundary
    if boundary.endswith(".json"):
        boundary = str(Path(boundary).resolve())
    return {
        "shape": list(space.shape),
        "max_edge_sq": space.max_edge_sq,
        "boundary": boundary,
        "conormal": args.conormal,
        "energy": args.energy,
        "drop_flat_folds": bool(args.drop_flat_folds),
        "formulation": args.formulation,
    }


def _certify_solution(args, space, result):
    """The optimality certificate of an optimal answer (its claim printed), or ``None`` without one."""
    from tumcheck.optimality import STOPPED, describe, optimality_certificate

    optimal = result.status == "optimal" and result.integrality is not None
    if result.dual is None or not (optimal or result.status in STOPPED):
        return None  # (a run stopped before its first solve carries no dual)
    spec = _solve_spec(args, space)
    if args.method in RESTRICTED_METHODS:
        spec.update(method=args.method, quadrangle_ids=np.asarray(result.details["quadrangle_ids"]).tolist())
    try:
        certificate = optimality_certificate(result, spec)
    except ValueError as exc:  # e.g. a fractional point whose vertex was not proved: nothing more is claimed
        print(f"not certified: {exc}")
        return None
    label = "certified" if certificate["point"] is not None else "proven bound"
    print(f"{label}: " + describe(certificate) + ("" if args.out else " (--out writes the certificate)"))
    return certificate


def _explore_face(args, space, result, progress: bool) -> None:
    """``solve --explore-face``: the optimal face's vertices, exactly; with ``--out`` a certificate per tie."""
    from pathlib import Path

    from tumcheck.faces import explore_face
    from tumcheck.ties import face_certificates, strict_gap_certificate, write_certificate

    spec = _solve_spec(args, space)
    lp = result
    if args.method == "colgen":
        from tumcheck.colgen.face import explore_colgen_face

        # The restricted model's optimal face is a face of the full one once an exact dual prices every
        # quadrangle outside it (tumcheck.colgen.face): certify, then explore.
        found = explore_colgen_face(
            space,
            result.model.boundary,
            args.energy,
            drop_flat_folds=bool(args.drop_flat_folds),
            directions=args.explore_face,
            time_limit=args.time_limit,
            face_time_limit=args.time_limit,
            progress=progress,
            colgen_result=result,
        )
        print(found.message)
        if found.face is None or not found.certified:
            print("optimal face not determined for the whole dictionary: nothing is claimed about it")
            return
        lp, face = found.lp, found.face
        spec.update(method="colgen", quadrangle_ids=found.quadrangle_ids.tolist())
        print("face of the restricted model (all triangles, certified quadrangles): a face of the full optimal face")
    else:
        face = explore_face(lp, directions=args.explore_face, progress=True, time_limit=args.time_limit)
    print(face.summary())
    if not args.out:
        return
    out = Path(args.out)
    certificates = face_certificates(face, spec)
    for k, certificate in enumerate(certificates):
        path = write_certificate(certificate, out / f"tie-{k}.json")
        print(f"wrote {path} (tie: fractional optimal vertex {k} and an integral optimum of the same value)")
    if face.fractional_vertices and not certificates:
        try:
            path = write_certificate(strict_gap_certificate(spec, model=lp.model, cost=face.cost), out / "gap.json")
            print(f"wrote {path} (strict integrality gap)")
        except ValueError as exc:
            print(f"no certificate: no integral point found on the face, and no strict gap proved ({exc})")

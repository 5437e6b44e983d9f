"""Benchmark: the LP relaxation (9) through its orbit LP (``--method symmetric``, ``orbits``) against HiGHS.

Each solver runs in its own fresh process, from the same parameters, on the
hemisphere problem (``circle:R`` in ``(2R, 2R, R)``, conormal ``up``) and the
squares with conormal ``up``:

* **symmetric** -- :func:`tumcheck.symmetry.solve_symmetric` after the build:
  the lattice symmetries found and checked, the orbit LP, the LP on its
  optimal face, the exact integrality check, and the optimality certificate
  (:func:`tumcheck.optimality.optimality_certificate`, checked when made);
* **orbits** -- :func:`tumcheck.orbit_lp.solve_orbit_lp`: the same orbit LP
  built from the lattice, one quadrangle per orbit, without the full model,
  then the face and the certificate of its restricted model (the exact
  pricing of every other quadrangle included);
* **sifted** -- the same with ``sifting`` (``--sift``, default 0.5): the orbit
  LP starts from the cheapest orbit columns and prices the others in;
* **HiGHS** -- its dual simplex on the full model (:func:`tumcheck.solve.solve_lp`)
  after the same build, with the same exact check and certificate.

Both times run from the build on.  A peer stopped by ``--timeout`` gives a
lower bound on the ratio.  The optima must agree to 1e-9 relative; an
integral LP optimum is the ILP's (8).

Usage::

    python bench/bench_symmetry.py                          # the instances below, one run each
    python bench/bench_symmetry.py --only circle:5 --timeout 900
    python bench/bench_symmetry.py --repeats 3 --only circle:3 --max-edge-sq 5
    python bench/bench_symmetry.py --solvers orbits symmetric --only circle:4 --max-edge-sq 9
    python bench/bench_symmetry.py --solvers sifted orbits --max-edge-sq 5 9 13
    python bench/bench_symmetry.py --solvers sifted orbits --instance 8,8,4:9:circle:4
"""

from __future__ import annotations

import argparse
import json
import statistics
import sys
import time
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))

from bench_colgen import _peak_gb, in_fresh_process, machine_load, with_cpu  # noqa: E402

INSTANCES = [
    ("circle:2", (4, 4, 2), 5),
    ("rect:4x4", (4, 4, 2), 5),
    ("circle:3", (6, 6, 3), 5),
    ("circle:2", (4, 4, 2), 9),
    ("circle:4", (8, 8, 4), 5),
    ("rect:8x8", (8, 8, 4), 5),
    ("circle:2", (4, 4, 2), 13),
    ("circle:5", (10, 10, 5), 5),
    ("circle:3", (6, 6, 3), 9),
]


def run(solver: str, spec: str, shape, m: int, sifting: float = 0.5) -> dict:
    from tumcheck.boundary import parse_boundary
    from tumcheck.lattice import TriangleSpace
    from tumcheck.optimality import optimality_certificate
    from tumcheck.solve import build_model, solve_lp
    from tumcheck.symmetry import solve_symmetric

    start = time.perf_counter()
    space = TriangleSpace(tuple(shape), m)
    boundary = parse_boundary(space, spec, "up")
    record = {"shape": list(shape), "max_edge_sq": m, "boundary": spec, "conormal": "up"}
    if solver in ("orbits", "sifted"):
        from tumcheck.orbit_lp import solve_orbit_lp

        build = 0.0
        result = solve_orbit_lp(space, boundary, sifting=sifting if solver == "sifted" else None)
        record.update(method="orbits", quadrangle_ids=result.details["quadrangle_ids"].tolist())
        n_cols = space.n_oriented + result.details["dictionary_quadrangles"]
    else:
        model = build_model(space, boundary)
        build = time.perf_counter() - start
        result = solve_symmetric(model, gap=False) if solver == "symmetric" else solve_lp(model)
        n_cols = model.n_cols
    certificate = None
    if result.status == "optimal":
        certificate = optimality_certificate(result, record)
    row = {
        "solver": solver,
        "status": result.status,
        "objective": result.objective,
        "integral": bool(result.integrality and result.integrality.integral),
        "certified_gap": None if certificate is None else certificate["gap_float"],
        "build": build,
        "total": time.perf_counter() - start,
        "peak_gb": _peak_gb(),
        "n_cols": n_cols,
    }
    details = getattr(result, "details", {})
    for key in ("symmetries", "column_orbits", "row_orbits", "face_columns", "face_quadrangles", "sifting"):
        if key in details:
            row[key] = details[key]
    for key in ("symmetries", "orbits", "orbit_lp", "face", "face_lp"):
        if key in result.timings:
            row[f"{key}_seconds"] = result.timings[key]
    return row


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--only", nargs="+", help="boundary specs to run, e.g. circle:2 rect:4x4")
    parser.add_argument(
        "--instance",
        action="append",
        metavar="NX,NY,NZ:M:SPEC",
        help="run this instance instead of the list (repeatable), e.g. 8,8,4:9:circle:4",
    )
    parser.add_argument("--max-edge-sq", type=int, nargs="+", help="only these max_edge_sq")
    parser.add_argument("--repeats", type=int, default=1, help="fresh runs per solver and instance (median)")
    parser.add_argument("--timeout", type=float, default=900.0, help="seconds per run (the peer's bound)")
    parser.add_argument(
        "--solvers",
        nargs="+",
        choices=["symmetric", "orbits", "sifted", "highs"],
        default=["symmetric", "orbits", "highs"],
    )
    parser.add_argument("--sift", type=float, default=0.5, help="the fraction the sifted orbit LP starts from")
    parser.add_argument("--json", help="write the numbers here (rewritten after every instance)")
    args = parser.parse_args(argv)
    rows = [
        r
        for r in INSTANCES
        if (not args.only or r[0] in args.only) and (not args.max_edge_sq or r[2] in args.max_edge_sq)
    ]
    if args.instance:
        rows = []
        for text in args.instance:
            shape, m, spec = text.split(":", 2)
            rows.append((spec, tuple(int(n) for n in shape.split(",")), int(m)))
    print(machine_load())
    records = []
    for spec, shape, m in rows:
        runs = {}
        for solver in args.solvers:
            got = [
                in_fresh_process(with_cpu, run, solver, spec, shape, m, args.sift, timeout=args.timeout)
                for _ in range(args.repeats)
            ]
            runs[solver] = got
        line = f"{spec} in {shape}, max_edge_sq {m}:"
        medians = {}
        for solver, got in runs.items():
            done = [g for g in got if g.get("status") == "optimal"]
            if done:
                medians[solver] = statistics.median(g["total"] for g in done)
                g = done[0]
                face = g.get("face_columns", g.get("face_quadrangles"))
                extra = (
                    f", {len(g.get('symmetries', []))} symmetries, {g.get('column_orbits')} column orbits, face "
                    f"{face} {'columns' if solver == 'symmetric' else 'quadrangles'}"
                    if solver != "highs"
                    else ""
                )
                line += (
                    f"\n  {solver:<9} {medians[solver]:8.2f} s (median of {len(done)}; CPU {g['cpu']:.1f} s), peak "
                    f"{max(x['peak_gb'] for x in done):.2f} GB, LP {g['objective']:.10g}"
                    f"{' integral' if g['integral'] else ''}, certified within {g['certified_gap']:.3g}{extra}"
                )
            else:
                line += f"\n  {solver:<9} {got[0].get('status')} (timeout {args.timeout:g} s)"
        for mine in ("symmetric", "orbits", "sifted"):
            if mine not in medians:
                continue
            sym = next(g for g in runs[mine] if g.get("status") == "optimal")
            candidates = ("highs", "symmetric", "orbits") if mine == "sifted" else ("highs", "symmetric")
            peers = [p for p in candidates if p != mine and p in runs]
            for peer_name in peers:
                if peer_name in medians:
                    peer = next(g for g in runs[peer_name] if g.get("status") == "optimal")
                    same = abs(peer["objective"] - sym["objective"]) <= 1e-9 * max(1.0, abs(peer["objective"]))
                    line += (
                        f"\n  {mine} against {peer_name}: {medians[peer_name] / medians[mine]:.2f}x the time, "
                        f"{peer['peak_gb'] / sym['peak_gb']:.2f}x less memory, same optimum: {same}"
                    )
                elif peer_name == "highs":
                    line += f"\n  {mine}: ratio > {args.timeout / medians[mine]:.2f}x (HiGHS did not finish)"
        print(line, flush=True)
        records.append({"instance": [spec, list(shape), m], "runs": runs})
        if args.json:
            Path(args.json).write_text(json.dumps(records, indent=1))
    print(machine_load())
    return 0


if __name__ == "__main__":
    sys.exit(main())

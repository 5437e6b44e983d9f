"""Benchmark: the Willmore ILP (8) at high definition, proven optimal by column generation, beside the smooth energy.

Instances: the hemisphere problem -- a digitized circle of radius ``R`` (2 to
5) in the plane ``z = 0`` of the box ``(2R, 2R, R)``, conormal ``up`` (the
round hemisphere leaves its equator vertically) -- and the ``4 x 4`` and
``8 x 8`` squares with conormal ``up`` in ``(4, 4, 2)`` and ``(8, 8, 4)`` (the
second is the first at twice the resolution), each at ``max_edge_sq`` 5, 9
and 13.  For each, in a fresh process:

* :func:`tumcheck.colgen.solve_ilp_colgen` (LP by row/column generation,
  reduced-cost fixing, root {0, 1/2}-cuts, HiGHS branch and cut), with a time
  limit: the dictionary's columns, the LP's generated columns, LP and ILP
  values, the gap and the share the cuts closed, time and peak memory;
* HiGHS's branch and cut on the full model (:func:`tumcheck.solve.solve_ilp`)
  where the full model has at most ``--full-max`` quadrangles.

The smooth reference for the hemisphere: eq. (5) approximates ``int ((k1 +
k2) / 2)^2 dA`` (``tumcheck.energy``, sphere table: icospheres settle near
``1.015 * 4 pi``), which is ``2 pi`` on a round hemisphere of any radius.  The
squares have no closed-form smooth reference; the ILP values along
``(4, 4, 2)`` -> ``(8, 8, 4)`` show whether the discrete optimum settles.

Usage::

    python bench/bench_highdef.py --json highdef.json                # everything (hours at the largest sizes)
    python bench/bench_highdef.py --only circle:2 circle:3 --max-edge-sq 5 9
    python bench/bench_highdef.py --only rect:8x8 --max-edge-sq 5 --no-colgen   # HiGHS's MIP alone
"""

from __future__ import annotations

import argparse
import json
import math
import sys
import time
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))

from bench_colgen import _peak_gb, add_growth_arguments, in_fresh_process, machine_load, with_cpu  # noqa: E402

from tumcheck.colgen.region import DEFAULT_FLAT_DEPTH, DEFAULT_PARTNERS_PER_LEAK  # noqa: E402

SMOOTH_HEMISPHERE = 2 * math.pi  # int ((k1 + k2) / 2)^2 dA over a round hemisphere, any radius


def instances(only=None, max_edge_sq=(5, 9, 13)):
    rows = []
    for m in max_edge_sq:
        for r in (2, 3, 4, 5):
            rows.append((f"circle:{r}", (2 * r, 2 * r, r), m))
        rows.append(("rect:4x4", (4, 4, 2), m))
        rows.append(("rect:8x8", (8, 8, 4), m))
    if only:
        rows = [row for row in rows if row[0] in only]
    return sorted(rows, key=lambda row: _size(row[1], row[2]))


def _size(shape, m) -> int:
    from tumcheck.colgen import full_d_bytes
    from tumcheck.lattice import TriangleSpace

    return full_d_bytes(TriangleSpace(shape, m))["quadrangles"]


def run_ilp_colgen(spec, shape, m, time_limit, growth=(DEFAULT_FLAT_DEPTH, DEFAULT_PARTNERS_PER_LEAK)) -> dict:
    from tumcheck.boundary import parse_boundary
    from tumcheck.colgen import full_d_bytes, solve_ilp_colgen
    from tumcheck.lattice import TriangleSpace

    start = time.perf_counter()
    space = TriangleSpace(tuple(shape), m)
    boundary = parse_boundary(space, spec, "up")
    result = solve_ilp_colgen(space, boundary, time_limit=time_limit, flat_depth=growth[0], partners_per_leak=growth[1])
    total = time.perf_counter() - start
    d = result.details
    sizes = full_d_bytes(space)
    proven = result.status == "optimal" and bool(result.integrality and result.integrality.integral)
    return {
        "solver": "colgen ILP",
        "status": result.status,
        "proven": proven,
        "columns": space.n_oriented + sizes["quadrangles"],
        "quadrangles": sizes["quadrangles"],
        "lp_generated": d.get("lp_generated_quadrangles", d.get("generated_quadrangles")),
        "lp_region": d.get("lp_region_triangles", d.get("region_triangles")),
        "kept": d.get("kept_quadrangles"),
        "lp": d.get("lp_objective", result.objective if result.status == "optimal" else None),
        "ilp": result.objective,
        "dual_bound": (result.mip or {}).get("dual_bound"),
        "bounds": d.get("bounds"),
        "root": d.get("root_bound"),
        "cuts": d.get("cuts"),
        "gap_closed": d.get("gap_closed"),
        "nodes": (result.mip or {}).get("nodes"),
        "total": total,
        "timings": result.timings,
        "peak_gb": _peak_gb(),
        "message": result.message,
    }


def run_ilp_highs(spec, shape, m, time_limit) -> dict:
    """HiGHS's branch and cut on the full model, from the build on (``tumcheck.solve.solve`` with ``ilp``
    would stop at an integral LP optimum instead)."""
    from tumcheck.boundary import parse_boundary
    from tumcheck.lattice import TriangleSpace
    from tumcheck.solve import build_model, solve_ilp

    start = time.perf_counter()
    space = TriangleSpace(tuple(shape), m)
    model = build_model(space, parse_boundary(space, spec, "up"))
    result = solve_ilp(model, time_limit=None if time_limit is None else time_limit - (time.perf_counter() - start))
    return {
        "solver": "HiGHS MIP (full model)",
        "status": result.status,
        "ilp": result.objective,
        "dual_bound": (result.mip or {}).get("dual_bound"),
        "total": time.perf_counter() - start,
        "peak_gb": _peak_gb(),
    }


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--only", nargs="+", help="boundary specs to run, e.g. circle:2 rect:4x4")
    parser.add_argument("--max-edge-sq", type=int, nargs="+", default=[5, 9, 13])
    parser.add_argument(
        "--skip", nargs="+", default=[], metavar="SPEC/M", help="instances to leave out, e.g. circle:2/5"
    )
    parser.add_argument("--time-limit", type=float, default=600.0, help="seconds per solver and instance")
    parser.add_argument("--full-max", type=float, default=1e7, help="largest full model (quadrangles) for HiGHS")
    parser.add_argument("--no-highs", action="store_true", help="column generation only")
    parser.add_argument("--no-colgen", action="store_true", help="HiGHS's MIP on the full model only")
    add_growth_arguments(parser)
    parser.add_argument("--json", help="write the numbers here (rewritten after every instance)")
    args = parser.parse_args(argv)
    if args.no_colgen and args.no_highs:
        parser.error("--no-colgen with --no-highs leaves nothing to run")
    rows = []
    for spec, shape, m in instances(args.only, args.max_edge_sq):
        if f"{spec}/{m}" in args.skip:
            continue
        print(f"\n{spec} in {shape}, max_edge_sq {m}, conormal up ({machine_load()})", flush=True)
        wait = args.time_limit + 300
        growth = (args.flat_depth, args.partners_per_leak)
        row = {"boundary": spec, "shape": list(shape), "max_edge_sq": m}
        if not args.no_colgen:
            mine = in_fresh_process(with_cpu, run_ilp_colgen, spec, shape, m, args.time_limit, growth, timeout=wait)
            row["colgen"] = mine
            if "solver" in mine:
                gap = None if mine["lp"] is None or mine["ilp"] is None else mine["ilp"] - mine["lp"]
                closed = "-" if mine["gap_closed"] is None else f"{100 * mine['gap_closed']:.0f} %"
                proven_value = spec.startswith("circle") and mine["ilp"] is not None
                smooth = f", ILP / 2 pi = {mine['ilp'] / SMOOTH_HEMISPHERE:.4f}" if proven_value else ""
                print(
                    f"  colgen: {mine['status']} (proven {mine['proven']}) in {mine['total']:.1f} s "
                    f"(CPU {mine['cpu']:.1f} s), "
                    f"peak {mine['peak_gb']:.2f} GB; {mine['columns']} columns, LP generated {mine['lp_generated']}, "
                    f"kept after fixing {mine['kept']}; LP {mine['lp']}, ILP {mine['ilp']}, gap {gap}, "
                    f"cuts {mine['cuts']} closed {closed}{smooth}; bounds {mine['bounds']}; {mine['message'][:160]}",
                    flush=True,
                )
            else:
                print(f"  colgen: {mine['status']}", flush=True)
        if not args.no_highs and _size(shape, m) <= args.full_max:
            peer = in_fresh_process(with_cpu, run_ilp_highs, spec, shape, m, args.time_limit, timeout=wait)
            row["highs"] = peer
            if "solver" in peer:
                print(
                    f"  HiGHS MIP on the full model: {peer['status']} {peer['ilp']} (dual bound {peer['dual_bound']}) "
                    f"in {peer['total']:.1f} s (CPU {peer['cpu']:.1f} s), peak {peer['peak_gb']:.2f} GB",
                    flush=True,
                )
            else:
                print(f"  HiGHS MIP on the full model: {peer['status']}", flush=True)
        rows.append(row)
        if args.json:
            Path(args.json).write_text(json.dumps(rows, indent=1, default=str))
    return 0


if __name__ == "__main__":
    sys.exit(main())

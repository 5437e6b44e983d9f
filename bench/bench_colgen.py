"""Benchmark: the LP relaxation (9) by row/column generation against CLP and HiGHS on the full model, in one run.

Each solver runs in its own fresh process (peak resident memory ``ru_maxrss``
is its own), from the same ``TriangleSpace`` parameters and boundary spec:

* **colgen** -- :func:`tumcheck.colgen.solve_colgen`: everything from the
  (lazy) triangle space to the checked answer, including the final pricing
  round over every quadrangle (``--final-pricing``, default ``exact``);
* **CLP** -- CLP's dual simplex (cylp) on the full D, the paper's solver;
* **HiGHS** -- HiGHS's dual simplex on the full D (:func:`tumcheck.solve.solve_lp`).

The peers' numbers are split into build (D and weights), load and solve; the
ratios are printed against both the peer's solve alone (conservative) and
its build + load + solve (end to end).  Optima must agree to 1e-9 relative.

``--ladder`` climbs richer and larger spaces (per-solver timeout
``--timeout`` seconds; a peer that runs out gives a lower bound on the
ratio).  ``--ilp`` compares the ILP pipeline (reduced-cost fixing, root
{0, 1/2}-cuts, branch and cut) with HiGHS's branch and cut on the full model
for the certified fractional instances in ``proofs/``.  ``--beyond-memory``
solves two spaces whose full D does not fit in this machine's memory (1.6e9
and 1.6e10 quadrangles); ``--extension zero`` sets the duals outside the
region to 0 instead of a third of each triangle's cost.

Usage::

    python bench/bench_colgen.py                   # the 1.8 M column instance: colgen vs CLP vs HiGHS
    python bench/bench_colgen.py --repeats 5       # the same, median of 5 fresh runs per solver and instance
    python bench/bench_colgen.py --repeats 5 --instance 8,8,2:9:rect:8x8:up --no-clp   # one instance, HiGHS alone
    python bench/bench_colgen.py --ladder --ilp    # plus the ladder and the ILP comparison (long)
    python bench/bench_colgen.py --scaled          # plus box and square growing together (about 8 minutes)
    python bench/bench_colgen.py --box            # the 4 x 4 square in boxes up to (8,8,2)
    python bench/bench_colgen.py --beyond-memory   # the two out-of-memory instances (colgen only)
    python bench/bench_colgen.py --beyond-memory 1.6e9 --extension zero   # the first, duals 0 outside
    python bench/bench_colgen.py --growth-sweep    # colgen alone: eight growth settings on seven instances
    python bench/bench_colgen.py --no-symmetry     # colgen's plain master instead of its orbit master
"""

from __future__ import annotations

import argparse
import json
import math
import resource
import sys
import time
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))

from bench_solve import in_fresh_process, run_clp, run_highs  # noqa: E402

from tumcheck.colgen.region import DEFAULT_FLAT_DEPTH, DEFAULT_PARTNERS_PER_LEAK  # noqa: E402

DEFAULT = ((4, 4, 2), 9, "rect:4x4", "up")
LADDER = [
    ((4, 4, 2), 12, "rect:4x4", "up"),
    ((4, 4, 2), 16, "rect:4x4", "up"),
    ((4, 4, 2), 24, "rect:4x4", "up"),
    ((5, 5, 2), 9, "rect:4x4", "up"),
    ((6, 6, 2), 9, "rect:4x4", "up"),
]
# The same square in ever wider boxes (``--box``): with the default growth the region stops growing with the box.
BOX = [
    ((5, 5, 2), 9, "rect:4x4", "up"),
    ((6, 6, 2), 9, "rect:4x4", "up"),
    ((7, 7, 2), 9, "rect:4x4", "up"),
    ((8, 8, 2), 9, "rect:4x4", "up"),
]
# Box and boundary growing together: the square fills the box's footprint.
SCALED = [
    ((5, 5, 2), 9, "rect:5x5", "up"),
    ((6, 6, 2), 9, "rect:6x6", "up"),
    ((8, 8, 2), 9, "rect:8x8", "up"),
]
# The growth sweep (``--growth-sweep``): colgen alone, every setting on every instance.
SWEEP_INSTANCES = [
    DEFAULT,
    ((4, 4, 2), 16, "rect:4x4", "up"),
    ((4, 4, 2), 24, "rect:4x4", "up"),
    ((6, 6, 2), 9, "rect:4x4", "up"),
    ((8, 8, 2), 9, "rect:4x4", "up"),
    ((6, 6, 2), 9, "rect:6x6", "up"),
    ((8, 8, 2), 9, "rect:8x8", "up"),
]
SWEEP_GROWTHS = [(0, 4), (6, 2), (0, 3), (0, 6), (1, 3), (1, 4), (1, 6), (2, 4)]
# The flat optimum keeps the region small; with conormal "up" the region of a box this tall grows too
# large (see the module docstring of tumcheck.colgen and the report).
BEYOND_MEMORY = ((4, 4, 16), 36, "rect:4x4", "inward", "willmore+area")
# Ten times more quadrangles (1.6e10) in the same box: every edge the box holds (its diagonal has length^2 288).
BEYOND_MEMORY_10X = ((4, 4, 16), 288, "rect:4x4", "inward", "willmore+area")
PROOFS = Path(__file__).resolve().parent.parent / "proofs"


def _peak_gb() -> float:
    return resource.getrusage(resource.RUSAGE_SELF).ru_maxrss * 1024 / 1e9


def _cpu_seconds() -> float:
    usage = resource.getrusage(resource.RUSAGE_SELF)
    return usage.ru_utime + usage.ru_stime


def with_cpu(function, *args) -> dict:
    """Run ``function(*args)`` (in the child process) and add its CPU seconds, all threads, as ``cpu``.

    On a shared machine the CPU time is the steadier measure; wall times are reported too.
    """
    import importlib

    for name in ("highspy", "cylp.cy", "tumcheck.boundary", "tumcheck.energy", "tumcheck.solve", "tumcheck.colgen"):
        importlib.import_module(name)  # imports are not part of anyone's time
    start = _cpu_seconds()
    row = function(*args)
    if isinstance(row, dict):
        row["cpu"] = _cpu_seconds() - start
    return row


def run_colgen(
    shape,
    max_edge_sq,
    boundary,
    conormal,
    final_pricing="exact",
    time_limit=None,
    energy="willmore",
    flat_depth=DEFAULT_FLAT_DEPTH,
    partners_per_leak=DEFAULT_PARTNERS_PER_LEAK,
    extension="area",
    symmetry=True,
) -> dict:
    from tumcheck.boundary import parse_boundary
    from tumcheck.colgen import full_d_bytes, solve_colgen
    from tumcheck.lattice import TriangleSpace

    start = time.perf_counter()
    space = TriangleSpace(tuple(shape), max_edge_sq)
    result = solve_colgen(
        space,
        parse_boundary(space, boundary, conormal),
        energy,
        final_pricing=final_pricing,
        time_limit=time_limit,
        flat_depth=flat_depth,
        partners_per_leak=partners_per_leak,
        extension=extension,
        symmetry=symmetry,
    )
    total = time.perf_counter() - start
    details = result.details
    final = details["final_pricing"] or {}
    sizes = full_d_bytes(space)
    return {
        "solver": "colgen",
        "n_rows": 3 * space.n_oriented,
        "n_cols": space.n_oriented + details["dictionary_quadrangles"],
        "build": result.timings.get("setup", 0.0),
        "load": 0.0,
        "solve": total - result.timings.get("setup", 0.0),
        "total": total,
        "status": result.status,
        "objective": result.objective,
        "iterations": details["simplex_iterations"],
        "integral": bool(result.integrality and result.integrality.integral),
        "check": result.integrality.message if result.integrality else result.message,
        "peak_gb": _peak_gb(),
        "rounds": details["rounds"],
        "region": details["region_triangles"],
        "symmetries": details.get("symmetries", []),
        "master_columns": details.get("master_orbit_columns"),
        "generated": details["generated_quadrangles"],
        "dominated": details.get("dominated_quadrangles"),
        "min_reduced_cost": final.get("min_reduced_cost"),
        "lagrangian_bound": final.get("lagrangian_bound"),
        "final_pricing_s": final.get("seconds"),
        "full_d": sizes,
        "timings": result.timings,
    }


def _total(r: dict) -> float:
    return r.get("total", r["build"] + r["load"] + r["solve"])


def _line(r: dict) -> str:
    if "solver" not in r:
        return f"{'':<8} {r['status']}"
    objective = "-" if r.get("objective") is None else f"{r['objective']:.12g}"
    return (
        f"{r['solver']:<17} {r['n_cols']:>10} cols  build {r['build']:6.2f} s  load {r['load']:5.2f} s  "
        f"solve {r['solve']:7.2f} s  total {_total(r):7.2f} s  cpu {r.get('cpu', 0):7.2f} s  "
        f"peak {r['peak_gb']:5.2f} GB  {r['status']}  "
        f"objective {objective}"
    )


def best_of(repeats: int, run, statistic: str = "median") -> dict:
    """The median (or, with ``statistic="best"``, the fastest) by total wall time of ``repeats`` runs of
    ``run()``, each in its own fresh process.

    Wall times on this shared machine vary by tens of percent from run to run; the median is the
    honest summary, the minimum the least disturbed run (as ``timeit`` reports).  ``repeats_total``
    lists every run's total, ``repeats_cpu`` every run's CPU seconds.
    """
    runs = [run() for _ in range(max(1, repeats))]
    finished = sorted((r for r in runs if "solver" in r), key=_total)
    if not finished:
        return runs[0]
    chosen = dict(finished[0] if statistic == "best" else finished[(len(finished) - 1) // 2])
    chosen["repeats_total"] = [round(_total(r), 4) for r in finished]
    chosen["repeats_cpu"] = [round(r.get("cpu", 0.0), 4) for r in finished]
    chosen["statistic"] = f"{statistic} of {len(finished)}"
    return chosen


def machine_load() -> str:
    """The load averages (1, 5, 15 min) and the number of CPUs: how busy the shared machine was."""
    import os

    one, five, fifteen = os.getloadavg()
    return f"load average {one:.2f} / {five:.2f} / {fifteen:.2f} on {os.cpu_count()} CPUs"


def compare(
    shape,
    max_edge_sq,
    boundary,
    conormal,
    *,
    timeout=None,
    final_pricing="exact",
    peers=True,
    energy="willmore",
    repeats=1,
    growth=(DEFAULT_FLAT_DEPTH, DEFAULT_PARTNERS_PER_LEAK),
    statistic="median",
    clp=True,
    extension="area",
    symmetry=True,
) -> dict:
    print(
        f"\ninstance: shape {tuple(shape)}, max_edge_sq {max_edge_sq}, {boundary} (conormal {conormal}), {energy}; "
        f"colgen flat_depth {growth[0]}, partners_per_leak {growth[1]}, extension {extension}, "
        f"symmetry {'on' if symmetry else 'off'}"
    )
    print(f"  machine: {machine_load()}")
    colgen = best_of(
        repeats,
        lambda: in_fresh_process(
            with_cpu,
            run_colgen,
            shape,
            max_edge_sq,
            boundary,
            conormal,
            final_pricing,
            None,
            energy,
            *growth,
            extension,
            symmetry,
            timeout=timeout,
        ),
        statistic,
    )
    print(_line(colgen))
    if repeats > 1 and "repeats_total" in colgen:
        print(f"  {colgen['statistic']}: totals {colgen['repeats_total']} s, CPU {colgen['repeats_cpu']} s")
    if "solver" in colgen:
        print(
            f"  colgen: {colgen['rounds']} rounds, region {colgen['region']} triangles, master "
            f"{colgen['master_columns']} columns on the orbits of {len(colgen['symmetries']) + 1} maps "
            f"({', '.join(colgen['symmetries']) or 'identity alone'}), {colgen['generated']} "
            f"quadrangles generated ({colgen['dominated']} more left out as dominated); "
            f"final pricing ({final_pricing}) {colgen['final_pricing_s']:.3f} s, "
            f"min reduced cost {colgen['min_reduced_cost']:.3g}, Lagrangian bound {colgen['lagrangian_bound']:.12g}"
        )
    row = {"instance": [list(shape), max_edge_sq, boundary, conormal], "growth": list(growth), "colgen": colgen}
    if not peers:
        return row
    peers_run = (("clp", run_clp, ()),) if clp else ()
    peers_run += (("highs", run_highs, ("simplex", timeout)),)
    for name, function, extra in peers_run:
        wait = None if timeout is None else timeout + 60
        r = best_of(
            repeats,
            lambda function=function, extra=extra, wait=wait: in_fresh_process(
                with_cpu, function, shape, max_edge_sq, boundary, conormal, *extra, timeout=wait
            ),
            statistic,
        )
        row[name] = r
        print(_line(r))
        if repeats > 1 and "repeats_total" in r:
            print(f"  {r['statistic']}: totals {r['repeats_total']} s, CPU {r['repeats_cpu']} s")
    print(f"  machine: {machine_load()}")
    ran = [n for n, _, _ in peers_run]
    ok = [row[n] for n in ran if row[n].get("status") == "optimal"]
    if colgen.get("status") == "optimal" and ok:
        ref = ok[0]["objective"]
        same = all(abs(r["objective"] - colgen["objective"]) <= 1e-9 * max(1.0, abs(ref)) for r in ok)
        fastest_solve = min(r["solve"] for r in ok)
        fastest_total = min(_total(r) for r in ok)
        fastest_cpu = min(r["cpu"] for r in ok)
        row.update(
            same_optimum=same,
            ratio_solve=fastest_solve / colgen["total"],
            ratio_total=fastest_total / colgen["total"],
            ratio_cpu=fastest_cpu / colgen["cpu"],
        )
        print(
            f"same optimum (1e-9): {same};  faster peer / colgen (wall): solve alone {row['ratio_solve']:.1f}x, "
            f"build + load + solve {row['ratio_total']:.1f}x;  CPU, everything: {row['ratio_cpu']:.1f}x"
        )
        for n in ran:
            r = row[n]
            if r.get("status") == "optimal":
                print(
                    f"  {n}: solve / colgen {r['solve'] / colgen['total']:.1f}x, total / colgen "
                    f"{_total(r) / colgen['total']:.1f}x, peak memory {r['peak_gb'] / colgen['peak_gb']:.1f}x"
                )
    elif colgen.get("status") == "optimal" and timeout:
        print(f"no peer finished within {timeout} s: ratio > {timeout / colgen['total']:.1f}x")
        row.update(ratio_solve=None, ratio_lower_bound=timeout / colgen["total"] if timeout else None)
    return row


def print_ladder(title: str, rows: list[dict]) -> None:
    """One summary line per rung: columns, colgen's time, the ratios (or a lower bound when the peers timed out)."""
    print(f"\n{title} (faster peer / colgen: wall, peer's solve alone | CPU, everything):")
    for row in rows:
        ratio = row.get("ratio_solve")
        shown = (
            f"{ratio:.1f}x | {row['ratio_cpu']:.1f}x"
            if ratio
            else f"> {row.get('ratio_lower_bound') or 0:.1f}x (peers timed out)"
        )
        colgen = row["colgen"]
        print(f"  {row['instance']}: {colgen.get('n_cols')} columns, colgen {colgen.get('total', 0):.2f} s, {shown}")


def growth_sweep(repeats: int = 1, timeout=None) -> dict:
    """Colgen alone under each growth setting on each instance (fresh processes, median of ``repeats``).

    Prints a table of seconds (rounds, region) and, per setting, how often it is the fastest and how
    far it falls behind the fastest setting of an instance: the measure behind the choice of defaults.
    """
    times: dict = {}
    print("\ngrowth sweep: colgen total seconds (rounds, region triangles), median of", max(1, repeats))
    header = "  growth   " + "".join(f"{f'{tuple(i[0])} m{i[1]} {i[2]}':>28}" for i in SWEEP_INSTANCES)
    print(header)
    for growth in SWEEP_GROWTHS:
        cells = []
        for instance in SWEEP_INSTANCES:
            r = best_of(
                repeats,
                lambda instance=instance, growth=growth: in_fresh_process(
                    with_cpu, run_colgen, *instance, "exact", None, "willmore", *growth, timeout=timeout
                ),
            )
            ok = r.get("status") == "optimal"
            times[(growth, instance)] = r["total"] if ok else float("inf")
            cells.append(f"{r['total']:.2f} s ({r['rounds']}, {r['region']})" if ok else r.get("status", "failed"))
        print(f"  {str(growth):<9}" + "".join(f"{c:>28}" for c in cells), flush=True)
    best = {i: min(times[(g, i)] for g in SWEEP_GROWTHS) for i in SWEEP_INSTANCES}
    summary = []
    for growth in SWEEP_GROWTHS:
        # An instance no setting solved ranks nobody; a setting that failed one is infinitely slower there.
        slowdown = [times[(growth, i)] / best[i] for i in SWEEP_INSTANCES if math.isfinite(best[i])]
        wins = sum(1 for i in SWEEP_INSTANCES if math.isfinite(best[i]) and times[(growth, i)] == best[i])
        worst = max(slowdown, default=math.inf)
        summary.append({"growth": list(growth), "fastest_on": wins, "worst_slowdown": worst})
        print(f"  {str(growth):<9} fastest on {wins} of {len(SWEEP_INSTANCES)}; at worst {worst:.2f}x the best")
    return {
        "instances": [list(map(str, i)) for i in SWEEP_INSTANCES],
        "times": {f"{g} {i}": t for (g, i), t in times.items()},
        "summary": summary,
    }


def ilp_comparison() -> list[dict]:
    """The ILP pipeline against HiGHS branch and cut on the full model, for the certified fractional instances."""
    from tumcheck.colgen import solve_ilp_colgen
    from tumcheck.fig5 import hunt_model
    from tumcheck.solve import solve_ilp

    rows = []
    print("\nILP (8) on the certified fractional instances: colgen pipeline vs HiGHS branch and cut on the full model")
    for path in sorted(PROOFS.glob("fractional-*.json")):
        spec = json.loads(path.read_text())["spec"]
        model, numerators, denominator = hunt_model(spec)
        start = time.perf_counter()
        mine = solve_ilp_colgen(model.space, model.boundary, cost=numerators / denominator)
        t_mine = time.perf_counter() - start
        start = time.perf_counter()
        full = solve_ilp(model)
        t_full = time.perf_counter() - start
        d = mine.details
        row = {
            "instance": path.name,
            "lp": d["lp_objective"],
            "root_bound": d["root_bound"],
            "ilp": mine.objective,
            "ilp_highs": full.objective,
            "gap_closed": d["gap_closed"],
            "cuts": d["cuts"],
            "kept_quadrangles": d["kept_quadrangles"],
            "dictionary_quadrangles": d["dictionary_quadrangles"],
            "seconds": t_mine,
            "seconds_highs": t_full,
        }
        rows.append(row)
        closed = "-" if d["gap_closed"] is None else f"{100 * d['gap_closed']:.1f} %"
        print(
            f"{path.name:<42} LP {d['lp_objective']:.7f}  root+cuts {d['root_bound']:.7f}  ILP {mine.objective:.7f} "
            f"(HiGHS {full.objective:.7f})  gap closed by {d['cuts']} cuts: {closed}  kept {d['kept_quadrangles']} of "
            f"{d['dictionary_quadrangles']} quadrangles  time {t_mine:.2f} s vs {t_full:.2f} s "
            f"({t_full / t_mine:.1f}x)"
        )
    return rows


def add_growth_arguments(parser: argparse.ArgumentParser) -> None:
    """``--flat-depth`` and ``--partners-per-leak``, defaulting to column generation's own defaults."""
    parser.add_argument(
        "--flat-depth",
        type=int,
        default=DEFAULT_FLAT_DEPTH,
        help=f"colgen's flat continuation depth (default {DEFAULT_FLAT_DEPTH})",
    )
    parser.add_argument(
        "--partners-per-leak",
        type=int,
        default=DEFAULT_PARTNERS_PER_LEAK,
        help=f"colgen's partners per leak (default {DEFAULT_PARTNERS_PER_LEAK})",
    )


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--ladder", action="store_true", help="also the ladder of richer and larger spaces")
    parser.add_argument("--scaled", action="store_true", help="also a ladder where box and square grow together")
    parser.add_argument("--box", action="store_true", help="also the 4 x 4 square in boxes (5,5,2) to (8,8,2)")
    add_growth_arguments(parser)
    parser.add_argument("--ilp", action="store_true", help="also the ILP pipeline on proofs/fractional-*.json")
    parser.add_argument(
        "--growth-sweep", action="store_true", help="only colgen, under eight growth settings on seven instances"
    )
    parser.add_argument(
        "--beyond-memory",
        nargs="?",
        const="both",
        choices=["1.6e9", "1.6e10", "both"],
        help="only the spaces whose full D exceeds memory: 1.6e9 or 1.6e10 quadrangles, or both (default)",
    )
    parser.add_argument(
        "--extension",
        choices=["area", "zero"],
        default="area",
        help="colgen's duals outside the region: a third of each triangle's cost (default), or 0",
    )
    parser.add_argument("--final-pricing", choices=["exact", "full", "bound"], default="exact")
    parser.add_argument("--timeout", type=float, default=600.0, help="seconds per solver and instance")
    parser.add_argument("--json", help="write all numbers here")
    parser.add_argument("--repeats", type=int, default=1, help="runs per solver and instance, each fresh")
    parser.add_argument(
        "--statistic", choices=["median", "best"], default="median", help="which of the repeats is reported"
    )
    parser.add_argument(
        "--instance",
        metavar="X,Y,Z:M:SPEC:CONORMAL",
        help="only this instance, e.g. 8,8,2:9:rect:8x8:up (instead of the default one)",
    )
    parser.add_argument("--no-clp", action="store_true", help="leave CLP out (HiGHS alone as the peer)")
    parser.add_argument(
        "--no-symmetry", action="store_true", help="colgen's plain master (symmetry=False), not its orbit master"
    )
    args = parser.parse_args(argv)
    growth = (args.flat_depth, args.partners_per_leak)
    report: dict = {"growth": list(growth)}
    if args.growth_sweep:
        report["growth_sweep"] = growth_sweep(args.repeats, args.timeout)
    elif args.beyond_memory:
        from tumcheck.colgen import full_d_bytes
        from tumcheck.lattice import TriangleSpace

        report["beyond_memory"] = []
        chosen = {"1.6e9": [BEYOND_MEMORY], "1.6e10": [BEYOND_MEMORY_10X]}.get(
            args.beyond_memory, [BEYOND_MEMORY, BEYOND_MEMORY_10X]
        )
        for shape, m, boundary, conormal, energy in chosen:
            sizes = full_d_bytes(TriangleSpace(shape, m))
            print(
                f"\nspace {shape}, max_edge_sq {m}: {sizes['quadrangles']} quadrangles; the full D would take "
                f"{sizes['csc_int64'] / 1e9:.1f} GB as scipy CSC (int64 indices, {sizes['nnz']} nonzeros > 2^31), "
                f"{sizes['csc_compact'] / 1e9:.1f} GB in the most compact CSC (int32 rows), plus "
                f"{sizes['quadrangle_arrays'] / 1e9:.1f} GB of quadrangle arrays to generate it"
            )
            report["beyond_memory"].append(
                compare(
                    shape,
                    m,
                    boundary,
                    conormal,
                    timeout=args.timeout,
                    final_pricing=args.final_pricing,
                    peers=False,
                    energy=energy,
                    growth=growth,
                    extension=args.extension,
                    symmetry=not args.no_symmetry,
                )
            )
    else:
        options = {
            "timeout": args.timeout,
            "final_pricing": args.final_pricing,
            "growth": growth,
            "repeats": args.repeats,
            "statistic": args.statistic,
            "clp": not args.no_clp,
            "extension": args.extension,
            "symmetry": not args.no_symmetry,
        }
        instance = DEFAULT
        if args.instance:
            shape, m, *spec, conormal = args.instance.split(":")
            instance = (tuple(int(v) for v in shape.split(",")), int(m), ":".join(spec), conormal)
        report["default"] = compare(*instance, **options)
        measured = {}  # a rung both ladders hold is measured once
        if args.ladder:
            report["ladder"] = [measured.setdefault(rung, compare(*rung, **options)) for rung in LADDER]
            print_ladder("ladder", [report["default"]] + report["ladder"])
        if args.box:
            report["box"] = [measured[rung] if rung in measured else compare(*rung, **options) for rung in BOX]
            print_ladder("box ladder", [report["default"]] + report["box"])
        if args.scaled:
            report["scaled"] = [compare(*rung, **options) for rung in SCALED]
            print_ladder("scaled ladder", report["scaled"])
        if args.ilp:
            report["ilp"] = ilp_comparison()
    if args.json:
        Path(args.json).write_text(json.dumps(report, indent=1, default=str))
    return 0


if __name__ == "__main__":
    sys.exit(main())

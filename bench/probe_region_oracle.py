"""Probe: how much of column generation's time is the growth of its region, and not the region itself?

Column generation (:func:`tumcheck.colgen.solve_colgen`) starts from the
conormal triangles and grows its region round by round, at the leaks of the
master, until none is left.  This script solves each instance twice, in one
process:

* ``default``: as the toolkit does;
* ``oracle``: the same call, with the *final* region of the first run handed
  to the master before its first solve (the master's first ``add_triangles``
  receives it), so that one master solve and the final pricing are all that
  is left.

The oracle is not an algorithm (it needs the answer's region); it bounds what
any better growth rule could gain on the instance, with the same master, the
same proof and the same optimum.  Times are medians of ``--repeats`` runs each.

Usage::

    python bench/probe_region_oracle.py                      # the box ladder: the 4 x 4 square in (4,4,2)..(8,8,2)
    python bench/probe_region_oracle.py --instance 6,6,3:9:circle:3
"""

from __future__ import annotations

import argparse
import json
import statistics
import time

import numpy as np

BOX_LADDER = [f"{n},{n},2:9:rect:4x4" for n in range(4, 9)]


def solve(instance: str, region: np.ndarray | None = None) -> tuple[float, dict]:
    """One run of ``solve_colgen`` on ``NX,NY,NZ:M:SPEC`` (conormal up), with ``region`` seeded if given."""
    import tumcheck.colgen.master as master_module
    from tumcheck.boundary import parse_boundary
    from tumcheck.colgen import solve_colgen
    from tumcheck.lattice import TriangleSpace

    shape, max_edge_sq, spec = instance.split(":", 2)
    space = TriangleSpace(tuple(int(n) for n in shape.split(",")), int(max_edge_sq))
    boundary = parse_boundary(space, spec, "up")
    original = master_module.RelaxedMaster.add_triangles
    seeded = {"done": region is None}

    def add_triangles(self, triangles):
        if not seeded["done"]:
            seeded["done"] = True
            triangles = np.concatenate([np.asarray(triangles, dtype=np.int64), region])
        return original(self, triangles)

    master_module.RelaxedMaster.add_triangles = add_triangles
    try:
        start = time.perf_counter()
        result = solve_colgen(space, boundary)
        seconds = time.perf_counter() - start
    finally:
        master_module.RelaxedMaster.add_triangles = original
    if result.status != "optimal":
        raise SystemExit(f"{instance}: column generation returned {result.status}: {result.message}")
    details = result.details
    return seconds, {
        "objective": result.objective,
        "rounds": details["rounds"],
        "region_triangles": details["region_triangles"],
        "simplex_iterations": details["simplex_iterations"],
        "master_solve_s": result.timings["solve"],
        "region": details["region"],
    }


def probe(instance: str, repeats: int) -> dict:
    runs = [solve(instance) for _ in range(repeats)]
    region = runs[0][1]["region"]
    oracle_runs = [solve(instance, region) for _ in range(repeats)]
    row = {"instance": instance}
    for name, group in (("default", runs), ("oracle", oracle_runs)):
        info = {key: value for key, value in group[0][1].items() if key != "region"}
        info["total_s"] = statistics.median(seconds for seconds, _ in group)
        info["master_solve_s"] = statistics.median(entry["master_solve_s"] for _, entry in group)
        row[name] = info
    optimum = row["default"]["objective"]
    if abs(optimum - row["oracle"]["objective"]) > 1e-9 * max(1.0, abs(optimum)):
        raise SystemExit(f"{instance}: the oracle run found another optimum: {row}")
    row["default_over_oracle"] = row["default"]["total_s"] / row["oracle"]["total_s"]
    return row


def main(argv: list[str] | None = None) -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--instance", nargs="+", default=BOX_LADDER, help="NX,NY,NZ:MAX_EDGE_SQ:BOUNDARY (conormal up)")
    parser.add_argument("--repeats", type=int, default=3)
    parser.add_argument("--json", help="write the rows here")
    args = parser.parse_args(argv)
    rows = []
    for instance in args.instance:
        row = probe(instance, args.repeats)
        rows.append(row)
        default, oracle = row["default"], row["oracle"]
        print(
            f"{instance}: default {default['total_s']:.2f} s ({default['rounds']} rounds, "
            f"{default['simplex_iterations']} iterations, master {default['master_solve_s']:.2f} s, region "
            f"{default['region_triangles']}); oracle {oracle['total_s']:.2f} s ({oracle['rounds']} rounds, "
            f"{oracle['simplex_iterations']} iterations, master {oracle['master_solve_s']:.2f} s); "
            f"default / oracle {row['default_over_oracle']:.2f}x; objective {default['objective']:.10g}",
            flush=True,
        )
    if args.json:
        with open(args.json, "w") as handle:
            json.dump(rows, handle, indent=1)


if __name__ == "__main__":
    main()

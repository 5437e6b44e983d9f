"""Benchmark: sweeps on dask.distributed.

Measures, in one run on this machine:

1. the **phase table** (:func:`tumcheck.sweep.phase_table_sweep`) on a local
   cluster of 1 worker and of 2 workers: wall time of each, their ratio (the
   speed-up; target >= 1.7 on 2 cores), and that the two stores agree modulo
   timing fields;
2. per-task time (median, mean, max; from the 1-worker run, which the other
   worker does not disturb) and bytes moved per task: the spec text sent and
   the record text returned, and the pickled size of the Dask call
   (``_run_chunk`` with its arguments) as Dask ships it;
3. the runner's own cost per task: no-op tasks (:func:`example_task` with one
   draw) on 2 workers, one spec per Dask task and 25 per Dask task;
4. the **fractional-vertex hunt**: a sample of hunt LPs of each level on
   2 workers, per-task time and bytes;
5. from those figures, an estimate of the hunt on a 100-node cluster.

Other people's work shares the 2 cores of this machine, so the load averages
(``os.getloadavg``) are printed beside every figure.

Run::

    python bench/bench_sweep.py               # about 2-4 minutes
    python bench/bench_sweep.py --repeats 2   # alternate 1 and 2 workers twice, keep the best of each
"""

from __future__ import annotations

import argparse
import dataclasses
import math
import os
import statistics
import tempfile
import time
from pathlib import Path

import cloudpickle
from distributed import Client

from tumcheck.sweep import (
    canonical_spec,
    example_task,
    hunt_sweep,
    load_results,
    local_cluster,
    phase_table_sweep,
    run_sweep,
    seeded_specs,
)
from tumcheck.sweep.worker import _run_chunk


def load() -> str:
    one, five, fifteen = os.getloadavg()
    return f"load {one:.2f} / {five:.2f} / {fifteen:.2f}"


def warm_up() -> None:
    """Run a tiny phase cell (with CMR and a certificate) and a tiny hunt LP, so every lazy import is done.

    Run on each worker with ``client.run`` (the worker's main thread, where
    passagemath-cmr must be imported first); returns nothing.
    """
    from tumcheck.fig5 import hunt_task
    from tumcheck.phase import phase_cell

    phase_cell({"shape": [1, 1, 0], "max_edge_sq": 2, "matrix": "D", "drop_flat_folds": False, "cmr": True})
    hunt_task({"shape": [1, 1, 1], "max_edge_sq": 2, "boundary": "rect:1x1", "conormal": "up", "seed": 0})


def cluster(workers: int) -> tuple[object, Client, float]:
    """A local cluster whose workers have done every import the tasks need, and the seconds that took."""
    start = time.perf_counter()
    local = local_cluster(workers, silence_logs=50)  # the cluster run_sweep would start
    client = Client(local, set_as_default=False)
    client.run(warm_up)  # so that the timed sweeps measure tasks, not first imports
    return local, client, time.perf_counter() - start


def timed_sweep(sweep, client: Client, out: Path, **options) -> tuple[float, object]:
    start = time.perf_counter()
    summary = sweep.run(out, client=client, progress=False, **options)
    return time.perf_counter() - start, summary


def without_timing(records: dict) -> dict:
    return {key: {f: v for f, v in record.items() if f != "timing"} for key, record in records.items()}


def task_times(records: dict, kind: str = "wall_seconds") -> list[float]:
    return [r["timing"][kind] for r in records.values()]


def run_figures(records: dict, wall: float, workers: int) -> str:
    """How busy the workers were and how much CPU the sweep got: the two things a loaded machine takes away."""
    busy = sum(task_times(records)) / (workers * wall)
    cores = sum(task_times(records, "cpu_seconds")) / wall
    return f"workers busy {busy:.0%} of the time, CPU obtained {cores:.2f} cores"


def dask_call_bytes(sweep) -> float:
    """Mean pickled size of the Dask task of one spec: the function, the spec text, the task and timing keys."""
    sizes = [
        len(cloudpickle.dumps((_run_chunk, [canonical_spec(s)], sweep.task, sweep.timing_keys), protocol=5))
        for s in sweep.specs
    ]
    return statistics.fmean(sizes)


def describe_times(times: list[float]) -> str:
    return (
        f"median {statistics.median(times) * 1e3:.1f} ms, mean {statistics.fmean(times) * 1e3:.1f} ms, "
        f"max {max(times) * 1e3:.1f} ms over {len(times)} tasks"
    )


def estimate(level: str, n: int, cpu: list[float], overhead: float, start: float, workers: int) -> list[str]:
    """The worked estimate of one hunt level on ``workers`` single-threaded workers.

    N tasks of mean CPU time t (longest t_max) on W workers, with o the cost
    per Dask task of handing it out and storing its record (one scheduler and
    one client do these one after the other, so at most 1 / o tasks per
    second), and c specs per Dask task:

    * N <= W: every LP gets a core (c = 1); makespan ~ start + max(N o, t_max);
    * N >> W: the workers consume W / t tasks per second, so c >= W o / t keeps
      dispatch below compute; makespan ~ start + N t / W + t_max + c t, which
      is within 10 % of N t / W once N >= 10 W (t_max + c t) / t.
    """
    mean, longest = statistics.fmean(cpu), max(cpu)
    work = n * mean
    lines = [
        f"hunt {level}: N = {n} LPs of mean CPU time t = {mean * 1e3:.0f} ms (longest t_max = {longest:.2f} s), "
        f"work N t = {work:.0f} core-s: on this machine's 2 cores at least {work / 2:.0f} s"
    ]
    for label, o in (("Dask's ~1 ms", 1e-3), ("as measured here, scheduler and client on the 2 busy cores", overhead)):
        as_is = start + max(n * o, longest, work / workers)
        chunk = max(1, math.ceil(workers * o / mean))
        needed = math.ceil(10 * workers * (longest + chunk * mean) / mean)
        lines.append(
            f"  o = {o * 1e3:.1f} ms per Dask task ({label}): the grid as it is (N <= W, chunksize 1) takes "
            f"~ {start:.0f} s start + max(N o = {n * o:.1f} s, t_max = {longest:.2f} s) = {as_is:.1f} s, "
            f"{work / as_is:.0f}x one core; {workers} busy workers would take W / t = {workers / mean:.0f} LPs/s "
            f"against 1 / o = {1 / o:.0f} dispatched, so a grid that fills them needs chunksize >= W o / t = {chunk} "
            f"and N >= 10 W (t_max + c t) / t = {needed:.2g} LPs ({needed / n:.0f}x this grid) to run within 10 % "
            f"of N t / W"
        )
    return lines


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--shapes", nargs="+", metavar="NXxNYxNZ", help="phase-table shapes (default: the paper's)")
    parser.add_argument("--max-edge-sq", type=int, nargs="+", metavar="K", help="default: 1 2 3 4 5")
    parser.add_argument("--repeats", type=int, default=1, help="alternate 1 and 2 workers this many times")
    parser.add_argument("--hunt-sample", type=int, default=60, help="hunt LPs sampled per level")
    parser.add_argument("--nodes", type=int, default=100, help="for the cluster estimate")
    parser.add_argument("--cores-per-node", type=int, default=32, help="for the cluster estimate")
    args = parser.parse_args()
    print(f"bench_sweep on {os.cpu_count()} cores; {load()}")
    work = Path(tempfile.mkdtemp(prefix="bench-sweep-"))
    phase = phase_table_sweep(args.shapes, args.max_edge_sq)
    print(f"phase table: {len(phase.specs)} cells (tasks)")

    # ------------------------------------------------------------ phase table, 1 vs 2 workers
    walls: dict[int, list[float]] = {1: [], 2: []}
    stores: dict[int, dict] = {}
    summaries: dict[int, object] = {}
    startup: dict[int, float] = {}
    for repeat in range(args.repeats):
        for workers in (1, 2):
            local, client, startup[workers] = cluster(workers)
            try:
                out = work / f"phase-{workers}-{repeat}"
                wall, summaries[workers] = timed_sweep(phase, client, out)
            finally:
                client.close()
                local.close()
            if summaries[workers].failed or summaries[workers].status != "complete":
                raise SystemExit(f"phase table on {workers} workers: {summaries[workers].message}")
            walls[workers].append(wall)
            stores[workers] = load_results(out)
            print(
                f"  {workers} worker(s), run {repeat + 1}: {wall:.2f} s "
                f"(cluster start and warm-up {startup[workers]:.1f} s, not included); {load()}"
            )
    best1, best2 = min(walls[1]), min(walls[2])
    same = without_timing(stores[1]) == without_timing(stores[2])
    print(f"phase table speed-up, 2 workers vs 1: {best1 / best2:.2f}x ({best1:.2f} s / {best2:.2f} s); target >= 1.7")
    for workers in (1, 2):
        print(f"  {workers} worker(s): {run_figures(stores[workers], walls[workers][-1], workers)}")
    print(f"  stores of the 1- and 2-worker runs identical modulo timing: {same}")
    times, cpu = task_times(stores[1]), task_times(stores[1], "cpu_seconds")
    print(f"  per-task wall time (1-worker run): {describe_times(times)}; sum {sum(times):.2f} s")
    print(f"  per-task CPU time (1-worker run): {describe_times(cpu)}; sum {sum(cpu):.2f} s")
    print(
        f"  on 2 idle cores the 2-worker time would be about max(sum / 2, longest) = "
        f"{max(sum(cpu) / 2, max(cpu)):.2f} s of CPU: the best speed-up of this task mix is "
        f"{sum(cpu) / max(sum(cpu) / 2, max(cpu)):.2f}x"
    )
    one = summaries[1]
    print(
        f"  bytes per task: spec {one.bytes_sent / one.total:.0f} B out, record {one.bytes_received / one.total:.0f} B "
        f"back (JSON text), Dask call {dask_call_bytes(phase):.0f} B pickled"
    )

    # ------------------------------------------------------------ runner overhead and the hunt
    noop = seeded_specs([{"draws": 1, "index": i} for i in range(400)], base_seed=0)
    local, client, start2 = cluster(2)
    hunt = {}
    try:
        overhead = {}
        for chunksize in (1, 25):
            begin = time.perf_counter()
            run_sweep(
                example_task, noop, work / f"noop-{chunksize}", client=client, progress=False, chunksize=chunksize
            )
            overhead[chunksize] = (time.perf_counter() - begin) / len(noop)
            print(
                f"runner cost per no-op task on 2 workers, chunksize {chunksize}: "
                f"{overhead[chunksize] * 1e3:.2f} ms; {load()}"
            )
        for level in ("small", "default"):
            full = hunt_sweep(level, seeds=4)
            step = max(1, len(full.specs) // args.hunt_sample)
            sample = dataclasses.replace(full, specs=full.specs[::step][: args.hunt_sample])
            wall, summary = timed_sweep(sample, client, work / f"hunt-{level}")
            records = load_results(work / f"hunt-{level}")
            solved = [r for r in records.values() if r["status"] == "done" and r["result"]["status"] == "optimal"]
            hunt[level] = {"n": len(full.specs), "cpu": [r["timing"]["cpu_seconds"] for r in solved]}
            cols = max((r["result"]["n_cols"] for r in solved), default=0)
            print(
                f"hunt {level}: {len(full.specs)} LPs in the grid; a sample of {len(sample.specs)} on 2 workers in "
                f"{wall:.1f} s ({summary.failed} failed, {len(solved)} solved to optimality); "
                f"CPU per LP {describe_times(hunt[level]['cpu'])}; largest {cols} columns; "
                f"record {summary.bytes_received / summary.total:.0f} B, "
                f"spec {summary.bytes_sent / summary.total:.0f} B, Dask call {dask_call_bytes(sample):.0f} B; {load()}"
            )
    finally:
        client.close()
        local.close()

    # ------------------------------------------------------------ the cluster estimate
    workers = args.nodes * args.cores_per_node
    print(f"\nestimate for {args.nodes} nodes x {args.cores_per_node} cores = {workers} single-threaded workers:")
    for level, figures in hunt.items():
        for line in estimate(level, figures["n"], figures["cpu"], overhead[1], start2, workers):
            print(line)
    print(f"\nloads at the end: {load()}; working folder {work}")


if __name__ == "__main__":
    main()

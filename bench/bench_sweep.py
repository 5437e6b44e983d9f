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
from distributed import Client, LocalCluster

from tumcheck.sweep import (
    _run_chunk,
    canonical_spec,
    example_task,
    hunt_sweep,
    load_results,
    phase_table_sweep,
    run_sweep,
    seeded_specs,
)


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


def cluster(workers: int) -> tuple[LocalCluster, Client, float]:
    """A local cluster whose workers have done every import the tasks need, and the seconds that took."""
    start = time.perf_counter()
    local = LocalCluster(
        n_workers=workers, threads_per_worker=1, processes=True, dashboard_address=":0", silence_logs=50
    )
    client = Client(local, set_as_default=False)
    client.run(warm_up)  # so that the timed sweeps measure tasks, not first imports
    return local, client, time.perf_counter() - start


def timed_sweep(sweep, client: Client, out: Path, **options) -> tuple[float, object]:
    start = time.perf_counter()
    summary = sweep.run(out, client=client, progress=False, **options)
    return time.perf_counter() - start, summary


def without_timing(records: dict) -> dict:
    return {key: {f: v for f, v in record.items() if f != "timing"} for key, record in records.items()}


def task_times(records: dict) -> list[float]:
    return [r["timing"]["wall_seconds"] for r in records.values()]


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


def estimate(
    level: str, n: int, times: list[float], overhead: dict[int, float], start: float, workers: int
) -> list[str]:
    """The worked estimate of one hunt level on ``workers`` single-threaded workers.

    Model: makespan ~ worker start + max(N t / W, N o / c, t_max), with N tasks
    of mean time t and longest t_max, W workers, o the dispatch cost per Dask
    task (the scheduler hands tasks out one at a time, the client stores them
    one at a time) and c specs per Dask task (``chunksize``).
    """
    mean, longest = statistics.fmean(times), max(times)
    work = n * mean
    lines = [
        f"hunt {level}: N = {n} LPs, mean t = {mean * 1e3:.0f} ms, longest t_max = {longest:.2f} s "
        f"(measured on one core here); work N t = {work:.0f} core-s",
        f"  this machine (2 workers): about {work / 2:.0f} s",
    ]
    for label, o in (("measured here", overhead[1]), ("Dask's documented ~1 ms", 1e-3)):
        chunk = max(1, math.ceil(workers * o / mean))
        dispatch = n * o
        makespan = start + max(work / workers, dispatch, longest)
        lines.append(
            f"  {workers} workers, o = {o * 1e3:.1f} ms/task ({label}): compute N t / W = {work / workers:.2f} s, "
            f"dispatch N o = {dispatch:.1f} s, t_max = {longest:.2f} s -> makespan ~ {makespan:.1f} s "
            f"(worker start {start:.1f} s included); W o / t = {workers * o / mean:.1f}, so chunksize >= {chunk} "
            f"keeps dispatch below compute once N is large"
        )
    busy = 3600 * workers / mean
    lines.append(
        f"  to keep {workers} workers busy for an hour: N ~ {busy:.2e} LPs of this mix "
        f"({busy / n:.0f} times this grid, e.g. --seeds {math.ceil(4 * busy / n)}), dispatch then "
        f"{busy * 1e-3 / max(1, math.ceil(workers * 1e-3 / mean)):.0f} s at 1 ms per Dask task with chunksize "
        f"{max(1, math.ceil(workers * 1e-3 / mean))}"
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
    print(f"  stores of the 1- and 2-worker runs identical modulo timing: {same}")
    times = task_times(stores[1])
    print(f"  per-task time (1-worker run): {describe_times(times)}; sum {sum(times):.2f} s")
    print(
        f"  ideal 2-worker time max(sum / 2, longest) = {max(sum(times) / 2, max(times)):.2f} s, "
        f"so the best possible speed-up of this task mix is {sum(times) / max(sum(times) / 2, max(times)):.2f}x"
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
            hunt[level] = {"n": len(full.specs), "times": [r["timing"]["wall_seconds"] for r in solved]}
            cols = max((r["result"]["n_cols"] for r in solved), default=0)
            print(
                f"hunt {level}: {len(full.specs)} LPs in the grid; a sample of {len(sample.specs)} on 2 workers in "
                f"{wall:.1f} s ({summary.failed} failed, {len(solved)} solved to optimality); "
                f"per LP {describe_times(hunt[level]['times'])}; largest {cols} columns; "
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
        for line in estimate(level, figures["n"], figures["times"], overhead, start2, workers):
            print(line)
    print(f"\nloads at the end: {load()}; working folder {work}")


if __name__ == "__main__":
    main()

"""The runner: :func:`run_sweep` maps task specs to stored records on a Dask cluster.

It connects to a cluster (a new :func:`local_cluster`, a scheduler address,
or the caller's client), skips the specs the store already holds as done,
submits the rest in chunks, appends each batch of finished records to the
store as it completes, and returns a :class:`SweepSummary`.
"""

from __future__ import annotations

import contextlib
import json
import logging
import os
import sys
import time
from collections.abc import Callable, Collection, Iterable, Iterator
from dataclasses import dataclass, field
from pathlib import Path
from typing import TYPE_CHECKING, Any

from tumcheck.errors import InputError
from tumcheck.sweep.plain import _key_of_canonical, _positive_int, canonical_spec
from tumcheck.sweep.store import STORE_NAME, _Store, load_results
from tumcheck.sweep.worker import _error_dict, _Preload, _record_line, _run_chunk

if TYPE_CHECKING:
    from distributed import Client


@dataclass
class SweepSummary:
    """What a sweep did, in the manner of ``scipy.optimize.OptimizeResult``.

    ``status`` is ``"complete"`` (every task has a record of this run or an
    earlier one), ``"time_limit"`` (stopped waiting; ``pending`` tasks left) or
    ``"interrupted"``.  ``done`` / ``failed`` count the tasks finished in this
    run, ``skipped`` the ones already done in the store, ``duplicates`` the
    specs that repeated an earlier spec of the list.  ``task_seconds`` is the
    sum of the tasks' own wall times; ``bytes_sent`` / ``bytes_received`` the
    payloads moved (spec text out, record text back).  ``failures`` lists
    ``{"key", "spec", "type", "message"}`` of each failed task.
    """

    status: str
    message: str
    total: int
    done: int
    skipped: int
    failed: int
    pending: int
    duplicates: int
    out_dir: Path
    workers: int
    seconds: float
    task_seconds: float
    bytes_sent: int
    bytes_received: int
    failures: list[dict] = field(default_factory=list)
    unreadable_lines: int = 0

    @property
    def success(self) -> bool:
        return self.status == "complete" and self.failed == 0

    @property
    def store(self) -> Path:
        return self.out_dir / STORE_NAME

    def results(self) -> dict[str, dict]:
        """The store's records by key (see :func:`load_results`)."""
        return load_results(self.out_dir)


def _task_name(task_function: Callable) -> str:
    module = getattr(task_function, "__module__", None) or "?"
    name = getattr(task_function, "__qualname__", None) or type(task_function).__name__
    return f"{module}:{name}"


def _default_workers() -> int:
    try:
        return len(os.sched_getaffinity(0))
    except AttributeError:  # not on Linux
        return os.cpu_count() or 1


def _check_connection(workers: int | None, scheduler: str | None, client: Client | None) -> None:
    if sum(x is not None for x in (workers, scheduler, client)) > 1:
        raise InputError("give at most one of workers (a local cluster), scheduler (an address) and client")
    if scheduler is not None and (not isinstance(scheduler, str) or "://" not in scheduler):
        raise InputError(f"scheduler address {scheduler!r} must look like tcp://HOST:PORT")
    if workers is not None and (isinstance(workers, bool) or not isinstance(workers, int) or workers < 1):
        raise InputError(f"workers={workers!r} must be a positive integer")


@contextlib.contextmanager
def _connect(workers: int | None, scheduler: str | None, client: Client | None) -> Iterator[Client]:
    """The Client to run on: the caller's, one to ``scheduler``, or one to a new LocalCluster (closed after)."""
    _check_connection(workers, scheduler, client)
    if client is not None:
        yield client
        return
    from distributed import Client

    if scheduler is not None:
        with Client(scheduler, timeout="10s", set_as_default=False) as remote:
            yield remote
        return
    cluster = local_cluster(workers or _default_workers())
    try:
        with Client(cluster, set_as_default=False) as local:
            yield local
    finally:
        cluster.close()


def local_cluster(workers: int, *, silence_logs: int = logging.ERROR):
    """The ``LocalCluster`` a sweep starts: ``workers`` single-threaded worker processes.

    The scheduler hands a worker its next task only when the worker is idle
    (``distributed.scheduler.worker-saturation`` 1.0; Dask's default 1.1 also
    queues one task on each busy worker, where it can wait behind a long task
    while another worker idles).  An existing cluster keeps its own setting.
    The dashboard gets a free port.
    """
    import dask
    from distributed import LocalCluster

    with dask.config.set({"distributed.scheduler.worker-saturation": 1.0}):
        return LocalCluster(
            n_workers=_positive_int(workers, "workers"),
            threads_per_worker=1,
            processes=True,
            dashboard_address=":0",
            silence_logs=silence_logs,
        )


def run_sweep(
    task_function: Callable[[dict], Any],
    specs: Iterable[dict],
    out_dir: str | Path,
    *,
    workers: int | None = None,
    scheduler: str | None = None,
    client: Client | None = None,
    progress: bool = True,
    timing_keys: Collection[str] = (),
    time_limit: float | None = None,
    chunksize: int = 1,
    preload: Collection[str] = (),
    name: str | None = None,
) -> SweepSummary:
    """Map ``task_function`` over ``specs`` on dask.distributed, storing each result in ``out_dir`` as it finishes.

    Parameters
    ----------
    task_function : callable
        ``task_function(spec) -> result``, importable on the workers (a
        module-level function); ``result`` is plain data (see :func:`to_plain`).
    specs : iterable of dict
        The task specifications, plain data, each with its own seed if the
        task is random.  Repeated specs run once.
    out_dir : path
        The output folder; its ``results.jsonl`` is read first, and tasks with
        a ``done`` record are skipped (resume).
    workers : int, optional
        Size of the LocalCluster started for this sweep (default: the cores
        available); ignored together with ``scheduler`` or ``client``.
    scheduler : str, optional
        Address ``tcp://HOST:PORT`` of an existing Dask scheduler to use.
    client : distributed.Client, optional
        A client to use (not closed afterwards).
    progress : bool
        A tqdm bar over tasks on stderr.
    timing_keys : collection of str
        Result fields that hold timings, as dotted paths (``"seconds"``,
        ``"cmr.seconds"``); they are stored under ``timing["fields"]``, apart
        from the result.
    time_limit : float, optional
        Seconds to wait for results; the tasks left are cancelled and counted
        as ``pending`` (they run on resume).
    chunksize : int
        Specs per Dask task (as in ``concurrent.futures.Executor.map``): for
        tasks of a few milliseconds, where Dask's own overhead per task (about
        a millisecond) would dominate.  A chunk's records are stored when the
        chunk finishes; a worker lost mid-chunk costs the whole chunk.
    preload : collection of str
        Modules to import on every worker's main thread before tasks run
        (for extension modules that must be imported there, see
        :data:`MAIN_THREAD_MODULES`).
    name : str, optional
        The sweep's name for the progress bar and the message.

    Returns
    -------
    SweepSummary
    """
    started = time.perf_counter()
    out_dir = Path(out_dir)
    task = _task_name(task_function)
    name = name or getattr(task_function, "__name__", "sweep")
    timing_keys = tuple(timing_keys)
    preload = tuple(preload)
    _check_connection(workers, scheduler, client)
    chunksize = _positive_int(chunksize, "chunksize")
    if time_limit is not None and not time_limit > 0:
        raise InputError(f"time_limit={time_limit!r} must be positive seconds (or None)")
    unique: dict[str, str] = {}
    duplicates = 0
    for i, spec in enumerate(specs):
        text = canonical_spec(spec, f"spec #{i}")
        key = _key_of_canonical(text)
        if key in unique:
            duplicates += 1
        else:
            unique[key] = text
    store = _Store(out_dir, task)
    try:
        todo = {k: t for k, t in unique.items() if store.statuses.get(k) != "done"}
        skipped = len(unique) - len(todo)
        counts = {"done": 0, "failed": 0}
        failures: list[dict] = []
        totals = {"task_seconds": 0.0, "sent": 0, "received": 0}
        status = "complete"
        n_workers = 0
        bar = _progress_bar(progress, len(unique), skipped, name)
        try:
            if todo:
                with _connect(workers, scheduler, client) as dask_client:
                    if preload:
                        dask_client.register_plugin(_Preload(preload))
                    n_workers = len(dask_client.scheduler_info().get("workers", {}))
                    status = _map_and_store(
                        dask_client,
                        task_function,
                        todo,
                        timing_keys,
                        time_limit,
                        chunksize,
                        store,
                        bar,
                        counts,
                        failures,
                        totals,
                    )
                    bar.close()  # before the cluster shuts down, so the bar's rate is the sweep's
        except KeyboardInterrupt:
            status = "interrupted"
        finally:
            bar.close()
    finally:
        store.close()
    pending = len(todo) - counts["done"] - counts["failed"]
    summary = SweepSummary(
        status=status,
        message="",
        total=len(unique),
        done=counts["done"],
        skipped=skipped,
        failed=counts["failed"],
        pending=pending,
        duplicates=duplicates,
        out_dir=out_dir,
        workers=n_workers,
        seconds=time.perf_counter() - started,
        task_seconds=totals["task_seconds"],
        bytes_sent=totals["sent"],
        bytes_received=totals["received"],
        failures=failures,
        unreadable_lines=store.unreadable,
    )
    summary.message = _message(name, summary)
    if status == "interrupted":
        raise KeyboardInterrupt(summary.message)
    return summary


def _progress_bar(progress: bool, total: int, initial: int, name: str):
    from tqdm.auto import tqdm

    return tqdm(total=total, initial=initial, desc=f"sweep {name}", unit="task", disable=not progress, file=sys.stderr)


def _map_and_store(
    client, task_function, todo, timing_keys, time_limit, chunksize, store, bar, counts, failures, totals
) -> str:
    """Submit the tasks, then write the records of each batch of completed futures; return the sweep status.

    Results are collected as they complete, in whatever batches have finished
    (one fsync per batch), and each future is dropped once stored, so the
    cluster forgets its result.
    """
    from distributed import TimeoutError as DaskTimeoutError
    from distributed import as_completed

    token = os.urandom(4).hex()  # fresh Dask keys per run: a rerun never picks up a stale result
    keys = list(todo)
    chunks = [keys[i : i + chunksize] for i in range(0, len(keys), chunksize)]
    futures = client.map(
        _run_chunk,
        [[todo[k] for k in chunk] for chunk in chunks],
        key=[f"sweep-{chunk[0]}-{len(chunk)}-{token}" for chunk in chunks],
        task_function=task_function,
        timing_keys=timing_keys,
        pure=False,
    )
    remaining = {f.key: (f, chunk) for f, chunk in zip(futures, chunks, strict=True)}
    completed = as_completed(futures, loop=client.loop, with_results=True, raise_errors=False, timeout=time_limit)
    del futures
    try:
        for batch in completed.batches():
            text = []
            for future, outcome in batch:
                chunk = remaining.pop(future.key)[1]
                if future.status == "finished":
                    text.append(outcome)
                else:  # the chunk never returned: KilledWorker, cancelled, lost scheduler
                    error = _error_dict(outcome[1] if isinstance(outcome, tuple) else outcome)
                    for key in chunk:
                        spec = json.loads(todo[key])
                        text.append(_record_line(key, spec, status="failed", result=None, error=error, timing={}))
                totals["sent"] += sum(len(todo[k]) for k in chunk)
            store.append("".join(text))
            lines = "".join(text).splitlines(keepends=True)
            for line in lines:
                _count(json.loads(line), len(line), counts, failures, totals)
            bar.update(len(lines))
            if counts["failed"]:
                bar.set_postfix(failed=counts["failed"], refresh=False)
    except DaskTimeoutError:
        client.cancel([f for f, _ in remaining.values()])
        return "time_limit"
    except BaseException:
        client.cancel([f for f, _ in remaining.values()])
        raise
    return "complete"


def _count(record: dict, size: int, counts: dict, failures: list, totals: dict) -> None:
    counts[record["status"]] += 1
    totals["task_seconds"] += record["timing"].get("wall_seconds", 0.0)
    totals["received"] += size
    if record["status"] == "failed":
        error = record["error"]
        failures.append(
            {"key": record["key"], "spec": record["spec"], "type": error["type"], "message": error["message"]}
        )


def _message(name: str, s: SweepSummary) -> str:
    parts = [f"{s.done} done", f"{s.skipped} skipped", f"{s.failed} failed"]
    if s.pending:
        parts.append(f"{s.pending} pending")
    head = f"sweep {name}: {s.total} tasks: " + ", ".join(parts)
    tail = f" in {s.seconds:.1f} s on {s.workers} workers; results in {s.store}"
    notes = {
        "time_limit": " (stopped at the time limit; rerun to resume)",
        "interrupted": " (interrupted; rerun to resume)",
    }
    extra = notes.get(s.status, "")
    if s.duplicates:
        extra += f"; {s.duplicates} repeated specs ran once"
    if s.unreadable_lines:
        extra += f"; {s.unreadable_lines} unreadable store lines skipped"
    return head + tail + extra

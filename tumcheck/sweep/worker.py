"""What runs on a worker: one task spec to its store record, the main-thread preload, an example task.

``_run_chunk`` and ``_run_task`` are what :func:`~tumcheck.sweep.runner.run_sweep`
submits to Dask: they seed the global generators from the spec, run the task
function, convert its result to plain data, move its timing fields apart
(:func:`merge_timing` puts them back) and return the record as one JSON line,
a raised exception as the task's failure.  ``_Preload`` imports modules in
each worker's main thread before tasks run.
"""

from __future__ import annotations

import contextlib
import hashlib
import json
import os
import random
import socket
import time
import traceback
from collections.abc import Callable
from typing import Any

import numpy as np
from distributed.diagnostics.plugin import WorkerPlugin

from tumcheck.sweep.plain import _key_of_canonical, to_plain

_TRACEBACK_CHARS = 4000


# ----------------------------------------------------------- the example
def example_task(spec: dict) -> dict:
    """A small task function for trying out sweeps: seeded draws, optional sleep and failure.

    Draws ``spec["draws"]`` integers in ``[0, 1000)`` from
    ``numpy.random.default_rng(spec["seed"])`` and returns them with their
    total; sleeps ``spec.get("sleep", 0)`` seconds first (to stand for real
    work) and raises ``ValueError`` if ``spec.get("fail")`` is true.

    >>> example_task({"draws": 3, "seed": 1})
    {'draws': [473, 511, 755], 'total': 1739}
    """
    if spec.get("sleep"):
        time.sleep(float(spec["sleep"]))
    if spec.get("fail"):
        raise ValueError(f"task asked to fail (draws={spec.get('draws')})")
    draws = np.random.default_rng(spec["seed"]).integers(0, 1000, size=int(spec["draws"]))
    return {"draws": draws.tolist(), "total": int(draws.sum())}


# Stores name their task function by module and qualified name (sweep.json): keep the name it has always had.
example_task.__module__ = "tumcheck.sweep"


# --------------------------------------------------------- on the worker
class _Preload(WorkerPlugin):
    """Import modules on every worker, present and future, in its main thread, before it runs tasks.

    Tasks run in a worker's thread pool, and some extension modules may only
    be imported in a main thread (cysignals, which passagemath-cmr loads,
    installs signal handlers on import).  A module that is not installed is
    skipped: the task then reports its own ImportError.
    """

    def __init__(self, modules: tuple[str, ...]):
        self.modules = modules
        self.name = "tumcheck-preload-" + hashlib.sha256(",".join(modules).encode()).hexdigest()[:12]

    def setup(self, worker) -> None:
        import importlib

        for module in self.modules:
            with contextlib.suppress(ImportError):
                importlib.import_module(module)


def _seed_globals(spec: dict) -> None:
    seed = spec.get("seed")
    if isinstance(seed, int) and not isinstance(seed, bool):
        random.seed(seed)
        np.random.seed(seed % 2**32)


def _run_task(canonical: str, task_function: Callable, timing_keys: tuple[str, ...]) -> str:
    """Run one task on a worker and return its store record as one JSON line.

    The record is serialized here, on the worker, so that a result that is not
    plain data is recorded as that task's failure, and only text travels back.
    """
    spec = json.loads(canonical)
    started = time.time()
    clock = time.perf_counter()
    # CPU time of the whole worker process (solvers may run in threads of their own, as highspy does):
    # what the task costs, whatever else shares the core.
    cpu_clock = time.process_time()
    fields: dict[str, Any] = {}
    try:
        _seed_globals(spec)
        result = to_plain(task_function(spec))
        fields = _split_timing(result, timing_keys)
        record = {"status": "done", "result": result, "error": None}
    except Exception as exc:  # a failing task is data, not a reason to stop the sweep
        record = {"status": "failed", "result": None, "error": _error_dict(exc)}
    timing = {
        "wall_seconds": time.perf_counter() - clock,
        "cpu_seconds": time.process_time() - cpu_clock,
        "started": started,
        "worker": f"{socket.gethostname()}:{os.getpid()}",
        "fields": fields,
    }
    return _record_line(_key_of_canonical(canonical), spec, timing=timing, **record)


def _split_timing(result: Any, timing_keys: tuple[str, ...]) -> dict[str, Any]:
    """Remove the timing fields from ``result`` (in place) and return them by path.

    A timing key is a dotted path of dict keys (``"cmr.seconds"`` is
    ``result["cmr"]["seconds"]``); paths that are absent are skipped.
    """
    timing = {}
    for path in timing_keys:
        *parents, last = path.split(".")
        node = result
        for part in parents:
            node = node.get(part) if isinstance(node, dict) else None
        if isinstance(node, dict) and last in node:
            timing[path] = node.pop(last)
    return timing


def merge_timing(record: dict) -> Any:
    """A record's result with its timing fields put back where the task returned them.

    >>> merge_timing({"result": {"cmr": {"verdict": "TU"}}, "timing": {"fields": {"cmr.seconds": 1.5}}})
    {'cmr': {'verdict': 'TU', 'seconds': 1.5}}
    """
    result = json.loads(json.dumps(record["result"]))
    for path, value in record.get("timing", {}).get("fields", {}).items():
        *parents, last = path.split(".")
        node = result
        for part in parents:
            node = node.get(part) if isinstance(node, dict) else None
        if isinstance(node, dict):
            node[last] = value
    return result


def _error_dict(exc: BaseException) -> dict:
    text = "".join(traceback.format_exception(type(exc), exc, exc.__traceback__))
    return {"type": type(exc).__name__, "message": str(exc), "traceback": text[-_TRACEBACK_CHARS:]}


def _record_line(key: str, spec: dict, *, status: str, result: Any, error: dict | None, timing: dict) -> str:
    record = {"key": key, "spec": spec, "status": status, "result": result, "error": error, "timing": timing}
    return json.dumps(record, sort_keys=True, separators=(",", ":"), allow_nan=False) + "\n"


def _run_chunk(canonicals: list[str], task_function: Callable, timing_keys: tuple[str, ...]) -> str:
    """Run the tasks of one chunk in turn; their records, one line each."""
    return "".join(_run_task(text, task_function, timing_keys) for text in canonicals)

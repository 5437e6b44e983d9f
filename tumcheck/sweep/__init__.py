"""Sweeps: many independent tasks mapped to results on dask.distributed, stored so that they resume.

A *sweep* is a list of **task specifications** -- plain data (dicts of
``str``, ``int``, ``float``, ``bool``, ``None``, lists and dicts), the
parameters of one task plus its own ``seed`` -- and a **task function** that
maps one specification to one result (a dict of plain data).
:func:`run_sweep` maps the specifications to results on a Dask cluster
(Dask's *futures* interface, https://distributed.dask.org/en/stable/client.html):

* by default on a ``LocalCluster`` of worker processes on this machine
  (``processes=True, threads_per_worker=1``: the tasks are CPU bound and
  release no GIL, so one single-threaded process per core);
* ``scheduler="tcp://HOST:PORT"`` uses an existing cluster (its workers need
  tumcheck installed, since task functions travel by reference);
* ``client=`` uses a ``distributed.Client`` the caller already holds.

The subpackage, one module per part (each imports only those above it):

* :mod:`~tumcheck.sweep.plain` -- specs and results as plain data, keys and seeds (:func:`spec_key`);
* :mod:`~tumcheck.sweep.store` -- the results file, read back and resumed (:func:`load_results`);
* :mod:`~tumcheck.sweep.worker` -- what a worker runs: one spec to its record (:func:`example_task`);
* :mod:`~tumcheck.sweep.runner` -- the cluster and the loop that stores results (:func:`run_sweep`);
* :mod:`~tumcheck.sweep.builtin` -- :class:`Sweep`, the phase table and the hunts (:func:`phase_table_sweep`);
* :mod:`~tumcheck.sweep.search` -- randomized searches for TU violators (:func:`search_sweep`);
* :mod:`~tumcheck.sweep.describe` -- the closing summary (:func:`describe_results`).

**The store.**  Each finished task is appended at once (written, flushed and
fsync-ed together with whatever else finished at the same moment) as one line
of ``results.jsonl`` in the output folder, keyed by :func:`spec_key`, the
SHA-256 of the spec's canonical JSON.  A record is::

    {"key": ..., "spec": {...}, "status": "done" | "failed",
     "result": {...} | null, "error": null | {"type", "message", "traceback"},
     "timing": {"wall_seconds", "cpu_seconds", "started", "worker", "fields": {...}}}

Everything that varies from run to run lives in ``timing``: the task's wall
time and CPU time (of its worker process, all threads, while it ran), its
start (Unix time), the worker that ran it, and under ``fields`` the
result fields named in ``timing_keys`` (dotted paths such as
``"cmr.seconds"``; :func:`merge_timing` puts them back).  All other fields
depend only on the spec, so two runs of a sweep give the same
records modulo ``timing`` whatever the number of workers or the order of
completion.  JSON Lines rather than Parquet because results arrive one at a
time and must be durable at once: appending a line is atomic enough (a torn
last line from a crash is detected and skipped), whereas Parquet files are
written whole, so one task per row would mean one file per task or rewriting
the file; and results are nested, ragged dicts (certificates, fraction lists)
that fit no fixed Arrow schema.  For analysis, ``pyarrow.json.read_json``
reads the store directly as long as each field keeps one type.  ``sweep.json`` beside it names the task function,
so that a folder never mixes two sweeps.

**Resume.**  Re-running a sweep into the same folder skips every spec whose
key already has a ``done`` record; failed tasks are tried again.

**Seeds.**  Determinism is the task's business -- it must draw its random
numbers from ``spec["seed"]`` only -- and :func:`task_seed` derives a task's
seed from its parameters and a base seed, so seeds do not depend on the
position of a spec in the list either.  As a safety net the runner also
seeds Python's and numpy's global generators from ``spec["seed"]`` before the
task runs.

**Faults.**  A task that raises is recorded with its error and the sweep goes
on.  A worker process that dies takes only its running tasks with it: the
scheduler reruns them elsewhere (up to ``distributed.scheduler.allowed-failures``
deaths per task, then the task is recorded as failed with ``KilledWorker``),
and the local cluster's nanny starts a new worker.  ``time_limit`` stops
waiting; the tasks left run when the sweep is run again.

**Granularity.**  Dask spends about a millisecond per task (more on a busy
machine); for tasks of a few milliseconds ``chunksize`` runs several specs
per Dask task.

Built-in sweeps (:func:`phase_table_sweep`, :func:`hunt_sweep`,
:func:`search_sweep`) turn plain parameters into a :class:`Sweep`: its spec
list, its task function, its timing keys and the modules its workers must
import first.  On the command line::

    tumcheck sweep phase-table|hunt|search [--workers N | --scheduler tcp://HOST:PORT] --out DIR
                   [--seeds N] [--chunksize K] [--time-limit SECONDS]

shows a progress bar over tasks and ends with the summary.

Example
-------
>>> import tempfile
>>> specs = seeded_specs([{"draws": n} for n in (1, 2, 3)], base_seed=7)
>>> with tempfile.TemporaryDirectory() as out:
...     first = run_sweep(example_task, specs, out, workers=1, progress=False)
...     again = run_sweep(example_task, specs, out, workers=1, progress=False)
...     records = load_results(out)
>>> first.done, first.failed, again.done, again.skipped
(3, 0, 0, 3)
>>> sorted(r["result"]["total"] == example_task(r["spec"])["total"] for r in records.values())
[True, True, True]
"""

from tumcheck.sweep.builtin import (
    FACE_TIMING_KEYS as FACE_TIMING_KEYS,  # public, though never in __all__
)
from tumcheck.sweep.builtin import (
    HUNT_TIMING_KEYS,
    MAIN_THREAD_MODULES,
    PHASE_TIMING_KEYS,
    Sweep,
    face_hunt_sweep,
    hunt_sweep,
    phase_table_sweep,
    write_phase_table,
)
from tumcheck.sweep.describe import describe_results
from tumcheck.sweep.plain import canonical_spec, seeded_specs, spec_key, task_seed, to_plain
from tumcheck.sweep.runner import SweepSummary, local_cluster, run_sweep
from tumcheck.sweep.search import search_sweep, search_task
from tumcheck.sweep.store import MANIFEST_NAME, STORE_NAME, load_results
from tumcheck.sweep.worker import example_task, merge_timing

__all__ = [
    "SweepSummary",
    "run_sweep",
    "local_cluster",
    "load_results",
    "spec_key",
    "canonical_spec",
    "task_seed",
    "seeded_specs",
    "to_plain",
    "example_task",
    "Sweep",
    "search_sweep",
    "search_task",
    "hunt_sweep",
    "face_hunt_sweep",
    "HUNT_TIMING_KEYS",
    "phase_table_sweep",
    "write_phase_table",
    "PHASE_TIMING_KEYS",
    "MAIN_THREAD_MODULES",
    "describe_results",
    "merge_timing",
    "STORE_NAME",
    "MANIFEST_NAME",
]

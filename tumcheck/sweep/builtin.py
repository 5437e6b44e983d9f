"""The built-in sweeps: :class:`Sweep` (a ready sweep) and the phase-table and fractional-vertex hunts.

:func:`phase_table_sweep` (with :func:`write_phase_table`), :func:`hunt_sweep`
and :func:`face_hunt_sweep` turn plain parameters into a :class:`Sweep`: its
spec list, its task function (in :mod:`tumcheck.phase` or
:mod:`tumcheck.fig5`), its timing keys and the modules its workers must import
first.  The randomized search sweep is :mod:`tumcheck.sweep.search`.
"""

from __future__ import annotations

import json
from collections.abc import Callable, Iterable, Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from tumcheck.errors import InputError
from tumcheck.files import write_text
from tumcheck.sweep.plain import _positive_int, _shape
from tumcheck.sweep.runner import SweepSummary, run_sweep
from tumcheck.sweep.store import load_results
from tumcheck.sweep.worker import merge_timing


@dataclass(frozen=True)
class Sweep:
    """A ready sweep: its name, task function, spec list, the result fields that are timings, and preloads.

    >>> from tumcheck.sweep.search import search_sweep, search_task
    >>> sweep = search_sweep((1, 1, 0), 2, matrix="D", max_size=3, tries=5, seeds=2)
    >>> sweep.name, len(sweep.specs), sweep.task is search_task
    ('search', 2, True)
    """

    name: str
    task: Callable[[dict], Any]
    specs: list[dict]
    timing_keys: tuple[str, ...] = ()
    preload: tuple[str, ...] = ()

    def run(self, out_dir: str | Path, **options) -> SweepSummary:
        """:func:`run_sweep` of this sweep into ``out_dir`` (``options`` as there)."""
        return run_sweep(
            self.task,
            self.specs,
            out_dir,
            timing_keys=self.timing_keys,
            preload=self.preload,
            name=self.name,
            **options,
        )


#: Modules that must be imported in a worker's main thread: passagemath-cmr (the CMR oracle of
#: :mod:`tumcheck.cmr`) loads cysignals, which installs signal handlers when imported.
MAIN_THREAD_MODULES = ("sage.matrix.matrix_cmr_sparse",)
PHASE_TIMING_KEYS = ("seconds", "build_seconds", "cmr.seconds")


def phase_table_sweep(
    shapes: Iterable[Sequence[int]] | None = None,
    max_edge_sqs: Iterable[int] | None = None,
    *,
    time_limit: float | None = 120.0,
    cmr: bool | str = "auto",
    cmr_time_limit: float = 30.0,
) -> Sweep:
    """The TU phase table of :mod:`tumcheck.phase`: one cell (B, D or D without flat folds of one space) per task.

    The specs are :func:`tumcheck.phase.phase_specs` (by default the paper's
    shapes and ``max_edge_sq`` 1..5, 60 cells) and the task
    :func:`tumcheck.phase.phase_cell`, which is deterministic (no seed); its
    times go to the records' ``timing``.  ``time_limit`` bounds each cell's
    walk search and ``cmr_time_limit`` its CMR cross-check, so a cell that
    reaches a limit on a slower or busier machine can come out ``UNDECIDED``
    (or without CMR's answer) where a faster one decides it.
    :func:`write_phase_table` turns the store into ``phase-table.md``.

    >>> sweep = phase_table_sweep([(1, 1, 0)], [2])
    >>> [(s["matrix"], s["drop_flat_folds"]) for s in sweep.specs]
    [('B', False), ('D', False), ('D', True)]
    """
    from tumcheck.phase import PAPER_MAX_EDGE_SQ, PAPER_SHAPES, phase_cell, phase_specs

    shapes = [_shape(s) for s in (PAPER_SHAPES if shapes is None else shapes)]
    max_edge_sqs = [
        _positive_int(k, "max_edge_sq") for k in (PAPER_MAX_EDGE_SQ if max_edge_sqs is None else max_edge_sqs)
    ]
    if not shapes or not max_edge_sqs:
        raise InputError("a phase table needs at least one shape and one max_edge_sq")
    specs = phase_specs(shapes, max_edge_sqs, time_limit=time_limit, cmr=cmr, cmr_time_limit=cmr_time_limit)
    preload = MAIN_THREAD_MODULES if cmr else ()
    return Sweep("phase-table", phase_cell, specs, timing_keys=PHASE_TIMING_KEYS, preload=preload)


def write_phase_table(out_dir: str | Path) -> tuple[Path, list[str]]:
    """Write ``phase-table.md`` and the cells' certificates from a phase-table sweep's store.

    Every certificate is re-checked by :func:`tumcheck.certificate.verify_certificate`
    before it is written; a rejected one raises ``RuntimeError`` (the table
    would claim NOT TU without a valid certificate).  Returns the table's path
    and the certificate files written (relative to ``out_dir``).
    """
    from tumcheck.certificate import verify_certificate
    from tumcheck.phase import phase_markdown

    out_dir = Path(out_dir)
    cells = [merge_timing(r) for r in load_results(out_dir).values() if r["status"] == "done"]
    written = []
    (out_dir / "certificates").mkdir(exist_ok=True)
    for cell in sorted(cells, key=lambda c: (c["shape"], c["max_edge_sq"], c["matrix"], bool(c["drop_flat_folds"]))):
        if cell.get("certificate") is None:
            continue
        kind = "B" if cell["matrix"] == "B" else ("D-no-flat-folds" if cell["drop_flat_folds"] else "D")
        name = f"certificates/{'x'.join(map(str, cell['shape']))}-k{cell['max_edge_sq']}-{kind}.json"
        check = verify_certificate(cell["certificate"])
        if not check.ok:
            raise RuntimeError(f"certificate of cell {name} rejected: {'; '.join(check.reasons)}")
        write_text(out_dir / name, json.dumps(cell["certificate"], indent=1) + "\n")
        written.append(name)
    header = (
        "# TU phase table\n\nB (eq. 1) and D (eq. 8) of `TriangleSpace(shape, max_edge_sq)`; sizes are rows x "
        "columns. Computed by `tumcheck sweep phase-table`; the certificates of the NOT TU cells, each re-checked "
        "by the independent verifier, are in `certificates/`.\n\n"
    )
    path = out_dir / "phase-table.md"
    path.write_text(header + phase_markdown(cells))
    return path, written


HUNT_TIMING_KEYS = ("seconds", "build_seconds", "solve_seconds")


def hunt_sweep(
    level: str = "small", *, seeds: int = 4, base_seed: int = 0, scales: Sequence[float] | None = None
) -> Sweep:
    """The fractional-vertex hunt of :mod:`tumcheck.fig5`: one LP per task.

    The grid is :func:`tumcheck.fig5.hunt_specs` (triangle spaces of the
    ``level`` x boundaries x conormals x cost perturbations), with perturbation
    seeds ``base_seed, ..., base_seed + seeds - 1``; each task carries its own
    seed, and :func:`tumcheck.fig5.hunt_task` solves its LP with HiGHS and
    checks the integrality of the optimum exactly.  Build and solve times go
    to the records' ``timing``.  Each LP has a time limit of its own (see
    :func:`tumcheck.fig5.hunt_task`), so on a slower machine an LP can end
    with status ``"time_limit"`` where a faster one solves it.

    >>> sweep = hunt_sweep("small", seeds=2, base_seed=10)
    >>> sweep.name, len(sweep.specs), sorted({s["seed"] for s in sweep.specs})
    ('hunt', 850, [10, 11])
    """
    from tumcheck.fig5 import hunt_specs, hunt_task

    if isinstance(base_seed, bool) or not isinstance(base_seed, int | np.integer):
        raise InputError(f"base seed {base_seed!r} must be an integer")
    seed_values = range(int(base_seed), int(base_seed) + _positive_int(seeds, "seeds"))
    options = {} if scales is None else {"scales": tuple(float(x) for x in scales)}
    return Sweep("hunt", hunt_task, hunt_specs(level, seeds=seed_values, **options), timing_keys=HUNT_TIMING_KEYS)


FACE_TIMING_KEYS = ("seconds", "build_seconds", "solve_seconds", "face_seconds", "face.timings")


def face_hunt_sweep(level: str = "small") -> Sweep:
    """The hunt on optimal faces of :mod:`tumcheck.fig5`: one unperturbed LP and its face per task.

    The grid is :func:`tumcheck.fig5.face_specs` (boundaries x conormals x
    energies x ``max_edge_sq`` x box heights); :func:`tumcheck.fig5.face_task`
    solves the LP, computes its exact duals and explores its optimal face
    (:func:`tumcheck.faces.explore_face`).

    >>> sweep = face_hunt_sweep("small")
    >>> sweep.name, len(sweep.specs) > 100, sweep.specs[0]["energy"]
    ('hunt-faces', True, 'willmore')
    """
    from tumcheck.fig5 import face_specs, face_task

    return Sweep("hunt-faces", face_task, face_specs(level), timing_keys=FACE_TIMING_KEYS)

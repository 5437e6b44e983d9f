"""The hunt for fractional optima: one LP per spec, plain data in and out, so that a sweep runner can map it.

:func:`hunt_task` solves one spec (a boundary from :func:`tumcheck.instances.hunt_boundary`, a seeded cost
perturbation from :func:`tumcheck.instances.hunt_cost`) and reports its integrality; :func:`hunt_specs` is the
search grid (spaces x boundaries x conormals x perturbations x seeds); :func:`run_hunt` runs a grid in turn and
sums it up in a :class:`HuntSummary`.
"""

from __future__ import annotations

import json
import time
from collections.abc import Iterable, Sequence
from dataclasses import dataclass, field
from pathlib import Path

from tumcheck.errors import InputError
from tumcheck.instances import hunt_model
from tumcheck.solve import solve_lp

HUNT_TIME_LIMIT = 120.0


def hunt_task(spec: dict) -> dict:
    """Solve one LP of the hunt and report its integrality (plain data, for a sweep runner).

    ``spec``: ``shape``, ``max_edge_sq``, ``boundary`` (a spec for
    :func:`hunt_boundary`), ``conormal``, optional ``energy`` (default
    ``"willmore"``), ``drop_flat_folds``, ``perturbation``
    (:func:`hunt_cost`), ``seed``, ``denominator``, ``time_limit`` (seconds
    for the LP, default :data:`HUNT_TIME_LIMIT`: a few perturbed LPs make the
    dual simplex crawl).  A boundary that cannot be built is reported with
    status ``"bad_input"``, an LP out of time with ``"time_limit"``.
    """
    start = time.perf_counter()
    base = {"spec": {k: spec[k] for k in ("shape", "max_edge_sq", "boundary", "conormal") if k in spec}}
    try:
        model, _, _ = hunt_model(spec)
    except InputError as exc:
        return {**base, "status": "bad_input", "message": str(exc), "seconds": time.perf_counter() - start}
    result = solve_lp(model, time_limit=spec.get("time_limit", HUNT_TIME_LIMIT))
    report = result.integrality
    out = {
        **base,
        "status": result.status,
        "message": result.message,
        "objective": result.objective,
        "n_rows": model.n_rows,
        "n_cols": model.n_cols,
        "integral": bool(report and report.integral),
        "vertex_proved": bool(report and report.vertex_proved),
        "n_fractional": len(report.exact_values) if report else None,
        "fractional_values": [str(v) for v in report.distinct_values] if report else [],
        "fractional_labels": [label for _, _, label in report.fractional[:12]] if report else [],
        "check": report.message if report else None,
        "build_seconds": model.timings.get("build", 0.0),
        "solve_seconds": result.timings.get("solve", 0.0),
        "seconds": time.perf_counter() - start,
    }
    return out


# Stores name their task function by module and qualified name (sweep.json): keep the name it has always had.
hunt_task.__module__ = "tumcheck.fig5"


def hunt_specs(
    level: str = "default",
    *,
    seeds: Iterable[int] = range(4),
    scales: Sequence[float] = (0.0, 0.01, 0.05, 0.2, 1.0),
) -> list[dict]:
    """The search grid of the hunt: spaces x boundaries x conormals x perturbations x seeds.

    ``level`` ``"small"`` keeps spaces below ~20k columns, ``"default"`` goes
    to ~300k, ``"large"`` adds the ~1.8M-column space of the benchmark.
    Scale 0 is the unperturbed Willmore energy (one seed only).
    """
    spaces = {
        "small": [([2, 2, 1], 2), ([2, 2, 1], 3), ([2, 2, 2], 2), ([2, 2, 2], 3), ([3, 3, 1], 3)],
        "default": [([2, 2, 2], 3), ([3, 3, 1], 3), ([3, 3, 2], 3), ([2, 2, 2], 5), ([3, 3, 2], 5), ([3, 3, 3], 5)],
        "large": [([3, 3, 2], 5), ([4, 4, 2], 5), ([4, 4, 3], 5), ([4, 4, 2], 9)],
    }
    if level not in spaces:
        raise InputError(f"unknown hunt level {level!r}: expected small, default, large")
    boundaries = [
        ("rect:2x2", "up"),
        ("rect:2x2", "inward"),
        ("rect:1x1+1+1", "up"),
        ("loops:2x2@0:1", "toward"),
        ("loops:2x2@0:2", "toward"),
        ("loops:2x2@0:2", "away"),
        ("loops:2x2@0:2", "inward"),
        ("saddle:2", "centroid"),
        ("saddle:2", "above"),
        ("circle:1.5+1.5+1.5", "up"),
    ]
    seeds = list(seeds)
    specs = []
    for shape, max_edge_sq in spaces[level]:
        for boundary, conormal in boundaries:
            for kind in ("additive", "relative"):
                for scale in scales:
                    if scale == 0 and kind != "additive":
                        continue
                    for seed in seeds if scale else seeds[:1]:
                        specs.append(
                            {
                                "shape": shape,
                                "max_edge_sq": max_edge_sq,
                                "boundary": boundary,
                                "conormal": conormal,
                                "perturbation": {"kind": "none" if scale == 0 else kind, "scale": scale},
                                "seed": int(seed),
                            }
                        )
    return specs


@dataclass
class HuntSummary:
    """What a hunt searched and found."""

    lps_solved: int = 0
    bad_input: int = 0
    infeasible: int = 0
    time_limit: int = 0
    fractional: list[dict] = field(default_factory=list)
    largest_n_cols: int = 0
    largest_space: str = ""
    seconds: float = 0.0

    def __str__(self) -> str:
        return (
            f"{self.lps_solved} LPs solved ({self.infeasible} infeasible, {self.time_limit} out of time, "
            f"{self.bad_input} specs without a boundary), "
            f"{len(self.fractional)} fractional optima; largest space searched {self.largest_space} "
            f"({self.largest_n_cols} columns); {self.seconds:.1f} s"
        )


def run_hunt(specs: Iterable[dict], out: str | Path | None = None, *, progress: bool = False) -> HuntSummary:
    """Run :func:`hunt_task` on each spec in turn; append each result to ``out/hunt.jsonl`` if given."""
    specs = list(specs)
    summary = HuntSummary()
    start = time.perf_counter()
    store = None
    if out is not None:
        Path(out).mkdir(parents=True, exist_ok=True)
        store = open(Path(out) / "hunt.jsonl", "a")  # noqa: SIM115 -- closed below
    iterator = specs
    if progress:
        from tqdm import tqdm

        iterator = tqdm(specs, desc="hunt", unit="LP", leave=False)
    try:
        for spec in iterator:
            result = hunt_task(spec)
            if store is not None:
                store.write(json.dumps({"spec": spec, "result": result}) + "\n")
                store.flush()
            if result["status"] == "bad_input":
                summary.bad_input += 1
                continue
            summary.lps_solved += 1
            summary.infeasible += result["status"] == "infeasible"
            summary.time_limit += result["status"] == "time_limit"
            if result.get("n_cols", 0) > summary.largest_n_cols:
                summary.largest_n_cols = result["n_cols"]
                summary.largest_space = f"shape {tuple(spec['shape'])}, max_edge_sq {spec['max_edge_sq']}"
            if result["status"] == "optimal" and not result["integral"]:
                summary.fractional.append({"spec": spec, "result": result})
    finally:
        if store is not None:
            store.close()
    summary.seconds = time.perf_counter() - start
    return summary

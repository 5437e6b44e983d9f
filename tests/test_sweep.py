"""The sweep runner: store and resume, per-task seeds, recorded errors, worker faults, cluster choices."""

from __future__ import annotations

import json
import os
import re
import signal
import sys
import threading
import time
from fractions import Fraction

import cloudpickle
import numpy as np
import pytest
from distributed import Client

from tumcheck.errors import InputError
from tumcheck.sweep import (
    HUNT_TIMING_KEYS,
    MAIN_THREAD_MODULES,
    MANIFEST_NAME,
    STORE_NAME,
    canonical_spec,
    describe_results,
    example_task,
    hunt_sweep,
    load_results,
    local_cluster,
    merge_timing,
    phase_table_sweep,
    run_sweep,
    search_sweep,
    search_task,
    seeded_specs,
    spec_key,
    task_seed,
    to_plain,
    write_phase_table,
)
from tumcheck.sweep.store import _Store

# The task functions defined below travel to the workers by value, since the
# worker processes cannot rely on importing this test module by name.  Workers
# that can import it do so, so heavier imports live inside the tests that use them.
cloudpickle.register_pickle_by_value(sys.modules[__name__])


def global_rng_task(spec: dict) -> dict:
    """Uses the global generators, which the runner seeds from spec["seed"]."""
    import random

    return {"python": random.random(), "numpy": float(np.random.random())}


def opaque_result_task(spec: dict) -> dict:
    return {"handle": object()}


def timed_task(spec: dict) -> dict:
    return {"value": spec["seed"] % 7, "elapsed": time.perf_counter(), "nested": {"kept": 1, "elapsed": time.time()}}


def without_timing(records: dict) -> dict:
    return {key: {f: v for f, v in record.items() if f != "timing"} for key, record in records.items()}


def store_lines(out) -> list[str]:
    path = out / STORE_NAME
    return path.read_text().splitlines() if path.exists() else []


@pytest.fixture(scope="module")
def cluster():
    with local_cluster(2, silence_logs=50) as local:
        yield local


@pytest.fixture(scope="module")
def client(cluster):
    with Client(cluster, set_as_default=False) as c:
        yield c


def mixed_specs(n: int = 10, failing: tuple[int, ...] = (3, 7), sleep: float = 0.05) -> list[dict]:
    params = [{"draws": 1 + i % 4, "index": i, "sleep": sleep, "fail": i in failing} for i in range(n)]
    return seeded_specs(params, base_seed=2024)


# ------------------------------------------------------------- plain data, keys, seeds
def test_spec_key_is_canonical():
    a = {"shape": (1, 1, 0), "max_edge_sq": 2, "seed": 5}
    b = {"seed": 5, "max_edge_sq": 2, "shape": [1, 1, 0]}
    assert spec_key(a) == spec_key(b)
    assert canonical_spec(a) == '{"max_edge_sq":2,"seed":5,"shape":[1,1,0]}'
    assert spec_key({**a, "seed": 6}) != spec_key(a)
    assert spec_key({"x": 1}) != spec_key({"x": 1.0}) != spec_key({"x": True})
    assert spec_key({"n": np.int64(3)}) == spec_key({"n": 3})


@pytest.mark.parametrize(
    "spec, named",
    [
        ({"a": {"b": object()}}, "spec['a']['b']"),
        ({"x": float("nan")}, "spec['x']"),
        ({"m": {1: 2}}, "spec['m'] has a key 1"),
        ([1, 2], "spec is a list"),
    ],
)
def test_canonical_spec_rejects_non_plain_data(spec, named):
    with pytest.raises(InputError) as info:
        canonical_spec(spec)
    assert named in str(info.value)


def test_run_sweep_names_the_bad_spec(tmp_path):
    with pytest.raises(InputError, match=r"spec #1\['p'\]"):
        run_sweep(example_task, [{"seed": 1, "draws": 1}, {"p": {1, 2}}], tmp_path, progress=False)
    assert not (tmp_path / STORE_NAME).exists()


def test_task_seeds_depend_on_parameters_not_position():
    params = [{"index": i} for i in range(200)]
    forward = {s["index"]: s["seed"] for s in seeded_specs(params, base_seed=1)}
    backward = {s["index"]: s["seed"] for s in seeded_specs(params[::-1], base_seed=1)}
    assert forward == backward
    assert len(set(forward.values())) == 200
    assert forward != {s["index"]: s["seed"] for s in seeded_specs(params, base_seed=2)}
    assert all(0 <= s < 2**32 for s in forward.values())
    assert task_seed({"index": 0}, 1) == forward[0]
    with pytest.raises(InputError, match="already have a 'seed'"):
        seeded_specs([{"seed": 1}], base_seed=0)


def test_to_plain_converts_exactly_and_names_what_it_cannot():
    value = {
        "det": np.int64(-2),
        "x": np.array([[0.5, 1.0]]),
        "frac": [Fraction(-1, 3), Fraction(2)],
        "set": {3, 1},
        4: float("inf"),
    }
    assert to_plain(value) == {"det": -2, "x": [[0.5, 1.0]], "frac": ["-1/3", "2"], "set": [1, 3], "4": "inf"}
    with pytest.raises(TypeError, match=r"result\['a'\]\[1\] of type object"):
        to_plain({"a": [1, object()]})


def test_connection_arguments_are_checked(tmp_path):
    specs = seeded_specs([{"draws": 1}], 0)
    with pytest.raises(InputError, match="at most one"):
        run_sweep(example_task, specs, tmp_path, workers=2, scheduler="tcp://127.0.0.1:1", progress=False)
    with pytest.raises(InputError, match="tcp://HOST:PORT"):
        run_sweep(example_task, specs, tmp_path, scheduler="127.0.0.1:8786", progress=False)
    with pytest.raises(InputError, match="workers=0"):
        run_sweep(example_task, specs, tmp_path, workers=0, progress=False)


def test_a_folder_holds_one_task_and_one_running_sweep(tmp_path):
    (tmp_path / MANIFEST_NAME).write_text(json.dumps({"task": "tumcheck.sweep:other_task"}))
    with pytest.raises(InputError, match="holds results of task tumcheck.sweep:other_task"):
        run_sweep(example_task, seeded_specs([{"draws": 1}], 0), tmp_path, progress=False)
    busy = tmp_path / "busy"
    store = _Store(busy, "tumcheck.sweep:example_task")
    try:
        with pytest.raises(InputError, match="in use by another running sweep"):
            run_sweep(example_task, seeded_specs([{"draws": 1}], 0), busy, progress=False)
    finally:
        store.close()


def test_stores_name_the_built_in_tasks_as_before(tmp_path):
    """sweep.json names the task function by module and name, so a store written earlier still resumes."""
    from tumcheck.fig5 import face_task, hunt_task

    tasks = ((example_task, "tumcheck.sweep"), (search_task, "tumcheck.sweep"))
    for task, module in tasks + ((hunt_task, "tumcheck.fig5"), (face_task, "tumcheck.fig5")):
        name = task.__name__
        run_sweep(task, [], tmp_path / name, progress=False)
        assert json.loads((tmp_path / name / MANIFEST_NAME).read_text())["task"] == f"{module}:{name}"


# ------------------------------------------------------------------ on a cluster
def test_one_worker_and_two_workers_give_identical_stores(tmp_path, cluster, client):
    specs = mixed_specs()
    one = run_sweep(example_task, specs, tmp_path / "one", workers=1, progress=False)
    # The same sweep in the opposite order, on a two-worker cluster given by its address.
    two = run_sweep(example_task, specs[::-1], tmp_path / "two", scheduler=cluster.scheduler_address, progress=False)
    assert (one.workers, two.workers) == (1, 2)
    assert (one.done, one.failed, one.skipped) == (two.done, two.failed, two.skipped) == (8, 2, 0)
    records_one, records_two = load_results(tmp_path / "one"), load_results(tmp_path / "two")
    assert without_timing(records_one) == without_timing(records_two)
    chunked = run_sweep(example_task, specs, tmp_path / "chunked", client=client, chunksize=4, progress=False)
    assert (chunked.done, chunked.failed) == (8, 2)
    assert without_timing(load_results(tmp_path / "chunked")) == without_timing(records_one)
    assert records_one != records_two  # the timing fields do differ ...
    assert len({r["timing"]["worker"] for r in records_two.values()}) == 2  # ... and both workers ran tasks
    # The store reads as a table for analysis, failed records and all.
    import pyarrow.json

    table = pyarrow.json.read_json(tmp_path / "one" / STORE_NAME)
    assert table.num_rows == 10 and table.column("status").to_pylist().count("failed") == 2
    # Every result is the task's own value for its spec, computed here in-process.
    for record in records_one.values():
        if record["spec"]["fail"]:
            assert record["status"] == "failed" and record["result"] is None
        else:
            assert record["status"] == "done" and record["result"] == example_task(record["spec"])


def test_resume_skips_what_is_done(tmp_path, client):
    specs = mixed_specs(12, failing=(5,), sleep=0)
    first = run_sweep(example_task, specs[:5], tmp_path, client=client, progress=False)
    assert (first.done, first.skipped, first.failed) == (5, 0, 0)
    # An interrupted write leaves a torn last line behind.
    with (tmp_path / STORE_NAME).open("a") as handle:
        handle.write('{"key": "0123')
    second = run_sweep(example_task, specs, tmp_path, client=client, progress=False)
    assert (second.done, second.skipped, second.failed, second.unreadable_lines) == (6, 5, 1, 1)
    assert second.status == "complete" and not second.success
    assert len(store_lines(tmp_path)) == 5 + 1 + 7  # no done task was run twice
    # Failed tasks are tried again; done ones never; with nothing to run no cluster is needed.
    third = run_sweep(example_task, specs, tmp_path, client=client, progress=False)
    assert (third.done, third.skipped, third.failed) == (0, 11, 1)
    done_only = [s for s in specs if not s["fail"]]
    fourth = run_sweep(example_task, done_only + done_only[:2], tmp_path, workers=1, progress=False)
    assert (fourth.done, fourth.skipped, fourth.duplicates, fourth.workers) == (0, 11, 2, 0)
    records = load_results(tmp_path)
    assert sorted(records) == sorted(spec_key(s) for s in specs)
    assert sum(r["status"] == "done" for r in records.values()) == 11


def test_errors_are_recorded_and_do_not_stop_the_sweep(tmp_path, client):
    specs = mixed_specs(6, failing=(0, 4), sleep=0)
    summary = run_sweep(example_task, specs, tmp_path / "raises", client=client, progress=False)
    assert (summary.done, summary.failed) == (4, 2)
    assert sorted(f["spec"]["index"] for f in summary.failures) == [0, 4]
    assert "4 done, 0 skipped, 2 failed" in summary.message
    failed = [r for r in load_results(tmp_path / "raises").values() if r["status"] == "failed"]
    for record in failed:
        assert record["error"]["type"] == "ValueError"
        assert record["error"]["message"] == f"task asked to fail (draws={record['spec']['draws']})"
        assert "example_task" in record["error"]["traceback"]
    # A result that is not plain data is that task's failure, named in the error.
    opaque = run_sweep(opaque_result_task, specs[:2], tmp_path / "opaque", client=client, progress=False)
    assert opaque.failed == 2
    assert opaque.failures[0]["type"] == "TypeError"
    assert "result['handle'] of type object is not plain data" in opaque.failures[0]["message"]


def test_global_generators_are_seeded_per_task(tmp_path, client):
    specs = seeded_specs([{"index": i} for i in range(6)], base_seed=3)
    first = run_sweep(global_rng_task, specs, tmp_path / "a", client=client, progress=False)
    second = run_sweep(global_rng_task, specs[::-1], tmp_path / "b", client=client, progress=False)
    assert first.done == second.done == 6
    a, b = load_results(tmp_path / "a"), load_results(tmp_path / "b")
    assert without_timing(a) == without_timing(b)
    assert len({r["result"]["numpy"] for r in a.values()}) == 6


def test_timing_keys_are_kept_apart_from_results(tmp_path, client):
    specs = seeded_specs([{"index": i} for i in range(3)], base_seed=0)
    keys = ("elapsed", "nested.elapsed", "absent", "value.not_a_dict")
    run_sweep(timed_task, specs, tmp_path, client=client, progress=False, timing_keys=keys)
    for record in load_results(tmp_path).values():
        assert record["result"] == {"value": record["spec"]["seed"] % 7, "nested": {"kept": 1}}
        assert set(record["timing"]) == {"wall_seconds", "cpu_seconds", "started", "worker", "fields"}
        assert set(record["timing"]["fields"]) == {"elapsed", "nested.elapsed"}
        merged = merge_timing(record)
        assert merged["nested"] == {"kept": 1, "elapsed": record["timing"]["fields"]["nested.elapsed"]}
        assert merged["elapsed"] == record["timing"]["fields"]["elapsed"]


def test_time_limit_stops_waiting_and_the_rest_resumes(tmp_path, client):
    specs = seeded_specs([{"draws": 1, "index": i, "sleep": 0.6} for i in range(6)], base_seed=0)
    # Six 0.6 s tasks on two workers need at least 1.8 s, so some are still pending at 1.2 s.
    partial = run_sweep(example_task, specs, tmp_path, client=client, progress=False, time_limit=1.2)
    assert partial.status == "time_limit"
    assert partial.pending == 6 - partial.done > 0
    assert "pending" in partial.message
    rest = run_sweep(example_task, specs, tmp_path, client=client, progress=False)
    assert (rest.status, rest.skipped, rest.done) == ("complete", partial.done, partial.pending)


def test_a_killed_worker_costs_only_its_tasks(tmp_path):
    """SIGKILL one worker process of two mid-sweep: its tasks rerun and the results match an undisturbed run."""
    specs = seeded_specs([{"draws": 3, "index": i, "sleep": 0.25} for i in range(16)], base_seed=9)
    with (
        local_cluster(2, silence_logs=50) as lc,
        Client(lc, set_as_default=False) as faulty,
    ):
        pids = faulty.run(os.getpid)
        victim = sorted(pids.values())[0]
        killed_at: list[int] = []

        def kill_when_running():
            deadline = time.monotonic() + 30
            while len(store_lines(tmp_path)) < 2 and time.monotonic() < deadline:
                time.sleep(0.02)
            killed_at.append(len(store_lines(tmp_path)))
            os.kill(victim, signal.SIGKILL)

        killer = threading.Thread(target=kill_when_running, daemon=True)
        killer.start()
        summary = run_sweep(example_task, specs, tmp_path, client=faulty, progress=False, time_limit=60)
        killer.join(timeout=5)
        assert killed_at and killed_at[0] < len(specs)  # the kill came while tasks were running
        faulty.wait_for_workers(2, timeout=30)
        assert victim not in faulty.run(os.getpid).values()
    assert (summary.status, summary.done, summary.failed, summary.pending) == ("complete", 16, 0, 0)
    records = load_results(tmp_path)
    assert {r["key"]: r["result"] for r in records.values()} == {
        spec_key(s): example_task({**s, "sleep": 0}) for s in specs
    }
    assert len(store_lines(tmp_path)) == 16


# ------------------------------------------------------------------ built-in sweeps
def test_search_sweep_specs_are_plain_seeded_and_checked():
    sweep = search_sweep((1, 1, 1), 2, matrix="B", max_size=6, tries=50, seeds=5, base_seed=11)
    assert sweep == search_sweep([1, 1, 1], 2, matrix="B", max_size=6, tries=50, seeds=5, base_seed=11)
    assert [s["replica"] for s in sweep.specs] == list(range(5))
    assert len({s["seed"] for s in sweep.specs}) == 5
    assert all(json.loads(canonical_spec(s)) == s for s in sweep.specs)
    assert sweep.specs[0]["seed"] != search_sweep((1, 1, 1), 2, matrix="B", base_seed=12).specs[0]["seed"]
    for bad, named in [
        ({"matrix": "C"}, "matrix='C'"),
        ({"method": "holes"}, "method='holes'"),
        ({"seeds": 0}, "seeds=0"),
        ({"shape": (1, 1)}, "shape=(1, 1)"),
    ]:
        with pytest.raises(InputError, match=re.escape(named)):
            search_sweep(**{"shape": (1, 1, 1), "max_edge_sq": 2, **bad})


@pytest.mark.parametrize("matrix, method, max_size", [("B", "det", 8), ("D", "camion", 20)])
def test_search_sweep_finds_certificates_that_check_independently(tmp_path, client, matrix, method, max_size):
    import sympy

    from tumcheck.matrices import build_matrix

    sweep = search_sweep((1, 1, 1), 2, matrix=matrix, method=method, max_size=max_size, tries=150, seeds=3)
    summary = sweep.run(tmp_path, client=client, progress=False)
    assert (summary.done, summary.failed) == (3, 0)
    matrix = build_matrix((1, 1, 1), 2, matrix).matrix.toarray()
    found = 0
    for record in load_results(tmp_path).values():
        result = record["result"]
        assert "search_seconds" not in result and "seconds" not in result["stats"]
        assert result["stats"]["seed"] == record["spec"]["seed"]
        if result["verdict"] == "NOT TU":
            found += 1
            cert = result["certificate"]
            entries = matrix[np.ix_(cert["rows"], cert["cols"])]
            assert entries.tolist() == cert["entries"]
            assert sympy.Matrix(entries.tolist()).det() == cert["determinant"] and abs(cert["determinant"]) >= 2
            if method == "camion":
                eulerian = result["stats"]["eulerian_submatrix"]
                square = matrix[np.ix_(eulerian["rows"], eulerian["cols"])]
                assert not (square.sum(axis=0) % 2).any() and not (square.sum(axis=1) % 2).any()
                assert square.sum() % 4 == 2
        else:
            assert result["verdict"] == "UNDECIDED" and result["certificate"] is None
    assert found >= 1  # B of the unit cube has 6 x 6 violators, D 9 x 9 ones; 150 tries meet some


def test_cli_sweep_search_runs_resumes_and_reports(tmp_path, cluster, capsys):
    from tumcheck.cli import main

    argv = ["sweep", "search", "--matrix", "B", "--max-size", "6", "--tries", "100", "--no-progress"]
    argv += ["--scheduler", cluster.scheduler_address, "--out", str(tmp_path)]
    assert main([*argv, "--seeds", "2"]) == 0
    first = capsys.readouterr().out
    assert "sweep search: 2 tasks: 2 done, 0 skipped, 0 failed" in first and "verdicts:" in first
    assert main([*argv, "--seeds", "3"]) == 0
    assert "3 tasks: 1 done, 2 skipped, 0 failed" in capsys.readouterr().out
    assert main(["sweep", "search", "--workers", "0", "--out", str(tmp_path)]) == 2
    assert capsys.readouterr().err.strip() == "tumcheck sweep: error: workers=0 must be a positive integer"


def test_hunt_sweep_runs_the_fig5_lps_as_a_direct_call_would(tmp_path, client):
    from tumcheck.fig5 import hunt_task

    sweep = hunt_sweep("small", seeds=2, base_seed=0)
    assert len({canonical_spec(s) for s in sweep.specs}) == len(sweep.specs)
    assert {s["seed"] for s in sweep.specs} == {0, 1}
    specs = sweep.specs[:3] + sweep.specs[-3:]
    summary = run_sweep(sweep.task, specs, tmp_path, client=client, timing_keys=sweep.timing_keys, progress=False)
    assert (summary.done, summary.failed) == (6, 0)
    for record in load_results(tmp_path).values():
        assert set(HUNT_TIMING_KEYS) == set(record["timing"]["fields"])
        direct = to_plain(hunt_task(record["spec"]))
        assert record["result"] == {k: v for k, v in direct.items() if k not in HUNT_TIMING_KEYS}
    lines = describe_results("hunt", load_results(tmp_path))
    assert lines[0].startswith("LP statuses: ") and any(line.startswith("fractional optima: ") for line in lines)


def test_cli_sweep_hunt_builds_the_hunt_grid(tmp_path):
    from tumcheck.cli import build_parser
    from tumcheck.cli.sweep import _sweep_of
    from tumcheck.fig5 import hunt_specs

    args = build_parser().parse_args(["sweep", "hunt", "--seeds", "2", "--base-seed", "5", "--out", str(tmp_path)])
    sweep = _sweep_of(args)
    assert (sweep.name, sweep.timing_keys) == ("hunt", HUNT_TIMING_KEYS)
    assert sweep.specs == hunt_specs("small", seeds=[5, 6])


def test_phase_table_sweep_with_cmr_on_workers_writes_a_verified_table(tmp_path, cluster):
    """phase_cell runs CMR, whose import must happen on a worker's main thread: the sweep preloads it."""
    from tumcheck.certificate import verify_certificate
    from tumcheck.phase import phase_cell

    sweep = phase_table_sweep(["1x1x0"], [2], cmr=True)
    assert sweep.preload == MAIN_THREAD_MODULES and len(sweep.specs) == 3
    summary = sweep.run(tmp_path, scheduler=cluster.scheduler_address, progress=False)
    assert (summary.done, summary.failed) == (3, 0), summary.failures
    records = load_results(tmp_path)
    for record in records.values():
        assert set(record["timing"]["fields"]) >= {"seconds", "build_seconds", "cmr.seconds"}
        direct = phase_cell(record["spec"])
        assert merge_timing(record).keys() == direct.keys()
        assert (
            record["result"]["verdict"] == direct["verdict"]
            and record["result"]["cmr"]["verdict"] == direct["cmr"]["verdict"]
        )
    verdicts = sorted(
        (r["spec"]["matrix"], r["spec"]["drop_flat_folds"], r["result"]["verdict"]) for r in records.values()
    )
    assert verdicts == [("B", False, "TU"), ("D", False, "NOT TU"), ("D", True, "TU")]
    table, certificates = write_phase_table(tmp_path)
    assert certificates == ["certificates/1x1x0-k2-D.json"]
    assert "| (1, 1, 0) | 2 | 6 x 8 | TU; CMR TU" in table.read_text()
    assert verify_certificate(tmp_path / certificates[0]).ok
    assert describe_results("phase-table", records) == ["cells: NOT TU 1, TU 2"]
    # A stored certificate that no longer checks out stops the table from being written.
    lines = store_lines(tmp_path)
    tampered = [json.loads(line) for line in lines]
    for record in tampered:
        if record["result"]["certificate"]:
            record["result"]["certificate"]["submatrix"]["determinant"] *= -1
    (tmp_path / STORE_NAME).write_text("".join(json.dumps(r) + "\n" for r in tampered))
    with pytest.raises(RuntimeError, match="certificate of cell certificates/1x1x0-k2-D.json rejected"):
        write_phase_table(tmp_path)


def test_cli_sweep_phase_table_writes_the_table(tmp_path, cluster, capsys):
    from tumcheck.cli import main

    argv = ["sweep", "phase-table", "--shapes", "1x1x0", "--max-edge-sq", "2", "--cmr", "never", "--no-progress"]
    argv += ["--scheduler", cluster.scheduler_address, "--out", str(tmp_path)]
    assert main(argv) == 0
    out = capsys.readouterr().out
    assert "sweep phase-table: 3 tasks: 3 done, 0 skipped, 0 failed" in out
    assert "cells: NOT TU 1, TU 2" in out and "1 certificates, each re-checked by the verifier" in out
    assert "| (1, 1, 0) | 2 | 6 x 8 | TU |" in (tmp_path / "phase-table.md").read_text()
    assert main(["sweep", "phase-table", "--shapes", "1x1", "--out", str(tmp_path)]) == 2
    assert "shape='1x1'" in capsys.readouterr().err

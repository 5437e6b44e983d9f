"""What a new user meets at the command line: refusals in one line, words for path errors, quiet pipes,
Ctrl-C, help texts, and labels that cost nothing until read."""

import json
import os
import subprocess
import sys

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

import tumcheck.cli.build
from tumcheck.cli import main
from tumcheck.lattice import TriangleSpace

SMALL = ["--shape", "1", "1", "1", "--max-edge-sq", "2"]


def one_line_error(capsys) -> str:
    captured = capsys.readouterr()
    assert captured.out == ""
    lines = captured.err.strip().splitlines()
    assert len(lines) == 1, captured.err
    return lines[0]


@pytest.mark.parametrize("command", [["build"], ["solve", "--boundary", "rect:2x2"]])
def test_a_space_too_large_is_refused_in_one_line_with_its_estimate(capsys, command):
    assert main([command[0], "--shape", "200", "200", "200", "--max-edge-sq", "9", *command[1:]]) == 2
    line = one_line_error(capsys)
    assert "refusing to build: estimated" in line and "GB" in line and "--max-memory" in line


def test_the_default_memory_limit_is_the_memory_available(capsys, monkeypatch):
    import tumcheck.solve

    monkeypatch.setattr(tumcheck.solve, "available_memory_gb", lambda: 0.05)
    assert main(["build", *SMALL]) == 2  # the estimate (0.15 GB) is above what is "available"
    assert "above the limit of 0.05 GB" in one_line_error(capsys)
    assert main(["build", *SMALL, "--max-memory", "inf"]) == 0


@pytest.mark.parametrize("limit", ["-1", "0", "nan"])
def test_a_memory_limit_that_is_not_positive_is_bad_input(capsys, limit):
    assert main(["build", *SMALL, "--max-memory", limit]) == 2
    assert "--max-memory" in one_line_error(capsys)


def test_a_bad_boundary_is_one_line_before_any_estimate(capsys):
    assert main(["solve", "--shape", "2", "2", "1", "--max-edge-sq", "2", "--boundary", "square:2"]) == 2
    line = one_line_error(capsys)
    assert "unknown boundary spec 'square:2'" in line and "saddle:W" in line


@pytest.mark.parametrize(
    "make, args, words",
    [
        (lambda p: p.write_text("x"), ["reproduce", "theorem1", "--out"], "not a folder"),
        (lambda p: None, ["build", *SMALL, "--out"], "does not exist"),
    ],
)
def test_path_errors_are_said_in_words_naming_the_path(tmp_path, capsys, make, args, words):
    target = tmp_path / "taken"
    make(target)
    path = str(target) if args[0] == "reproduce" else str(tmp_path / "missing" / "D.mtx")
    assert main([*args, path]) == 2
    line = one_line_error(capsys)
    assert words in line and "Errno" not in line
    assert (str(target) if args[0] == "reproduce" else str(tmp_path / "missing")) in line


def test_ctrl_c_is_one_line_and_status_130(capsys, monkeypatch):
    def interrupted(args):
        raise KeyboardInterrupt

    monkeypatch.setattr(tumcheck.cli.build, "_run_build", interrupted)  # where the parser looks it up
    assert main(["build", *SMALL]) == 130
    assert capsys.readouterr().err.strip() == "tumcheck build: interrupted"


def test_an_interrupted_write_leaves_no_file(tmp_path, monkeypatch):
    import scipy.io

    from tumcheck.matrices import build_matrix

    def half_then_interrupt(stream, *args, **kwargs):
        stream.write(b"%%MatrixMarket half")
        raise KeyboardInterrupt

    monkeypatch.setattr(scipy.io, "mmwrite", half_then_interrupt)
    with pytest.raises(KeyboardInterrupt):
        build_matrix((1, 1, 1), 2, "D").write(tmp_path / "D.mtx")
    assert list(tmp_path.iterdir()) == []


def test_a_closed_pipe_is_normal():
    done = subprocess.run(
        f"{sys.executable} -m tumcheck.cli build {' '.join(SMALL)} | head -1",
        shell=True,
        capture_output=True,
        text=True,
    )
    assert done.stdout.startswith("TriangleSpace(")
    assert "Broken pipe" not in done.stderr and "Traceback" not in done.stderr


def test_labels_are_recomputed_from_the_provenance(tmp_path, capsys):
    from tumcheck.certificate import labels_file

    assert main(["build", *SMALL, "--out", str(tmp_path / "D.mtx")]) == 0
    assert main(["build", *SMALL, "--out", str(tmp_path / "L.mtx"), "--labels"]) == 0
    assert not (tmp_path / "D.mtx.labels.json").exists() and (tmp_path / "L.mtx.labels.json").exists()
    stored = json.loads((tmp_path / "L.mtx.labels.json").read_text())
    rows, cols = labels_file(tmp_path / "D.mtx")
    assert list(rows) == stored["rows"] and list(cols) == stored["columns"]


def test_labels_are_refused_for_an_edited_matrix(tmp_path, capsys):
    from tumcheck.certificate import labels_file
    from tumcheck.errors import InputError
    from tumcheck.verdict import as_integer_matrix

    assert main(["build", *SMALL, "--out", str(tmp_path / "D.mtx")]) == 0
    text = (tmp_path / "D.mtx").read_text().splitlines()
    text[3] = text[3].rsplit(" ", 1)[0] + " -1"  # flip one entry, keep the provenance header
    (tmp_path / "D.mtx").write_text("\n".join(text) + "\n")
    with pytest.raises(InputError, match="entries differ"):
        labels_file(tmp_path / "D.mtx", as_integer_matrix(tmp_path / "D.mtx"))


def test_help_texts_explain_every_option(capsys):
    with pytest.raises(SystemExit):
        main(["solve", "--help"])
    text = " ".join(capsys.readouterr().out.split())
    for needle in ("lattice box", "squared edge length", "Willmore energy", "inward / outward", "up / down",
                   "toward / away", "centroid", "curves", "'leak'", "memory available", "saddle:W"):  # fmt: skip
        assert needle in text, needle
    with pytest.raises(SystemExit):
        main(["--help"])
    assert "examples:" in capsys.readouterr().out
    with pytest.raises(SystemExit):
        main(["verify", "--help"])
    assert "determinant" in capsys.readouterr().out


@settings(max_examples=40, deadline=None)
@given(st.tuples(st.integers(0, 3), st.integers(0, 3), st.integers(0, 2)), st.integers(1, 10))
def test_template_counts_equal_the_enumeration(shape, max_edge_sq):
    space = TriangleSpace(shape, max_edge_sq)
    counts = space.dictionary_counts()
    k = space.edge_triangle_counts().astype(int)
    assert counts.n_triangles == space.n_triangles
    assert counts.sum_k_sq == int((k**2).sum())
    assert counts.n_edges_bound >= space.n_edges


def test_ctrl_c_stops_a_running_highs_solve_at_once():
    import os
    import signal
    import threading

    from tumcheck.boundary import circle
    from tumcheck.solve import build_model, load_model, new_highs, run_interruptibly

    space = TriangleSpace((4, 4, 2), 5)
    model = build_model(space, circle(space, 2.0, (2.0, 2.0, 0), conormal="up"))
    highs = new_highs()
    load_model(highs, model)
    highs.setOptionValue("presolve", "off")
    # A real SIGINT to this process, with Python's own handler (another test may have left a different one), sent
    # once HiGHS is running, so that it lands inside the solve whatever the machine's speed.
    previous = signal.signal(signal.SIGINT, signal.default_int_handler)
    start_solve = highs.startSolve
    timers = []

    def start_then_interrupt():
        thread = start_solve()
        timers.append(threading.Timer(0.05, os.kill, (os.getpid(), signal.SIGINT)))
        timers[0].start()
        return thread

    highs.startSolve = start_then_interrupt
    try:
        with pytest.raises(KeyboardInterrupt):
            run_interruptibly(highs)
    finally:
        for timer in timers:
            timer.cancel()
        signal.signal(signal.SIGINT, previous)
    import highspy

    assert highs.getModelStatus() == highspy.HighsModelStatus.kInterrupt


def test_verbose_anywhere_switches_the_solver_log(monkeypatch, capsys):
    import tumcheck.solve.highs  # new_highs reads the switch there

    monkeypatch.setattr(tumcheck.solve.highs, "_SOLVER_LOG", False)
    assert main(["build", *SMALL, "--verbose"]) == 0
    assert tumcheck.solve.highs._SOLVER_LOG is True
    monkeypatch.setattr(tumcheck.solve.highs, "_SOLVER_LOG", False)
    assert main(["build", *SMALL]) == 0
    assert tumcheck.solve.highs._SOLVER_LOG is False


def test_progress_bars_redraw_rarely_when_stderr_is_a_file(monkeypatch, capsys):
    # tqdm reads TQDM_MININTERVAL when first imported; a log file keeps every redraw, so the CLI asks for few.
    monkeypatch.setenv("TQDM_MININTERVAL", "")  # recorded, so that the teardown restores the session's value
    monkeypatch.delenv("TQDM_MININTERVAL")
    assert main(["build", "--shape", "1", "1", "0", "--max-edge-sq", "2", "--matrix", "B"]) == 0
    assert os.environ["TQDM_MININTERVAL"] == "30"
    monkeypatch.setenv("TQDM_MININTERVAL", "2")  # the user's own setting wins
    assert main(["build", "--shape", "1", "1", "0", "--max-edge-sq", "2", "--matrix", "B"]) == 0
    assert os.environ["TQDM_MININTERVAL"] == "2"


def test_a_log_file_gets_a_few_redraws_of_column_generations_bar_not_one_per_round():
    env = {key: value for key, value in os.environ.items() if key != "TQDM_MININTERVAL"}
    args = ["solve", "--shape", "4", "4", "2", "--max-edge-sq", "5", "--boundary", "rect:4x4", "--conormal", "up"]
    run = subprocess.run(
        [sys.executable, "-m", "tumcheck.cli", *args, "--method", "colgen", "--progress"],
        capture_output=True,
        text=True,
        env=env,
        check=False,
    )
    assert run.returncode == 0, run.stderr
    rounds = int(run.stdout.split("optimal: ")[1].split(" rounds")[0])
    redraws = run.stderr.replace("\r", "\n").count("row/column generation:")
    assert rounds >= 10 and 1 <= redraws <= 3, (rounds, redraws)


@pytest.mark.parametrize("limit", ["0", "-5", "nan"])
def test_a_time_limit_that_is_not_positive_is_bad_input(capsys, limit):
    argv = ["solve", "--shape", "2", "2", "1", "--max-edge-sq", "2", "--boundary", "rect:2x2", "--conormal", "up"]
    assert main([*argv, "--time-limit", limit]) == 2
    err = capsys.readouterr().err.strip()
    assert err == f"tumcheck solve: error: --time-limit must be positive, got {float(limit)}"

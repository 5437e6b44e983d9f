"""The store: a sweep's append-only ``results.jsonl``, read back by key for analysis and resume.

:func:`load_results` reads the records by key (the last ``done`` record of a
key, else its last record; torn lines skipped).  ``_Store`` is the file one
running sweep appends to: it holds the output folder's lock, checks that
``sweep.json`` names the same task function, and fsyncs every batch of
records it appends.
"""

from __future__ import annotations

import json
import os
from pathlib import Path
from typing import Any

from tumcheck.errors import InputError

STORE_NAME = "results.jsonl"
MANIFEST_NAME = "sweep.json"
_LOCK_NAME = ".sweep.lock"
_FORMAT = "tumcheck-sweep/1"


def load_results(out_dir: str | Path) -> dict[str, dict]:
    """The records of a sweep's store, by key: the last ``done`` record of each key, else its last record.

    Torn or unreadable lines (an interrupted write) are skipped.

    >>> import tempfile
    >>> with tempfile.TemporaryDirectory() as out:
    ...     _ = (Path(out) / STORE_NAME).write_text(
    ...         '{"key": "k", "status": "failed"}\\n{"key": "k", "status": "done"}\\n{"key": "j", "sta')
    ...     records = load_results(out)
    >>> {key: record["status"] for key, record in records.items()}
    {'k': 'done'}
    """
    return _read_store(Path(out_dir) / STORE_NAME)[0]


def _read_store(path: Path, statuses_only: bool = False) -> tuple[dict[str, Any], int]:
    """Records (or just their statuses) by key, and the number of unreadable lines."""
    records: dict[str, Any] = {}
    unreadable = 0
    if not path.exists():
        return records, 0
    with path.open("r", encoding="ascii", errors="replace") as handle:
        for line in handle:
            if not line.strip():
                continue
            try:
                record = json.loads(line)
                key, status = record["key"], record["status"]
            except (ValueError, KeyError, TypeError):
                unreadable += 1
                continue
            previous = records.get(key)
            previous_status = previous if statuses_only or previous is None else previous["status"]
            if previous is None or status == "done" or previous_status != "done":
                records[key] = status if statuses_only else record
    return records, unreadable


class _Store:
    """The append-only results file of one output folder, locked while a sweep writes to it."""

    def __init__(self, out_dir: Path, task: str):
        self.out_dir = out_dir
        self.path = out_dir / STORE_NAME
        out_dir.mkdir(parents=True, exist_ok=True)
        self._lock = (out_dir / _LOCK_NAME).open("a")
        try:
            import fcntl

            fcntl.flock(self._lock, fcntl.LOCK_EX | fcntl.LOCK_NB)
        except ImportError:  # no advisory locks on this platform: go without
            pass
        except OSError:
            self._lock.close()
            raise InputError(f"output folder {out_dir} is in use by another running sweep") from None
        try:
            self._check_manifest(task)
            self.statuses, self.unreadable = _read_store(self.path, statuses_only=True)
            self._file = self.path.open("a", encoding="ascii")
            if not self._ends_with_newline():
                self._file.write("\n")  # end a torn last line so the next record starts clean
        except BaseException:
            self._lock.close()
            raise

    def _ends_with_newline(self) -> bool:
        with self.path.open("rb") as handle:
            if handle.seek(0, os.SEEK_END) == 0:
                return True
            handle.seek(-1, os.SEEK_END)
            return handle.read(1) == b"\n"

    def _check_manifest(self, task: str) -> None:
        from tumcheck import __version__

        manifest = self.out_dir / MANIFEST_NAME
        if manifest.exists():
            try:
                existing = json.loads(manifest.read_text())
            except ValueError:
                raise InputError(f"{manifest} is not valid JSON") from None
            if existing.get("task") != task:
                raise InputError(
                    f"output folder {self.out_dir} holds results of task {existing.get('task')}, not {task}"
                )
        else:
            manifest.write_text(json.dumps({"format": _FORMAT, "task": task, "tumcheck": __version__}, indent=1))

    def append(self, line: str) -> None:
        self._file.write(line)
        self._file.flush()
        os.fsync(self._file.fileno())

    def close(self) -> None:
        self._file.close()
        self._lock.close()

"""The time limit of a search: it counts search nodes and candidates and looks at the time every few of them."""

from __future__ import annotations

import time

_CLOCK_EVERY = 256  # search nodes or candidates between two looks at the clock


class SearchTimeout(Exception):
    """The time limit was reached inside a search."""


class _Clock:
    """The time limit of a search: counts search nodes and candidates, and looks at the time every few of them."""

    def __init__(self, time_limit: float | None, start: float | None = None):
        self.start = time.perf_counter() if start is None else start
        self.deadline = None if time_limit is None else self.start + time_limit
        self.nodes = 0
        self._steps = 0

    def tick(self) -> None:
        """One search node."""
        self.nodes += 1
        self.step()

    def step(self) -> None:
        """One unit of work (a node, a candidate tested); raises :class:`SearchTimeout` past the deadline."""
        self._steps += 1
        if self.deadline is not None and self._steps % _CLOCK_EVERY == 0 and time.perf_counter() > self.deadline:
            raise SearchTimeout

    def expired(self) -> bool:
        return self.deadline is not None and time.perf_counter() > self.deadline

    @property
    def elapsed(self) -> float:
        return time.perf_counter() - self.start

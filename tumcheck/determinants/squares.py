"""The candidate square submatrices of a block: ESU enumeration of the connected Eulerian ones, randomized growth.

:func:`eulerian_squares` lists every connected Eulerian ``k x k`` submatrix once (the candidates of the
exhaustive search); :func:`random_squares` yields the squares met while growing one connected submatrix at
random (the random search).
"""

from __future__ import annotations

import bisect
from collections.abc import Iterator

import numpy as np

from tumcheck.determinants.clock import _Clock
from tumcheck.determinants.graph import Block, SearchGraph

_BITMASK_LIMIT = 4096  # blocks with at most this many vertices are searched on one set of bit masks


def _bit_masks(block: Block, vertices: list[int]) -> tuple[list[int], int]:
    """Adjacency bit masks of the subgraph induced on sorted ``vertices`` (renumbered 0, 1, ...), and its row mask."""
    position = {v: i for i, v in enumerate(vertices)}.get
    neighbours = block.neighbours
    adjacency = []
    for v in vertices:
        mask = 0
        for u in neighbours[v]:
            i = position(u)
            if i is not None:
                mask |= 1 << i
        adjacency.append(mask)
    return adjacency, (1 << bisect.bisect_left(vertices, block.n_rows)) - 1  # rows come first


def _ball_above(block: Block, root: int, radius: int) -> list[int]:
    """``root`` and the vertices above it reachable from it within ``radius`` steps through vertices above it."""
    seen = {root}
    layer = [root]
    for _ in range(radius):
        following = []
        for v in layer:
            for u in block.neighbours[v]:
                if u > root and u not in seen:
                    seen.add(u)
                    following.append(u)
        if not following:
            break
        layer = following
    return sorted(seen)


def _esu_eulerian(adjacency: list[int], row_mask: int, n_vertices: int, k: int, roots, clock: _Clock) -> Iterator[int]:
    """ESU over bit masks: the connected Eulerian sets of ``k`` rows and ``k`` columns rooted in ``roots``.

    The search tree is ``2k`` deep, so it is walked with an explicit stack (a
    recursion would reach Python's limit near order 500).
    """
    col_mask = ((1 << n_vertices) - 1) ^ row_mask
    full = 2 * k

    def viable(check: int, usable: int) -> bool:
        # Every odd-degree vertex in ``check`` still has a usable neighbour.
        while check:
            low = check & -check
            check ^= low
            if not adjacency[low.bit_length() - 1] & usable:
                return False
        return True

    for root in roots:
        above_root = ~((2 << root) - 1)
        low = 1 << root
        start = adjacency[root] & above_root
        if start.bit_count() < 2:
            continue  # the root needs two neighbours above it
        is_row = 1 if low & row_mask else 0
        # A node to enter: (chosen, odd, extension, closed, n_r, n_c, check), where ``check`` holds the
        # odd-degree vertices whose degree or options changed since the parent was viable.
        entering: tuple | None = (low, 0, start, adjacency[root] | low, is_row, 1 - is_row, 0)
        # An open node: [chosen, odd, closed, n_r, n_c, usable, branch, touched by the child last entered].
        stack: list[list] = []
        while True:
            if entering is not None:
                chosen, odd, extension, closed, n_r, n_c, check = entering
                entering = None
                clock.tick()
                usable = extension
                if n_r == k:
                    usable &= col_mask
                if n_c == k:
                    usable &= row_mask
                if viable(check, usable):
                    size = n_r + n_c
                    if size == full:
                        if not odd:
                            yield chosen  # connected, all degrees even (so >= 2)
                    elif size == full - 1:
                        # One vertex is missing: it must touch exactly the odd-degree vertices, an even number.
                        if odd and not odd.bit_count() & 1:
                            while usable:
                                last = usable & -usable
                                usable ^= last
                                if adjacency[last.bit_length() - 1] & chosen == odd:
                                    yield chosen | last
                    else:
                        # Branch on the options of the odd-degree vertex with the fewest (all of usable if there
                        # is none): once they are all excluded, that vertex is stuck, so the remaining siblings
                        # are dead.
                        branch, fewest, rest = usable, full + 1, odd
                        while rest:
                            last = rest & -rest
                            rest ^= last
                            options = adjacency[last.bit_length() - 1] & usable
                            count = options.bit_count()
                            if count < fewest:
                                branch, fewest = options, count
                        stack.append([chosen, odd, closed, n_r, n_c, usable, branch, None])
            if not stack:
                break
            frame = stack[-1]
            chosen, odd, closed, n_r, n_c, usable, branch, touched = frame
            if touched is not None and usable and not viable(odd & touched, usable):
                stack.pop()
                continue
            if not branch:
                stack.pop()
                continue
            last = branch & -branch
            branch ^= last
            usable ^= last
            neighbours = adjacency[last.bit_length() - 1]
            touched = neighbours & chosen
            child_odd = odd ^ touched
            if touched.bit_count() & 1:
                child_odd |= last
            if last & row_mask:
                child_r, child_c, bounded = n_r + 1, n_c, n_r + 1 == k
            else:
                child_r, child_c, bounded = n_r, n_c + 1, n_c + 1 == k
            frame[5], frame[6], frame[7] = usable, branch, touched
            entering = (
                chosen | last,
                child_odd,
                usable | (neighbours & ~closed & above_root),
                closed | neighbours,
                child_r,
                child_c,
                child_odd if bounded else child_odd & (touched | last),
            )


def eulerian_squares(block: Block, k: int, clock: _Clock) -> Iterator[tuple[list[int], list[int]]]:
    """Every connected Eulerian ``k x k`` submatrix of ``block``, once each (local rows, cols).

    ESU enumeration (S. Wernicke, *IEEE/ACM TCBB* 3(4), 2006) of connected
    vertex sets with ``k`` rows and ``k`` columns: the smallest vertex is the
    root, and a set grows only by vertices larger than the root from its
    *extension* set (neighbours of the vertices added that are not adjacent
    to earlier ones).  A vertex adjacent to the current set is either in the
    extension set now or can never be added later.  Hence the pruning: a
    chosen vertex of odd degree needs one more neighbour from the extension
    set, and the search branches on the options of the most constrained such
    vertex only (every completion adds one of them).  Sets are bit masks;
    a large block is searched root by root on the ball of radius ``2k - 1``
    above the root, which holds every set rooted there.
    """
    if block.n_vertices <= _BITMASK_LIMIT:
        adjacency, row_mask = _bit_masks(block, list(range(block.n_vertices)))
        for chosen in _esu_eulerian(adjacency, row_mask, block.n_vertices, k, range(block.n_vertices), clock):
            yield block.split(_bits(chosen))
        return
    n_rows = block.n_rows
    for root in range(block.n_vertices):
        clock.tick()  # roots cost time even when they yield no search node
        if sum(u > root for u in block.neighbours[root]) < 2:
            continue  # the root needs two neighbours above it
        ball = _ball_above(block, root, 2 * k - 1)
        ball_rows = bisect.bisect_left(ball, n_rows)  # the ball is sorted: rows come first
        if ball_rows < k or len(ball) - ball_rows < k:
            continue
        adjacency, row_mask = _bit_masks(block, ball)
        for chosen in _esu_eulerian(adjacency, row_mask, len(ball), k, (0,), clock):
            yield block.split(ball[i] for i in _bits(chosen))


def random_squares(
    graph: SearchGraph, max_size: int, rng: np.random.Generator
) -> Iterator[tuple[Block, list[int], list[int]]]:
    """One randomized growth: the square submatrices met while growing a connected submatrix.

    Starts from a uniformly random nonzero entry and adds rows and columns
    adjacent to the current submatrix, alternately, up to ``max_size x
    max_size``; yields the submatrix (block, local rows, local cols) each time
    it is square.  A candidate is drawn with weight ``16**s`` where ``s`` is the
    number of odd-degree chosen vertices it touches minus the number of
    even-degree ones (a chordless extension of a path scores 1, closing a
    chordless cycle 2), which steers the growth towards Eulerian submatrices,
    the shape of every smallest violator.  (The base 16 was the best of 2, 4,
    8, 16, 64 and 1000 on D of the unit cube.)
    """
    blocks = graph.blocks
    nnz = np.array([b.nnz for b in blocks], dtype=float)
    block = blocks[int(rng.choice(len(blocks), p=nnz / nnz.sum()))]
    neighbours, n_rows = block.neighbours, block.n_rows
    degrees = np.array([len(neighbours[i]) for i in range(n_rows)], dtype=float)
    row = int(rng.choice(n_rows, p=degrees / degrees.sum()))
    col = neighbours[row][int(rng.integers(len(neighbours[row])))]
    degree = {row: 1, col: 1}  # degree of each chosen vertex inside the chosen set
    frontier = (set(neighbours[row]) | set(neighbours[col])) - degree.keys()
    n_r = n_c = 1
    while True:
        if n_r == n_c:
            if n_r >= 2:
                yield (block, *block.split(degree))
            if n_r >= max_size:
                return
            candidates = sorted(frontier)
        elif n_r > n_c:
            candidates = sorted(w for w in frontier if w >= n_rows)
        else:
            candidates = sorted(w for w in frontier if w < n_rows)
        if not candidates:
            return
        scores = np.array([sum(1 if degree[u] & 1 else -1 for u in neighbours[w] if u in degree) for w in candidates])
        weights = 16.0 ** np.clip(scores, -4, 4)
        w = candidates[int(rng.choice(len(candidates), p=weights / weights.sum()))]
        touched = [u for u in neighbours[w] if u in degree]
        for u in touched:
            degree[u] += 1
        degree[w] = len(touched)
        frontier.discard(w)
        frontier.update(u for u in neighbours[w] if u not in degree)
        if w < n_rows:
            n_r += 1
        else:
            n_c += 1


def _bits(mask: int) -> list[int]:
    out = []
    while mask:
        low = mask & -mask
        out.append(low.bit_length() - 1)
        mask ^= low
    return out

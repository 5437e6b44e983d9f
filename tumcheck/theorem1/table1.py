"""The printed Table 1 read literally: what its row and column heads say, and why it cannot be the proof.

:func:`printed_table_facts` computes from the printed heads
(:data:`PRINTED_COLUMNS`, :data:`PRINTED_ROWS`) the facts that
``PRINTED_TABLE_NOTES`` states in the reproduction (``proofs/theorem-1.md``,
Section 9).
"""

from __future__ import annotations

from collections.abc import Sequence

#: The column heads of the printed Table 1, as in the paper copy (3 triangles, 22 quadrangles).
PRINTED_COLUMNS = (
    "T1", "T5", "T9", "T1,2", "T2,3", "T3,4", "T4,5", "T2,5", "T5,6", "T1,6", "T1,7", "T7,8", "T2,8",
    "T1,9", "T9,10", "T10,11", "T1,12", "T12,13", "T9,13", "T9,5", "T5,14", "T14,15", "T6,15", "T16,17", "T5,17",
)  # fmt: skip
#: The 19 printed rows (triangle, edge).
PRINTED_ROWS = tuple(
    [(f"T{i}", "e1") for i in range(1, 9)]
    + [(f"T{i}", "e2") for i in range(9, 14)]
    + [("T9", "e3"), ("T5", "e3")]
    + [(f"T{i}", "e3") for i in range(14, 18)]
)
#: The triangles the text puts around each edge (e2 also holds T1, which shares it with T9).
PRINTED_CHAINS = {"e1": set(range(1, 9)), "e2": {1, *range(9, 14)}, "e3": {5, 9, *range(14, 18)}}
_FAN_EDGES = {1: ("e1", "e2"), 5: ("e1", "e3"), 9: ("e2", "e3")}


def printed_table_facts(columns: Sequence[str] = PRINTED_COLUMNS, rows: Sequence = PRINTED_ROWS) -> dict:
    """What the printed Table 1 says when read literally, computed from its row and column heads.

    A quadrangle ``Ti,j`` lies on the edge whose chain (``PRINTED_CHAINS``)
    holds both triangles; the triangle columns T1, T5, T9 meet their two
    fan edges.  Returned: the printed size, the quadrangles on no common edge,
    the rows the columns need but the table lacks, the rows with an odd sum
    once those are added, and, per edge, whether the quadrangle graph is
    bipartite and which side T1, T5, T9 fall on.

    >>> f = printed_table_facts()
    >>> f["printed_size"], f["no_common_edge"], f["missing_rows"]
    ((19, 25), ['T6,15'], ['(T1, e2)'])
    """
    entries: dict[tuple[str, str], list[str]] = {}
    no_edge, graphs = [], {e: [] for e in PRINTED_CHAINS}
    for col in columns:
        numbers = [int(x) for x in col[1:].split(",")]
        if len(numbers) == 1:
            for edge in _FAN_EDGES[numbers[0]]:
                entries.setdefault((f"T{numbers[0]}", edge), []).append(col)
            continue
        on = [e for e, chain in PRINTED_CHAINS.items() if set(numbers) <= chain]
        if len(on) != 1:
            no_edge.append(col)
            continue
        graphs[on[0]].append(tuple(numbers))
        for n in numbers:
            entries.setdefault((f"T{n}", on[0]), []).append(col)
    printed = {f"({t}, {e})" for t, e in rows}
    needed = sorted(f"({t}, {e})" for t, e in entries)
    missing = [r for r in needed if r not in printed]
    odd = []
    for (t, e), cols in sorted(entries.items()):
        total = sum(1 if c in ("T1", "T5", "T9") else -1 for c in cols)
        if total % 2:
            odd.append(f"({t}, {e})")
    sides = {}
    for edge, pairs in graphs.items():
        colour: dict[int, int] = {}
        bipartite = True
        for start in sorted({n for p in pairs for n in p}):
            if start in colour:
                continue
            colour[start] = 0
            stack = [start]
            while stack:
                u = stack.pop()
                for a, b in pairs:
                    if u in (a, b):
                        w = b if u == a else a
                        if w not in colour:
                            colour[w] = 1 - colour[u]
                            stack.append(w)
                        elif colour[w] == colour[u]:
                            bipartite = False
        fan = {f"T{n}": colour.get(n) for n in (1, 5, 9) if n in PRINTED_CHAINS[edge]}
        sides[edge] = {"quadrangles": len(pairs), "bipartite": bipartite, "fan_sides": fan}
    return {
        "printed_size": (len(rows), len(columns)),
        "no_common_edge": no_edge,
        "missing_rows": missing,
        "rows_needed": len(needed),
        "odd_rows": odd,
        "edges": sides,
        "entry_sum": 2 * 3 - 2 * (len(columns) - 3),
    }


#: What ``theorem1.md`` says of the printed Table 1: a format string over :func:`printed_table_facts`.
PRINTED_TABLE_NOTES = """\
Read literally, the printed Table 1 cannot be the matrix of the proof:

* it has {rows} rows and {cols} columns, so it is not square;
* the columns T1,9 and T1,12 need the row (T1, e2), which is not printed (with it, {needed} rows);
* the column {no_edge} names T6 (a triangle of the e1 chain) and T15 (of the e3 chain), which share no edge,
  so it is no quadrangle of the configuration;
* with (T1, e2) added, the rows {odd} have odd sums, so the matrix is not Eulerian;
* the e1 chain puts T1 and T5 on the same side of its quadrangle graph (both induce the same orientation of
  e1), while T1,9 and T9,5 join T9 directly to both: for three triangles around a vertex this is impossible,
  since the number of such same-orientation contacts is always even (the fan lemma, proofs/theorem-1.md);
  read as T15,16, the column T6,15 would close the odd cycle T5-T14-T15-T16-T17 on e3, impossible when
  quadrangles join opposite orientations (eq. 8);
* its entry sum would be 2 * 3 - 2 * 22 = {total}, 2 mod 4, whatever the rows: that part of the claim only
  counts columns.

More fundamentally, **no** matrix with only T1, T5, T9 as triangle columns and quadrangle chains around
e1, e2, e3 violates Camion's criterion in D as tumcheck builds it (quadrangles join triangles inducing
opposite orientations): going around such an Eulerian submatrix passes T1, T5, T9 in a fan, and a fan is
never twisted (proofs/theorem-1.md, Lemma 4). A violation needs a twisted (Moebius-like) closed chain of
triangle columns, and the shortest has four. The reconstruction therefore keeps the paper's fan and its
chains on e3 (T5 - T9) and e2 (T9 - T1), and replaces the chain on e1 by the cheapest route from T1 back
into T5 through e1 that twists the chain. It then chooses the smallest such configuration, in the
smallest triangle space that holds one (fewest lattice points, then smallest max_edge_sq). Labels follow
the paper's scheme: T1, T5, T9 for the fan, T2..T8 for further triangles met on e1, T10..T13 on e2,
T14..T17 on e3, T18.. for the rest.
"""

"""Summaries of a sweep's stored results: the lines ``tumcheck sweep`` prints at the end."""

from __future__ import annotations


def describe_results(name: str, records: dict[str, dict]) -> list[str]:
    """A few lines summing up a sweep's stored results (what ``tumcheck sweep`` prints at the end).

    >>> describe_results("search", {"k": {"status": "done", "spec": {"seed": 4}, "result": {
    ...     "verdict": "NOT TU", "certificate": {"rows": [0, 1], "determinant": -2}}}})
    ['verdicts: NOT TU 1', 'smallest certificate: 2 x 2, determinant -2 (seed 4, key k)']
    """
    done = {k: r for k, r in records.items() if r["status"] == "done"}
    if name == "search":
        verdicts: dict[str, int] = {}
        for record in done.values():
            verdicts[record["result"]["verdict"]] = verdicts.get(record["result"]["verdict"], 0) + 1
        lines = ["verdicts: " + ", ".join(f"{v} {n}" for v, n in sorted(verdicts.items()))]
        found = [(len(r["result"]["certificate"]["rows"]), k) for k, r in done.items() if r["result"]["certificate"]]
        if found:
            size, key = min(found)
            best = done[key]
            lines.append(
                f"smallest certificate: {size} x {size}, determinant {best['result']['certificate']['determinant']} "
                f"(seed {best['spec']['seed']}, key {key})"
            )
        return lines
    if name == "hunt":
        return _describe_hunt(done)
    if name == "hunt-faces":
        return _describe_face_hunt(done)
    if name == "phase-table":
        verdicts = {}
        for record in done.values():
            verdicts[record["result"]["verdict"]] = verdicts.get(record["result"]["verdict"], 0) + 1
        return ["cells: " + ", ".join(f"{v} {n}" for v, n in sorted(verdicts.items()))]
    return [f"{len(done)} of {len(records)} stored tasks done"]


def _describe_hunt(done: dict[str, dict]) -> list[str]:
    statuses: dict[str, int] = {}
    for record in done.values():
        statuses[record["result"]["status"]] = statuses.get(record["result"]["status"], 0) + 1
    lines = ["LP statuses: " + ", ".join(f"{s} {n}" for s, n in sorted(statuses.items()))]
    optimal = [r for r in done.values() if r["result"]["status"] == "optimal"]
    if optimal:
        largest = max(optimal, key=lambda r: r["result"]["n_cols"])
        lines.append(
            f"largest LP solved: {largest['result']['n_cols']} columns "
            f"(shape {tuple(largest['spec']['shape'])}, max_edge_sq {largest['spec']['max_edge_sq']})"
        )
    fractional = [r for r in optimal if not r["result"]["integral"]]
    proved = sum(r["result"]["integral"] and r["result"]["vertex_proved"] for r in optimal)
    lines.append(f"integral optima: {len(optimal) - len(fractional)} ({proved} with the vertex proved exactly)")
    lines.append(f"fractional optima: {len(fractional)}")
    for record in fractional[:5]:
        spec, result = record["spec"], record["result"]
        lines.append(
            f"  {record['key']}: shape {tuple(spec['shape'])}, max_edge_sq {spec['max_edge_sq']}, "
            f"{spec['boundary']} {spec['conormal']}, seed {spec['seed']}: {result['n_fractional']} fractional "
            f"entries, values {', '.join(result['fractional_values'])} (vertex proved: {result['vertex_proved']})"
        )
    return lines


def _describe_face_hunt(done: dict[str, dict]) -> list[str]:
    optimal = [r for r in done.values() if r["result"]["status"] == "optimal" and "face" in r["result"]]
    statuses: dict[str, int] = {}
    for record in done.values():
        statuses[record["result"]["status"]] = statuses.get(record["result"]["status"], 0) + 1
    lines = ["LP statuses: " + ", ".join(f"{s} {n}" for s, n in sorted(statuses.items()))]
    if not optimal:
        return lines
    complete = sum(r["result"]["face"]["complete"] for r in optimal)
    undetermined = sum(not r["result"]["face"]["success"] for r in optimal)
    largest = max(optimal, key=lambda r: r["result"]["n_cols"])
    lines.append(
        f"faces: {complete} enumerated completely, {len(optimal) - complete} sampled, "
        f"{undetermined} not determined exactly; largest LP {largest['result']['n_cols']} columns"
    )
    fractional = [r for r in optimal if r["result"]["face"]["fractional_vertices"]]
    lines.append(f"faces with a fractional optimal vertex: {len(fractional)}")
    for record in fractional[:5]:
        spec, face = record["spec"], record["result"]["face"]
        lines.append(
            f"  {record['key']}: shape {tuple(spec['shape'])}, max_edge_sq {spec['max_edge_sq']}, "
            f"{spec['boundary']} {spec['conormal']} {spec.get('energy')}: {face['fractional_vertices']} fractional "
            f"of {face['vertices']} vertices, denominators {face['denominators']}"
        )
    return lines

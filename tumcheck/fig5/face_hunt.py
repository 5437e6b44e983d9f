"""The hunt on optimal faces: unperturbed energies, each LP's optimal face explored exactly.

:func:`face_task` solves one spec (:func:`tumcheck.instances.face_model`, or column generation with
``"method": "colgen"``) and explores its optimal face (:func:`tumcheck.faces.explore_face`); :func:`face_specs`
is the grid; :func:`face_hunt_data` and :func:`face_hunt_table` sum up a sweep's records.  :func:`vertex_result`
and :func:`draw_face_pair` picture two optimal vertices of one face.
"""

from __future__ import annotations

import time
from collections.abc import Iterable
from pathlib import Path
from typing import Any

import numpy as np

from tumcheck.errors import InputError
from tumcheck.fig5.hunt import HUNT_TIME_LIMIT
from tumcheck.instances import energy_instance, face_model
from tumcheck.solve import solve_lp


def face_task(spec: dict) -> dict:
    """Solve one LP of the face hunt, explore its optimal face (:func:`tumcheck.faces.explore_face`), plain data out.

    ``spec`` as for :func:`face_model`, plus ``directions`` (random
    directions, default 20), ``time_limit`` (LP seconds, default
    :data:`HUNT_TIME_LIMIT`) and ``face_time_limit`` (direction LPs, default
    60 s).  Records columns, solve time, the face's free columns, support,
    dimension bound, vertices found, fractional vertices with denominators,
    and whether the face was enumerated completely or sampled.
    """
    return _explore_spec(spec)[3]


# Stores name their task function by module and qualified name (sweep.json): keep the name it has always had.
face_task.__module__ = "tumcheck.fig5"


def _explore_spec(spec: dict):
    """``(model, lp, face, plain record)`` of :func:`face_task` (``lp``/``face`` ``None`` when not reached)."""
    from tumcheck.faces import explore_face

    start = time.perf_counter()
    keys = ("shape", "max_edge_sq", "boundary", "conormal", "energy", "area_weight")
    base = {"spec": {k: spec[k] for k in keys if k in spec}}
    if spec.get("method") == "colgen":
        return _explore_colgen_spec(spec, base, start)
    try:
        model, cost = face_model(spec)
    except InputError as exc:
        return (
            None,
            None,
            None,
            {**base, "status": "bad_input", "message": str(exc), "seconds": time.perf_counter() - start},
        )
    lp = solve_lp(model, keep_basis=True, time_limit=spec.get("time_limit", HUNT_TIME_LIMIT))
    out: dict[str, Any] = {
        **base,
        "status": lp.status,
        "message": lp.message,
        "objective": lp.objective,
        "n_rows": model.n_rows,
        "n_cols": model.n_cols,
        "returned_integral": bool(lp.integrality and lp.integrality.integral),
        "build_seconds": model.timings.get("build", 0.0),
        "solve_seconds": lp.timings.get("solve", 0.0),
    }
    face = None
    if lp.status == "optimal":
        face = explore_face(
            lp,
            cost=cost,
            directions=int(spec.get("directions", 20)),
            seed=int(spec.get("seed", 0)),
            time_limit=float(spec.get("face_time_limit", 60.0)),
        )
        out["face"] = face.as_dict()
        out["face_seconds"] = face.timings.get("total", 0.0)
        out["fractional"] = _fractional_records(model, face)
    out["seconds"] = time.perf_counter() - start
    return model, lp, face, out


def _fractional_records(model, face) -> list[dict]:
    return [
        {
            "entries": len(v.fractional),
            "denominators": v.denominators,
            "values": [str(q) for q in v.values[:8]],
            "labels": [model.col_label(j) for j in sorted(v.fractional)[:12]],
        }
        for v in face.fractional_vertices[:5]
    ]


def _explore_colgen_spec(spec: dict, base: dict, start: float):
    """:func:`_explore_spec` through column generation (:func:`tumcheck.colgen.face.explore_colgen_face`)."""
    from tumcheck.colgen.face import explore_colgen_face

    base["spec"]["method"] = "colgen"
    try:
        if (spec.get("perturbation") or {}).get("kind", "none") != "none":
            raise InputError("the column generation face hunt takes the unperturbed energies only")
        space, boundary, energy, weight, drop_flat_folds = energy_instance(spec)
        found = explore_colgen_face(
            space,
            boundary,
            energy,
            area_weight=weight,
            drop_flat_folds=drop_flat_folds,
            directions=int(spec.get("directions", 20)),
            seed=int(spec.get("seed", 0)),
            time_limit=spec.get("time_limit", 1800.0),
            face_time_limit=float(spec.get("face_time_limit", 60.0)),
            **{name: int(spec[name]) for name in ("flat_depth", "partners_per_leak") if name in spec},
        )
    except InputError as exc:
        return (
            None,
            None,
            None,
            {**base, "status": "bad_input", "message": str(exc), "seconds": time.perf_counter() - start},
        )
    lp, face = found.lp, found.face
    model = None if lp is None else lp.model
    out: dict[str, Any] = {
        **base,
        "status": found.colgen.status if lp is None else lp.status,
        "message": found.message,
        "objective": found.colgen.objective if lp is None else lp.objective,
        "n_rows": None if model is None else model.n_rows,
        "n_cols": found.dictionary_columns,
        "returned_integral": bool(found.colgen.integrality and found.colgen.integrality.integral),
        "build_seconds": 0.0,
        "solve_seconds": found.timings.get("colgen", 0.0) + found.timings.get("restricted_lp", 0.0),
        "colgen": found.as_dict(),
        "face_of_full_polytope": found.certified,
    }
    if face is not None:
        out["face"] = face.as_dict()
        out["face_seconds"] = found.timings.get("face", 0.0)
        out["fractional"] = _fractional_records(model, face)
    if not found.certified and face is not None:
        out["status"] = "uncertified"  # nothing is claimed for the whole dictionary
    out["seconds"] = time.perf_counter() - start
    return model, lp, face, out


def vertex_result(lp, vertex):
    """``lp`` with its point replaced by a face vertex (:class:`tumcheck.faces.FaceVertex`), checked exactly."""
    from dataclasses import replace

    from tumcheck.solve import check_integrality

    model = lp.model
    x = vertex.as_array(model.n_cols)
    n_tri = model.n_triangle_columns
    selected = x > 1e-9
    return replace(
        lp,
        x=x,
        objective=float(vertex.objective),
        integrality=check_integrality(model, x),
        triangles=np.flatnonzero(selected[:n_tri]),
        quadrangles=np.flatnonzero(selected[n_tri:]),
    )


def draw_face_pair(lp, face, out: Path, name: str) -> list[str]:
    """Pictures of two optimal vertices of one face: a fractional one beside an integral one when there is one,
    else two distinct integral ones.  Returns the file names (``[]`` with fewer than two vertices)."""
    from tumcheck.surface import SurfaceMesh, render_png

    pair = []
    if face.fractional_vertices and face.integral_vertices:
        pair = [face.fractional_vertices[0], face.integral_vertices[0]]
    elif len(face.vertices) >= 2:
        pair = face.vertices[:2]
    names = []
    for k, vertex in enumerate(pair):
        kind = f"fractional (denominators {vertex.denominators})" if vertex.fractional else "integral"
        title = f"{name}: optimal vertex {k + 1} of its face, {kind}\nobjective {vertex.objective} (exact)"
        if len(title) > 160:
            title = f"{name}: optimal vertex {k + 1} of its face, {kind}\nobjective {float(vertex.objective):.12g}"
        mesh = SurfaceMesh.from_result(vertex_result(lp, vertex))
        names.append(render_png(mesh, out / f"{name}-face-vertex-{k + 1}.png", title=title).name)
    return names


def face_specs(level: str = "small") -> list[dict]:
    """The face hunt's grid on the unperturbed energies (see ``proofs/fig5-unperturbed.md``).

    A box ``(w + 2) x (w + 2) x h`` holds, one unit in from its sides, a
    ``w x w`` square (at ``z = 0`` with conormal ``up``, at ``z = h`` with
    ``down``, at ``z = h // 2`` with ``inward`` and ``outward``), a circle
    around the box's middle (radius ``w / 2 + 1/2``, same conormals) and two
    ``w x w`` loops at heights ``0`` and ``h`` (``toward``, ``inward``).
    Energies: Willmore, and Willmore plus area at weights 0.1 and 1.  The
    levels choose ``(w, h, max_edge_sq)``: ``small`` boxes of up to ~50k
    columns, ``default`` up to ~300k, ``large`` up to ~800k, and ``huge`` the
    12.6 M-column dictionary of ``(4, 4, 2)`` with ``max_edge_sq`` 24, Willmore
    energy only, solved by column generation (``"method": "colgen"``: the face
    explored is that of the restricted model, priced exactly against the rest
    of the dictionary).
    """
    spaces = {
        "small": [(1, 1, 3), (1, 2, 3), (1, 3, 3), (1, 1, 5), (2, 1, 3), (2, 2, 3)],
        "default": [(1, 2, 5), (1, 1, 6), (1, 1, 9), (2, 3, 3), (2, 1, 5), (1, 3, 5), (1, 1, 13), (3, 2, 3)],
        "large": [(2, 2, 5), (1, 2, 6), (3, 3, 3), (2, 4, 3), (1, 2, 9)],
        # through column generation: the 12.6 M-column dictionary of (4, 4, 2), max_edge_sq 24
        "huge": [(2, 2, 24)],
    }
    if level not in spaces:
        raise InputError(f"unknown face hunt level {level!r}: expected small, default, large, huge")
    energies = [("willmore", None), ("willmore+area", 0.1), ("willmore+area", 1.0)]
    if level == "huge":
        energies = energies[:1]  # the paper's energy; each point is a column generation solve and a large face
    specs = []
    # Energies outermost: a sweep cut short by its time limit has covered every space with Willmore first.
    for energy, weight in energies:
        for w, h, max_edge_sq in spaces[level]:
            radius = w / 2 + 0.5
            boundaries = [(f"rect:{w}x{w}+1+1@{z}", c) for z, c in ((0, "up"), (h, "down"))]
            boundaries += [(f"rect:{w}x{w}+1+1@{h // 2}", c) for c in ("inward", "outward")]
            boundaries += [(f"circle:{radius:g}@{z}", c) for z, c in ((0, "up"), (h, "down"))]
            boundaries += [(f"circle:{radius:g}@{h // 2}", c) for c in ("inward", "outward")]
            boundaries += [(f"loops:{w}x{w}+1+1@0:{h}", c) for c in ("toward", "inward")]
            for boundary, conormal in boundaries:
                spec = {
                    "shape": [w + 2, w + 2, h],
                    "max_edge_sq": max_edge_sq,
                    "boundary": boundary,
                    "conormal": conormal,
                    "energy": energy,
                }
                if weight is not None:
                    spec["area_weight"] = weight
                if level == "huge":
                    spec["method"] = "colgen"
                specs.append(spec)
    return specs


def face_hunt_data(records: Iterable[dict]) -> dict:
    """Compact data of a face hunt (sweep records ``{"spec", "result"}`` of :func:`face_task`), and its totals.

    Per instance: the spec, columns, LP status and optimum, solve and face
    seconds, free columns, dimension bound, support, vertices found (integral,
    fractional, denominators), complete or sampled, and ``ilp_equals_lp``: an
    integral vertex of exact objective ``L(y)`` was found, which proves the ILP
    optimum equal to the LP optimum exactly.
    """
    instances = []
    for record in records:
        result = record["result"]
        timing = {**record.get("timing", {}).get("fields", {}), **result}  # a sweep store keeps timings apart
        row = {"spec": record["spec"], "status": result["status"], "n_cols": result.get("n_cols")}
        if result["status"] == "bad_input":
            row["message"] = result["message"]
        face = result.get("face")
        if face:
            row.update(
                objective=face["objective"],
                objective_float=face["objective_float"],
                solve_seconds=round(timing["solve_seconds"], 3),
                face_seconds=round(timing["face_seconds"], 3),
                returned_integral=result["returned_integral"],
                face={k: face[k] for k in face if k not in ("timings",)},
                ilp_equals_lp=bool(
                    face["success"] and face["integral_vertices"] > 0 and result.get("face_of_full_polytope", True)
                ),
                fractional=result.get("fractional", []),
            )
        if result.get("colgen"):
            # the face of a restricted model: a face of the whole LP's optimal face only when certified
            colgen = result["colgen"]
            row.update(
                method="colgen",
                certified=bool(result.get("face_of_full_polytope")),
                restricted_columns=colgen.get("restricted_columns"),
                certify_rounds=colgen.get("certify_rounds"),
                outside_pricing=colgen.get("outside_pricing"),
                colgen_seconds=round(colgen.get("timings", {}).get("colgen", 0.0), 3),
            )
        instances.append(row)
    explored = [r for r in instances if r.get("face")]

    def determined(r: dict) -> bool:
        # a restricted face (column generation) says nothing about the whole LP until it is certified
        return bool(r["face"]["success"] and r.get("certified", True))

    totals = {
        "instances": len(instances),
        "bad_input": sum(r["status"] == "bad_input" for r in instances),
        "lp_optimal": sum(r["status"] == "optimal" for r in instances),
        "faces_explored": len(explored),
        "complete": sum(r["face"]["complete"] and determined(r) for r in explored),
        "sampled": sum(not r["face"]["complete"] and determined(r) for r in explored),
        "not_determined": sum(not determined(r) for r in explored),
        "with_fractional_vertex": sum(r["face"]["fractional_vertices"] > 0 for r in explored),
        "ilp_equals_lp_proved": sum(r["ilp_equals_lp"] for r in explored),
        "largest_n_cols": max((r["n_cols"] for r in explored), default=0),
        "colgen": sum(r.get("method") == "colgen" for r in explored),
        "colgen_certified": sum(bool(r.get("certified")) for r in explored),
        "vertices_checked": sum(r["face"]["vertices"] for r in explored),
    }
    return {"totals": totals, "instances": instances}


def face_hunt_table(data: dict) -> str:
    """Markdown: one row per (space, boundary, conormal) with the energies' faces, from :func:`face_hunt_data`."""
    lines = [
        "| space | boundary (conormal) | energy | columns | free | dim <= | vertices | fractional | how | ILP = LP |",
        "|---|---|---|---|---|---|---|---|---|---|",
    ]
    for r in data["instances"]:
        spec = r["spec"]
        energy = spec.get("energy", "willmore") + (f" {spec['area_weight']:g}" if "area_weight" in spec else "")
        where = f"{tuple(spec['shape'])} k={spec['max_edge_sq']}"
        if not r.get("face"):
            why = "no boundary" if r["status"] == "bad_input" else r["status"]
            lines.append(
                f"| {where} | {spec['boundary']} ({spec['conormal']}) | {energy} | - | - | - | - | - | {why} | - |"
            )
            continue
        f = r["face"]
        how = "complete" if f["complete"] else f"sampled, {f['n_lps']} LPs"
        if not f["success"]:
            how = "not determined"
        elif r.get("method") == "colgen":
            how += ", colgen " + ("certified" if r.get("certified") else "NOT certified: restricted face only")
        lines.append(
            f"| {where} | {spec['boundary']} ({spec['conormal']}) | {energy} | {r['n_cols']} | {f['n_free']} "
            f"| {f['dimension_bound']} | {f['vertices']} | {f['fractional_vertices']} | {how} "
            f"| {'yes (exact)' if r['ilp_equals_lp'] else '-'} |"
        )
    return "\n".join(lines) + "\n"

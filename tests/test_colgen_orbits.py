"""Column generation on the orbits of lattice symmetries (tumcheck.colgen.orbits) against the plain master."""

import numpy as np
import pytest

from tumcheck.boundary import parse_boundary, rhs_d
from tumcheck.colgen import EdgeFans, QuadrangleCosts, solve_colgen
from tumcheck.colgen.orbits import MasterOrbits, SymmetryBroken, instance_group
from tumcheck.lattice import SIDE_VERTICES, TriangleSpace
from tumcheck.lattice_maps import flag_map, lattice_maps, triangle_map
from tumcheck.optimality import optimality_certificate, verify_optimality_certificate

SYMMETRIC = [
    ((4, 4, 2), 5, "rect:4x4", "up", "willmore"),
    ((4, 4, 2), 5, "circle:2", "up", "willmore"),
    ((4, 4, 2), 5, "rect:4x4", "inward", "willmore+area"),
    ((2, 2, 2), 3, "circle:1", "up", "willmore"),
]


@pytest.mark.parametrize("shape, max_edge_sq, spec, conormal, energy", SYMMETRIC)
def test_the_orbit_master_proves_the_plain_masters_optimum_with_a_vertex(shape, max_edge_sq, spec, conormal, energy):
    space = TriangleSpace(shape, max_edge_sq)
    boundary = parse_boundary(space, spec, conormal)
    plain = solve_colgen(space, boundary, energy, symmetry=False)
    mine = solve_colgen(space, boundary, energy)
    assert plain.details["symmetries"] == [] and mine.details["symmetries"]
    assert plain.status == mine.status == "optimal"
    assert mine.objective == pytest.approx(plain.objective, rel=1e-9, abs=1e-9)
    assert mine.integrality.vertex_proved and mine.integrality.feasible
    final = mine.details["final_pricing"]
    assert final["min_reduced_cost"] >= -1e-9
    assert final["lagrangian_bound"] == pytest.approx(mine.objective, rel=1e-9, abs=1e-9)
    # one column per orbit: the master is smaller than the plain one, the restricted model holds whole orbits
    assert mine.details["master_orbit_columns"] < plain.details["master_orbit_columns"]
    ids = mine.details["quadrangle_ids"]
    assert np.all(np.diff(ids) > 0) and mine.model.n_cols == space.n_oriented + len(ids)
    orbits = MasterOrbits(EdgeFans(space), QuadrangleCosts(EdgeFans(space), energy), _elements(space, boundary))
    assert np.array_equal(orbits.spread_quadrangles(ids, np.zeros(len(ids)))[0], ids)
    # The certificate checks it like any column generation answer, exactly.
    cert_spec = {"shape": list(shape), "max_edge_sq": max_edge_sq, "boundary": spec, "conormal": conormal}
    cert_spec.update(energy=energy, method="colgen", quadrangle_ids=ids.tolist())
    check = verify_optimality_certificate(optimality_certificate(mine, cert_spec))
    assert check.ok and check.optimal


def _elements(space, boundary):
    costs = QuadrangleCosts(EdgeFans(space))
    return instance_group(space, rhs_d(boundary), boundary.fixed_triangles, costs.triangle, {})[0]


def test_an_instance_without_symmetry_runs_the_plain_master():
    space = TriangleSpace((3, 3, 1), 5)
    boundary = parse_boundary(space, "rect:2x2", "up")  # in a corner of the box: no map keeps it
    assert _elements(space, boundary) == []
    mine = solve_colgen(space, boundary)
    plain = solve_colgen(space, boundary, symmetry=False)
    assert mine.details["symmetries"] == []
    assert mine.objective == plain.objective
    assert mine.details["master_orbit_columns"] == plain.details["master_orbit_columns"]


def test_an_explicit_cost_vector_is_not_assumed_symmetric():
    space = TriangleSpace((2, 2, 2), 3)
    boundary = parse_boundary(space, "circle:1", "up")
    model_cost = np.random.default_rng(1).uniform(0, 1, space.n_oriented + EdgeFans(space).n_quadrangles)
    result = solve_colgen(space, boundary, cost=model_cost)
    assert result.status == "optimal" and result.details["symmetries"] == []


def test_a_map_that_fails_on_a_quadrangle_restarts_without_the_group(monkeypatch):
    space = TriangleSpace((4, 4, 2), 5)
    boundary = parse_boundary(space, "rect:4x4", "up")
    plain = solve_colgen(space, boundary, symmetry=False)

    def broken(self, block, cost):
        raise SymmetryBroken("rotate 90", "a quadrangle's cost is not invariant")

    monkeypatch.setattr(MasterOrbits, "quadrangle_orbits", broken)
    result = solve_colgen(space, boundary)
    assert result.status == "optimal" and result.objective == plain.objective
    assert result.details["symmetries"] == []
    assert result.details["symmetry_dropped"] == "rotate 90: a quadrangle's cost is not invariant"


def test_a_triangle_cost_that_breaks_the_group_is_caught_where_the_master_meets_it():
    """Column generation checks triangles as they join (``whole=False``); the orbit LP checks them all at once."""
    space = TriangleSpace((4, 4, 2), 5)
    boundary = parse_boundary(space, "rect:4x4", "inward")
    fans = EdgeFans(space)
    costs = QuadrangleCosts(fans, "willmore+area")
    far = int(np.argmax(costs.triangle))  # a costly triangle: no boundary triangle, not on the optimum
    costs.triangle[far] *= 1.5
    args = (space, rhs_d(boundary), boundary.fixed_triangles, costs.triangle, {})
    lazy, _ = instance_group(*args, whole=False)
    kept = [e.name for e in lazy]
    assert kept == ["rotate 180", "mirror x=y", "mirror x=-y"]  # the maps the boundary alone keeps
    whole, rejected = instance_group(*args)
    assert whole == [] and all(rejected[name] == "a triangle's cost is not invariant" for name in kept)
    orbits = MasterOrbits(fans, costs, lazy)
    far_orbit = [far] + [int(e.triangle_image(np.array([far]))[0]) for e in lazy]
    others = np.setdiff1d(np.arange(space.n_oriented), far_orbit)[:50]
    assert orbits.triangle_orbits(others)[0].shape == (50,)  # triangles whose orbits keep their costs pass
    with pytest.raises(SymmetryBroken, match="a triangle's cost is not invariant"):
        orbits.triangle_orbits(np.array([far]))
    # The lazy images are the whole permutations' own.
    for element in lazy:
        assert np.array_equal(element.triangle_image(others), element.triangle_map[others])
        flags = 3 * others[:, None] + np.arange(3)
        assert np.array_equal(element.flag_image(flags.ravel()), element.flag_map[flags.ravel()])


def test_the_group_of_the_hemisphere_is_its_rotations_and_the_reflections_fail_on_the_boundary():
    space = TriangleSpace((4, 4, 2), 5)
    boundary = parse_boundary(space, "circle:2", "up")
    costs = QuadrangleCosts(EdgeFans(space))
    elements, rejected = instance_group(space, rhs_d(boundary), boundary.fixed_triangles, costs.triangle, {})
    assert [e.name for e in elements] == ["rotate 90", "rotate 180", "rotate 270"]
    assert [e.checked for e in elements] == [True, False, False]  # the others are compositions
    assert set(rejected.values()) == {"the right-hand side is not invariant"}
    # the composed maps are the compositions
    r90, r180, r270 = (e.flag_map for e in elements)
    assert np.array_equal(r90[r90], r180) and np.array_equal(r90[r180], r270)
    orbits = MasterOrbits(EdgeFans(space), costs, elements)
    rep, size = orbits.flag_orbits(np.arange(3 * space.n_oriented))
    assert np.all(rep <= np.arange(3 * space.n_oriented)) and set(np.unique(size).tolist()) <= {1, 2, 4}
    assert np.bincount(rep)[np.unique(rep)].tolist() == size[np.unique(rep)].tolist()


@pytest.mark.parametrize("shape", [(2, 2, 1), (3, 3, 2)])
def test_flag_maps_send_each_flag_to_the_image_triangles_side_on_the_image_edge(shape):
    space = TriangleSpace(shape, 5)
    flags = np.arange(3 * space.n_oriented)
    corners = space.triangles[flags // 6]
    for name, point_map in lattice_maps(space).items():
        triangle_perm = triangle_map(space, point_map, name.startswith("mirror"))
        image = flag_map(space, point_map, triangle_perm)
        assert np.array_equal(image // 3, triangle_perm[flags // 3])
        ends = np.sort(point_map[np.take_along_axis(corners, SIDE_VERTICES[flags % 3], axis=1)], axis=1)
        image_ends = np.sort(np.take_along_axis(space.triangles[image // 6], SIDE_VERTICES[image % 3], axis=1), axis=1)
        assert np.array_equal(ends, image_ends), name
        assert np.array_equal(flag_map(space, point_map, triangle_perm, flags[::7]), image[::7])


def test_the_cli_runs_the_plain_master_on_request_and_refuses_the_option_elsewhere(capsys):
    from tumcheck.cli import main

    argv = ["solve", "--shape", "4", "4", "2", "--max-edge-sq", "5", "--boundary", "circle:2", "--conormal", "up"]
    assert main([*argv, "--method", "colgen", "--no-gap", "--quiet"]) == 0
    assert "master on the orbits of 4 lattice maps" in capsys.readouterr().out
    assert main([*argv, "--method", "colgen", "--no-gap", "--quiet", "--no-symmetry"]) == 0
    out = capsys.readouterr().out
    assert "status: optimal" in out and "master on the orbits" not in out
    assert main([*argv, "--no-symmetry"]) == 2
    assert "--no-symmetry steers column generation: use it with --method colgen" in capsys.readouterr().err


def test_a_symmetric_optimum_on_a_tied_face_is_replaced_by_a_0_1_point_as_cheap():
    """Around the outward unit square the optimal face holds halves and an integral surface; the symmetric
    optimum averages fractional vertices, so the vertex of its support is fractional: the 0/1 point is found."""
    space = TriangleSpace((3, 3, 1), 6)
    boundary = parse_boundary(space, "rect:1x1+1+1@0", "outward")
    plain = solve_colgen(space, boundary, symmetry=False)
    mine = solve_colgen(space, boundary)
    assert "rotate 180" in mine.details["symmetries"]
    assert "a 0/1 point on the optimal face as cheap as the vertex" in mine.details["vertex"]
    assert mine.integrality.integral and mine.integrality.vertex_proved
    assert mine.objective == pytest.approx(plain.objective, rel=1e-12)

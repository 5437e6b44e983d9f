"""The package's import graph runs one way: no module imports another that (directly or not) imports it."""

import ast
from pathlib import Path

import networkx as nx

import tumcheck

PACKAGE = Path(tumcheck.__file__).resolve().parent


def import_graph() -> nx.DiGraph:
    """Module -> module it imports (at the top or inside a function), for every module of tumcheck."""
    modules = {}
    for path in PACKAGE.rglob("*.py"):
        name = ".".join(path.relative_to(PACKAGE.parent).with_suffix("").parts).removesuffix(".__init__")
        modules[name] = path
    graph = nx.DiGraph()
    for name, path in modules.items():
        graph.add_node(name)
        for node in ast.walk(ast.parse(path.read_text())):
            if isinstance(node, ast.Import):
                targets = [alias.name for alias in node.names]
            elif isinstance(node, ast.ImportFrom) and node.module and node.level == 0:
                targets = [node.module] + [f"{node.module}.{alias.name}" for alias in node.names]
            else:
                continue
            for target in targets:
                # A package's own submodules may import from it; the package is their namespace, not a peer.
                if target in modules and target != name and not name.startswith(target + "."):
                    graph.add_edge(name, target)
    return graph


def cycles(graph: nx.DiGraph) -> list[list[str]]:
    return sorted(sorted(c) for c in nx.strongly_connected_components(graph) if len(c) > 1)


def test_no_import_cycle():
    graph = import_graph()
    assert graph.has_edge("tumcheck.colgen.lp", "tumcheck.solve")  # the graph sees the imports it should
    assert graph.has_edge("tumcheck.methods", "tumcheck.colgen")  # lazy imports count too
    assert graph.has_edge("tumcheck.solve", "tumcheck.solve.ilp")  # a package's parts are modules of their own
    solve_modules = [m for m in graph if m == "tumcheck.solve" or m.startswith("tumcheck.solve.")]
    assert not [(m, t) for m in solve_modules for t in graph.successors(m) if t.startswith("tumcheck.colgen")]
    assert cycles(graph) == []


def test_the_checker_finds_a_cycle():
    graph = import_graph()
    graph.add_edge("tumcheck.solve.ilp", "tumcheck.colgen")  # what the dispatch inside solve() used to do
    assert any(len(c) > 1 for c in nx.strongly_connected_components(graph))

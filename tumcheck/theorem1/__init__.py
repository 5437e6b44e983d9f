"""Theorem 1 of the paper: where D and B stop being totally unimodular.

The paper (Section 4.2, Theorem 1, Fig. 4, Table 1) proves that D is not
totally unimodular (TU) by exhibiting a square Eulerian submatrix whose entry
sum is not divisible by 4 (Camion's criterion).  This package makes that claim
checkable inside real lattice triangle spaces: it knows which submatrices of D
and B can violate total unimodularity at all, searches them exactly, rebuilds
the Fig. 4 configuration in the smallest space it fits, and finds the minimal
violators.  The proofs are in ``proofs/theorem-1.md``.

It rebuilds Fig. 4 / Table 1 (:func:`reconstruct_fig4`,
:func:`smallest_embedding`; the printed table cannot be taken literally, see
:func:`printed_table_facts` and ``proofs/theorem-1.md``, Section 9), finds the
minimal violators and the smallest non-TU sub-dictionaries, draws them, and
writes the reproduction (:func:`reproduce_theorem1`, ``tumcheck reproduce
theorem1 --out DIR``).

The subpackage, one module per part (each imports only those above it):

* :mod:`~tumcheck.theorem1.fig4` -- Fig. 4 rebuilt (:class:`Fig4Configuration`, :func:`reconstruct_fig4`);
* :mod:`~tumcheck.theorem1.pictures` -- pictures of labelled triangles (:func:`draw_triangles`);
* :mod:`~tumcheck.theorem1.table1` -- the printed Table 1 read literally (:func:`printed_table_facts`);
* :mod:`~tumcheck.theorem1.minimal` -- minimal violators, smallest non-TU sub-dictionaries (:func:`minimal_violator`);
* :mod:`~tumcheck.theorem1.certificates` -- checked certificates of NOT TU verdicts (:func:`certify`);
* :mod:`~tumcheck.theorem1.reproduction` -- the reproduction (:func:`reproduce_theorem1`).

The searches behind it (holes as twisted closed walks, the walk graph, the
complete searches for smallest violators of D and B) live in
:mod:`tumcheck.walks`; the D of a sub-dictionary in
:class:`tumcheck.matrices.SubDictionary`.

Example
-------
>>> from tumcheck.lattice import TriangleSpace
>>> config = reconstruct_fig4(TriangleSpace((1, 1, 0), 2))
>>> config.size, configuration_verdict(config).verdict
(9, 'NOT TU')
"""

from tumcheck.matrices import SubDictionary, subdictionary_d
from tumcheck.theorem1.certificates import certificate_of, certify
from tumcheck.theorem1.fig4 import (
    Fig4Configuration,
    configuration_verdict,
    fan_configuration_verdict,
    fans,
    reconstruct_fig4,
    smallest_embedding,
)
from tumcheck.theorem1.minimal import (
    MINIMAL_CASES,
    minimal_violator,
    smallest_subdictionary,
    subdictionary_lower_bound,
)
from tumcheck.theorem1.pictures import draw_configuration, draw_triangles
from tumcheck.theorem1.reproduction import reproduce_theorem1
from tumcheck.theorem1.table1 import (
    PRINTED_CHAINS as PRINTED_CHAINS,  # public, though never in __all__
)
from tumcheck.theorem1.table1 import (
    PRINTED_COLUMNS,
    PRINTED_ROWS,
    printed_table_facts,
)
from tumcheck.theorem1.table1 import (
    PRINTED_TABLE_NOTES as PRINTED_TABLE_NOTES,  # public, though never in __all__
)
from tumcheck.walks import (
    DHole,
    WalkGraph,
    b_hole_search,
    find_odd_holes,
    general_lower_bound,
    odd_hole_search,
    twisted_walk_types,
)

__all__ = [
    "SubDictionary",
    "subdictionary_d",
    "WalkGraph",
    "DHole",
    "odd_hole_search",
    "find_odd_holes",
    "general_lower_bound",
    "b_hole_search",
    "twisted_walk_types",
    "fans",
    "Fig4Configuration",
    "reconstruct_fig4",
    "smallest_embedding",
    "draw_triangles",
    "draw_configuration",
    "PRINTED_COLUMNS",
    "PRINTED_ROWS",
    "printed_table_facts",
    "MINIMAL_CASES",
    "minimal_violator",
    "subdictionary_lower_bound",
    "smallest_subdictionary",
    "fan_configuration_verdict",
    "certificate_of",
    "certify",
    "configuration_verdict",
    "reproduce_theorem1",
]

"""tumcheck: total unimodularity analysis for the lattice-surface integer programs of
Schoenemann, Masnou and Cremers (the discrete Willmore boundary value problem).

Data flows one way: geometry (:mod:`tumcheck.lattice`, :mod:`tumcheck.boundary`,
:mod:`tumcheck.energy`) -> matrices (:mod:`tumcheck.matrices`) -> checks and solver
-> certificates and reports.
"""

__version__ = "0.1.0"

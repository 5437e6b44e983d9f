"""Fig. 5 of the paper: LP relaxations at increasing richness, and the hunt for fractional optima.

The paper (Section 4.3, Fig. 5) solved the relaxation (9) for a few boundary
constraints at low resolution and found integral optima, then a fractional
one ("two nested semi-spheres") in a richer triangle space; the copy states
neither the resolutions nor the curves.  This package

* runs a **series** (:data:`FIG5_CASES`, :func:`fig5_series`): for each case
  the sizes, build and solve times, objective, the exact integrality report
  (:func:`tumcheck.solve.check_integrality`), mesh statistics and a picture;
  where the LP optimum is fractional the ILP is solved too (integrality gap);
* **hunts** for fractional optima (:func:`hunt_task`, one LP per spec, plain
  data in and out so a sweep runner can map it): over boundaries (planar
  rectangles and circles, two loops, non-planar "saddle" loops), conormals,
  dictionary richness and seeded cost perturbations (:func:`hunt_cost`);
* **certifies** a fractional optimum (:func:`certify_fractional`,
  :func:`verify_fractional_certificate`): the instance, the exact cost vector,
  the HiGHS basis, the exact rational vertex, and an exact rational dual
  solution recomputed from the basis whose Lagrangian bound equals the
  vertex's objective -- a proof of optimality by weak duality.

Costs of the hunt are rationals with a fixed denominator (``denominator``,
default ``10**6``), so that the LP HiGHS solves and the LP the certificate
speaks about are the same up to the float rounding of those rationals, and
the certificate's claims are exact.

The subpackage, one module per part:

* :mod:`~tumcheck.fig5.hunt` -- the hunt, one LP per spec (:func:`hunt_task`, :func:`hunt_specs`, :func:`run_hunt`);
* :mod:`~tumcheck.fig5.face_hunt` -- the hunt on optimal faces (:func:`face_task`, :func:`face_specs`,
  :func:`face_hunt_data`, :func:`face_hunt_table`) and pictures of a face's vertices (:func:`draw_face_pair`);
* :mod:`~tumcheck.fig5.certificates` -- certificates of fractional optima (:func:`certify_fractional`,
  :func:`verify_fractional_certificate`, :func:`write_fractional_certificate`);
* :mod:`~tumcheck.fig5.series` -- the series (:data:`FIG5_CASES`, :func:`fig5_case`, :func:`fig5_series`);
* :mod:`~tumcheck.fig5.reproduce` -- ``tumcheck reproduce fig5`` (:func:`reproduce_fig5`).

The spec helpers (:func:`hunt_boundary`, :func:`hunt_cost`, :func:`hunt_model`,
:func:`face_model`, ...) live in :mod:`tumcheck.instances` and stay importable
from here.

>>> spec = {"shape": [1, 1, 1], "max_edge_sq": 2, "boundary": "rect:1x1", "conormal": "up", "seed": 0}
>>> result = hunt_task(spec)
>>> result["status"], result["integral"], result["vertex_proved"], result["n_cols"]
('optimal', True, True, 448)
"""

from tumcheck.fig5.certificates import (
    FractionalCheck,
    certify_fractional,
    verify_fractional_certificate,
    write_fractional_certificate,
)
from tumcheck.fig5.face_hunt import (
    draw_face_pair,
    face_hunt_data,
    face_hunt_table,
    face_specs,
    face_task,
    vertex_result,
)
from tumcheck.fig5.hunt import HUNT_TIME_LIMIT, HuntSummary, hunt_specs, hunt_task, run_hunt  # noqa: F401
from tumcheck.fig5.reproduce import reproduce_fig5
from tumcheck.fig5.series import FIG5_CASES, fig5_case, fig5_series, write_series_markdown

# The spec helpers live in tumcheck.instances; their names stay importable from here, as do the public names
# outside __all__ (HUNT_TIME_LIMIT, HuntSummary).
from tumcheck.instances import (  # noqa: F401
    energy_instance,
    face_model,
    hunt_boundary,
    hunt_cost,
    hunt_model,
    instance_mismatches,
    matrix_digest,
    space_of,
)

__all__ = [
    "FIG5_CASES",
    "fig5_case",
    "fig5_series",
    "hunt_boundary",
    "hunt_cost",
    "hunt_task",
    "hunt_specs",
    "run_hunt",
    "certify_fractional",
    "verify_fractional_certificate",
    "FractionalCheck",
    "write_series_markdown",
    "write_fractional_certificate",
    "reproduce_fig5",
    "face_model",
    "face_task",
    "face_specs",
    "vertex_result",
    "face_hunt_data",
    "face_hunt_table",
    "draw_face_pair",
]

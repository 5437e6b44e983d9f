"""What an exploration of the optimal face returns: :class:`FaceVertex` (one exact vertex) and :class:`FaceResult`.

>>> from fractions import Fraction
>>> v = FaceVertex({0: Fraction(1), 3: Fraction(1, 2)}, Fraction(5, 2), ["start"])
>>> v.integral, v.denominators, v.as_array(4).tolist()
(False, [2], [1.0, 0.0, 0.0, 0.5])
"""

from __future__ import annotations

from dataclasses import dataclass, field
from fractions import Fraction
from typing import Any

import numpy as np

from tumcheck.solve import (
    Model,
)

__all__ = ["FaceVertex", "FaceResult"]


# ================================================================ results
@dataclass
class FaceVertex:
    """One vertex of the optimal face, exact: ``x`` (nonzero entries), its fractional entries and denominators."""

    x: dict[int, Fraction]
    objective: Fraction
    found_by: list[str] = field(default_factory=list)

    @property
    def fractional(self) -> dict[int, Fraction]:
        return {j: v for j, v in self.x.items() if v.denominator != 1}

    @property
    def integral(self) -> bool:
        return not self.fractional

    @property
    def denominators(self) -> list[int]:
        return sorted({v.denominator for v in self.fractional.values()})

    @property
    def values(self) -> list[Fraction]:
        return sorted(set(self.fractional.values()))

    def as_array(self, n: int) -> np.ndarray:
        x = np.zeros(n)
        for j, v in self.x.items():
            x[j] = float(v)
        return x

    def key(self) -> tuple:
        return tuple(sorted(self.x.items()))


@dataclass
class FaceResult:
    """What :func:`explore_face` found, in the manner of ``scipy.optimize.OptimizeResult``.

    ``success`` is True when the starting point was proved optimal exactly
    (``c.x* = L(y)`` in rationals) and every vertex passed its exact checks.
    ``method`` is ``"complete"`` (every vertex of the face enumerated) or
    ``"sampled"`` (the vertices found by ``n_lps`` direction LPs).
    ``objective`` is the exact LP optimum ``L(y)``; ``dual`` the exact ``y``;
    ``free`` the columns with zero reduced cost and ``l < u`` (the face lives
    on them), ``n_fixed`` the others; ``dimension_bound`` is
    ``len(free) - rank A[:, free]`` (exact), an upper bound on ``dim F``;
    ``support`` the columns positive in some vertex found; ``ones`` the
    columns fixed at 1 on the face (every other column off ``free`` is 0).
    """

    success: bool
    message: str
    method: str
    objective: Fraction | None
    dual: list[Fraction]
    free: np.ndarray
    n_fixed: int
    dimension_bound: int | None
    vertices: list[FaceVertex]
    n_lps: int
    model: Model
    cost: list[Fraction] = field(default_factory=list)
    timings: dict[str, float] = field(default_factory=dict)
    rejected: list[str] = field(default_factory=list)
    ones: np.ndarray = field(default_factory=lambda: np.zeros(0, dtype=np.int64))

    @property
    def complete(self) -> bool:
        return self.method == "complete"

    @property
    def fractional_vertices(self) -> list[FaceVertex]:
        return [v for v in self.vertices if not v.integral]

    @property
    def integral_vertices(self) -> list[FaceVertex]:
        return [v for v in self.vertices if v.integral]

    @property
    def support(self) -> list[int]:
        return sorted({j for v in self.vertices for j, value in v.x.items() if value > 0})

    @property
    def denominators(self) -> list[int]:
        return sorted({d for v in self.vertices for d in v.denominators})

    def as_dict(self) -> dict[str, Any]:
        """Plain data (for a sweep record or JSON)."""
        return {
            "success": self.success,
            "method": self.method,
            "complete": self.complete,
            "message": self.message,
            "objective": None if self.objective is None else str(self.objective),
            "objective_float": None if self.objective is None else float(self.objective),
            "n_free": int(len(self.free)),
            "n_fixed": int(self.n_fixed),
            "dimension_bound": self.dimension_bound,
            "support": len(self.support),
            "n_lps": self.n_lps,
            "vertices": len(self.vertices),
            "integral_vertices": len(self.integral_vertices),
            "fractional_vertices": len(self.fractional_vertices),
            "denominators": self.denominators,
            "fractional_values": sorted({str(v) for f in self.fractional_vertices for v in f.values}),
            "timings": dict(self.timings),
        }

    def summary(self) -> str:
        """A few readable lines: face size, method, vertices, fractional ones with their denominators."""
        lines = [self.message]
        if self.objective is not None:
            lines.append(f"LP optimum (exact): {_short(self.objective)} ~ {float(self.objective):.12g}")
        lines.append(
            f"face: {len(self.free)} free columns, {self.n_fixed} fixed by nonzero reduced cost or bounds, "
            f"dimension <= {self.dimension_bound}; support of the vertices found: {len(self.support)} columns"
        )
        how = "complete enumeration" if self.complete else f"sampled by {self.n_lps} direction LPs"
        lines.append(
            f"vertices ({how}): {len(self.vertices)} distinct, {len(self.integral_vertices)} integral, "
            f"{len(self.fractional_vertices)} fractional"
        )
        for k, v in enumerate(self.fractional_vertices[:10]):
            values = ", ".join(str(q) for q in v.values[:6])
            lines.append(
                f"  fractional vertex {k}: {len(v.fractional)} fractional entries, denominators {v.denominators}, "
                f"values {values} (found by {', '.join(v.found_by[:3])})"
            )
        for reason in self.rejected[:5]:
            lines.append(f"  rejected: {reason}")
        return "\n".join(lines)


def _short(q: Fraction, limit: int = 60) -> str:
    text = str(q)
    return text if len(text) <= limit else f"{text[: limit // 2]}...{text[-limit // 2 :]} ({len(text)} digits)"

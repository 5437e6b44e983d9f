"""What a solve returns: :class:`SolveResult` (status, point, exact check, duals) and :class:`GapReport`."""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any, Literal

import numpy as np

from tumcheck.solve.exact import IntegralityReport
from tumcheck.solve.model import Model

Status = Literal["optimal", "infeasible", "time_limit", "iteration_limit", "unbounded", "error"]


@dataclass
class SolveResult:
    """The answer of an LP or ILP solve, in the manner of ``scipy.optimize.OptimizeResult``.

    ``status`` is ``"optimal"``, ``"infeasible"``, ``"time_limit"``,
    ``"iteration_limit"`` (column generation's ``max_rounds``), ``"unbounded"`` or
    ``"error"`` (failures are reported here, not raised); ``x`` is in the model's
    column order; ``triangles`` are the oriented triangle ids with ``x > tol``,
    ``quadrangles`` the indices into the model's quadrangles with ``x > tol``; ``integrality`` is the exact check;
    ``timings`` in seconds; ``mip`` holds gap, dual bound and node count of an
    ILP solve; ``basis`` (on request) the HiGHS basis status codes; ``dual``
    the LP relaxation's row duals ``y`` (reduced costs ``c - A^T y``; on an ILP
    result, those of its LP relaxation), which bound every point of the
    relaxation from below (:mod:`tumcheck.optimality`).
    """

    status: Status
    message: str
    objective: float | None
    x: np.ndarray | None
    triangles: np.ndarray
    quadrangles: np.ndarray
    integrality: IntegralityReport | None
    timings: dict[str, float]
    method: str
    model: Model
    iterations: int = 0
    mip: dict[str, float] | None = None
    basis: tuple[np.ndarray, np.ndarray] | None = None
    infeasibility: str | None = None
    gap: GapReport | None = None
    dual: np.ndarray | None = None

    @property
    def success(self) -> bool:
        return self.status == "optimal"

    def summary(self, max_entries: int = 40) -> str:
        """Readable report: status, objective, sizes, times, integrality with exact fractions and labels."""
        model = self.model
        lines = [str(model), f"status: {self.status} ({self.method}): {self.message}"]
        if self.objective is not None:
            lines.append(f"objective: {self.objective:.10g}")
        lines.append("times: " + ", ".join(f"{k} {v:.3f} s" for k, v in self.timings.items()))
        if self.mip:
            lines.append("ILP: " + ", ".join(f"{k} {v:g}" for k, v in self.mip.items()))
        if self.x is not None:
            lines.append(
                f"solution: {len(self.triangles)} triangles and {len(self.quadrangles)} quadrangles with x > 0"
            )
        report = self.integrality
        if report is not None:
            lines.append(report.message)
            for col, value, label in report.fractional[:max_entries]:
                exact = report.exact_values.get(col)
                lines.append(f"  x[{col}] = {exact if exact is not None else '?'} (~{value:.6f})  {label}")
            if len(report.fractional) > max_entries:
                lines.append(f"  ... {len(report.fractional) - max_entries} more")
        if self.gap is not None:
            lines.append(str(self.gap))
        return "\n".join(lines)


@dataclass
class GapReport:
    """LP relaxation value against the ILP optimum: the integrality gap of one instance."""

    lp_objective: float | None
    ilp_objective: float | None
    lp_status: str
    ilp_status: str
    lp_time: float
    ilp_time: float
    lp_fractional: int | None  # None: no LP point was checked
    ilp_nodes: int | None
    proven: bool

    @property
    def absolute(self) -> float | None:
        if self.lp_objective is None or self.ilp_objective is None:
            return None
        return self.ilp_objective - self.lp_objective

    @property
    def relative(self) -> float | None:
        if self.absolute is None:
            return None
        return self.absolute / max(abs(self.ilp_objective), 1e-12)

    def as_dict(self) -> dict[str, Any]:
        return {
            "lp_objective": self.lp_objective,
            "ilp_objective": self.ilp_objective,
            "gap": self.absolute,
            "relative_gap": self.relative,
            "lp_status": self.lp_status,
            "ilp_status": self.ilp_status,
            "lp_time": self.lp_time,
            "ilp_time": self.ilp_time,
            "lp_fractional": self.lp_fractional,
            "ilp_nodes": self.ilp_nodes,
            "ilp_proven_optimal": self.proven,
        }

    def __str__(self) -> str:
        lp = self.lp_status if self.lp_objective is None else f"{self.lp_objective:.10g}"
        ilp = self.ilp_status if self.ilp_objective is None else f"{self.ilp_objective:.10g}"
        gap = "n/a" if self.absolute is None else f"{self.absolute:.6g} (relative {self.relative:.3g})"
        proof = "proven optimal" if self.proven else "not proven"
        if not self.proven and self.ilp_objective is not None:
            proof = f"ILP {self.ilp_status}, not proven"
        fractional = "" if self.lp_fractional is None else f", {self.lp_fractional} fractional entries"
        nodes = "" if self.ilp_nodes is None else f", {self.ilp_nodes} nodes"
        return (
            f"integrality gap: LP {lp} ({self.lp_time:.2f} s{fractional}), "
            f"ILP {ilp} ({self.ilp_time:.2f} s{nodes}, {proof}): gap {gap}"
        )

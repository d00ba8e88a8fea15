"""The rows a step of the path must satisfy: :class:`LinearSystem`, what each block states, subsets.

The system is kept as coordinate triplets over the ``4N`` unknowns of a step (three position changes
and one speed change per waypoint, see :mod:`gelato.agents.linear`); the sparse matrix is built only
when a solver asks for it.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import TYPE_CHECKING, Any

import numpy as np
from numpy.typing import NDArray

if TYPE_CHECKING:
    import scipy.sparse as sp

__all__ = ["Array", "LinearSystem", "RowGroup", "pos_cols", "subset"]

Array = NDArray[np.float64]


@dataclass(frozen=True)
class RowGroup:
    """What a block of rows states: its key (``"constraint 2"``, ``"fixed_start"``), words, exactness;
    ``soft`` rows of no constraint may be violated at a cost like a constraint's (an outside check's
    linearisation, which may not be satisfiable within one step)."""

    key: str
    constraint: int | None
    text: str
    exact: bool
    soft: bool = False


@dataclass
class LinearSystem:
    """Rows ``lower <= C delta <= upper`` over ``4N`` unknowns, each with its :class:`RowGroup`."""

    n_waypoints: int
    rows: list[NDArray[np.int64]] = field(default_factory=list)
    cols: list[NDArray[np.int64]] = field(default_factory=list)
    vals: list[Array] = field(default_factory=list)
    lo: list[float] = field(default_factory=list)
    hi: list[float] = field(default_factory=list)
    groups: list[RowGroup] = field(default_factory=list)

    @property
    def n_rows(self) -> int:
        return len(self.lo)

    @property
    def lower(self) -> Array:
        return np.asarray(self.lo, dtype=np.float64)

    @property
    def upper(self) -> Array:
        return np.asarray(self.hi, dtype=np.float64)

    def add(self, cols: Any, vals: Any, lo: float, hi: float, group: RowGroup) -> None:
        """One row ``lo <= sum vals * delta[cols] <= hi``."""
        self.add_rows(np.reshape(cols, (1, -1)), np.reshape(vals, (1, -1)), [lo], [hi], group)

    def add_rows(self, cols: Any, vals: Any, lo: Any, hi: Any, group: RowGroup) -> None:
        """``K`` rows at once: ``cols``, ``vals`` ``(K, C)`` (C terms a row), ``lo``, ``hi`` ``(K,)``."""
        cols_a = np.asarray(cols, dtype=np.int64)
        k = len(cols_a)
        if k == 0:
            return
        cols_a = cols_a.reshape(k, -1)
        vals_a = np.asarray(vals, dtype=np.float64)
        vals_a = np.broadcast_to(vals_a if vals_a.ndim == 0 else vals_a.reshape(k, -1), cols_a.shape)
        r0 = self.n_rows
        self.rows.append(np.repeat(np.arange(r0, r0 + k), cols_a.shape[1]))
        self.cols.append(cols_a.ravel())
        self.vals.append(np.ascontiguousarray(vals_a).ravel())
        self.lo.extend(np.broadcast_to(np.asarray(lo, dtype=np.float64), (k,)).tolist())
        self.hi.extend(np.broadcast_to(np.asarray(hi, dtype=np.float64), (k,)).tolist())
        self.groups.extend([group] * k)

    def triplets(self) -> tuple[NDArray[np.int64], NDArray[np.int64], Array]:
        """``(row, column, value)`` of every nonzero coefficient."""
        if not self.rows:
            return np.zeros(0, np.int64), np.zeros(0, np.int64), np.zeros(0)
        return np.concatenate(self.rows), np.concatenate(self.cols), np.concatenate(self.vals)

    def matrix(self) -> sp.csr_matrix:
        import scipy.sparse as sp  # here, not at import: most reshapes never build the matrix

        if not self.rows:
            return sp.csr_matrix((self.n_rows, 4 * self.n_waypoints))
        data = (np.concatenate(self.vals), (np.concatenate(self.rows), np.concatenate(self.cols)))
        return sp.csr_matrix(data, shape=(self.n_rows, 4 * self.n_waypoints), dtype=np.float64)


def pos_cols(i: int | NDArray[np.int64]) -> NDArray[np.int64]:
    """Columns of waypoint ``i``'s position change ``(..., 3)``."""
    return 4 * np.asarray(i, dtype=np.int64)[..., None] + np.arange(3)


def subset(system: LinearSystem, keep: list[int]) -> LinearSystem:
    """The rows ``keep`` of ``system`` (in that order) as a system of their own."""
    out = LinearSystem(system.n_waypoints)
    if not keep:
        return out
    coo = system.matrix()[keep].tocoo()
    out.rows, out.cols, out.vals = [coo.row.astype(np.int64)], [coo.col.astype(np.int64)], [coo.data]
    out.lo = [system.lo[r] for r in keep]
    out.hi = [system.hi[r] for r in keep]
    out.groups = [system.groups[r] for r in keep]
    return out

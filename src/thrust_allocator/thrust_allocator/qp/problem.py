"""The allocation QP of paper eq. (38) for one combination of region pieces.

    J = min_{U, S, ubar}  U^T P U + S^T Q S + beta ubar
        s.t.  B U - S = tau,   A U <= b,   -ubar <= U <= ubar

in the standard form of section 3.3 with z = [U (2h), S (3), ubar]:
two-sided rows l <= C z <= h, the OSQP/DAQP convention, and the objective
0.5 z^T H z + g^T z with H = 2 diag(P, Q, 0), g = [0, 0, beta].
Row order: 3 rows B U - S = tau, then each thruster's region rows, then the
2 * 2h rows of -ubar <= U <= ubar. A line-segment piece (eq. (32)) gives one
equality row (its zero-width pair) and one interval row (its thrust limits);
a polygon piece (eq. (37)) gives one row per edge.

Thrust limits and the limit-caused shortfall. The region rows hold two
kinds of bound: shape and limits. A bound through the origin (a segment's
zero-width pair, a reverse segment's end at zero thrust, a sector's
rudder-angle sides from its apex) only restricts the direction of a
thruster's force: whatever it allows, it allows at any scale, so it never
saturates. A bound away from the origin (a segment's thrust limits, a
sector's arc edges) limits how much force a thruster gives: the thrust
limits. The slack S of eq. (38) has three causes: the finite weight Q
(S = B U - tau is nonzero even for an easily attainable tau), the shape,
and the limits; the first two scale with tau, which the adaptive law
learns. The relaxed form (``limits=False``) is the same problem with every
thrust limit dropped (that bound at +/-inf) and the shape kept; its solution
U_free gives the part of S that is not saturation. The limit-caused
shortfall of the allocation is

    Delta_tau_limits = B U - B U_free = S - S_free.

It is zero when no thrust limit is active at the optimum: the optimum then
meets the KKT conditions of the relaxed problem (the multipliers of the
inactive bounds are zero), and the relaxed problem has one optimum in U
(P > 0), so U_free = U. This is the force the anti-windup must see; the
weight-caused slack is not a saturation.

A failed thruster (``marine_common.thruster_health``: its only piece the
origin) is shape by this rule, its bounds all through the origin: what it
no longer gives is not counted. A derated one keeps its shape with smaller
limits, which are counted. Counting a failure as a limit at zero (its pair
left free in the relaxed form) was measured and refused: with the port
propeller of Cybership II failed on the paper ellipse, the anti-windup then
backed the law off directions the two thrusters left cannot give, and the
error after the failure grew from 5.8 mm to 454 mm at most.
"""

from __future__ import annotations

import itertools
from dataclasses import dataclass

import numpy as np

from marine_common.finite import all_finite
from marine_common.thrust_regions import Region
from marine_common.vessel import Vessel
from thrust_allocator.config import AllocatorConfig

DEFAULTS = AllocatorConfig()


@dataclass(frozen=True)
class AllocationWeights:
    """P (2h,) or (1,) diagonal (one value: P = p I), Q (3,) diagonal, beta; paper section 4.2:
    P = I6, Q = diag(100, 100, 1000), beta = 1 (``AllocatorConfig``'s defaults)."""

    p_diag: np.ndarray
    q_diag: np.ndarray
    beta: float

    def __post_init__(self) -> None:
        p, q = np.asarray(self.p_diag, dtype=float), np.asarray(self.q_diag, dtype=float)
        if q.shape != (3,) or p.ndim != 1:
            raise ValueError("weights: P is a diagonal of 2h values, Q a diagonal of 3 values")
        if not (all_finite(p) and all_finite(q) and np.isfinite(self.beta)):
            raise ValueError("weights: non-finite value")
        if np.any(p <= 0.0) or np.any(q <= 0.0) or self.beta < 0.0:
            raise ValueError("weights: P and Q must be positive definite, beta >= 0")
        object.__setattr__(self, "p_diag", p)
        object.__setattr__(self, "q_diag", q)
        object.__setattr__(self, "beta", float(self.beta))

    def sized(self, thrusters: int) -> AllocationWeights:
        """These weights for ``thrusters`` thrusters: a one-value P made p I (2h,)."""
        if self.p_diag.shape == (1,):
            return AllocationWeights(np.full(2 * thrusters, self.p_diag[0]), self.q_diag, self.beta)
        if self.p_diag.shape != (2 * thrusters,):
            raise ValueError(f"weights: P needs 1 or {2 * thrusters} diagonal values for {thrusters} thrusters")
        return self


def paper_weights(thrusters: int) -> AllocationWeights:
    """The paper's weights (section 4.2), ``AllocatorConfig``'s defaults, for ``thrusters`` thrusters."""
    return AllocationWeights(np.array(DEFAULTS.p_diag), np.array(DEFAULTS.q_diag), DEFAULTS.beta).sized(thrusters)


@dataclass(frozen=True)
class Combination:
    """One region combination: 1-based number (paper Table 3 order) and each thruster's piece."""

    number: int
    pieces: tuple[int, ...]
    regions: tuple[Region, ...]

    @property
    def modes(self) -> tuple[str, ...]:
        return tuple(r.mode for r in self.regions)


def combinations(vessel: Vessel) -> list[Combination]:
    """All combinations of each thruster's convex pieces, in Table 3 order.

    The product runs over thrusters in order with the last thruster varying
    fastest; with pieces (forward, reverse) for No. 2 and 3 this is Table 3:
    1 = (segment, sector, sector), 2 = (segment, sector, segment),
    3 = (segment, segment, sector), 4 = (segment, segment, segment).
    """
    pieces = [range(len(t.regions)) for t in vessel.thrusters]
    out = []
    for number, choice in enumerate(itertools.product(*pieces), start=1):
        regions = tuple(t.regions[i] for t, i in zip(vessel.thrusters, choice, strict=True))
        out.append(Combination(number, tuple(choice), regions))
    return out


def _block(normals: np.ndarray, i: int, n: int) -> np.ndarray:
    """Rows (k, n) with ``normals`` (k, 2) in thruster i's two columns of z."""
    block = np.zeros((normals.shape[0], n))
    block[:, 2 * i : 2 * i + 2] = normals
    return block


def _rows(
    b_matrix: np.ndarray, combination: Combination, extra_rows: list[np.ndarray] | None, n: int
) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """(C (m, n), l (m,), h (m,), equality (m,)) of eq. (38)'s rows in z = [U, S, ubar]: B U - S = tau
    (the tau rows, bounds set per solve), each thruster's region rows then its ``extra_rows``
    (unbounded), and the box -ubar <= U_j <= ubar."""
    nu_ = b_matrix.shape[1]
    tau_rows = np.zeros((3, n))
    tau_rows[:, :nu_] = b_matrix
    tau_rows[:, nu_ : nu_ + 3] = -np.eye(3)
    rows, lower, upper, equality = [tau_rows], [np.zeros(3)], [np.zeros(3)], [True, True, True]
    for i, region in enumerate(combination.regions):
        c, lo, hi = region.interval_rows()
        rows.append(_block(c, i, n))
        lower.append(lo)
        upper.append(hi)
        equality += [bool(a == b) for a, b in zip(lo, hi, strict=True)]
        extra = extra_rows[i] if extra_rows is not None else np.zeros((0, 2))
        if extra.shape[0]:
            rows.append(_block(extra, i, n))
            lower.append(np.full(extra.shape[0], -np.inf))
            upper.append(np.full(extra.shape[0], np.inf))
            equality += [False] * extra.shape[0]
    box = np.zeros((2 * nu_, n))
    box[:nu_, :nu_] = np.eye(nu_)
    box[nu_:, :nu_] = -np.eye(nu_)
    box[:, n - 1] = -1.0
    rows.append(box)
    lower.append(np.full(2 * nu_, -np.inf))
    upper.append(np.zeros(2 * nu_))
    equality += [False] * (2 * nu_)
    return np.vstack(rows), np.concatenate(lower), np.concatenate(upper), np.array(equality)


class QpForm:
    """Standard-form matrices of eq. (38) for one combination."""

    def __init__(
        self,
        b_matrix: np.ndarray,
        combination: Combination,
        weights: AllocationWeights,
        limits: bool = True,
        extra_rows: list[np.ndarray] | None = None,
    ) -> None:
        """``limits`` False: the relaxed form, every limit row unbounded (see the module docstring).
        ``extra_rows``: per thruster, normals (k, 2) of rows put after its region rows, unbounded here
        (the rate rows of ``reachable``, bounded step by step)."""
        self.combination = combination
        self.weights = weights
        nu_ = b_matrix.shape[1]
        if weights.p_diag.shape != (nu_,):
            raise ValueError(f"weights: P needs {nu_} diagonal values for {nu_ // 2} thrusters")
        self.n_u, self.n = nu_, nu_ + 4
        self.i_s, self.i_ubar = nu_, nu_ + 3
        self._pq_list = weights.p_diag.tolist() + weights.q_diag.tolist()  # the diagonals of P and Q in turn
        self.hessian = 2.0 * np.diag(np.concatenate([weights.p_diag, weights.q_diag, [0.0]]))
        self.gradient = np.zeros(self.n)
        self.gradient[self.i_ubar] = weights.beta
        self.constraints, self.lower, self.upper, self.equality = _rows(b_matrix, combination, extra_rows, self.n)
        region = np.zeros(self.lower.size, dtype=bool)
        region[3 : self.lower.size - 2 * nu_] = True
        inequality = region & ~self.equality
        # A limit is a bound side with a nonzero finite bound: a half-plane through the origin only
        # restricts a direction, never how much force a thruster gives (module docstring).
        self.upper_limits = inequality & np.isfinite(self.upper) & (self.upper != 0.0)  # (rows,)
        self.lower_limits = inequality & np.isfinite(self.lower) & (self.lower != 0.0)  # (rows,)
        self._region_sides(region)
        if not limits:
            self.upper[self.upper_limits] = np.inf
            self.lower[self.lower_limits] = -np.inf

    def _region_sides(self, region: np.ndarray) -> None:
        """Every finite side of the region rows (mask ``region``) as one-sided rows A U <= b (unit
        normals: residuals in N), and which of them are thrust limits: one product per step gives both
        (``residuals``). The limit rows come first, so that they are a slice of the residuals."""
        up, lo = region & np.isfinite(self.upper), region & np.isfinite(self.lower)
        c_u = self.constraints[:, : self.n_u]
        a = np.vstack([c_u[up], -c_u[lo]])
        b = np.concatenate([self.upper[up], -self.lower[lo]])
        is_limit = np.concatenate([self.upper_limits[up], self.lower_limits[lo]])
        order = np.argsort(~is_limit, kind="stable")
        self._region_a, self._region_b = a[order], b[order]
        self.limit_rows = int(is_limit.sum())  # the first rows of ``residuals`` that are thrust limits

    def residuals(self, u: np.ndarray) -> np.ndarray:
        """A U - b (m,) of every region row side at U (2h,), in N: positive outside."""
        return self._region_a @ u - self._region_b

    def limits_binding(self, u: np.ndarray, tol_n: float, residuals: list[float] | None = None) -> bool:
        """Whether a thrust limit of this combination is within ``tol_n`` (N, unit normals) of its bound at U
        (2h,); ``residuals``: those of U as a list, when already worked out."""
        r = self.residuals(u).tolist() if residuals is None else residuals
        return self.limit_rows > 0 and max(r[: self.limit_rows]) >= -tol_n

    def bounds(self, tau: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """(l, h) with the tau rows set; copies, the form itself is not changed."""
        lower, upper = self.lower.copy(), self.upper.copy()
        lower[:3] = tau
        upper[:3] = tau
        return lower, upper

    def cost(self, u: np.ndarray, slack: np.ndarray) -> float:
        """U^T P U + S^T Q S + beta max|U| (the paper's objective, not the 0.5 form)."""
        # Python floats: on 2h + 3 values, cheaper than the numpy calls (once per allocation step).
        us = u.tolist()
        squares = 0.0
        for w, x in zip(self._pq_list, us + slack.tolist(), strict=True):
            squares += w * x * x
        return squares + self.weights.beta * max(max(us), -min(us))

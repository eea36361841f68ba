"""Lower bounds of each combination's optimum from the multipliers of its last solve (weak duality).

For one combination, eq. (38) in the standard form of ``qp_problem``
(min 0.5 z^T H z + g^T z s.t. l <= C z <= h) has the Lagrange dual

    d(y) = min_z [0.5 z^T H z + (g + C^T y)^T z] - sum_i [max(y_i, 0) h_i + min(y_i, 0) l_i],

a lower bound of the optimum for every dual-feasible y (no positive y_i on
an infinite h_i, no negative one on an infinite l_i, and a zero coefficient
(g + C^T y) on ubar, whose Hessian entry is zero). Only the three tau rows
(l = h = tau) depend on tau, so a stored y gives a bound affine in tau:

    d(y; tau) = a - y_tau^T tau.

The multipliers of a combination's last QP, made dual-feasible (signs
clipped, the ubar box multipliers scaled to sum to beta), therefore bound
its optimum at every later step at the cost of one 3-vector product; in
closed loop, where tau moves little per step, the bound is within
O(|delta tau|^2) of the optimum. ``search.bounded_enumeration`` solves a
combination only when its bound could beat the best found.
"""

from __future__ import annotations

import numpy as np

from thrust_allocator.qp.problem import QpForm


class DualBounds:
    """The affine bounds a_k - y_k^T tau of every combination k that has been solved.

    ``keep`` only takes the multipliers; a bound is worked out when a search first needs it, for
    every combination solved since at once (their rows padded to one length with empty rows), so
    that the combination solved at every step (the previous one, tried first) costs nothing here.
    """

    def __init__(self, forms: list[QpForm]) -> None:
        form = forms[0]
        k, m, n = len(forms), max(f.lower.size for f in forms), form.n
        self._inv_h = 1.0 / np.diag(form.hessian)[: form.i_ubar]  # 1 / (2 P, 2 Q), (n - 1,)
        self._g = form.gradient
        self._beta = form.weights.beta
        self._i_ubar = form.i_ubar
        self._rows = [(f.lower.size,) for f in forms]  # each combination's multiplier shape
        self._ct = np.zeros((k, n, m))  # C^T per combination, padded with zero rows
        self._may_pos = np.zeros((k, m))  # 1 where y may be positive (a finite upper bound)
        self._may_neg = np.zeros((k, m))  # 1 where y may be negative (a finite lower bound)
        self._box = np.zeros((k, m))  # the -ubar <= U <= ubar rows
        self._upper = np.zeros((k, m))  # finite bounds (0 elsewhere and on the tau rows, whose term
        self._lower = np.zeros((k, m))  # y_tau^T tau is added per step)
        for j, f in enumerate(forms):
            r = f.lower.size
            self._ct[j, :, :r] = f.constraints.T
            self._may_pos[j, :r] = np.isfinite(f.upper)
            self._may_neg[j, :r] = np.isfinite(f.lower)
            self._box[j, :r] = f.constraints[:, f.i_ubar] != 0.0
            self._upper[j, 3:r] = np.where(np.isfinite(f.upper[3:]), f.upper[3:], 0.0)
            self._lower[j, 3:r] = np.where(np.isfinite(f.lower[3:]), f.lower[3:], 0.0)
        self._a = np.full(k, -np.inf)  # -inf: no bound (never solved)
        self._y_tau = np.zeros((k, 3))
        self._pending: dict[int, np.ndarray] = {}

    def keep(self, k: int, y: np.ndarray | None) -> None:
        """The multipliers y (rows,) of combination k's (0-based) latest solve."""
        if y is not None and y.shape == self._rows[k]:
            self._pending[k] = y.copy()
        elif y is not None:  # not this combination's rows: no bound from it
            self._pending.pop(k, None)
            self._a[k] = -np.inf

    def _work_out(self, ks: list[int]) -> None:
        # Every combination's row at once (cheaper than selecting the pending ones); only theirs kept.
        y = np.zeros(self._box.shape)
        kept = np.zeros(self._a.size, dtype=bool)
        for k in ks:
            given = self._pending.pop(k)
            y[k, : given.size] = given
            kept[k] = True
        positive = y > 0.0
        y *= np.where(positive, self._may_pos, self._may_neg)  # no multiplier on an infinite bound
        total = np.einsum("km,km->k", y, self._box)
        if self._beta > 0.0:
            usable = total > 0.0  # otherwise no scaling gives a zero ubar coefficient: no bound
            scale = self._beta / np.where(usable, total, np.inf)
        else:  # beta = 0: the box multipliers must all be zero
            usable = np.isfinite(total)
            scale = np.zeros_like(total)
        y *= self._box * (scale - 1.0)[:, None] + 1.0  # sum(y_box) = beta: g_ubar + (C^T y)_ubar = 0
        w = (self._g + np.matmul(self._ct, y[:, :, None])[:, :, 0])[:, : self._i_ubar]
        inner = -0.5 * ((w * w) @ self._inv_h)  # min over U, S of the Lagrangian
        # sum of y_i h_i where y_i > 0 and y_i l_i where y_i < 0
        bound = inner - np.einsum("km,km->k", y, np.where(positive, self._upper, self._lower))
        ok = usable & np.isfinite(bound)
        np.copyto(self._a, np.where(ok, bound, -np.inf), where=kept)
        np.copyto(self._y_tau, np.where(ok[:, None], y[:, :3], 0.0), where=kept[:, None])

    def bounds(self, tau: np.ndarray, skip: int | None = None) -> np.ndarray:
        """(K,) lower bounds of every combination's optimum at tau (3,); -inf for one never solved.
        ``skip``: a combination whose bound is not needed (solved first anyway): left as it was."""
        if len(self._pending) > (skip in self._pending):  # something besides ``skip`` to work out
            self._work_out([k for k in self._pending if k != skip])
        return self._a - self._y_tau @ tau


class StepDualBounds:
    """The same weak-duality bounds for rows whose bounds change every step (``reachable``).

    A combination's multipliers y from its last solve are kept dual-feasible (a multiplier on a side
    that was infinite, or on a row whose matrix entries change, the turn-rate cone, set to zero; the
    ubar box multipliers scaled to sum to beta), with their inner term -1/2 w^T H^-1 w, w = g + C^T y,
    which depends only on the fixed rows. At a step with bounds l, h (tau on the tau rows):

        d(y) = inner - sum_i [max(y_i, 0) h_i + min(y_i, 0) l_i]   (-inf where y_i > 0 meets h_i = inf)

    is a lower bound of that combination's optimum, at one product per combination.
    """

    def __init__(self, forms: list[QpForm], changing_rows: list[np.ndarray]) -> None:
        """``changing_rows``: per combination, the rows whose matrix entries change (their y is dropped)."""
        form = forms[0]
        k, m = len(forms), max(f.lower.size for f in forms)
        self._forms = forms
        self._inv_h = 1.0 / np.diag(form.hessian)[: form.i_ubar]
        self._beta = form.weights.beta
        self._changing = changing_rows
        self._y = np.zeros((k, m))
        self._inner = np.full(k, -np.inf)  # -inf: no bound (never solved)
        self._pending: dict[int, tuple[np.ndarray, np.ndarray, np.ndarray]] = {}

    def keep(self, k: int, y: np.ndarray | None, lower: np.ndarray, upper: np.ndarray) -> None:
        """Combination k's multipliers y (rows,) from a solve at bounds ``lower``, ``upper`` (rows,),
        kept as given (the caller's own arrays, not changed later); worked out when a search first
        needs its bound (the one solved every step seldom is)."""
        if y is None or y.shape != self._forms[k].lower.shape:
            self._pending.pop(k, None)
            self._inner[k] = -np.inf
            return
        self._pending[k] = (y.copy(), lower, upper)

    def _work_out(self, k: int, y: np.ndarray, lower: np.ndarray, upper: np.ndarray) -> None:
        form = self._forms[k]
        y = np.where(y > 0.0, np.where(np.isfinite(upper), y, 0.0), np.where(np.isfinite(lower), y, 0.0))
        y[self._changing[k]] = 0.0
        box = form.constraints[:, form.i_ubar] != 0.0
        total = float(y[box].sum())
        if self._beta > 0.0 and total <= 0.0:
            self._inner[k] = -np.inf  # no scaling gives a zero ubar coefficient: no bound
            return
        y[box] *= self._beta / total if self._beta > 0.0 else 0.0
        w = (form.gradient + form.constraints.T @ y)[: form.i_ubar]
        self._inner[k] = -0.5 * float((w * w) @ self._inv_h)
        self._y[k] = 0.0
        self._y[k, : y.size] = y

    def bounds(self, lower: np.ndarray, upper: np.ndarray, wanted: list[int]) -> np.ndarray:
        """(len(wanted),) lower bounds of the combinations ``wanted`` at this step's bounds ``lower``,
        ``upper`` (len(wanted), m) of theirs, padded rows 0."""
        for k in wanted:
            if k in self._pending:
                self._work_out(k, *self._pending.pop(k))
        y = self._y[wanted]
        with np.errstate(invalid="ignore"):
            terms = np.where(y > 0.0, y * upper, np.where(y < 0.0, y * lower, 0.0))
        return self._inner[wanted] - terms.sum(axis=1)

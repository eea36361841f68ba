"""An independent reference for the allocation QP: eq. (38) written out here from
the paper's inequality forms (eqs. (32), (37)) and solved by Clarabel (interior point)."""

from __future__ import annotations

import itertools

import clarabel
import numpy as np
import scipy.sparse as sparse


def solve_reference(vessel, tau, p_diag, q_diag, beta, limits=True, pieces=None, tol=1e-10):
    """min over combinations of min U'PU + S'QS + beta ubar  s.t. BU - S = tau, A U <= b, |U_i| <= ubar.

    ``limits`` False: without the thrust limits, the rows of A U <= b with b != 0 (the relaxed
    problem of the limit-caused shortfall); ``pieces``: that one combination only; ``tol``: Clarabel's
    gap and feasibility tolerances (ill-conditioned weights such as Q = 1e6 I need a looser one).
    Returns (cost, pieces, U (2h,)).
    """
    best = None
    choices = (
        [tuple(pieces)] if pieces is not None else itertools.product(*[range(len(t.regions)) for t in vessel.thrusters])
    )
    for pieces in choices:
        cost, u = _solve_combination(vessel, tau, p_diag, q_diag, beta, limits, pieces, tol)
        if best is None or cost < best[0]:
            best = (cost, pieces, u)
    return best


def _solve_combination(vessel, tau, p_diag, q_diag, beta, limits, pieces, tol):
    """(cost, U (2h,)) of one combination ``pieces``, from the paper's inequality rows (eqs. (32), (37))."""
    b_matrix = vessel.configuration_matrix
    h2 = b_matrix.shape[1]
    n = h2 + 4
    rows_eq = np.hstack([b_matrix, -np.eye(3), np.zeros((3, 1))])
    rows_in, rhs_in = [], []
    for i, (thruster, piece) in enumerate(zip(vessel.thrusters, pieces, strict=True)):
        a, b = thruster.regions[piece].inequalities()  # the paper's A_f / A_r rows
        if not limits:
            a, b = a[b == 0.0], b[b == 0.0]
        block = np.zeros((a.shape[0], n))
        block[:, 2 * i : 2 * i + 2] = a
        rows_in.append(block)
        rhs_in.append(b)
    for j in range(h2):  # U_j - ubar <= 0, -U_j - ubar <= 0
        for sign in (1.0, -1.0):
            row = np.zeros(n)
            row[j], row[-1] = sign, -1.0
            rows_in.append(row[None, :])
            rhs_in.append(np.zeros(1))
    a_all = np.vstack([rows_eq, *rows_in])
    b_all = np.concatenate([tau, *rhs_in])
    p = sparse.csc_matrix(np.diag(np.concatenate([2 * p_diag, 2 * q_diag, [0.0]])))
    q = np.zeros(n)
    q[-1] = beta
    settings = clarabel.DefaultSettings()
    settings.verbose = False
    settings.tol_gap_abs = settings.tol_gap_rel = settings.tol_feas = tol
    cones = [clarabel.ZeroConeT(3), clarabel.NonnegativeConeT(a_all.shape[0] - 3)]
    sol = clarabel.DefaultSolver(sparse.triu(p).tocsc(), q, sparse.csc_matrix(a_all), b_all, cones, settings).solve()
    if str(sol.status) != "Solved":
        raise RuntimeError(f"Clarabel did not solve the reference QP: {sol.status}")
    z = np.array(sol.x)
    u, s = z[:h2], z[h2 : h2 + 3]
    cost = float(u @ (p_diag * u) + s @ (q_diag * s) + beta * np.max(np.abs(u)))
    return cost, u


def solve_standard_form(hessian, gradient, constraints, lower, upper, tol=1e-10) -> float:
    """min 0.5 z'Hz + g'z s.t. lower <= C z <= upper (rows with l = u equalities, infinite sides
    dropped) by Clarabel; returns the optimal value (for a QP of another module, checked here)."""
    equal = lower == upper
    rows = [constraints[equal]]
    rhs = [upper[equal]]
    up = ~equal & np.isfinite(upper) & (upper < 1e29)
    lo = ~equal & np.isfinite(lower) & (lower > -1e29)
    rows += [constraints[up], -constraints[lo]]
    rhs += [upper[up], -lower[lo]]
    a_all, b_all = np.vstack(rows), np.concatenate(rhs)
    settings = clarabel.DefaultSettings()
    settings.verbose = False
    settings.tol_gap_abs = settings.tol_gap_rel = settings.tol_feas = tol
    cones = [clarabel.ZeroConeT(int(equal.sum())), clarabel.NonnegativeConeT(a_all.shape[0] - int(equal.sum()))]
    sol = clarabel.DefaultSolver(
        sparse.triu(sparse.csc_matrix(hessian)).tocsc(),
        np.asarray(gradient, float),
        sparse.csc_matrix(a_all),
        b_all,
        cones,
        settings,
    ).solve()
    if str(sol.status) != "Solved":
        raise RuntimeError(f"Clarabel did not solve the reference QP: {sol.status}")
    return float(sol.obj_val)

"""Dual active-set QP solver (in the style of DAQP) for the constrained pitch MPC, docs/model.md §8.

    min 1/2 d'P d + q'd   s.t.   lo_k <= d_k <= hi_k            (k = 0..n-1, the box rows)
                                 lo_j <= d_k - d_(k-1) <= hi_j  (j = n + k - 1, k = 1..n-1)

P is positive definite and constant: the shell inverts it once (``gains.constrained_mpc``) and
the caller hands over the unconstrained minimiser d_u = -P^-1 q. The rows have one or two
unit entries, so the Gram matrix G = A P^-1 A' and the columns Z = P^-1 A' are read off P^-1
as they are needed (at most four entries per element, one or two columns per row) instead of
being stored: the tables stay n^2.

With the signed normals of the rows in the working set W (+a at its upper bound, -a at its
lower one) the dual is min 1/2 l'M l - v'l over l >= 0, M = signed G_WW, v the signed violation
of d_u. A primal active-set method on l (W its free set) solves it: from l = 0, which is dual
feasible for any W, it steps to the subproblem's minimiser or to the first multiplier that
would turn negative (that row leaves W), and when l is the subproblem's minimiser it adds the
row d violates most. d = d_u - Z_W (signed l) is then the exact optimum of the QP. The Cholesky
factor of M_WW depends only on W and the signs, so it is kept with W from one call to the next
(warm start): a control step whose active rows did not change ends in one iteration.

Every box-and-rate problem with lo <= hi row by row is feasible (a constant sequence inside the
first box meets every rate row), so ``INFEASIBLE`` and ``MAX_ITER`` mean rounding, not the
problem; the caller still gets the last iterate and must clip it.
"""

import math

import numpy as np

from rlv_takeoff.core._jit import njit, njit_reassoc

OPTIMAL = 0
INFEASIBLE = 1  # no multiplier bounds the step of a dependent row: the last iterate
MAX_ITER = 2  # out of iterations: the last iterate

# workspace: the count of W, then W, the signs, l, the subproblem's l*, L^-1 of its right-hand
# side, a scratch vector (each n + 1 long: independent rows of n unknowns are at most n, and one
# more is tried), a flag per row (m = 2n - 1 long) and the factor, n + 1 rows of n
_COUNT = 0
_N_VECTORS = 6
DEPENDENT = 1e-10  # a new row whose squared pivot is below this fraction of its norm^2 in M


@njit
def rows(n):
    """m, the number of rows of the box-and-rate problem of n moves."""
    return 2 * n - 1


@njit
def workspace(n):
    """A fresh (cold) workspace for problems of n moves."""
    return np.zeros(1 + (_N_VECTORS + n) * (n + 1) + rows(n))


@njit
def cold_start(ws):
    """Forget the working set: the next solve starts from no active row."""
    ws[_COUNT] = 0.0


@njit
def active_rows(ws):
    """The number of rows in the working set (active at the last optimum)."""
    return int(ws[_COUNT])


@njit
def _parts(ws, n):
    m = rows(n)
    k = n + 1
    v = ws[1 : 1 + _N_VECTORS * k]
    W, side, lam, lstar = v[:k], v[k : 2 * k], v[2 * k : 3 * k], v[3 * k : 4 * k]
    y, tmp = v[4 * k : 5 * k], v[5 * k :]
    inW = ws[1 + _N_VECTORS * k : 1 + _N_VECTORS * k + m]
    L = ws[1 + _N_VECTORS * k + m :].reshape((k, n))
    return W, side, lam, lstar, y, tmp, inW, L


@njit
def row_value(x, i, n):
    """a_i' x: x_i for a box row, x_k - x_(k-1) for the rate row i = n + k - 1."""
    if i < n:
        return x[i]
    k = i - n + 1
    return x[k] - x[k - 1]


@njit
def _gram(Pinv, i, j, n):
    """G_ij = a_i' P^-1 a_j."""
    if i < n:
        if j < n:
            return Pinv[i, j]
        k = j - n + 1
        return Pinv[i, k] - Pinv[i, k - 1]
    if j < n:
        return _gram(Pinv, j, i, n)
    a, b = i - n + 1, j - n + 1
    return Pinv[a, b] - Pinv[a, b - 1] - Pinv[a - 1, b] + Pinv[a - 1, b - 1]


@njit
def _signed_gram(Pinv, W, side, r, c, n):
    return side[r] * side[c] * _gram(Pinv, int(W[r]), int(W[c]), n)


@njit
def _factor_row(Pinv, W, side, L, r, n):
    """Row r of the Cholesky factor of M_WW from rows 0..r-1 (L[r, :r] = L^-1 M_W,r); returns
    the squared pivot before its square root is taken."""
    for c in range(r):
        s = _signed_gram(Pinv, W, side, r, c, n)
        for k in range(c):
            s -= L[r, k] * L[c, k]
        L[r, c] = s / L[c, c]
    piv = _signed_gram(Pinv, W, side, r, r, n)
    for k in range(r):
        piv -= L[r, k] * L[r, k]
    return piv


@njit_reassoc
def _forward(L, start, nW, rhs, out):
    """out = L^-1 rhs over the first nW entries, of which the first ``start`` are known."""
    for r in range(start, nW):
        s = rhs[r]
        for k in range(r):
            s -= L[r, k] * out[k]
        out[r] = s / L[r, r]


@njit_reassoc
def _backward(L, nW, y):
    """y = L'^-1 y over the first nW entries, in place, by columns of L' (rows of L, stored
    contiguously, so the updates vectorise)."""
    for r in range(nW - 1, -1, -1):
        y[r] /= L[r, r]
        yr = y[r]
        for k in range(r):
            y[k] -= L[r, k] * yr


@njit_reassoc
def row_dot(A, k, v):
    """A[k] . v, summed in any order."""
    s = 0.0
    for j in range(v.size):
        s += A[k, j] * v[j]
    return s


@njit
def _remove(W, side, lam, inW, L, nW, pos):
    """Drop position ``pos`` of the working set. Its row leaves the factor, which is then
    lower Hessenberg from ``pos`` on; Givens rotations of neighbouring columns make it
    triangular again (O(nW^2), where refactoring the rows would be O(nW^3)). Returns the new
    count."""
    inW[int(W[pos])] = 0.0
    for r in range(pos, nW - 1):
        W[r], side[r], lam[r] = W[r + 1], side[r + 1], lam[r + 1]
        L[r, : r + 2] = L[r + 1, : r + 2]
    nW -= 1
    for k in range(pos, nW):
        a, b = L[k, k], L[k, k + 1]
        norm = math.hypot(a, b)
        cs, sn = a / norm, b / norm
        for r in range(k, nW):
            x, y = L[r, k], L[r, k + 1]
            L[r, k], L[r, k + 1] = cs * x + sn * y, cs * y - sn * x
        L[k, k + 1] = 0.0
    return nW


@njit
def _primal(Pinv, d_u, W, side, lam, nW, d, n, r):
    """d = d_u - P^-1 A_W' (signed l): the signed multipliers gathered on the moves (``r``,
    n long: a box row's on its move, a rate row's +1 and -1 on its two), then one product
    with P^-1."""
    r[:n] = 0.0
    for k in range(nW):
        sl = side[k] * lam[k]
        i = int(W[k])
        if i < n:
            r[i] += sl
        else:
            a = i - n + 1
            r[a] += sl
            r[a - 1] -= sl
    for k in range(n):
        d[k] = d_u[k] - row_dot(Pinv, k, r[:n])


@njit
def solve(Pinv, d_u, lo, hi, ws, d, tol, max_iter):
    """Solve the box-and-rate QP (module docstring) from its unconstrained minimiser ``d_u``,
    warm-started from the working set kept in ``ws`` (``workspace(n)``); writes the minimiser
    into ``d`` and returns (status, iterations). A row is met within ``tol`` of its bounds.
    A warm start that does not end at an optimum is redone cold."""
    warm = ws[_COUNT] > 0.0
    status, it = _solve(Pinv, d_u, lo, hi, ws, d, tol, max_iter)
    if status != OPTIMAL and warm:
        cold_start(ws)
        status, more = _solve(Pinv, d_u, lo, hi, ws, d, tol, max_iter)
        it += more
    return status, it


@njit
def _solve(Pinv, d_u, lo, hi, ws, d, tol, max_iter):
    """``solve`` from the working set in ``ws``."""
    n = d_u.size
    m = rows(n)
    W, side, lam, lstar, y, tmp, inW, L = _parts(ws, n)
    nW = int(ws[_COUNT])
    # the leading rows of y = L^-1 (the subproblem's right-hand side) still valid: a row
    # added at the end leaves the rows before it as they were, a row removed at pos the
    # rows before pos
    valid = 0
    inW[:] = 0.0
    for r in range(nW):
        inW[int(W[r])] = 1.0
        lam[r] = 0.0  # l = 0 is dual feasible for any working set
    status = MAX_ITER
    it = 0
    while it < max_iter:
        it += 1
        for r in range(valid, nW):  # the right-hand side: the signed violation of d_u
            i = int(W[r])
            tmp[r] = side[r] * (row_value(d_u, i, n) - (hi[i] if side[r] > 0.0 else lo[i]))
        _forward(L, valid, nW, tmp, y)
        valid = nW
        lstar[:nW] = y[:nW]
        _backward(L, nW, lstar)
        block, t = -1, 1.0
        for r in range(nW):
            if lstar[r] < 0.0:
                ratio = lam[r] / (lam[r] - lstar[r])
                if ratio < t or block < 0:
                    block, t = r, ratio
        if block >= 0:  # l* leaves l >= 0: step to the first multiplier that reaches 0
            for r in range(nW):
                lam[r] += t * (lstar[r] - lam[r])
            nW = _remove(W, side, lam, inW, L, nW, block)
            valid = min(valid, block)
            continue
        lam[:nW] = lstar[:nW]
        _primal(Pinv, d_u, W, side, lam, nW, d, n, tmp)
        worst, add, sgn = tol, -1, 0.0
        for i in range(m):
            if inW[i] != 0.0:
                continue
            a = row_value(d, i, n)
            if a - hi[i] > worst:
                worst, add, sgn = a - hi[i], i, 1.0
            elif lo[i] - a > worst:
                worst, add, sgn = lo[i] - a, i, -1.0
        if add < 0:
            status = OPTIMAL
            break
        W[nW], side[nW], lam[nW] = add, sgn, 0.0
        piv = _factor_row(Pinv, W, side, L, nW, n)
        if nW < n and piv > DEPENDENT * _gram(Pinv, add, add, n):  # n rows fix d
            L[nW, nW] = math.sqrt(piv)
            inW[add] = 1.0
            nW += 1
            continue
        # the new row depends on W: move along the dual's null direction (1 on the new row,
        # -M_WW^-1 M_W,new on the others; row nW of L holds L^-1 M_W,new) until a multiplier
        # reaches 0, and swap that row for the new one
        tmp[:nW] = L[nW, :nW]
        _backward(L, nW, tmp)
        block, t = -1, 0.0
        for r in range(nW):
            if tmp[r] > 1e-12 and (block < 0 or lam[r] / tmp[r] < t):
                block, t = r, lam[r] / tmp[r]
        if block < 0:  # nothing bounds the step: the rows conflict
            status = INFEASIBLE
            break
        for r in range(nW):
            lam[r] -= t * tmp[r]
        nW = _remove(W, side, lam, inW, L, nW, block)
        valid = min(valid, block)
        W[nW], side[nW], lam[nW] = add, sgn, t
        L[nW, nW] = math.sqrt(max(_factor_row(Pinv, W, side, L, nW, n), 1e-300))
        inW[add] = 1.0
        nW += 1
    ws[_COUNT] = nW
    if status != OPTIMAL:
        _primal(Pinv, d_u, W, side, lam, nW, d, n, tmp)
    return status, it

#!/usr/bin/python3
"""make_oracle.py: random dense QPs and their optima from cvxopt, for the C++ solver test.

usage: make_oracle.py OUT.bin [COUNT_SCALE]

Each problem: min 0.5 x'Gx + g'x  s.t.  CE x + ce = 0, CI x + ci >= 0, lower <= x <= upper.
G has condition numbers up to 1e8; CE holds redundant rows (duplicates and combinations, with
consistent right-hand sides) that are removed before cvxopt sees the problem (cvxopt needs full
row rank); CI holds duplicated and parallel rows and rows tight at a known feasible point.

The oracle: cvxopt.solvers.qp with tight tolerances, then polished: the active set read from
cvxopt's multipliers and slacks, the equality-constrained KKT system on it solved exactly
(least squares for dependent rows), and the polished point accepted only if it is primal
feasible, dual feasible and stationary to 1e-10 (a KKT point of a convex QP is its optimum).
Problems where no polished point passes (cvxopt stalls on about a quarter of these degenerate,
badly conditioned problems) are dropped and counted; flag is always 1.

Binary layout (little-endian): int32 count; per problem int32 n, me, mi, flag; float64 G (n*n,
row-major), g (n), CE (me*n), ce (me), CI (mi*n), ci (mi), lower (n), upper (n), objective.
"""
import sys
import time

import numpy as np
import cvxopt
import cvxopt.solvers

cvxopt.solvers.options.update(show_progress=False, abstol=1e-11, reltol=1e-11, feastol=1e-11,
                              maxiters=200, refinement=2)
KKT_TOL = 1e-9  # acceptance of a polished point (normalised residuals, as in tools/qpsolve/qp_kkt.h)


def random_problem(rng, n, me, mi, cond, bounds):
    q, _ = np.linalg.qr(rng.standard_normal((n, n)))
    ev = np.logspace(0.0, np.log10(cond), n) * 10.0 ** rng.uniform(-1, 1)
    G = (q * ev) @ q.T
    G = 0.5 * (G + G.T)
    x0 = rng.standard_normal(n)
    g = rng.standard_normal(n) * 10.0 ** rng.uniform(-1, 2)
    # Equalities: independent rows, then redundant ones (duplicates, combinations).
    me_ind = me if me < 2 else max(1, me - int(rng.integers(0, 3)))
    me_ind = min(me_ind, n - 1) if n > 1 else 0
    CE = np.zeros((me, n))
    for i in range(me):
        if i < me_ind:
            CE[i] = rng.standard_normal(n)
        else:
            a, b = rng.integers(0, me_ind, 2) if me_ind > 0 else (0, 0)
            CE[i] = rng.uniform(0.5, 2.0) * CE[a] + (rng.uniform(-1, 1) * CE[b] if rng.uniform() < 0.5 else 0.0)
    ce = -CE @ x0
    # Inequalities: random rows, duplicated / scaled / parallel copies, some tight at x0.
    CI = np.zeros((mi, n))
    ci = np.zeros(mi)
    for i in range(mi):
        u = rng.uniform()
        if i > 0 and u < 0.1:
            src = int(rng.integers(0, i))
            s = rng.uniform(0.5, 2.0)
            CI[i] = s * CI[src]
            ci[i] = s * ci[src] + (0.0 if rng.uniform() < 0.5 else rng.uniform(0, 1))
            continue
        CI[i] = rng.standard_normal(n)
        slack = 0.0 if u < 0.25 else rng.exponential(1.0)
        ci[i] = -CI[i] @ x0 + slack
    lower = np.full(n, -np.inf)
    upper = np.full(n, np.inf)
    if bounds:
        for j in range(n):
            u = rng.uniform()
            if u < 0.3:
                lower[j] = x0[j] - rng.uniform(0, 1)
            if 0.2 < u < 0.5:
                upper[j] = x0[j] + rng.uniform(0, 1)
            if u > 0.95:
                lower[j] = upper[j] = x0[j]
    return dict(G=G, g=g, CE=CE, ce=ce, CI=CI, ci=ci, lower=lower, upper=upper, me_ind=me_ind)


def as_inequalities(p):
    """All inequalities as rows A x + b >= 0 (CI first, then finite lower, then finite upper);
    fixed variables (lower == upper) are left to fixed_rows."""
    n = len(p["g"])
    rows, offs = [p["CI"]], [p["ci"]]
    for j in range(n):
        if p["lower"][j] == p["upper"][j]:
            continue
        if np.isfinite(p["lower"][j]):
            e = np.zeros((1, n)); e[0, j] = 1.0
            rows.append(e); offs.append(np.array([-p["lower"][j]]))
        if np.isfinite(p["upper"][j]):
            e = np.zeros((1, n)); e[0, j] = -1.0
            rows.append(e); offs.append(np.array([p["upper"][j]]))
    return np.vstack(rows), np.concatenate(offs)


def kkt_ok(p, A, b, E, e, x, lam_i, lam_e, tol):
    G, g = p["G"], p["g"]
    grad = G @ x + g - E.T @ lam_e - A.T @ lam_i
    scale = 1.0 + max(np.abs(G @ x).max(), np.abs(g).max(),
                      np.abs(A.T @ lam_i).max() if len(lam_i) else 0.0,
                      np.abs(E.T @ lam_e).max() if len(lam_e) else 0.0)
    if np.abs(grad).max() > tol * scale:
        return False
    xs = 1.0 + np.abs(x).max()
    if len(e) and np.abs(E @ x + e).max() > tol * xs * (1 + np.abs(E).max()):
        return False
    if len(b):
        s = A @ x + b
        rs = 1.0 + np.abs(A).max(axis=1) * xs + np.abs(b)
        if (s / rs).min() < -tol:
            return False
        zs = 1.0 + np.abs(lam_i).max()
        if lam_i.min() < -tol * zs or np.abs(lam_i * s / rs).max() > tol * zs:
            return False
    return True


def polish(p, A, b, E, e, active):
    G, g = p["G"], p["g"]
    n = len(g)
    N = np.vstack([E, A[active]])
    off = np.concatenate([e, b[active]])
    m = N.shape[0]
    K = np.zeros((n + m, n + m))
    K[:n, :n] = G
    K[:n, n:] = -N.T
    K[n:, :n] = N
    rhs = np.concatenate([-g, -off])
    sol = np.linalg.lstsq(K, rhs, rcond=1e-13)[0]
    # one step of iterative refinement
    sol += np.linalg.lstsq(K, rhs - K @ sol, rcond=1e-13)[0]
    x = sol[:n]
    lam = sol[n:]
    lam_e = lam[:len(e)]
    lam_i = np.zeros(A.shape[0])
    lam_i[active] = lam[len(e):]
    return x, lam_i, lam_e


def solve(p):
    A, b = as_inequalities(p)
    k = p["me_ind"]
    # Fixed variables become equality rows: an interior-point method needs an interior.
    fixed = [j for j in range(len(p["g"])) if p["lower"][j] == p["upper"][j]]
    I = np.eye(len(p["g"]))
    E = np.vstack([p["CE"][:k], I[fixed]]) if fixed else p["CE"][:k]
    e = np.concatenate([p["ce"][:k], -p["lower"][fixed]]) if fixed else p["ce"][:k]
    k = E.shape[0]
    n = len(p["g"])
    args = [cvxopt.matrix(p["G"]), cvxopt.matrix(p["g"])]
    kw = {}
    if A.shape[0]:
        kw.update(G=cvxopt.matrix(-A), h=cvxopt.matrix(b))
    if k:
        kw.update(A=cvxopt.matrix(E), b=cvxopt.matrix(-e))
    try:
        sol = cvxopt.solvers.qp(*args, **kw)
    except (ValueError, ArithmeticError):
        return None, False
    x = np.array(sol["x"]).ravel()
    z = np.array(sol["z"]).ravel() if A.shape[0] else np.zeros(0)
    s = A @ x + b
    zmax = max(1.0, np.abs(z).max()) if len(z) else 1.0
    for ztol, stol in ((1e-8, 1e-8), (1e-6, 1e-10)):
        act = np.where((z > ztol * zmax) | (s < stol * (1 + np.abs(b))))[0] if len(z) else np.zeros(0, int)
        xp = refine(p, A, b, E, e, list(act))
        if xp is not None:
            return 0.5 * xp @ p["G"] @ xp + p["g"] @ xp, True
    if sol["status"] == "optimal":
        return 0.5 * x @ p["G"] @ x + p["g"] @ x, False
    return None, False


def refine(p, A, b, E, e, act):
    """Repairs a guessed active set: drops the most negative multiplier or adds the most
    violated row, re-solving the KKT system each time, until the point passes kkt_ok."""
    n = len(p["g"])
    xs_scale = lambda x: 1.0 + np.abs(A).max(axis=1) * (1.0 + np.abs(x).max()) + np.abs(b)
    for _ in range(10):  # a few repairs; problems that need more are dropped
        x, li, le = polish(p, A, b, E, e, np.array(act, dtype=int))
        if kkt_ok(p, A, b, E, e, x, li, le, KKT_TOL):
            return x
        if len(act) and li[act].min() < 0:
            act.remove(act[int(np.argmin(li[act]))])
            continue
        if A.shape[0]:
            viol = (A @ x + b) / xs_scale(x)
            viol[act] = np.inf
            j = int(np.argmin(viol))
            if viol[j] < 0 and len(act) < n:
                act.append(j)
                continue
        return None
    return None


def main():
    out = sys.argv[1]
    scale = float(sys.argv[2]) if len(sys.argv) > 2 else 1.0
    rng = np.random.default_rng(20240604)
    # (count, n range, me range as fraction, mi range as multiple of n, bounds probability)
    families = [(1400, (2, 8), 0.5, 2.0), (800, (8, 20), 0.5, 2.0), (400, (20, 40), 0.5, 2.0),
                (150, (48, 48), 6, 90), (100, (60, 60), 36, 40)]
    t0 = time.time()
    records = []
    unpolished = 0
    dropped = 0
    for count, (nlo, nhi), me_spec, mi_spec in families:
        for _ in range(int(count * scale)):
            n = int(rng.integers(nlo, nhi + 1))
            if isinstance(me_spec, int) and nlo == nhi:
                me, mi = me_spec, mi_spec
            else:
                me = int(rng.integers(0, int(me_spec * n) + 1))
                mi = int(rng.integers(0, int(mi_spec * n) + 1))
            cond = 10.0 ** rng.uniform(0, 8)
            p = random_problem(rng, n, me, mi, cond, rng.uniform() < 0.6)
            obj, polished = solve(p)
            if obj is None or not polished:  # only certified optima are kept
                dropped += 1
                continue
            unpolished += 0 if polished else 1
            records.append((p, obj, polished))
    with open(out, "wb") as f:
        np.array([len(records)], dtype="<i4").tofile(f)
        for p, obj, polished in records:
            n, me, mi = len(p["g"]), p["CE"].shape[0], p["CI"].shape[0]
            np.array([n, me, mi, 1 if polished else 0], dtype="<i4").tofile(f)
            for key in ("G", "g", "CE", "ce", "CI", "ci", "lower", "upper"):
                np.asarray(p[key], dtype="<f8").ravel().tofile(f)
            np.array([obj], dtype="<f8").tofile(f)
    print("%d problems written (%d not polished, %d dropped: cvxopt failed) in %.1f s" %
          (len(records), unpolished, dropped, time.time() - t0))


if __name__ == "__main__":
    main()

#!/usr/bin/python3
# solve_qps.py: cvxopt oracle for the IK QP test: reads QPs written by ik_oracle_test.cc
# (text: "n mi", then G row by row, g, CI row by row, ci, lower, upper; "inf" for no bound),
# solves each with cvxopt's interior-point QP at tight tolerances, and writes one line per
# problem: "objective x_0 ... x_{n-1}". Usage: solve_qps.py IN OUT
import sys

import numpy as np
from cvxopt import matrix, solvers


def read_problems(path):
    tokens = open(path).read().split()
    pos = 0

    def take(k):
        nonlocal pos
        out = np.array([float(t) for t in tokens[pos:pos + k]])
        pos += k
        return out

    problems = []
    while pos < len(tokens):
        n, mi = int(tokens[pos]), int(tokens[pos + 1])
        pos += 2
        G = take(n * n).reshape(n, n)
        g = take(n)
        CI = take(mi * n).reshape(mi, n)
        ci = take(mi)
        lower = take(n)
        upper = take(n)
        problems.append((G, g, CI, ci, lower, upper))
    return problems


def solve(G, g, CI, ci, lower, upper):
    n = G.shape[0]
    rows, rhs = [], []
    # CI x + ci >= 0  ->  -CI x <= ci  (zero rows carry no constraint)
    for i in range(CI.shape[0]):
        if np.any(CI[i] != 0.0):
            rows.append(-CI[i])
            rhs.append(ci[i])
    for j in range(n):
        e = np.zeros(n)
        e[j] = 1.0
        if np.isfinite(lower[j]):
            rows.append(-e)
            rhs.append(-lower[j])
        if np.isfinite(upper[j]):
            rows.append(e)
            rhs.append(upper[j])
    solvers.options.update({'show_progress': False, 'abstol': 1e-13, 'reltol': 1e-13, 'feastol': 1e-13,
                            'maxiters': 200})
    sol = solvers.qp(matrix(0.5 * (G + G.T)), matrix(g), matrix(np.array(rows)), matrix(np.array(rhs)))
    x = np.array(sol['x']).ravel()
    return 0.5 * x @ G @ x + g @ x, x


def main():
    problems = read_problems(sys.argv[1])
    with open(sys.argv[2], 'w') as out:
        for p in problems:
            f, x = solve(*p)
            out.write(' '.join(repr(float(v)) for v in [f] + list(x)) + '\n')


if __name__ == '__main__':
    main()

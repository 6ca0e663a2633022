#!/usr/bin/python3
"""Reference solutions of the continuous algebraic Riccati equation
    A^T X + X A - X B R^-1 B^T X + Q = 0
computed with SciPy's solve_continuous_are (a generalised Schur method, independent of the
matrix-sign-function solver in core/analyze/src/riccati.cpp), for tests/analyze/test_riccati.cpp.

Run with Debian's python3-scipy:  /usr/bin/python3 tools/riccati_reference.py > tests/data/analyze/riccati_scipy.json
The output is committed, so neither CI nor a user needs SciPy.
"""
import json

import numpy as np
import scipy
from scipy.linalg import solve_continuous_are


def case(name, a, b, q, r):
    a, b, q, r = (np.atleast_2d(np.array(m, dtype=float)) for m in (a, b, q, r))
    x = solve_continuous_are(a, b, q, r)
    return {"name": name, "A": a.tolist(), "B": b.tolist(), "Q": q.tolist(), "R": r.tolist(), "X": x.tolist()}


rng = np.random.RandomState(20261216)
cases = [
    # The ankle law's augmented plant [theta, theta', tau_f] of balance.json (I = 0.13333,
    # A L = 4.905, l = 0.10): theta'' = (AL theta + tau)/I, tau_f' = tau/l.
    case("inverted_pendulum_with_integrator",
         [[0, 1, 0], [4.905 / 0.133333, 0, 0], [0, 0, 0]], [[0], [1 / 0.133333], [1 / 0.1]],
         np.diag([100.0, 1.0, 1.0]), [[0.01]]),
    # Unstable 2x2 with two inputs.
    case("unstable_two_inputs", [[1.0, 2.0], [-0.5, 0.3]], [[1.0, 0.0], [0.2, 1.0]], np.eye(2), np.diag([1.0, 4.0])),
    # Random 4x4, single input, dense Q.
]
a = rng.randn(4, 4)
b = rng.randn(4, 1)
m = rng.randn(4, 4)
cases.append(case("random_4x4_single_input", a, b, m @ m.T + 0.1 * np.eye(4), [[0.5]]))
a = rng.randn(3, 3) + 2.0 * np.eye(3)  # all unstable
b = rng.randn(3, 2)
cases.append(case("random_3x3_unstable_two_inputs", a, b, np.diag([1.0, 10.0, 0.1]), np.diag([1.0, 0.1])))

print(json.dumps({"source": "scipy.linalg.solve_continuous_are, SciPy " + scipy.__version__ +
                  ", NumPy " + np.__version__ + " (tools/riccati_reference.py)", "cases": cases}, indent=1))

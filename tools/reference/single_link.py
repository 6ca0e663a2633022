#!/usr/bin/python3
"""Reference solution of the single-link ankle balance (paper Sec. II), massless welded foot.
Integrated with DOP853 at rtol 1e-11 (the fastest closed-loop pole, about -200 1/s, is not stiff here).

    I theta'' = A L sin(theta - theta_f) + tau                           (eq. (1)-(3))
    tau = -K_d theta' + K_p (theta_d - theta) + K_f tau_f,  tau_f' = tau / l   (eq. (4), (8), (12))

with tilted gravity g(-sin a, -cos a) (docs/conventions.md: F_x = -M g sin a, F_y = +M g (1 - cos a),
so A = M g and theta_f = a exactly), a uniform rod (I = 4/3 M L^2), theta_d = theta(0), tau_f(0) = 0.
The cell forces of the massless foot follow from (10)-(11): F_T,H = -/+ tau/(2 l) + f_y/2 with
f_y = M y_G'' + M g cos a the link's load on the foot along its normal (y_G = L cos theta).

Outputs (into the directory given, default tests/data/reference):
  single_link_summary.csv   per case (l, alpha, theta0): theta(end), t_s 2 %, t_s 1 mrad, min cell force
  single_link_samples.csv   theta and tau at the sample times
Run:  /usr/bin/python3 tools/reference/single_link.py [OUT_DIR]
"""
import math
import os
import sys

import numpy as np
from scipy.integrate import solve_ivp

G, M, L = 9.81, 2.5, 0.2
I = 4.0 / 3.0 * M * L * L
KD, KP, KF = 30.0, 500.0, 1.0
CASES = [(0.02, 0.0, 0.05), (0.02, 0.1, 0.0), (0.02, 0.2, 0.0), (0.10, 0.0, 0.05), (0.10, 0.1, 0.0),
         (0.10, 0.2, 0.0)]
SAMPLE_T = [0.1, 0.5, 1.0, 2.0, 5.0, 10.0, 20.0, 40.0]
T_END = 80.0


def simulate(ell, alpha, theta0):
    a, theta_f = M * G, alpha

    def torque(y):
        theta, omega, tau_f = y
        return -KD * omega + KP * (theta0 - theta) + KF * tau_f

    def rhs(t, y):
        tau = torque(y)
        return [y[1], (a * L * math.sin(y[0] - theta_f) + tau) / I, tau / ell]

    t_eval = np.round(np.arange(0.0, T_END + 5e-4, 0.001), 10)
    sol = solve_ivp(rhs, (0.0, T_END), [theta0, 0.0, 0.0], method="DOP853", rtol=1e-11, atol=1e-13, t_eval=t_eval)
    if not sol.success:
        raise RuntimeError(sol.message)
    theta, omega = sol.y[0], sol.y[1]
    tau = np.array([torque(sol.y[:, i]) for i in range(len(sol.t))])
    theta_ddot = (a * L * np.sin(theta - theta_f) + tau) / I
    # Load on the foot along its normal: the link's CoM acceleration and gravity's normal part.
    y_ddot = -L * (np.sin(theta) * theta_ddot + np.cos(theta) * omega ** 2)
    f_y = M * (y_ddot + G * math.cos(alpha))
    f_toe = -tau / (2 * ell) + f_y / 2
    f_heel = tau / (2 * ell) + f_y / 2
    return sol.t, theta, tau, theta_f, np.minimum(f_toe, f_heel)


def last_outside(t, x, band):
    out = np.nonzero(np.abs(x) > band)[0]
    return float(t[out[-1] + 1]) if len(out) and out[-1] + 1 < len(t) else 0.0


def main():
    out_dir = sys.argv[1] if len(sys.argv) > 1 else os.path.join(os.path.dirname(__file__), "../../tests/data/reference")
    os.makedirs(out_dir, exist_ok=True)
    summary = ["half_length_m,alpha_rad,theta0_rad,theta_end_rad,settle_2pct_s,settle_1mrad_s,min_cell_force_n"]
    samples = ["half_length_m,alpha_rad,theta0_rad,t_s,theta_rad,tau_nm"]
    for ell, alpha, theta0 in CASES:
        t, theta, tau, theta_f, f_min = simulate(ell, alpha, theta0)
        err = theta - theta_f
        t2 = last_outside(t, err, 0.02 * abs(theta0 - theta_f))
        t1 = last_outside(t, err, 1e-3)
        summary.append(f"{ell:g},{alpha:g},{theta0:g},{theta[-1]:.6f},{t2:.3f},{t1:.3f},{f_min.min():.3f}")
        print(summary[-1], flush=True)
        for ts in SAMPLE_T:
            i = int(round(ts / 0.001))
            samples.append(f"{ell:g},{alpha:g},{theta0:g},{ts:g},{theta[i]:.6f},{tau[i]:.6f}")
    with open(os.path.join(out_dir, "single_link_summary.csv"), "w") as f:
        f.write("\n".join(summary) + "\n")
    with open(os.path.join(out_dir, "single_link_samples.csv"), "w") as f:
        f.write("\n".join(samples) + "\n")


if __name__ == "__main__":
    main()

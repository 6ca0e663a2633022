#!/usr/bin/python3
"""Reference solution of the double-support weight shift (paper Sec. III), welded massless feet.

The 5-link lateral chain (docs/conventions.md) with both feet welded is a four-bar linkage with
one degree of freedom, the sway angle phi = (theta_RA - theta_LA)/2 (eq. (25)). This script
integrates it in that one coordinate:

    m(phi) phi'' + 1/2 m'(phi) phi'^2 + V'(phi) = tau_phi                 (Lagrange, 1 DoF)
    tau_phi = -K_d phi' + K_p (phi_d - phi) + K_f tau_f,  tau_f' = P_d(t) - P    (eq. (26))

with m(phi) the mass seen by phi, V the potential of tilted gravity g(-sin a, -cos a) on every
link, and the CoP P from the whole-body momentum balance about the ankle midpoint:

    P F_all = sum_j [r_j x m_j (a_j - g)]_z + sum_j I_j alpha_j,   F_all = sum_j m_j (a_j - g)_y.

The joint torques and cell forces follow the "HIPW" distribution (ankle torques zero, hip torques
weighted by the expected foot loads): each foot's load then sits at its ankle, split equally
between its two cells, and f_L - f_R = P F_all / x_f.

Kinematics are evaluated in closed form (closure solved by Newton), derivatives along the
one-dimensional configuration manifold by central differences.

Outputs (into the directory given, default tests/data/reference):
  weight_shift_samples.csv        per case D1..D4: phi and P at the sample times
  weight_shift_summary.csv        per case: phi(inf), P(inf), settle/threshold times, P_max
  ds_timeseries_<case>.csv        every 10 ms for 40 s, the columns t, phi, P, tauf, thRA, thRH,
                                  thLH, thLA, tauRA, tauRH, tauLH, tauLA, FRO, FRI, FLI, FLO (SI)
Run:  /usr/bin/python3 tools/reference/weight_shift.py [OUT_DIR]   (python3-scipy, python3-numpy)
"""
import math
import multiprocessing
import os
import sys

import numpy as np
from scipy.integrate import solve_ivp

G = 9.81
M_BODY, M_LEG = 2.5, 1.25
L_LEG, L_COM, L_B, L_F = 0.20, 0.10, 0.07, 0.02
I_BODY = M_BODY * (2 * L_B) ** 2 / 12
I_LEG = M_LEG * L_LEG ** 2 / 12
KD, KP, KF = 5.0, 10.0, 100.0
P_FINAL, RAMP_S = 0.05, 5.0
CASES = {"D1": (0.07, 0.0), "D2": (0.07, 0.2), "D3": (0.10, 0.0), "D4": (0.10, 0.2)}
SAMPLE_T = [1.0, 2.5, 4.0, 5.0, 6.0, 7.5, 10.0, 15.0, 20.0]
FD = 1e-5


class Chain:
    """Closed four-bar of the double support: ankles at (-x_f, 0) and (+x_f, 0)."""

    def __init__(self, x_f):
        self.x_f = x_f
        self.sigma = 0.0  # (theta_RA + theta_LA)/2 of the last solution: the Newton start

    def angles(self, phi):
        """theta_RA, theta_LA with the hips 2 l_B apart; the upright branch (near the last one)."""
        s = self.sigma
        for _ in range(50):
            ra, la = s + phi, s - phi
            dx = (self.x_f - L_LEG * math.sin(la)) - (-self.x_f + L_LEG * math.sin(ra))
            dy = L_LEG * math.cos(la) - L_LEG * math.cos(ra)
            f = dx * dx + dy * dy - (2 * L_B) ** 2
            ddx = -L_LEG * math.cos(la) - L_LEG * math.cos(ra)
            ddy = -L_LEG * math.sin(la) + L_LEG * math.sin(ra)
            df = 2 * dx * ddx + 2 * dy * ddy
            step = f / df
            s -= step
            if abs(step) < 1e-15:
                break
        self.sigma = s
        return s + phi, s - phi

    def bodies(self, phi):
        """[(x, y, angle)] of the right leg, the body, the left leg (CoM positions, CCW angles)."""
        ra, la = self.angles(phi)
        rh = np.array([-self.x_f + L_LEG * math.sin(ra), L_LEG * math.cos(ra)])
        lh = np.array([self.x_f - L_LEG * math.sin(la), L_LEG * math.cos(la)])
        ar = np.array([-self.x_f, 0.0])
        al = np.array([self.x_f, 0.0])
        leg_r = ar + (L_COM / L_LEG) * (rh - ar)
        leg_l = al + (L_COM / L_LEG) * (lh - al)
        body = 0.5 * (rh + lh)
        a_b = math.atan2(lh[1] - rh[1], lh[0] - rh[0])
        return np.array([[leg_r[0], leg_r[1], -ra], [body[0], body[1], a_b], [leg_l[0], leg_l[1], la]])

    def joint_angles(self, phi):
        ra, la = self.angles(phi)
        a_b = self.bodies(phi)[1, 2]
        return ra, math.pi / 2 + a_b + ra, math.pi / 2 - a_b + la, la  # RA, RH, LH, LA (docs)

    def derivatives(self, phi):
        """q(phi), dq/dphi, d2q/dphi2 of the bodies' (x, y, angle)."""
        q0 = self.bodies(phi)
        qp = self.bodies(phi + FD)
        qm = self.bodies(phi - FD)
        self.bodies(phi)
        return q0, (qp - qm) / (2 * FD), (qp - 2 * q0 + qm) / FD ** 2


MASS = np.array([M_LEG, M_BODY, M_LEG])
INERTIA = np.array([I_LEG, I_BODY, I_LEG])


def gravity(alpha):
    return np.array([-G * math.sin(alpha), -G * math.cos(alpha)])


def generalised_mass(d1):
    return float(np.sum(MASS * (d1[:, 0] ** 2 + d1[:, 1] ** 2) + INERTIA * d1[:, 2] ** 2))


def mass_slope(d1, d2):
    """dm/dphi = 2 sum (m r' . r'' + I a' a'')."""
    return float(2 * np.sum(MASS * (d1[:, 0] * d2[:, 0] + d1[:, 1] * d2[:, 1]) + INERTIA * d1[:, 2] * d2[:, 2]))


def potential_slope(d1, g):
    """V'(phi) with V = -sum m g . r."""
    return float(-np.sum(MASS * (d1[:, 0] * g[0] + d1[:, 1] * g[1])))


def cop(q, d1, d2, phi_dot, phi_ddot, g):
    """Whole-body CoP from the momentum balance about the ankle midpoint; also F_all."""
    acc = d1 * phi_ddot + d2 * phi_dot ** 2  # (a_x, a_y, alpha) of each body
    fx = MASS * (acc[:, 0] - g[0])
    fy = MASS * (acc[:, 1] - g[1])
    moment = np.sum(q[:, 0] * fy - q[:, 1] * fx + INERTIA * acc[:, 2])
    f_all = float(np.sum(fy))
    return float(moment) / f_all, f_all


def p_ref(t):
    return P_FINAL * min(t / RAMP_S, 1.0)


class Case:
    def __init__(self, x_f, alpha):
        self.chain = Chain(x_f)
        self.x_f = x_f
        self.g = gravity(alpha)
        self.phi0 = alpha  # balanced at P = 0: phi = alpha for any geometry (docs/conventions.md)
        _, d1, _ = self.chain.derivatives(self.phi0)
        # At rest tau_phi must hold gravity: K_f tau_f0 = V'(phi0); phi_d = phi0.
        self.tau_f0 = potential_slope(d1, self.g) / KF

    def accel(self, t, y):
        phi, phi_dot, tau_f = y
        q, d1, d2 = self.chain.derivatives(phi)
        tau_phi = -KD * phi_dot + KP * (self.phi0 - phi) + KF * tau_f
        m = generalised_mass(d1)
        phi_ddot = (tau_phi - 0.5 * mass_slope(d1, d2) * phi_dot ** 2 - potential_slope(d1, self.g)) / m
        p, f_all = cop(q, d1, d2, phi_dot, phi_ddot, self.g)
        return phi_ddot, p, f_all, tau_phi

    def rhs(self, t, y):
        phi_ddot, p, _, _ = self.accel(t, y)
        return [y[1], phi_ddot, p_ref(t) - p]

    def solve(self, t_end, dt):
        t_eval = np.round(np.arange(0.0, t_end + dt / 2, dt), 10)
        sol = solve_ivp(self.rhs, (0.0, t_end), [self.phi0, 0.0, self.tau_f0], method="DOP853", rtol=1e-10,
                        atol=1e-12, t_eval=t_eval, max_step=0.01)
        if not sol.success:
            raise RuntimeError(sol.message)
        return sol.t, sol.y

    def row(self, t, y):
        """One time-series row (SI units) with the HIPW joint torques and the cell forces."""
        phi, phi_dot, tau_f = y
        _, p, f_all, tau_phi = self.accel(t, y)
        ra, rh, lh, la = self.chain.joint_angles(phi)
        j1, j2, j3 = 2 * L_B * math.sin(lh), L_LEG * math.sin(lh + rh), 2 * L_B * math.sin(rh)
        j_rh, j_lh = 2 / (j1 + j3) * (j1 - j2), 2 / (j1 + j3) * (j2 - j3)  # eq. (33)-(36)
        pd = p_ref(t)
        w_r = min(max((self.x_f - pd) / (2 * self.x_f), 0.02), 1.0)
        w_l = min(max((self.x_f + pd) / (2 * self.x_f), 0.02), 1.0)
        d = w_r * j_rh ** 2 + w_l * j_lh ** 2
        tau_rh, tau_lh = w_r * j_rh * tau_phi / d, w_l * j_lh * tau_phi / d
        f_l = 0.5 * (f_all + p * f_all / self.x_f)
        f_r = f_all - f_l
        return [t, phi, p, tau_f, ra, rh, lh, la, 0.0, tau_rh, tau_lh, 0.0, f_r / 2, f_r / 2, f_l / 2, f_l / 2]


def last_outside(t, x, centre, band):
    out = np.nonzero(np.abs(x - centre) >= band)[0]
    return float(t[out[-1] + 1]) if len(out) and out[-1] + 1 < len(t) else 0.0


def run_case(name):
    """Integrate one case; returns (time-series rows, sample lines, summary line)."""
    x_f, alpha = CASES[name]
    case = Case(x_f, alpha)
    t, y = case.solve(40.0, 0.001)
    rows = [case.row(t[i], y[:, i]) for i in range(0, len(t), 10)]
    p = np.array([case.accel(t[i], y[:, i])[1] for i in range(len(t))])
    samples = []
    for ts in SAMPLE_T:
        i = int(round(ts / 0.001))
        samples.append(f"{name},{ts:g},{y[0, i]:.6f},{p[i] * 1e3:.4f}")
    i38 = int(np.argmax(p >= 0.038))
    imax = int(np.argmax(p))
    summary = (f"{name},{x_f:g},{alpha:g},{y[0, -1]:.6f},{p[-1] * 1e3:.4f},{case.tau_f0:.6e},{t[i38]:.3f},"
               f"{p[imax] * 1e3:.3f},{t[imax]:.3f},{last_outside(t, p, P_FINAL, 0.001):.3f}")
    print(summary, flush=True)
    return rows, samples, summary


def main():
    out_dir = sys.argv[1] if len(sys.argv) > 1 else os.path.join(os.path.dirname(__file__), "../../tests/data/reference")
    os.makedirs(out_dir, exist_ok=True)
    header = "t,phi,P,tauf,thRA,thRH,thLH,thLA,tauRA,tauRH,tauLH,tauLA,FRO,FRI,FLI,FLO"
    samples = ["case,t_s,phi_rad,p_mm"]
    summary = ["case,x_f_m,alpha_rad,phi_end_rad,p_end_mm,tau_f0,t_p38_s,p_max_mm,t_p_max_s,t_settle_1mm_s"]
    with multiprocessing.Pool(len(CASES)) as pool:  # one process per case
        results = pool.map(run_case, list(CASES))
    for name, (rows, case_samples, case_summary) in zip(CASES, results):
        with open(os.path.join(out_dir, f"ds_timeseries_{name}.csv"), "w") as f:
            f.write(header + "\n")
            for r in rows:
                f.write(",".join(f"{v:.10g}" for v in r) + "\n")
        samples += case_samples
        summary.append(case_summary)
    with open(os.path.join(out_dir, "weight_shift_samples.csv"), "w") as f:
        f.write("\n".join(samples) + "\n")
    with open(os.path.join(out_dir, "weight_shift_summary.csv"), "w") as f:
        f.write("\n".join(summary) + "\n")


if __name__ == "__main__":
    main()

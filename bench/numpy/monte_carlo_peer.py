#!/usr/bin/env python3
"""The Monte Carlo a NumPy user would write instead of robot::monte_carlo, vectorized across robots.

The same problem as BM_MonteCarloIdeal in bench/robot_batch_bench.cpp (ideal profile): N robots
(default 10^4) of the kit (thesis Table 2.1) with m_r, m_w, l_AB, l_AC, I_r_B, I_w_C, K_e = K_t
and R_m each drawn uniformly within +-20 %, g and V_max nominal; initial lean uniform in +-2 deg
from rest; the LQR of the nominal robot (Q = diag(100, 1, 1e-4), R = 1, continuous gain) run as
u = sat(-K x, +-12 V) at 100 Hz on the exact state, held between samples; the nonlinear plant
(eqs. (2.6)-(2.12), sin theta) by RK4 with Ts/20 steps for 10 s. A robot falls at |theta| >= 12 deg
and is frozen there; it balanced when it never fell and ends with |theta| < 0.1 deg and
|theta_dot| < 1 deg/s. Prints the balanced fraction. The random numbers are NumPy's, so the
fraction agrees with the C++ one statistically, not robot for robot.

Usage: python3 bench/numpy/monte_carlo_peer.py [robots] [horizon_s]
"""
import sys

import numpy as np

DEG = np.pi / 180.0
# Thesis Table 2.1 (plant::kit_rev2).
M_R, M_W, L_AB, L_AC, I_RB, I_WC, K_M, R_M, G, V_MAX = (
    0.2948, 0.0695, 0.065, 0.13, 4.46e-4, 8.68e-5, 0.019, 6.48, 9.81, 12.0)


def coefficients(m_r, m_w, l_ab, l_ac, i_rb, i_wc, k, r_m):
    """km = K_t / R_m, ke = K_e, g B_1 / J, 1 / J, 1 / I_w with J = A_1 - I_w (robot::RobotPlant)."""
    a1 = m_r * l_ab**2 + m_w * l_ac**2 + i_rb + i_wc
    b1 = m_r * l_ab + m_w * l_ac
    j = a1 - i_wc
    return k / r_m, k, G * b1 / j, 1.0 / j, 1.0 / i_wc


def lqr_gain():
    """The continuous LQR of the nominal linearized model, from the stable invariant subspace of
    the Hamiltonian matrix (Laub's method)."""
    km, ke, gbj, inv_j, inv_iw = coefficients(M_R, M_W, L_AB, L_AC, I_RB, I_WC, K_M, R_M)
    # x = [theta, theta_dot, omega]: theta_dd = gbj theta - km inv_j (V - ke omega),
    # omega_dot = km inv_iw (V - ke omega) - theta_dd.
    a = np.array([[0.0, 1.0, 0.0],
                  [gbj, 0.0, km * ke * inv_j],
                  [-gbj, 0.0, -km * ke * (inv_iw + inv_j)]])
    b = np.array([[0.0], [-km * inv_j], [km * (inv_iw + inv_j)]])
    q = np.diag([100.0, 1.0, 1e-4])
    r = np.array([[1.0]])
    h = np.block([[a, -b @ np.linalg.solve(r, b.T)], [-q, -a.T]])
    w, v = np.linalg.eig(h)
    stable = v[:, w.real < 0]
    p = np.real(stable[3:, :] @ np.linalg.inv(stable[:3, :]))
    return np.linalg.solve(r, b.T @ p).ravel()


def main():
    n = int(sys.argv[1]) if len(sys.argv) > 1 else 10000
    horizon = float(sys.argv[2]) if len(sys.argv) > 2 else 10.0
    ts, substeps, spread = 0.01, 20, 0.2
    rng = np.random.default_rng(1)

    def draw(v):
        return v * (1.0 + spread * rng.uniform(-1.0, 1.0, n))

    km, ke, gbj, inv_j, inv_iw = coefficients(draw(M_R), draw(M_W), draw(L_AB), draw(L_AC), draw(I_RB),
                                              draw(I_WC), draw(K_M), draw(R_M))
    kgain = lqr_gain()
    th = rng.uniform(-2.0 * DEG, 2.0 * DEG, n)
    thd = np.zeros(n)
    om = np.zeros(n)
    alive = np.ones(n)
    fall = 12.0 * DEG
    h = ts / substeps

    def deriv(th, thd, om, v):
        t = km * (v - ke * om)
        thdd = gbj * np.sin(th) - t * inv_j
        return thd, thdd, t * inv_iw - thdd

    for _ in range(int(round(horizon / ts))):
        u = np.clip(-(kgain[0] * th + kgain[1] * thd + kgain[2] * om), -V_MAX, V_MAX) * alive
        for _ in range(substeps):
            a1, b1, c1 = deriv(th, thd, om, u)
            a2, b2, c2 = deriv(th + 0.5 * h * a1, thd + 0.5 * h * b1, om + 0.5 * h * c1, u)
            a3, b3, c3 = deriv(th + 0.5 * h * a2, thd + 0.5 * h * b2, om + 0.5 * h * c2, u)
            a4, b4, c4 = deriv(th + h * a3, thd + h * b3, om + h * c3, u)
            w = alive * (h / 6.0)
            th = th + w * (a1 + 2.0 * (a2 + a3) + a4)
            thd = thd + w * (b1 + 2.0 * (b2 + b3) + b4)
            om = om + w * (c1 + 2.0 * (c2 + c3) + c4)
            alive = np.where(np.abs(th) >= fall, 0.0, alive)
        if not alive.any():
            break
    balanced = (alive > 0) & (np.abs(th) < 0.1 * DEG) & (np.abs(thd) < 1.0 * DEG)
    print(f"robots {n} balanced {int(balanced.sum())} fraction {balanced.mean():.4f} K {kgain}")


if __name__ == "__main__":
    main()

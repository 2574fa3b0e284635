#!/usr/bin/env python3
"""High-precision reference for the sampled-data PID loops at tiny sampling periods.

At Ts = 1e-6 s the thesis's PID (Kp = -280, Ki = -60, Kd = -23, thesis section 3.1.3) gives a
sampled loop whose slowest poles satisfy 1 - |z| ~ 3e-9, close to the stability tolerance 1e-9, and
whose controller coefficients are dominated by Kd / Ts = 2.3e7: a double-precision answer there
depends on the realization. This script evaluates the same loops with 60 significant digits
(mpmath), from the controller's transfer function in companion form (the C++ code and Octave use a
parallel realization), and writes data/sampled_mpmath_thesis-printed.json.

Loop (negative feedback, feedback(Gd, C)): x[k+1] = Ad x + Bd u, y = C x,
u[k] = -v[k] (no delay) or u[k] = -v[k-1] (one sample of delay), v = C(z) y, with
C(z) = Kp + Ki F(z) + Kd (z - 1) / (Ts z), F(z) = Ts z / (z - 1) (backward Euler) or
(Ts / 2) (z + 1) / (z - 1) (Tustin). Ad, Bd from the exponential of [[A, B], [0, 0]] Ts.

Run: python3 tests/oracle/sampled_mpmath.py   (needs mpmath; deterministic output)
"""
import json
import os

import mpmath as mp

mp.mp.dps = 60

A = mp.matrix([[0, 1, 0], [mp.mpf("96.524"), 0, mp.mpf("0.0194")], [mp.mpf("-96.524"), 0, mp.mpf("-0.667")]])
B = mp.matrix([[0], [mp.mpf("-1.0235")], [mp.mpf("34.7743")]])
C = [1, 0, 0]


def zoh(T):
    M = mp.zeros(4, 4)
    for i in range(3):
        for j in range(3):
            M[i, j] = A[i, j] * T
        M[i, 3] = B[i, 0] * T
    E = mp.expm(M)
    return E[0:3, 0:3], [E[i, 3] for i in range(3)]


def pid_tf(Kp, Ki, Kd, T, integral):
    """num, den (z^2 + a1 z + a2 form, highest power first) over the common denominator z (z - 1)."""
    if integral == "tustin":
        num = [Kp + Ki * T / 2 + Kd / T, -Kp + Ki * T / 2 - 2 * Kd / T, Kd / T]
    else:
        num = [Kp + Ki * T + Kd / T, -Kp - 2 * Kd / T, Kd / T]
    return num, [1, -1, 0]


def loop_matrix(T, num, den, delay):
    Ad, Bd = zoh(T)
    k = len(den) - 1
    d0 = num[0]
    r = [num[i + 1] - d0 * den[i + 1] for i in range(k)]
    Ac = mp.zeros(k, k)
    for j in range(k):
        Ac[0, j] = -den[j + 1]
    for i in range(1, k):
        Ac[i, i - 1] = 1
    Bc = [1] + [0] * (k - 1)
    n = 3 + k + (1 if delay else 0)
    M = mp.zeros(n, n)
    for i in range(3):
        for j in range(3):
            M[i, j] = Ad[i, j]
    if delay:
        for i in range(3):
            M[i, n - 1] = -Bd[i]
        for j in range(3):
            M[n - 1, j] = d0 * C[j]
        for j in range(k):
            M[n - 1, 3 + j] = r[j]
    else:
        for i in range(3):
            for j in range(3):
                M[i, j] -= Bd[i] * d0 * C[j]
            for j in range(k):
                M[i, 3 + j] -= Bd[i] * r[j]
    for i in range(k):
        for j in range(3):
            M[3 + i, j] = Bc[i] * C[j]
        for j in range(k):
            M[3 + i, 3 + j] += Ac[i, j]
    return M


def main():
    here = os.path.dirname(os.path.abspath(__file__))
    cases = []
    for integral in ["backward_euler", "tustin"]:
        for T in ["1e-6", "1e-5"]:
            for delay in [False, True]:
                Tm = mp.mpf(T)
                num, den = pid_tf(mp.mpf(-280), mp.mpf(-60), mp.mpf(-23), Tm, integral)
                ev = mp.eig(loop_matrix(Tm, num, den, delay), left=False, right=False)
                rho = max(abs(e) for e in ev)
                cases.append({
                    "id": "pid.pid.trial." + integral,
                    "Ts": float(Tm),
                    "delay": "one_sample" if delay else "none",
                    "spectral_radius_minus_one": float(rho - 1),
                })
    out = {
        "schema": "motobalance.oracle.sampled_mpmath/1",
        "provenance": {
            "script": "tests/oracle/sampled_mpmath.py",
            "mpmath": mp.__version__,
            "digits": mp.mp.dps,
            "plant": "thesis appendix .2 matrices (robots/thesis-printed.toml)",
            "regenerate": "python3 tests/oracle/sampled_mpmath.py",
        },
        "cases": cases,
    }
    with open(os.path.join(here, "data", "sampled_mpmath_thesis-printed.json"), "w") as f:
        json.dump(out, f, indent=1)
        f.write("\n")


if __name__ == "__main__":
    main()

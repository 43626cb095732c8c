#!/usr/bin/env python3
"""Scenario B tuned by SciPy's Nelder-Mead over a NumPy loop: the same
arithmetic as sloop's kernel (ZOH plant, filtered-derivative PID with
clamping anti-windup, 0..180 V drive, 100 Hz 1.5 um PWM, 20 ms at 100 kHz),
the same scaled search space (z = gain / upper bound), the same start,
the same normalisation (J / J_start) and the same tolerances as sloop's
nelder_mead run with fminsearch's rules. Prints one line of key=value pairs."""
import sys
import time

import numpy as np
from scipy.linalg import expm
from scipy.optimize import minimize

A = np.array([[0.0, 1.0], [-1.9512e7, -57018.0]])
B = np.array([[0.00591], [-333.55]])
C = np.array([1.0, 0.0])
T, VMIN, VMAX = 6.173e6, 0.0, 180.0
DT, STEPS = 1e-5, 2000
AMP, FREQ, DUTY = 1.5e-6, 100.0, 0.5
TF = 5e-5
UPPER = np.array([20.0, 2e4, 1e-3])
START = np.array([2.0, 8.0, 5.0])

M = np.zeros((3, 3))
M[:2, :2] = A * DT
M[:2, 2:] = B * DT
E = expm(M)
AD, BD = E[:2, :2], E[:2, 2]
ULO, UHI = VMIN / T, VMAX / T


def ise(kp, ki, kd):
    x = np.zeros(2)
    v = 0.0
    integral = filtered = previous = 0.0
    total = 0.0
    for k in range(STEPS):
        t = k * DT
        periods = t * FREQ
        r = AMP if periods - np.floor(periods) < DUTY else 0.0
        y = C @ x
        e = r - y
        if not np.isfinite(e):
            return np.inf
        d = (TF * filtered + kd * (e - previous)) / (TF + DT)
        u = kp * e + integral + d
        push = ki * e
        if not ((u > UHI and push > 0.0) or (u < ULO and push < 0.0)):
            integral += ki * DT * e
        filtered, previous = d, e
        v = min(max(T * u, VMIN), VMAX)
        total += e * e
        x = AD @ x + BD * v
    total *= DT
    return total if np.isfinite(total) else np.inf


def main():
    tol_x = float(sys.argv[1]) if len(sys.argv) > 1 else 1e-6
    tol_f = float(sys.argv[2]) if len(sys.argv) > 2 else 1e-8
    z0 = np.clip(START, 0.0, UPPER) / UPPER
    evaluations = 0
    t0, c0 = time.perf_counter(), time.process_time()
    j0 = ise(*(z0 * UPPER))

    def objective(z):
        nonlocal evaluations
        evaluations += 1
        g = np.clip(z, 0.0, 1.0) * UPPER
        return ise(*g) / j0

    res = minimize(objective, z0, method="Nelder-Mead",
                   options={"xatol": tol_x, "fatol": tol_f, "maxfev": 20000, "maxiter": 100000})
    wall, cpu = time.perf_counter() - t0, time.process_time() - c0
    g = np.clip(res.x, 0.0, 1.0) * UPPER
    print(f"peer=scipy seconds={wall:.6f} cpu_seconds={cpu:.6f} evaluations={evaluations + 1} "
          f"kp={g[0]:.6g} ki={g[1]:.6g} kd={g[2]:.6g} ise={res.fun * j0:.6g} start_ise={j0:.6g}")


if __name__ == "__main__":
    main()

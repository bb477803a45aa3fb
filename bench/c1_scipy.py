"""The isolated STSP network at C1 in NumPy, shared by the SciPy baselines of
bench/integrate_scipy.py and bench/orbit_scipy.py (constants of MODEL.md,
C1 from data/presets.csv, the toolkit's default start)."""
import numpy as np

N, GAMMA, A, W0, Z0, UMAX, TU, TPHI = 3, 20.0, 0.4, 190.0, 600.0, 1.0, 0.3, 0.6


def rhs(t, s):
    x, u, phi = s[:N], s[N:2 * N], s[2 * N:]
    y = 1.0 / (1.0 + np.exp(-A * x))
    e = u * phi * y
    dx = -GAMMA * x + W0 * y - Z0 * (e.sum() - e)
    du = (1.0 + (UMAX - 1.0) * y - u) / TU
    dphi = (1.0 - u * y / UMAX - phi) / TPHI
    return np.concatenate([dx, du, dphi])


def jac(s):
    x, u, phi = s[:N], s[N:2 * N], s[2 * N:]
    y = 1.0 / (1.0 + np.exp(-A * x))
    dy = A * y * (1 - y)
    J = np.zeros((3 * N, 3 * N))
    for j in range(N):
        for i in range(N):
            if i != j:
                J[i, j] = -Z0 * u[j] * phi[j] * dy[j]
                J[i, N + j] = -Z0 * phi[j] * y[j]
                J[i, 2 * N + j] = -Z0 * u[j] * y[j]
        J[j, j] = -GAMMA + W0 * dy[j]
        J[N + j, j] = (UMAX - 1) * dy[j] / TU
        J[N + j, N + j] = -1 / TU
        J[2 * N + j, j] = -u[j] * dy[j] / (UMAX * TPHI)
        J[2 * N + j, N + j] = -y[j] / (UMAX * TPHI)
        J[2 * N + j, 2 * N + j] = -1 / TPHI
    return J


def default_start():
    """include/stsp/stsp_network.hpp: neurons at rest, unequal vesicle levels."""
    return np.concatenate([np.zeros(N), np.ones(N), 0.2 + 0.7 * np.arange(N) / (N - 1)])

"""The isolated STSP network in NumPy, shared by every SciPy baseline in
bench/ (constants of MODEL.md, C1 from data/presets.csv, the toolkit's
default start). w0 and z0 default to C1; the phase-diagram baseline passes
its own."""
import numpy as np

N, GAMMA, A, W0, Z0, UMAX, TU, TPHI = 3, 20.0, 0.4, 190.0, 600.0, 1.0, 0.3, 0.6


def rate(x):
    return 1.0 / (1.0 + np.exp(-A * x))


def rhs_parts(x, u, phi, y, w0=W0, z0=Z0):
    """f from the split state and the firing rates y."""
    e = u * phi * y
    dx = -GAMMA * x + w0 * y - z0 * (e.sum() - e)
    du = (1.0 + (UMAX - 1.0) * y - u) / TU
    dphi = (1.0 - u * y / UMAX - phi) / TPHI
    return np.concatenate([dx, du, dphi])


def jac_parts(x, u, phi, y, w0=W0, z0=Z0):
    """df/ds from the split state and the firing rates y. Plain loops: for
    N = 3 they beat NumPy's fancy indexing by 2x (12.7 against 26-29 us)."""
    dy = A * y * (1 - y)
    J = np.zeros((3 * N, 3 * N))
    for j in range(N):
        for i in range(N):
            if i != j:
                J[i, j] = -z0 * u[j] * phi[j] * dy[j]
                J[i, N + j] = -z0 * phi[j] * y[j]
                J[i, 2 * N + j] = -z0 * u[j] * y[j]
        J[j, j] = -GAMMA + w0 * dy[j]
        J[N + j, j] = (UMAX - 1) * dy[j] / TU
        J[N + j, N + j] = -1 / TU
        J[2 * N + j, j] = -u[j] * dy[j] / (UMAX * TPHI)
        J[2 * N + j, N + j] = -y[j] / (UMAX * TPHI)
        J[2 * N + j, 2 * N + j] = -1 / TPHI
    return J


def split(s):
    return s[:N], s[N:2 * N], s[2 * N:]


def rhs(t, s, w0=W0, z0=Z0):
    x, u, phi = split(s)
    return rhs_parts(x, u, phi, rate(x), w0, z0)


def jac(s, w0=W0, z0=Z0):
    x, u, phi = split(s)
    return jac_parts(x, u, phi, rate(x), w0, z0)


def rhs_jac(s, w0=W0, z0=Z0):
    """f and df/ds with the firing rates computed once."""
    x, u, phi = split(s)
    y = rate(x)
    return rhs_parts(x, u, phi, y, w0, z0), jac_parts(x, u, phi, y, w0, z0)


def default_start():
    """include/stsp/stsp_network.hpp: neurons at rest, unequal vesicle levels."""
    return np.concatenate([np.zeros(N), np.ones(N), 0.2 + 0.7 * np.arange(N) / (N - 1)])

"""The isolated STSP network in NumPy, shared by every SciPy baseline in
bench/ (constants of MODEL.md, C1 from data/presets.csv, the toolkit's
default start). w0 and z0 default to C1; the phase-diagram baseline passes
its own."""
import numpy as np

N, GAMMA, A, W0, Z0, UMAX, TU, TPHI = 3, 20.0, 0.4, 190.0, 600.0, 1.0, 0.3, 0.6
OFF = 1.0 - np.eye(N)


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
    """df/ds from the split state and the firing rates y."""
    n = 3 * N
    dy = A * y * (1 - y)
    J = np.zeros((n, n))
    J[:N, :N] = -z0 * OFF * (u * phi * dy)[None, :]
    J[:N, :N] += np.diag(-GAMMA + w0 * dy)
    J[:N, N:2 * N] = -z0 * OFF * (phi * y)[None, :]
    J[:N, 2 * N:] = -z0 * OFF * (u * y)[None, :]
    r = np.arange(N)
    J[N + r, r] = (UMAX - 1) * dy / TU
    J[N + r, N + r] = -1 / TU
    J[2 * N + r, r] = -u * dy / (UMAX * TPHI)
    J[2 * N + r, N + r] = -y / (UMAX * TPHI)
    J[2 * N + r, 2 * N + r] = -1 / TPHI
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

"""Cross-checks against OpenSees (openseespy): the same step, computed by another code.

A damped single-degree-of-freedom oscillator under a harmonic load, from rest
(``f(0) = 0``, so every integrator starts from the same equilibrium
acceleration). Agreement to 1e-9 relative (of the peak response): the two
codes do the same arithmetic in a different order, so the difference is
round-off accumulated over the run, about 1e-13 here; 1e-9 leaves room for
that and for nothing else (a wrong coefficient gives 1e-4 or more).
"""

from __future__ import annotations

import numpy as np
import pytest

from opensees_models import import_opensees, sdof

ops, WHY = import_opensees()
pytestmark = pytest.mark.skipif(ops is None, reason=WHY)

RTOL = 1e-9

#: (kernel module, its parameters, OpenSees' integrator command for the same method)
CASES = [
    ("trapezoidal", {}, ("Newmark", 0.5, 0.25)),
    ("linear_acceleration", {}, ("Newmark", 0.5, 1.0 / 6.0)),
    ("newmark", {"beta": 0.3025, "gamma": 0.6}, ("Newmark", 0.6, 0.3025)),
]


@pytest.mark.parametrize("method, params, integrator", CASES, ids=[c[0] for c in CASES])
@pytest.mark.parametrize("xi", [0.0, 0.05])
def test_sdof_harmonic_load_matches_opensees(method, params, integrator, xi):
    import postint_kernels

    kernel = getattr(postint_kernels, method)
    omega, dt, n, nu = 3.0, 0.05, 400, 2.7
    force = lambda t: np.sin(nu * t)  # noqa: E731
    _, U, V = sdof(ops, integrator, omega, xi, dt, n, force)
    _, u, v = kernel.integrate(omega, dt, n, force, xi=xi, **params)
    assert np.max(np.abs(u - U)) <= RTOL * np.max(np.abs(U))
    assert np.max(np.abs(v - V)) <= RTOL * np.max(np.abs(V))


def test_the_cross_check_discriminates():
    """The same comparison fails between two different methods (a negative control)."""
    import postint_kernels

    omega, dt, n, nu = 3.0, 0.05, 400, 2.7
    force = lambda t: np.sin(nu * t)  # noqa: E731
    _, U, _ = sdof(ops, ("Newmark", 0.5, 1.0 / 6.0), omega, 0.05, dt, n, force)
    _, u, _ = postint_kernels.trapezoidal.integrate(omega, dt, n, force, xi=0.05)
    assert np.max(np.abs(u - U)) > 1e3 * RTOL * np.max(np.abs(U))

"""Models built in OpenSees (openseespy), the independent implementation practitioners trust.

OpenSees integrates ``M u'' + C u' + K u = p(t)``; here one mass on a zeroLength
spring (``Elastic``) and dashpot (``Viscous``), loaded by a ``Path`` time
series of the force samples at ``t_k = k dt``, linearly interpolated by
OpenSees between them. Force per unit mass ``f = p/m`` as in eq. (4).

Conventions of OpenSees' integrators (its manual):
``Newmark gamma beta``; ``HHT alpha`` with ``alpha_OpenSees = 1 + alpha_HHT``;
``GeneralizedAlpha alphaM alphaF`` with ``alphaM = 1 - alpha_m``,
``alphaF = 1 - alpha_f`` (Chung & Hulbert's ``alpha_m``, ``alpha_f``);
``CentralDifference``.
"""

from __future__ import annotations

import numpy as np


def import_opensees():
    """``openseespy.opensees``, or the reason it cannot be imported (a string)."""
    try:
        import openseespy.opensees as ops  # noqa: F401
    except Exception as exc:  # the Linux build raises RuntimeError without libblas3/liblapack3
        return None, (
            f"openseespy cannot be imported ({type(exc).__name__}: {exc}); it needs the test extra "
            "(pip install -e '.[test]') and Debian's libblas3 and liblapack3"
        )
    return ops, ""


def sdof(ops, integrator: tuple, omega: float, xi: float, dt: float, n_steps: int, force, mass: float = 2.0):
    """``(t, u, v)`` of one damped oscillator from rest under ``force(t)`` (per unit mass).

    ``integrator``: the arguments of OpenSees' ``integrator`` command, e.g.
    ``("Newmark", 0.5, 0.25)``. The time series holds one sample more than the
    run needs: OpenSees' time is accumulated in floating point and ends a few
    ulp past ``n_steps * dt``, where a series without that sample gives 0.
    """
    ops.wipe()
    ops.model("basic", "-ndm", 1, "-ndf", 1)
    ops.node(1, 0.0)
    ops.node(2, 0.0)
    ops.fix(1, 1)
    ops.mass(2, mass)
    ops.uniaxialMaterial("Elastic", 1, mass * omega**2)
    mats = [1]
    if xi > 0:
        ops.uniaxialMaterial("Viscous", 2, 2.0 * xi * omega * mass, 1.0)
        mats.append(2)
    ops.element("zeroLength", 1, 1, 2, "-mat", *mats, "-dir", *([1] * len(mats)))
    samples = mass * np.asarray(force(np.arange(n_steps + 2) * dt), dtype=float)
    ops.timeSeries("Path", 1, "-dt", dt, "-values", *samples.tolist())
    ops.pattern("Plain", 1, 1)
    ops.load(2, 1.0)
    ops.constraints("Plain")
    ops.numberer("Plain")
    ops.system("FullGeneral")
    ops.algorithm("Linear")
    ops.integrator(*integrator)
    ops.analysis("Transient")
    U, V = [0.0], [0.0]
    for _ in range(n_steps):
        if ops.analyze(1, dt) != 0:
            raise RuntimeError(f"OpenSees failed a step with integrator {integrator}")
        U.append(ops.nodeDisp(2, 1))
        V.append(ops.nodeVel(2, 1))
    ops.wipe()
    return np.arange(n_steps + 1) * dt, np.array(U), np.array(V)

"""Observed order of convergence of the damped kernels against the exact damped solution.

``u'' + 2 xi omega u' + omega**2 u = sin(nu t)`` with ``xi = 0.05``, ``u0 = 1``,
``v0 = 0.5`` (eq. 4 with damping, the paper's forcing of eq. 34), over three
periods; the exact solution is ``postint.numeric.exact`` (free response plus the
forced response from rest). The error is the largest of ``|u - u*|`` and
``|v - v*|/omega`` on the grid; halving dt from T/40 to T/320 must show, for
every registered method and parameter point (``registry_cases.cases``), the
order its derived record gives (``order``, raised by ``order_conditions``: 4 for
PI3, 2 for the trapezoidal rule, 1 for Newmark off gamma = 1/2, section 4.1).
"""

from __future__ import annotations

import numpy as np
import pytest
import registry_cases

from postint.numeric import exact
from postint.numeric.convergence import local_orders

kernels = pytest.importorskip("postint_kernels")

W, XI, U0, V0 = 2 * np.pi, 0.05, 1.0, 0.5
NU = 0.9 * W
PERIOD = 2 * np.pi / W
STEPS_PER_PERIOD = (40, 80, 160, 320)


def xi_of(name) -> float:
    """XI, or 0 for a step that ignores damping (its record's damped damping error is ``-xi`` at
    Omega**0, OpenSees' CentralDifferenceNoDamping): it solves the undamped equation only."""
    adr = registry_cases.record(name)["adr_damped"]
    return 0.0 if adr["power"] == 0 and adr["coefficient"] == "-xi" else XI


def errors(name, params, steps_per_period=STEPS_PER_PERIOD):
    k = getattr(kernels, name)
    out = []
    xi = xi_of(name)
    for N in steps_per_period:
        dt = PERIOD / N
        t, u, v = k.integrate(W, dt, 3 * N, lambda s: np.sin(NU * s), u0=U0, v0=V0, xi=xi, **params)
        uf, vf = exact.free_response(W, t, U0, V0, xi)
        us, vs = exact.sine_response(W, NU, t, xi)
        out.append(max(np.abs(u - uf - us).max(), np.abs(v - vf - vs).max() / W))
    return np.array(out)


#: the finest step a case may need to reach its asymptotic range
FINEST = 5120


def roundoff_floor(steps_per_period):
    """The smallest error an order can be read from over the 3 periods: rounding adds at most about an ulp
    of the unit amplitude a step (n eps over n steps; in practice it grows like sqrt(n) eps), so at 10 n eps
    it is below about 1/(10 sqrt(n)) of the error (under 1 % from n = 120), a change of the local order
    below 0.015."""
    return 10 * 3 * steps_per_period * np.finfo(float).eps

CASES = registry_cases.cases()


@pytest.mark.parametrize("name,params", CASES, ids=registry_cases.case_ids(CASES))
def test_observed_order(name, params):
    order = registry_cases.order(name, params)
    steps = STEPS_PER_PERIOD
    e = errors(name, params, steps)
    # A high order (sixth: quintic_lobatto4) reaches round-off before T/320: while the finest error is below
    # the round-off floor, move the window of steps one halving coarser, as long as the coarsest is stable;
    # an eighth order (pade_44) is there before T/40, and halving stops at T/5: then the finest run is
    # dropped, down to three runs (its error falls 256 times a halving: two local orders already show it)
    while e[-1] < roundoff_floor(steps[-1]):
        if steps[0] % 2 == 0:
            steps = (steps[0] // 2,) + steps[:-1]
            e = np.append(errors(name, params, steps[:1]), e[:-1])
        elif len(steps) > 3:
            steps, e = steps[:-1], e[:-1]
        else:
            break
    # the coarsest step must be stable: Omega = omega T/steps[0]
    assert registry_cases.stable_at(name, W * PERIOD / steps[0], params)
    if e[-1] < roundoff_floor(steps[-1]) and steps[0] % 2:
        # a tenth order (pade_55: 6.5e-9, 6.7e-12, 7.4e-15 at T/5, T/10, T/20) falls from T/5 to round-off in
        # two halvings: the order is read from the pairs (n, 2 n), n = 5, 6, 7, ..., whose finer run is above
        # the floor (each pair a halving; the grids of a pair nest). Above round-off these start at Omega >= 0.9,
        # where the next term of the expansion is not yet below a few percent: each pair within the 0.1 band,
        # at least three of them; the finest pair's 0.05 band is out of reach in double precision here
        pairs = []
        for n in range(steps[0], 2 * steps[0]):
            ep = errors(name, params, (n, 2 * n))
            if ep[1] < roundoff_floor(2 * n):
                break
            pairs.append(float(local_orders(PERIOD / np.array([n, 2 * n], dtype=float), ep)[0]))
        assert len(pairs) >= 3, f"{name} {params}: pairs (n, 2n) above round-off give orders {pairs}"
        assert np.all(np.abs(np.array(pairs) - order) < 0.1), f"{name} {params}: pairs (n, 2n) give orders {pairs}"
        return
    assert e[-1] >= roundoff_floor(steps[-1]), f"{name} {params}: errors {e} reach round-off"
    p = local_orders(PERIOD / np.asarray(steps, dtype=float), e)
    # The error is C_k dt**k + C_{k+1} dt**(k+1) + ...; where C_{k+1}/C_k is large (a strongly dissipative
    # member, e.g. Newmark at gamma near 2, or wbz at alpha = -3/2 with 1.89, 1.98, 1.995 at T/80 .. T/320)
    # the asymptotic range starts below T/320: halve further while the local order still moves by more than
    # 0.02 or one of the last three is 0.1 or more from the order, down to T/FINEST and above the round-off floor
    at_roundoff = False
    while (abs(p[-1] - p[-2]) > 0.02 or np.any(np.abs(p[-3:] - order) >= 0.1)) and steps[-1] < FINEST:
        finer = errors(name, params, (2 * steps[-1],))
        if finer[0] < roundoff_floor(2 * steps[-1]):
            at_roundoff = True
            break
        steps = steps + (2 * steps[-1],)
        e = np.append(e, finer)
        p = local_orders(PERIOD / np.asarray(steps, dtype=float), e)
    # at the finest pair the next term of the error expansion is below a few percent
    assert abs(p[-1] - order) < 0.05, f"{name} {params}: observed orders {p}"
    # and the last three local orders (the asymptotic range) approach the order
    near = np.abs(p[-3:] - order)
    if at_roundoff and np.any(near >= 0.1):
        # the window is held between T/5 and the round-off floor (a mixed Pade member near rho_inf = 1,
        # whose order-(2M - 1) term carries 1 - rho_inf: pade_mixed_44 at rho_inf = 27/32 shows 7.18,
        # 7.05, 7.008 from T/5 to T/40, and T/80 is at round-off): the expansion's next term then
        # shows as a departure from the order that falls by at least half each halving (C_{k+1}/C_k dt)
        assert np.all(near[1:] <= near[:-1] / 2), f"{name} {params}: observed orders {p}"
    else:
        assert np.all(near < 0.1), f"{name} {params}: observed orders {p}"

"""The industry methods' steps as their papers print them, for a single oscillator.

Written from the publications, independently of the derivation and the kernels:
``u'' + c u' + k u = f(t)`` with ``c = 2 xi omega``, ``k = omega**2`` (eq. 4),
the force sampled at ``t_n = n dt`` and linear in between (the load at an
intermediate time is the interpolant there). Each returns ``(t, u, v)`` on the
grid; a three-state method starts from the acceleration in equilibrium at
``t = 0``. Where a paper gives a choice of unknowns, the one used here is named
in the docstring (it differs from the derivation's elimination, so that
agreement is not the same arithmetic twice).
"""

from __future__ import annotations

import numpy as np


def _grid(dt, n, force):
    t = np.arange(n + 1) * dt
    return t, np.asarray(force(t), dtype=float)


def generalized_alpha(omega, xi, dt, n, force, alpha_m, alpha_f, beta, gamma, u0=0.0, v0=0.0):
    """Chung & Hulbert (1993), eqs. (2)-(4) with (5)-(6) (their notation):
    ``M a_{n+1-am} + C v_{n+1-af} + K d_{n+1-af} = F(t_{n+1-af})``,
    ``x_{n+1-a} = (1-a) x_{n+1} + a x_n``, and Newmark's updates
    ``d_{n+1} = d_n + dt v_n + dt**2 ((1/2 - beta) a_n + beta a_{n+1})``,
    ``v_{n+1} = v_n + dt ((1 - gamma) a_n + gamma a_{n+1})``; solved for ``a_{n+1}``."""
    c, k = 2 * xi * omega, omega**2
    t, F = _grid(dt, n, force)
    u, v, a = np.zeros(n + 1), np.zeros(n + 1), np.zeros(n + 1)
    u[0], v[0] = u0, v0
    a[0] = F[0] - c * v0 - k * u0
    lhs = (1 - alpha_m) + c * (1 - alpha_f) * gamma * dt + k * (1 - alpha_f) * beta * dt**2
    for i in range(n):
        d_pred = u[i] + dt * v[i] + dt**2 * (0.5 - beta) * a[i]
        v_pred = v[i] + dt * (1 - gamma) * a[i]
        rhs = ((1 - alpha_f) * F[i + 1] + alpha_f * F[i] - alpha_m * a[i]
               - c * ((1 - alpha_f) * v_pred + alpha_f * v[i]) - k * ((1 - alpha_f) * d_pred + alpha_f * u[i]))
        a[i + 1] = rhs / lhs
        u[i + 1] = d_pred + beta * dt**2 * a[i + 1]
        v[i + 1] = v_pred + gamma * dt * a[i + 1]
    return t, u, v


def _newmark_in_displacement(omega, xi, dt, n, force, beta, gamma, weights, u0, v0):
    """Newmark's updates solved for ``u_{n+1}`` (the effective-stiffness form):
    ``a_{n+1} = (u_{n+1} - u_n - dt v_n)/(beta dt**2) - (1/(2 beta) - 1) a_n``,
    with the equilibrium ``wm1 a_{n+1} + wm0 a_n + c (wf1 v_{n+1} + wf0 v_n)
    + k (wf1 u_{n+1} + wf0 u_n) = wf1 f_{n+1} + wf0 f_n`` (weights
    ``(wm1, wm0, wf1, wf0)``)."""
    c, k = 2 * xi * omega, omega**2
    wm1, wm0, wf1, wf0 = weights
    t, F = _grid(dt, n, force)
    u, v, a = np.zeros(n + 1), np.zeros(n + 1), np.zeros(n + 1)
    u[0], v[0] = u0, v0
    a[0] = F[0] - c * v0 - k * u0
    # a_{n+1} = A1 u_{n+1} + A0,  v_{n+1} = G1 u_{n+1} + G0
    for i in range(n):
        A1 = 1 / (beta * dt**2)
        A0 = -(u[i] + dt * v[i]) / (beta * dt**2) - (1 / (2 * beta) - 1) * a[i]
        G1 = gamma * dt * A1
        G0 = v[i] + dt * (1 - gamma) * a[i] + gamma * dt * A0
        rhs = wf1 * F[i + 1] + wf0 * F[i] - wm0 * a[i] - wm1 * A0 - c * (wf1 * G0 + wf0 * v[i]) - k * wf0 * u[i]
        u[i + 1] = rhs / (wm1 * A1 + c * wf1 * G1 + k * wf1)
        a[i + 1] = A1 * u[i + 1] + A0
        v[i + 1] = G1 * u[i + 1] + G0
    return t, u, v


def hht(omega, xi, dt, n, force, alpha, u0=0.0, v0=0.0):
    """Hilber, Hughes & Taylor (1977), eqs. (8)-(9): ``M a_{n+1} + (1 + alpha) C v_{n+1}
    - alpha C v_n + (1 + alpha) K d_{n+1} - alpha K d_n = F(t_{n+1+alpha})``,
    ``t_{n+1+alpha} = (1 + alpha) t_{n+1} - alpha t_n``, ``-1/3 <= alpha <= 0``,
    Newmark's updates with ``beta = (1 - alpha)**2/4``, ``gamma = (1 - 2 alpha)/2``."""
    return _newmark_in_displacement(omega, xi, dt, n, force, (1 - alpha) ** 2 / 4, 0.5 - alpha,
                                    (1.0, 0.0, 1 + alpha, -alpha), u0, v0)


def wbz(omega, xi, dt, n, force, alpha, u0=0.0, v0=0.0):
    """Wood, Bossak & Zienkiewicz (1980): ``(1 - alpha_B) M a_{n+1} + alpha_B M a_n
    + C v_{n+1} + K d_{n+1} = F_{n+1}``, ``alpha_B <= 0``, Newmark's updates with
    ``gamma = 1/2 - alpha_B``, ``beta = (1 - alpha_B)**2/4``."""
    return _newmark_in_displacement(omega, xi, dt, n, force, (1 - alpha) ** 2 / 4, 0.5 - alpha,
                                    (1 - alpha, alpha, 1.0, 0.0), u0, v0)


def central_difference(omega, xi, dt, n, force, u0=0.0, v0=0.0):
    """The central difference method in its three-term form (e.g. Bathe, Finite
    Element Procedures, eqs. 9.3-9.5): ``(u_{n+1} - 2 u_n + u_{n-1})/dt**2
    + c (u_{n+1} - u_{n-1})/(2 dt) + k u_n = f_n``, ``u_{-1} = u_0 - dt v_0 + dt**2 a_0/2``,
    ``v_n = (u_{n+1} - u_{n-1})/(2 dt)`` (one step more is run for the last velocity)."""
    c, k = 2 * xi * omega, omega**2
    t, F = _grid(dt, n + 1, force)
    u = np.zeros(n + 3)  # u[j] is u_{j-1}
    a0 = F[0] - c * v0 - k * u0
    u[1] = u0
    u[0] = u0 - dt * v0 + dt**2 * a0 / 2
    for i in range(n + 1):
        j = i + 1
        u[j + 1] = (F[i] - (k - 2 / dt**2) * u[j] - (1 / dt**2 - c / (2 * dt)) * u[j - 1]) / (1 / dt**2 + c / (2 * dt))
    v = (u[2:] - u[:-2]) / (2 * dt)
    return t[: n + 1], u[1 : n + 2], v[: n + 1]


def bathe(omega, xi, dt, n, force, rho_inf, gamma):
    """rho_inf-Bathe (Noh & Bathe 2019, eqs. 7-12): the trapezoidal rule over ``gamma dt``,
    then ``u_{n+1} = u_n + dt (q0 v_n + q1 v_{n+gamma} + q2 v_{n+1})`` and the same for v with
    the accelerations, ``q1 = (rho_inf + 1)/(2 gamma (rho_inf - 1) + 4)``,
    ``q0 = (gamma - 1) q1 + 1/2``, ``q2 = -gamma q1 + 1/2``; equilibrium at each point.
    ``rho_inf = 0``, ``gamma = 1/2`` is Bathe & Baig's (2005) trapezoidal/three-point
    backward-Euler composite. Solved for the velocities."""
    c, k = 2 * xi * omega, omega**2
    q1 = (rho_inf + 1) / (2 * gamma * (rho_inf - 1) + 4)
    q0, q2 = (gamma - 1) * q1 + 0.5, -gamma * q1 + 0.5
    f = lambda s: float(np.asarray(force(np.array([s])), dtype=float)[0])  # noqa: E731
    u, v = np.zeros(n + 1), np.zeros(n + 1)
    for i in range(n):
        t0 = i * dt
        a0 = f(t0) - c * v[i] - k * u[i]
        h, fg = gamma * dt / 2, f(t0 + gamma * dt)
        vg = (v[i] + h * a0 + h * (fg - k * (u[i] + h * v[i]))) / (1 + h * c + h * h * k)
        ug = u[i] + h * (v[i] + vg)
        ag = fg - c * vg - k * ug
        s, f1 = dt * q2, f(t0 + dt)
        pu = u[i] + dt * (q0 * v[i] + q1 * vg)
        pv = v[i] + dt * (q0 * a0 + q1 * ag)
        v[i + 1] = (pv + s * (f1 - k * pu)) / (1 + s * c + s * s * k)
        u[i + 1] = pu + s * v[i + 1]
    return np.arange(n + 1) * dt, u, v


def opensees_multistep(name, omega, xi, dt, n, force, u0=0.0, v0=0.0, option=0):
    """OpenSees' ``Houbolt``, ``ParkLMS3`` or ``BackwardEuler`` (``option``) for one oscillator
    of unit mass, transcribed from ``newStep`` and ``update`` in
    ``SRC/analysis/integrator/<name>.cpp``: the trial velocity and acceleration from the
    stored history, then one linear solve for the increment ``dU`` of equilibrium at
    ``t_{n+1}`` (the ``Linear`` algorithm), ``U += dU``, ``Udot += c2 dU``, ``Udotdot += c3 dU``.
    The first two steps (``step < 2``) are its trapezoidal start-up. Starts from ``u0, v0``
    and the acceleration in equilibrium at ``t = 0`` (the state committed before the run);
    the history vectors start at zero, as ``domainChanged`` creates them."""
    c, k = 2 * xi * omega, omega**2
    t, F = _grid(dt, n, force)
    U, Ud, Udd = float(u0), float(v0), F[0] - c * v0 - k * u0
    Ut = Utd = Utm1 = Utm1d = Utm2 = Utm2d = 0.0
    us, vs = [U], [Ud]
    h = dt
    for step in range(n):
        Utm2, Utm2d = Utm1, Utm1d
        Utm1, Utm1d = Ut, Utd
        Ut, Utd = U, Ud  # (Utdotdot is Udotdot until the trial below overwrites it)
        if step < 2:  # trapezoidal
            c2, c3 = 2.0 / h, 4.0 / (h * h)
            Ud = -Ud
            Udd = -Udd + (-4.0 / h) * Utd
        elif name == "Houbolt":
            c2, c3 = 11.0 / (6.0 * h), 2.0 / (h * h)
            Ud = -1.0 / (3.0 * h) * Utm2 + 3.0 / (2.0 * h) * Utm1 - 7.0 / (6.0 * h) * Ut
            Udd = -1.0 / (h * h) * Utm2 + 4.0 / (h * h) * Utm1 - 3.0 / (h * h) * Ut
        elif name == "ParkLMS3":
            c2, c3 = 10.0 / (6.0 * h), 25.0 / (9.0 * h * h)
            Ud = -1.0 / (6.0 * h) * Utm2 + 1.0 / h * Utm1 - 5.0 / (6.0 * h) * Ut
            Udd = (-5.0 / (18.0 * h * h) * Utm2 + 5.0 / (3.0 * h * h) * Utm1 - 25.0 / (18.0 * h * h) * Ut
                   - 1.0 / (6.0 * h) * Utm2d + 1.0 / h * Utm1d - 5.0 / (2.0 * h) * Utd)
        elif name == "BackwardEuler":
            c2 = 3.0 / (2.0 * h)
            c3 = 9.0 / (4.0 * h * h) if option == 0 else 2.0 / (h * h)
            Ud = 1.0 / (2.0 * h) * Utm1 - 1.0 / (2.0 * h) * Ut
            if option == 0:
                Udd = 3.0 / (4.0 * h * h) * Utm1 - 3.0 / (4.0 * h * h) * Ut + 1.0 / (2.0 * h) * Utm1d - 2.0 / h * Utd
            else:
                Udd = -2.0 / h * Utd
        else:
            raise ValueError(name)
        # the trial displacement is U = Ut; the unbalance at t_{n+1} and the tangent k + c2 c + c3
        dU = (F[step + 1] - Udd - c * Ud - k * U) / (k + c2 * c + c3)
        U, Ud, Udd = U + dU, Ud + c2 * dU, Udd + c3 * dU
        us.append(U)
        vs.append(Ud)
    return t, np.array(us), np.array(vs)

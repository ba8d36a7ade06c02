"""The references of eqs. (10)-(11): each method run one implicit step at a time without A or B,
by steppers written here from section 3 (PI3) and the textbook (the trapezoidal rule as Newmark's
step), and the kernels' recursion rebuilt from their own A and B. The run side has no such
stepper (its methods are the kernels), so these are the report's own references (numpy only)."""

from __future__ import annotations

import numpy as np

#: the problem of the step-by-step comparison: u'' + 2 xi omega u' + omega**2 u = f (eq. 4)
STEP_CASE = {"omega": 1.3, "dt": 0.21, "n": 200, "u0": 0.4, "v0": -0.2}


def _force(t):
    return np.sin(0.7 * t) + 0.3 * np.cos(2.1 * t)


def pi3_steps(omega, dt, n, f, u0, v0, xi):
    """PI3 as section 3 defines it, one implicit step at a time, without A or B.

    Eqs. (15)-(18): ``u_{n+1} = u_n + dt v_n + dt**2 sum_i w_i (1 - c_i) a(c_i)``,
    ``v_{n+1} = v_n + dt sum_i w_i a(c_i)`` with Simpson's rule (c = 0, 1/2, 1;
    w = 1/6, 2/3, 1/6), the acceleration from the equation of motion (eq. 4),
    ``a(c) = f(t_n + c dt) - 2 xi omega u'(c) - omega**2 u(c)``, and ``u`` the
    cubic Hermite polynomial of ``u_n, v_n, u_{n+1}, v_{n+1}``. The step is linear
    in ``(u_{n+1}, v_{n+1})``; each is solved in floating point.
    """
    c = np.array([0.0, 0.5, 1.0])
    w = np.array([1.0, 4.0, 1.0]) / 6.0
    h = np.array([2 * c**3 - 3 * c**2 + 1, c**3 - 2 * c**2 + c, -2 * c**3 + 3 * c**2, c**3 - c**2])
    dh = np.array([6 * c**2 - 6 * c, 3 * c**2 - 4 * c + 1, -6 * c**2 + 6 * c, 3 * c**2 - 2 * c])  # d/ds

    def accel(coef_u, coef_v, j):
        """The part of a(c) proportional to the nodal u (basis j) or v (basis j + 1), per node."""
        return -2 * xi * omega * dh[j] / dt * coef_u - omega**2 * h[j] * coef_u, \
            -2 * xi * omega * dh[j + 1] * coef_v - omega**2 * h[j + 1] * dt * coef_v

    au1, av1 = accel(1.0, 1.0, 2)
    au0, av0 = accel(1.0, 1.0, 0)
    M = np.array([[1 - dt**2 * np.sum(w * (1 - c) * au1), -dt**2 * np.sum(w * (1 - c) * av1)],
                  [-dt * np.sum(w * au1), 1 - dt * np.sum(w * av1)]])
    out = np.empty((n + 1, 2))
    out[0] = (u0, v0)
    for k in range(n):
        un, vn = out[k]
        a_known = f(k * dt + c * dt) + au0 * un + av0 * vn
        rhs = np.array([un + dt * vn + dt**2 * np.sum(w * (1 - c) * a_known), vn + dt * np.sum(w * a_known)])
        out[k + 1] = np.linalg.solve(M, rhs)
    return out[:, 0], out[:, 1]


def newmark_steps(omega, dt, n, f, u0, v0, xi, beta=0.25, gamma=0.5):
    """The textbook Newmark step (Hughes 1987, eqs. 9.1.5-9.1.6), with damping; the trapezoidal rule by default."""
    out = np.empty((n + 1, 2))
    out[0] = (u0, v0)
    a = f(0.0) - 2 * xi * omega * v0 - omega**2 * u0
    for k in range(n):
        un, vn = out[k]
        up = un + dt * vn + dt**2 * (0.5 - beta) * a
        vp = vn + (1 - gamma) * dt * a
        a = (f((k + 1) * dt) - 2 * xi * omega * vp - omega**2 * up) / (1 + 2 * xi * omega * gamma * dt
                                                                       + omega**2 * beta * dt**2)
        out[k + 1] = (up + beta * dt**2 * a, vp + gamma * dt * a)
    return out[:, 0], out[:, 1]


STEPPERS = {"pi3": pi3_steps, "trapezoidal": newmark_steps}


def _step_difference(kern, stepper, xi):
    """Max difference of integrate from the step-by-step method, relative to the latter's max, u and v."""
    p = STEP_CASE
    t, u, v = kern.integrate(p["omega"], p["dt"], p["n"], _force, u0=p["u0"], v0=p["v0"], xi=xi)
    ur, vr = stepper(p["omega"], p["dt"], p["n"], _force, p["u0"], p["v0"], xi)
    return float(max(np.max(np.abs(u - ur)) / np.max(np.abs(ur)), np.max(np.abs(v - vr)) / np.max(np.abs(vr))))



def _numeric_recursion(ctx, method):
    """Consistency: integrate equals y_{n+1} = A y_n + B r_n built from its own amplification and load_matrix."""
    k = ctx.kernel(method)
    p, f = STEP_CASE, _force
    omega, dt, n = p["omega"], p["dt"], p["n"]
    t, u, v = k.integrate(omega, dt, n, f, u0=p["u0"], v0=p["v0"])
    A = np.asarray(k.amplification(omega * dt, dt))
    B = np.asarray(k.load_matrix(omega * dt, dt))
    c = np.asarray(k.SAMPLES)
    y = np.array([p["u0"], p["v0"]])
    ref = [y]
    for j in range(n):
        y = A @ y + B @ f(j * dt + c * dt)
        ref.append(y)
    ref = np.array(ref)
    scale = np.max(np.abs(ref), axis=0)
    return float(max(np.max(np.abs(u - ref[:, 0])) / scale[0], np.max(np.abs(v - ref[:, 1])) / scale[1]))

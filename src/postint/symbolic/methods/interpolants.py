"""Displacement interpolants on one step (section 3 of the paper).

An interpolant turns the nodal values of a step into a displacement ``u(s)``
and a velocity ``u'(s)`` on ``0 <= s <= 1`` (``t = t_n + s*dt``). The
acceleration then comes from the equation of motion (eq. 19, with damping),
``u'' = f - 2 xi omega u' - omega**2 u``.

To add an interpolant, subclass :class:`Interpolant`, implement
``displacement`` (and ``velocity`` where it is not the derivative), give it a
unique ``name`` and list it in :data:`KNOWN`; a registry entry
(``derivations/postintegration.py``) then combines it with any quadrature rule, and
:func:`by_name` finds it by its name.
"""

from __future__ import annotations

from dataclasses import dataclass

import sympy as sp


@dataclass(frozen=True)
class Nodal:
    """Nodal values at both ends of a step, as symbols or expressions.

    ``a0`` and ``a1`` are the accelerations at the ends, for interpolants that
    use them (the quintic Hermite): the producer passes the equation of motion
    with the force at that end, ``a = f - 2 xi omega v - omega**2 u``.
    """

    u0: sp.Expr
    v0: sp.Expr
    a0: sp.Expr
    u1: sp.Expr
    v1: sp.Expr
    a1: sp.Expr
    dt: sp.Expr


class Interpolant:
    """Base class: ``u(s)`` and ``u'(s)`` on one step from nodal values."""

    name: str = ""

    def displacement(self, s: sp.Symbol, n: Nodal) -> sp.Expr:
        raise NotImplementedError

    def velocity(self, s: sp.Symbol, n: Nodal) -> sp.Expr:
        """Velocity in physical units (per unit time, not per unit ``s``)."""
        return sp.diff(self.displacement(s, n), s) / n.dt

    def uses_end_accelerations(self) -> bool:
        """True when ``u(s)`` or ``u'(s)`` depends on the nodal accelerations ``a0, a1``."""
        a0, a1 = sp.Symbol("a0"), sp.Symbol("a1")
        s, dt = sp.Symbol("s"), sp.Symbol("dt")
        n = Nodal(*sp.symbols("u0 v0"), a0, *sp.symbols("u1 v1"), a1, dt)
        used = self.displacement(s, n).free_symbols | self.velocity(s, n).free_symbols
        return bool(used & {a0, a1})

    def __repr__(self) -> str:
        return f"{type(self).__name__}()"


class LinearLagrange(Interpolant):
    """Linear Lagrange interpolation of the nodal displacements and velocities.

    ``u(s) = (1-s) u_n + s u_{n+1}`` and ``u'(s) = (1-s) v_n + s v_{n+1}``, so
    the acceleration from the equation of motion is the linear interpolant of
    the nodal accelerations, with equilibrium at both ends of the step. This is
    the standard Newmark method with damping (Hughes 1987, section 9.1; Bathe
    1982, section 9.2.4); in the undamped case (eq. 19) it is the paper's
    linear interpolant in ``u`` alone.
    """

    name = "linear"

    def displacement(self, s, n):
        return (1 - s) * n.u0 + s * n.u1

    def velocity(self, s, n):
        return (1 - s) * n.v0 + s * n.v1


class CubicHermite(Interpolant):
    """Cubic Hermite polynomial in ``u_n, v_n, u_{n+1}, v_{n+1}`` (PI3, section 3)."""

    name = "cubic_hermite"

    def displacement(self, s, n):
        h00 = 2 * s**3 - 3 * s**2 + 1
        h10 = s**3 - 2 * s**2 + s
        h01 = -2 * s**3 + 3 * s**2
        h11 = s**3 - s**2
        return h00 * n.u0 + h10 * n.dt * n.v0 + h01 * n.u1 + h11 * n.dt * n.v1


class QuinticHermite(Interpolant):
    """Quintic Hermite polynomial in nodal u, v and the accelerations ``a_n, a_{n+1}``
    taken from the equation of motion."""

    name = "quintic_hermite"

    def displacement(self, s, n):
        # the unique quintic matching value, first and second derivative at s = 0, 1
        c = sp.symbols("c0:6")
        p = sum(ci * s**i for i, ci in enumerate(c))
        conditions = [
            p.subs(s, 0) - n.u0,
            sp.diff(p, s).subs(s, 0) - n.dt * n.v0,
            sp.diff(p, s, 2).subs(s, 0) - n.dt**2 * n.a0,
            p.subs(s, 1) - n.u1,
            sp.diff(p, s).subs(s, 1) - n.dt * n.v1,
            sp.diff(p, s, 2).subs(s, 1) - n.dt**2 * n.a1,
        ]
        sol = sp.solve(conditions, c, dict=True)[0]
        return sp.expand(p.subs(sol))


#: the interpolants :func:`by_name` knows, in order of degree
KNOWN: tuple = (LinearLagrange, CubicHermite, QuinticHermite)


def by_name(name: str) -> Interpolant:
    """The interpolant called ``name`` (``linear``, ``cubic_hermite``, ``quintic_hermite``).

    Raises ``ValueError`` listing the known names for any other.
    """
    for cls in KNOWN:
        if cls.name == name:
            return cls()
    raise ValueError(f"unknown interpolant {name!r}; known: {', '.join(cls.name for cls in KNOWN)}")

"""The postintegration scheme, eqs. (15)-(21), derived exactly.

``u_{n+1} = u_n + dt v_n + D_n`` and ``v_{n+1} = v_n + V_n`` (eqs. 15-16) with

    D_n = dt**2 * integral_0^1 (1 - s) a(s) ds,   V_n = dt * integral_0^1 a(s) ds

(eqs. 17-18 in the local time ``t = t_n + s*dt``), where the acceleration comes
from the equation of motion with damping (eq. 4),
``a(s) = f(s) - 2 xi omega u'(s) - omega**2 u(s)``, ``u`` and ``u'`` from the
interpolant, each integral by its quadrature rule. The forcing is either
sampled at the quadrature nodes (PI3, eq. 24) or interpolated linearly from its
nodal values (the Newmark family, eq. 14). Solving the implicit step for
``u_{n+1}, v_{n+1}`` gives the time advance scheme ``y_{n+1} = A y_n + B r_n``
(eqs. 10-11).

An interpolant that uses the end accelerations (the quintic Hermite) takes
them from the equation of motion with the force at each end,
``a_n = f_n - 2 xi omega v_n - omega**2 u_n`` and ``a_{n+1}`` likewise with
``f_{n+1}``; with sampled forcing the ends 0 and 1 are then samples, whether
or not the rules have them as nodes.

A combination that cannot be derived (exact integration with sampled forcing,
a sample outside the step, a step whose equations do not determine
``u_{n+1}, v_{n+1}``) raises :class:`~.derived.NotDerivableError` naming it.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import sympy as sp

from postint.symbolic import symbols as S
from postint.symbolic.methods import opensees as _opensees
from postint.symbolic.methods.derived import (
    DerivedMethod,
    NotDerivableError,
    exact_samples,
    same_sample,
    to_Omega,
)
from postint.symbolic.methods.interpolants import Interpolant, Nodal
from postint.symbolic.methods.quadrature import Rule

SAMPLED = "sampled"
INTERPOLATED = "interpolated"


@dataclass(frozen=True)
class Scheme:
    """One member of the postintegration family: interpolant x quadrature x forcing.

    Parameters
    ----------
    name : the method's name, shared by its record, kernel module and tests.
    interpolant : the displacement interpolant.
    rule_d, rule_v : quadrature rules for the integrals of eqs. (20) and (21).
    forcing : ``"sampled"`` (f at the quadrature nodes) or ``"interpolated"``
        (f linear between its nodal values ``f_n, f_{n+1}``).
    params : the parameters the method keeps free (:class:`Param`: ``beta``,
        ``gamma`` for newmark).
    expected : exact values the derivation must reproduce, checked before
        anything is written (``{"beta": 1/4, "gamma": 1/2}`` for trapezoidal).
    equations, note : where the paper prints the results, and a remark for the
        kernel's docstring (see :class:`DerivedMethod`).
    opensees : the OpenSees integrator this method is (:mod:`.opensees`), or ``None``.
    same_as : methods to compare this one with exactly, as in
        :class:`~.step_equations.StepMethod`.
    """

    name: str
    interpolant: Interpolant
    rule_d: Rule
    rule_v: Rule
    forcing: str = SAMPLED
    params: tuple = ()
    expected: dict = field(default_factory=dict)
    description: str = ""
    equations: dict = field(default_factory=dict)
    note: str = ""
    opensees: dict | None = None
    same_as: tuple = ()

    def __post_init__(self):
        object.__setattr__(self, "opensees", _opensees.opensees_entry(self.opensees, self.params, f"scheme {self.name!r}"))
        object.__setattr__(self, "same_as", _opensees.same_as_entries(self.same_as, f"scheme {self.name!r}"))
        if self.forcing not in (SAMPLED, INTERPOLATED):
            raise ValueError(f"scheme {self.name!r}: forcing must be {SAMPLED!r} or {INTERPOLATED!r}")

    def combination(self) -> str:
        """The combination as a design-space spec writes it: ``cubic_hermite * simpson, simpson; forcing=sampled``."""
        return f"{self.interpolant.name} * {self.rule_d.name}, {self.rule_v.name}; forcing={self.forcing}"

    def fingerprint(self) -> str:
        """A canonical text of every input of the derivation (used for caching)."""
        return (
            f"{self.name}|{type(self.interpolant).__name__}|{self.rule_d!r}|{self.rule_v!r}|"
            f"{self.forcing}|{[p.name for p in self.params]}|{[(sp.sstr(p.default), sp.sstr(p.low), sp.sstr(p.high), p.low_open, p.high_open) for p in self.params]}|{sorted((k, str(v)) for k, v in self.expected.items())}"
        ) + ("" if self.opensees is None else "|" + _opensees.fingerprint(self.opensees)) + (
            "|" + _opensees.same_as_fingerprint(self.same_as) if self.same_as else "")

    def derive(self) -> DerivedMethod:
        """The exact A, B and samples (eqs. 15-21): :func:`derive`."""
        return derive(self)

    def step_system(self) -> tuple:
        """The unsolved step equations: :func:`step_system`."""
        return step_system(self)

    def _what(self) -> str:
        return f"scheme {self.name!r} ({self.combination()})"

    def samples(self) -> tuple:
        """Sample fractions of the forcing within a step, exact, sorted (eqs. 14, 24).

        Interpolated forcing: ``(0, 1)``. Sampled forcing: the nodes of both
        rules, and 0 and 1 when the interpolant uses the end accelerations.
        """
        if self.forcing == INTERPOLATED:
            return (sp.Integer(0), sp.Integer(1))
        nodes = []
        for rule in (self.rule_d, self.rule_v):
            if rule.exact:
                raise NotDerivableError(
                    f"{self._what()}: exact integration needs the force between the samples; "
                    "use forcing='interpolated' or a rule with nodes"
                )
            nodes += list(rule.nodes)
        if self.interpolant.uses_end_accelerations():
            nodes += [sp.Integer(0), sp.Integer(1)]
        return exact_samples(nodes, self.params, what=self._what())


def forcing_symbols(k: int) -> tuple:
    return sp.symbols(f"r0:{k}")


def _step_equations(scheme: Scheme, keep_end_accelerations: bool) -> tuple:
    """Eqs. (15)-(16) of ``scheme`` before solving: ``(unknowns, knowns, forces, residuals)``.

    With ``keep_end_accelerations`` an interpolant's end accelerations stay the
    unknowns ``a_n``, ``a_n1`` with their equilibrium rows (everything linear in
    ``omega**2`` and ``2 xi omega``); otherwise the equation of motion is
    substituted for them (eq. 4), as :func:`derive` solves it.
    """
    s, dt, w, xi = S.s, S.dt, S.omega, S.xi
    un, vn, u1, v1 = sp.symbols("u_n v_n u_n1 v_n1")
    samples = scheme.samples()
    r = forcing_symbols(len(samples))

    if scheme.forcing == INTERPOLATED:
        f0, f1 = r
        force_at = lambda c: (1 - c) * f0 + c * f1  # noqa: E731 - linear in the nodal forcing
    else:
        found = {}

        def force_at(c):
            # the sample symbol of node c, matched exactly (a node may be written differently)
            key = sp.srepr(c)
            if key not in found:
                hits = [i for i, x in enumerate(samples) if same_sample(c, x, scheme.params)]
                found[key] = r[hits[0]]
            return found[key]

    unknowns, extra = [u1, v1], []
    if scheme.interpolant.uses_end_accelerations():
        # the equation of motion with the force at each end of the step
        motion = (force_at(sp.Integer(0)) - 2 * xi * w * vn - w**2 * un, force_at(sp.Integer(1)) - 2 * xi * w * v1 - w**2 * u1)
        if keep_end_accelerations:
            a_end = sp.symbols("a_n a_n1")
            unknowns += list(a_end)
            extra = [sp.expand(a - m) for a, m in zip(a_end, motion)]
        else:
            a_end = motion
    else:
        a_end = (sp.Integer(0), sp.Integer(0))  # not used by this interpolant

    nodal = Nodal(un, vn, a_end[0], u1, v1, a_end[1], dt)
    u_s = scheme.interpolant.displacement(s, nodal)
    v_s = scheme.interpolant.velocity(s, nodal)

    def acceleration(c):
        uc, vc = u_s.subs(s, c), v_s.subs(s, c)
        return force_at(c) - 2 * xi * w * vc - w**2 * uc

    def quad(rule: Rule, kernel):
        if rule.exact:  # interpolated forcing only (samples() refuses the other)
            return rule.integrate(kernel * acceleration(s), s)
        return sp.Add(*[wt * kernel.subs(s, c) * acceleration(c) for c, wt in zip(rule.nodes, rule.weights)])

    D = dt**2 * quad(scheme.rule_d, 1 - s)
    V = dt * quad(scheme.rule_v, sp.Integer(1))

    # eqs. (15)-(16): linear in the unknowns u_{n+1}, v_{n+1}
    eqs = [sp.expand(u1 - (un + dt * vn + D)), sp.expand(v1 - (vn + V))] + extra
    return tuple(unknowns), (un, vn), tuple(r), tuple(eqs)


def step_system(scheme: Scheme) -> tuple:
    """The step's equations before solving, linear in the unknowns and in ``omega**2``,
    ``2 xi omega``: ``(unknowns, knowns, forces, residuals)``, each residual ``= 0``.

    Unknowns ``u_n1, v_n1`` (and ``a_n, a_n1`` for an interpolant that uses the
    end accelerations, with their equilibrium rows); knowns ``u_n, v_n``; the
    force samples in the order of :meth:`Scheme.samples`; the residuals of eqs.
    (15)-(16).
    """
    return _step_equations(scheme, keep_end_accelerations=True)


def derive(scheme: Scheme) -> DerivedMethod:
    """Derive A, B and the sample fractions of a scheme, exactly (eqs. 15-21).

    Raises :class:`~.derived.NotDerivableError` (a ``ValueError``) naming the
    combination when it cannot be derived.
    """
    samples = scheme.samples()
    (u1, v1), (un, vn), r, eqs = _step_equations(scheme, keep_end_accelerations=False)
    M, rhs = sp.linear_eq_to_matrix(eqs, [u1, v1])
    if sp.simplify(sp.cancel(M.det())) == 0:
        raise NotDerivableError(
            f"{scheme._what()}: singular step: eqs. (15)-(16) do not determine u_n+1, v_n+1 (det = 0 for every Omega)"
        )
    sol = M.LUsolve(rhs)
    sol = [sp.together(e) for e in sol]

    inputs = [un, vn]
    A = sp.Matrix(2, 2, lambda i, j: to_Omega(sp.diff(sol[i], inputs[j])))
    B = sp.Matrix(2, len(r), lambda i, j: to_Omega(sp.diff(sol[i], r[j])))
    return DerivedMethod.of(scheme, "postintegration", A, B, samples, opensees=scheme.opensees)

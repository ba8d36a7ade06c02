"""Accuracy of a time advance scheme: the local truncation error and the order (section 4).

All exact (SymPy), from the derived ``A`` and ``B`` of eqs. (10)-(11):

* **Local truncation error** (section 4), with the sign consistent with
  eq. (10): ``tau(t_n) = y(t_{n+1}) - A y(t_n) - L_n`` (the paper prints
  ``+ L_n``; see the erratum ``sec4-lte-sign``), at ``t_n = 0``: for the
  homogeneous part (eq. 8, ``L_n = 0``, Table 1) and for the particular
  solution of eq. (9) with ``f = exp(I nu t)`` sampled at the method's
  samples (Table 2).
* **Order**: of the local truncation error, or from the characteristic
  recurrence (any number of states), and a family's order conditions.

``A`` may be ``n x n`` (states ``u, v, a``): the LTE has one entry per state
(``a = u''``), the order comes from the characteristic recurrence of ``u``
and ``v``. Coefficients may be algebraic numbers (the number field of the
method's constants).

Stability and the spectral radius (section 4) are in :mod:`.stability`, the algorithmic
damping ratio and the relative period error (section 4.1) in :mod:`.adr_rpe`; every name
this module had stays importable from it (the private ones that tests and the mutation list
name as well).
"""

from __future__ import annotations

import sympy as sp

from postint.symbolic import symbols as S
from postint.symbolic.analysis import characteristic as ch
from postint.symbolic.analysis.adr_rpe import MAX_POWER, adr, adr_damped, rpe, rpe_damped
from postint.symbolic.analysis.adr_rpe import _damped_series as _damped_series
from postint.symbolic.analysis.characteristic import per_derivation
from postint.symbolic.analysis.stability import _hurwitz_cubic as _hurwitz_cubic
from postint.symbolic.analysis.stability import _params_condition as _params_condition
from postint.symbolic.analysis.stability import (
    reparametrised_stability,
    spectral_radius,
    spectral_radius_infinity,
    spectral_radius_sweep,
    stability,
    sweep_stable,
)
from postint.symbolic.methods.derived import DerivedMethod, state_label
from postint.symbolic.taylor import Taylor, trig_series

__all__ = [
    "homogeneous_solution", "particular_solution", "lte_homogeneous", "lte_particular", "recurrence_order",
    "displacement_order", "ORDER_DEFINITION", "order_definition", "order_of_accuracy", "order_conditions",
    "homogeneous_order_equations", "homogeneous_order_conditions",
    "adr", "rpe", "adr_damped", "rpe_damped", "stability", "reparametrised_stability", "spectral_radius",
    "spectral_radius_infinity", "spectral_radius_sweep", "sweep_stable", "kappa", "MAX_POWER",
]

Omega, dt, omega, nu, xi = S.Omega, S.dt, S.omega, S.nu, S.xi
u0, v0 = S.u0, S.v0
#: ``kappa = I nu``: the forcing ``exp(I nu t) = exp(kappa t)`` has real Taylor
#: coefficients in ``kappa``, so they live in a field over QQ (no ``I``)
kappa = sp.Symbol("kappa")


# --- local truncation error -----------------------------------------------------


def _in_dt(expr: sp.Expr) -> sp.Expr:
    """Back from ``Omega`` to ``omega*dt``, so that series are in ``dt`` at fixed ``omega``."""
    return expr.subs(Omega, omega * dt)


def _matrix_series(m: sp.Matrix, prec: int, K) -> list:
    return [[Taylor.of(_in_dt(m[i, j]), dt, prec, K) for j in range(m.shape[1])] for i in range(m.shape[0])]


def _mat_vec(ms: list, vec: list) -> list:
    out = []
    for row in ms:
        acc = None
        for a, v in zip(row, vec):
            term = a * v
            acc = term if acc is None else acc + term
        out.append(acc)
    return out


def homogeneous_solution(t: sp.Symbol) -> tuple:
    """``(u, v)`` of eq. (8) and its derivative."""
    u = u0 * sp.cos(omega * t) + v0 / omega * sp.sin(omega * t)
    return u, sp.diff(u, t)


def particular_solution(t: sp.Symbol) -> tuple:
    """``(u_p, v_p)`` of eq. (9), ``f = exp(I nu t)``, ``u_p(0) = v_p(0) = 0``, and its derivative."""
    I = sp.I
    up = (-omega * sp.cos(nu * t) + omega * sp.cos(omega * t) - I * omega * sp.sin(nu * t) + I * nu * sp.sin(omega * t)) / (
        omega * (nu**2 - omega**2)
    )
    return up, sp.diff(up, t)


def _exact_state(d: DerivedMethod, u: sp.Expr, t: sp.Symbol) -> list:
    """The exact state ``(u, v, a)[:n]`` of a displacement history: ``v = u'``, ``a = u''``;
    a history state ``u_k`` (``v_k``, ``a_k``) is the same ``k`` steps back, at ``t - k dt``."""
    if not d.history:
        out = [u, sp.diff(u, t), sp.diff(u, t, 2)]
        return out[: d.n_states]
    out = []
    for q in d.states:
        base, lag = state_label(q)
        e = sp.diff(u, t, "uva".index(base))
        out.append(e.subs(t, t - lag * dt) if lag else e)
    return out


@per_derivation
def _lte_homogeneous_series(d: DerivedMethod, prec: int) -> list:
    """``[tau_u, tau_v, (tau_a)]`` of the homogeneous solution (eq. 8), ``L_n = 0``, to ``O(dt**prec)``.

    The exact state at 0 is ``(u0, v0, -omega**2 u0)`` (``a = u''``).
    """
    K = ch.field(d, omega, u0, v0, *d.params, parts=("A",))
    A = _matrix_series(d.A.subs(xi, 0), prec, K)
    uh, _ = homogeneous_solution(dt)
    y = [trig_series(c, dt, prec, K) for c in _exact_state(d, uh, dt)]
    one = y[0].const(1)
    if d.history:
        y0 = [_history_series(d, q, uh, prec, K, one) for q in d.states]
        Ay = _mat_vec(A, y0)
    else:
        y0 = [u0, v0, -(omega**2) * u0][: d.n_states]
        Ay = _mat_vec(A, [one * c for c in y0])
    return [y[i] - Ay[i] for i in range(d.n_states)]


def _history_series(d: DerivedMethod, q: str, u: sp.Expr, prec: int, K, one, to_kappa=None):
    """The exact state ``q`` at ``t_n = 0`` of the history ``u`` (written in ``dt`` as the
    time): ``u(0)``, ``u'(0)``, ..., and ``u(-k dt)`` for a history label ``u_k``."""
    base, lag = state_label(q)
    e = sp.diff(u, dt, "uva".index(base))
    if not lag:
        return one * sp.simplify(e.subs(dt, 0))
    return trig_series(e.subs(dt, -lag * dt), dt, prec, K, to_kappa)


@per_derivation
def _lte_particular_series(d: DerivedMethod, prec: int, load_sign: int = -1) -> list:
    """``[tau_u, tau_v, (tau_a)]`` of the particular solution (eq. 9) to ``O(dt**prec)``.

    ``tau = y_p(dt) - A y_p(0) + load_sign * B r`` with ``r_j = exp(I nu s_j dt)``
    (eqs. 11, 14, 24); ``y_p(0) = 0`` for ``(u, v)``, and ``a_p(0) = f(0) = 1``.
    ``load_sign = -1`` is the definition consistent with eq. (10); ``+1`` is
    the one printed in section 4 (kept for the erratum). Coefficients in
    ``kappa = I nu`` (see :data:`kappa`).
    """
    K = ch.field(d, omega, kappa, *d.params, parts=("A", "B", "samples"))
    to_kappa = {nu: -sp.I * kappa}
    B = _matrix_series(d.B.subs(xi, 0), prec, K)
    up, _ = particular_solution(dt)
    y = [trig_series(c, dt, prec, K, to_kappa) for c in _exact_state(d, up, dt)]
    r = [trig_series(sp.exp(sp.I * nu * c * dt), dt, prec, K, to_kappa) for c in d.samples]
    Br = _mat_vec(B, r)
    tau = [y[i] + Br[i] * load_sign for i in range(d.n_states)]
    if d.history:  # A y_p(0): the particular solution's earlier steps are not zero
        A = _matrix_series(d.A.subs(xi, 0), prec, K)
        y0 = [_history_series(d, q, up, prec, K, y[0].const(1), to_kappa) for q in d.states]
        Ay = _mat_vec(A, y0)
        return [tau[i] - Ay[i] for i in range(d.n_states)]
    if d.n_states > 2:  # A y_p(0) with y_p(0) = (0, 0, 1): the last column of A
        A = _matrix_series(d.A.subs(xi, 0), prec, K)
        tau = [tau[i] - A[i][2] for i in range(d.n_states)]
    return tau


def _from_kappa(c: sp.Expr) -> sp.Expr:
    return sp.factor(sp.expand(sp.sympify(c).subs(kappa, sp.I * nu)))


def _precisions(start: int = 4) -> tuple:
    """The series precisions tried for a leading term, from ``start`` up to ``MAX_POWER + 1``.

    A term below the precision is exact at any precision, so starting higher finds the same
    leading term; it only saves the lower attempts when a bound on its power is known."""
    start = min(max(start, 4), MAX_POWER + 1)
    return (start, *(p for p in (7, MAX_POWER + 1) if p > start))


def _lte_leading(series_of, d: DerivedMethod, start: int = 4) -> dict:
    for prec in _precisions(start):
        tau = series_of(d, prec)
        # a history state's row is the shift, exact: its error is the earlier step's
        own = [i for i, q in enumerate(d.states) if not state_label(q)[1]]
        lead = [(_from_kappa(c), p) for c, p in (tau[i].leading() for i in own)]
        if all(p is not None for _, p in lead):
            return dict(zip([d.states[i] for i in own], lead))
    raise ValueError(f"{d.name}: local truncation error vanishes to O(dt**{MAX_POWER})")


def lte_homogeneous(d: DerivedMethod) -> dict:
    """Leading terms of the local truncation error of the homogeneous solution (Table 1).

    Returns
    -------
    dict
        ``{"u": (coefficient, power), "v": (coefficient, power)}`` (and ``"a"``
        for a three-state method): ``tau ~ coefficient * dt**power`` at
        ``t_n = 0``, ``y(0) = [u0, v0(, -omega**2 u0)]``; coefficients in
        ``omega``, ``u0``, ``v0`` (and ``beta``, ``gamma``: for the symbolic
        Newmark family the generic leading term).
    """
    return _lte_leading(_lte_homogeneous_series, d)


def lte_particular(d: DerivedMethod) -> dict:
    """Leading terms of the local truncation error of the particular solution (Table 2).

    The particular solution is eq. (9) (``f = exp(I nu t)``, ``y_p(0) = 0``;
    a three-state method's ``a_p(0) = 1``), ``L_0 = B r_0`` with the method's
    samples. Same layout as :func:`lte_homogeneous`; coefficients in ``omega``
    and ``nu``.
    """
    try:  # its power is usually the homogeneous one's or below (the homogeneous series is cheaper)
        start = min(p for _, p in lte_homogeneous(d).values()) + 1
    except ValueError:
        start = 4
    return _lte_leading(_lte_particular_series, d, start)


# --- the order from the characteristic recurrence (any number of states) ---------------


@per_derivation
def _recurrence_series(d: DerivedMethod, prec: int) -> list:
    """Residuals of ``P(E) q_n = (forcing)`` for the exact ``q = u, v``, over ``dt``, to ``O(dt**prec)``.

    By Cayley-Hamilton every component of ``y_{n+1} = A y_n + B r_n`` obeys
    ``sum_k p_k y_{n+k} = sum_k p_k sum_{j<k} A^(k-1-j) B r_{n+j}``, ``p_k`` the
    coefficients of the resonance polynomial: a linear multistep form of the
    method that does not depend on what the extra states mean. The residual of
    the exact solution is ``O(dt**(k+2))`` for a method of order ``k`` (the
    two-state trapezoidal rule: ``dt**4``); divided by ``dt`` it has the
    one-step LTE's convention (order ``k`` iff ``O(dt**(k+1))``).
    Returns ``[hom_u, hom_v, part_u, part_v]`` (homogeneous with ``u0, v0``;
    particular with ``f = exp(I nu t)``, coefficients in ``kappa``).
    """
    n = d.n_states
    P = ch.char_poly(d, False)
    pk = ch.x_coeffs(P)
    K = ch.field(d, omega, u0, v0, kappa, *d.params, parts=("A", "B", "samples"))
    to_kappa = {nu: -sp.I * kappa}
    p_series = [Taylor.of(_in_dt(c), dt, prec + 1, K) for c in pk]
    uh, _ = homogeneous_solution(dt)
    up, _ = particular_solution(dt)
    t = sp.Symbol("t")
    hom_state = _exact_state(d, uh.subs(dt, t), t)[:2]
    part_state = _exact_state(d, up.subs(dt, t), t)[:2]
    out = []
    for comp in hom_state:
        acc = None
        for k, pser in enumerate(p_series):
            term = pser * trig_series(comp.subs(t, k * dt), dt, prec + 1, K)
            acc = term if acc is None else acc + term
        out.append(acc)
    # forcing: A^m B r_0 for m < n, r_0 = [exp(kappa s_j dt)], x = exp(kappa dt)
    A = _matrix_series(d.A.subs(xi, 0), prec + 1, K)
    B = _matrix_series(d.B.subs(xi, 0), prec + 1, K)
    r = [trig_series(sp.exp(sp.I * nu * c * dt), dt, prec + 1, K, to_kappa) for c in d.samples]
    X = trig_series(sp.exp(sp.I * nu * dt), dt, prec + 1, K, to_kappa)
    w = [_mat_vec(B, r)]
    for _ in range(1, n):
        w.append(_mat_vec(A, w[-1]))
    one = X.const(1)
    xpow = [one]
    for _ in range(1, n):
        xpow.append(xpow[-1] * X)
    for i, comp in enumerate(part_state):
        acc = None
        for k, pser in enumerate(p_series):
            lhs = trig_series(comp.subs(t, k * dt), dt, prec + 1, K, to_kappa)
            rhs = None
            for j in range(k):
                term = xpow[j] * w[k - 1 - j][i]
                rhs = term if rhs is None else rhs + term
            term = pser * (lhs if rhs is None else lhs - rhs)
            acc = term if acc is None else acc + term
        out.append(acc)
    return [s.shift(-1).truncate(prec) for s in out]


def _recurrence_leading(d: DerivedMethod, start: int = 4) -> list:
    for prec in _precisions(start):
        tau = _recurrence_series(d, prec)
        lead = [t.leading() for t in tau]
        if all(p is not None for _, p in lead):
            return lead
    raise ValueError(f"{d.name}: recurrence residual vanishes to O(dt**{MAX_POWER})")


def recurrence_order(d: DerivedMethod) -> int:
    """The order of ``u`` and ``v`` from the characteristic recurrence (:func:`_recurrence_series`)."""
    return min(p for _, p in _recurrence_leading(d)) - 1


def displacement_order(d: DerivedMethod) -> int:
    """The order of ``u`` alone: its characteristic recurrence (:func:`_recurrence_series`), homogeneous
    and particular, undamped, generic parameters; independent of what the other states mean.

    At least :func:`order_of_accuracy`, and higher where another state limits that: the leapfrog
    forms of central differences carry ``v_n = (u_n - u_{n-1})/dt``, a first-order velocity at
    ``t_n``, with the displacements of the second-order central difference method.
    """
    # two states: at least the one-step order k, so the residual's terms start at dt**(k + 1)
    start = order_of_accuracy(d) + 2 if d.n_states == 2 else 4
    hom_u, _, part_u, _ = _recurrence_leading(d, start)
    return min(hom_u[1], part_u[1]) - 1


#: how the order of accuracy is defined, by number of states
ORDER_DEFINITION = {
    2: "one-step local truncation error of (u, v), homogeneous and particular",
    3: (
        "u and v from the characteristic recurrence P(E) y_n = (forcing) (Cayley-Hamilton), homogeneous and "
        "particular; independent of what the extra state means (the one-step LTE of a is reported, "
        "but a need not approximate u''(t_n): generalized-alpha's a_n approximates u'' at a shifted time)"
    ),
}


def order_definition(d: DerivedMethod) -> str:
    return ORDER_DEFINITION[2 if d.n_states == 2 else 3]


def order_of_accuracy(d: DerivedMethod) -> int:
    """``k`` with ``tau = O(dt**(k+1))`` for both parts and both components (generic parameters).

    Two states: the one-step LTE of ``u`` and ``v`` (Tables 1-2). More states:
    :func:`recurrence_order`, from ``u`` and ``v`` (an extra state such as
    generalized-alpha's ``a`` is an auxiliary variable; its one-step LTE with
    ``a = u''`` may be lower without limiting ``u`` and ``v``).
    """
    if d.n_states > 2:
        return recurrence_order(d)
    powers = [p for part in (lte_homogeneous(d), lte_particular(d)) for _, p in part.values()]
    return min(powers) - 1


def _order_series(d: DerivedMethod, prec: int) -> list:
    """The series whose coefficients of ``dt**j``, ``j <= k``, vanish iff the order is at least ``k``."""
    if d.n_states > 2:
        return _recurrence_series(d, prec)
    return _lte_homogeneous_series(d, prec) + _lte_particular_series(d, prec)


def _monomial_equations(coeff: sp.Expr, params: tuple) -> list:
    """The equations in ``params`` that make ``coeff`` vanish for all ``u0, v0, omega, nu``."""
    coeff = sp.together(sp.expand(coeff))
    num, _ = sp.fraction(coeff)
    num = sp.expand(num)
    if num == 0:
        return []
    gens = [g for g in (u0, v0, omega, nu, kappa) if num.has(g)]
    if not gens:
        return [num]
    return [sp.expand(c) for c in sp.Poly(num, *gens).coeffs()]


def _admissible(d: DerivedMethod, sol: dict) -> bool:
    """No parameter set to a number outside its range (generalized-alpha: ``rho_inf = -1`` is not a member)."""
    for p in d.parameters:
        v = sol.get(p.symbol)
        if v is not None and sp.sympify(v).is_number and not p.admits(v):
            return False
    return True


def homogeneous_order_equations(d: DerivedMethod, k: int) -> list:
    """The equations in the parameters for a homogeneous LTE ``O(dt**(k+1))`` (Table 1): every
    coefficient of ``dt**j``, ``j <= k``, zero for all ``u0, v0, omega``. Empty: order ``k`` holds."""
    tau = _lte_homogeneous_series(d, k + 2)
    return [e for t in tau for j in range(k + 1) for e in _monomial_equations(t.expr(j), tuple(d.params))]


@per_derivation
def homogeneous_order_conditions(d: DerivedMethod, max_order: int) -> list:
    """:func:`order_conditions` of the homogeneous LTE alone (eq. 8, Table 1): the order of ``A``."""
    return _order_conditions(d, _lte_homogeneous_series(d, max_order + 2), max_order)


@per_derivation
def order_conditions(d: DerivedMethod, max_order: int = 6) -> list:
    """Parameter values for each order of accuracy, from the LTE (the Newmark family).

    Order ``k`` needs every LTE coefficient of ``dt**j``, ``j <= k``, to vanish
    (homogeneous and particular, both components, all ``u0, v0, omega, nu``).

    Returns
    -------
    list of ``(k, solutions)``
        ``solutions`` a list of ``{param: value}`` dicts (empty dict: no
        condition), values outside a parameter's range dropped; the list
        stops at the first order with no solution.
        Empty for methods without parameters.
    """
    if not d.params:
        return []
    return _order_conditions(d, _order_series(d, max_order + 2), max_order)


def _order_conditions(d: DerivedMethod, tau: list, max_order: int) -> list:
    """The solutions order by order of the equations that the coefficients of ``tau`` vanish."""
    params = tuple(d.params)
    solutions = [{}]
    out = []
    for k in range(0, max_order + 1):
        eqs = [e for t in tau for e in _monomial_equations(t.expr(k), params)]
        new = []
        for sol in solutions:
            sub = [sp.expand(e.subs(sol)) for e in eqs]
            sub = [e for e in sub if e != 0]
            if not sub:
                new.append(sol)
                continue
            for s in sp.solve(sub, [p for p in params if p not in sol], dict=True):
                merged = {**{p: sp.simplify(v.subs(s)) for p, v in sol.items()}, **s}
                if merged not in new and _admissible(d, merged):
                    new.append(merged)
        solutions = new
        if k >= 1:
            out.append((k, [dict(sorted(s.items(), key=lambda kv: kv[0].name)) for s in solutions]))
        if not solutions:
            break
    return out

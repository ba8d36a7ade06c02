"""Exact checks a derivation must pass before ``make derive`` writes anything.

They guard the generator itself (as ACTS's stepper generator does): each is an
exact SymPy identity on the derived ``A`` and ``B`` (eqs. 10-11), for a state
``(u, v)`` or ``(u, v, a)``, and a failure stops the derivation with a
:class:`DerivationCheckError` naming the method.

For a state with the acceleration, a *consistent* state is one in
equilibrium, ``a = f - 2 xi omega v - omega**2 u`` (the kernels start from
one at ``t = 0``); the checks feed such states. A history state ``u_k`` of a
multistep method is consistent when it is the solution ``k`` steps back (its
Taylor polynomial in ``dt`` where the solution is not a polynomial). A
method's start-up steps pass the same checks as its own step.
"""

from __future__ import annotations

import sympy as sp

from postint.symbolic import symbols as S
from postint.symbolic.methods.derived import DerivedMethod, exact_zero, state_label


class DerivationCheckError(RuntimeError):
    """A derived scheme failed one of the exact checks."""


def _zero(expr) -> bool:
    return exact_zero(expr)


#: the Taylor degree in dt of a consistent history state (its step's entries divide by dt**2 at most)
HISTORY_DEGREE = 5


def _consistent(d: DerivedMethod, u, v, F, w, x=None) -> sp.Matrix:
    """The state ``[u, v]`` or ``[u, v, a]`` with ``a`` from equilibrium under the force F;
    a history state ``u_k`` (``v_k``, ``a_k``) is the solution through ``(u, v)`` at
    ``-k x``: exact where it is a polynomial (``omega = 0``, or the static ``v = 0``),
    else its Taylor polynomial of degree :data:`HISTORY_DEGREE`."""
    if not d.history:
        y = [u, v]
        if d.n_states == 3:
            y.append(F - 2 * S.xi * w * v - w**2 * u)
        return sp.Matrix(y)
    x = S.dt if x is None else x
    derivs = [u, v, F - 2 * S.xi * w * v - w**2 * u]  # u, u', u'' at t_n
    while len(derivs) < HISTORY_DEGREE + 3:
        derivs.append(sp.expand(-2 * S.xi * w * derivs[-1] - w**2 * derivs[-2]))
    y = []
    for q in d.states:
        base, lag = state_label(q)
        b = "uva".index(base)
        y.append(sum(derivs[b + j] * (-lag * x) ** j / sp.factorial(j) for j in range(HISTORY_DEGREE + 1)))
    return sp.Matrix(y)


def _step(d: DerivedMethod, y, F, A=None, B=None) -> sp.Matrix:
    """One step from ``y`` under the constant force ``F`` (every sample equal to F)."""
    A = d.A if A is None else A
    B = d.B if B is None else B
    return A * y + B * sp.ones(B.shape[1], 1) * F


def _fail(d, what, i, residual):
    label = d.states[i]
    raise DerivationCheckError(f"{d.name}: {what} (row {label}: residual {sp.simplify(residual)})")


def _steps(d: DerivedMethod):
    """``(A, B, what)`` of the method's step and of each start-up step."""
    yield d.A, d.B, ""
    for i, st in enumerate(d.startup):
        yield st.A, st.B, f" (start-up step {i})"


def static_fixed_point(d: DerivedMethod) -> None:
    """A constant force F has the static solution ``u = F/omega**2, v = 0`` (and ``a = 0``)
    as a fixed point: ``A y* + B [F, ..., F] = y*``."""
    F = sp.Symbol("F")
    w = S.Omega / S.dt
    ystar = _consistent(d, F / w**2, 0, F, w)  # a = F - omega**2 (F/omega**2) = 0
    for A, B, what in _steps(d):
        for i, e in enumerate(_step(d, ystar, F, A, B) - ystar):
            if not _zero(e):
                _fail(d, "the static solution is not a fixed point" + what, i, e)


def _at_zero(e, x):
    v = e.subs(x, 0)
    if v.has(sp.nan, sp.zoo, sp.oo, -sp.oo):
        v = sp.limit(e, x, 0)
    return v


def free_fall(d: DerivedMethod) -> None:
    """With omega = 0 a constant force F is integrated exactly from any (consistent) state:
    ``u = u0 + v0 dt + F dt**2/2``, ``v = v0 + F dt`` (and ``a = F``).

    A method the registry declares first order (``expected={"order": 1}``: the leapfrog forms
    whose velocity is a backward difference, backward Euler) integrates ``v`` exactly and ``u``
    with an error ``c F dt**2`` (``c`` a nonzero number), and nothing else."""
    F = sp.Symbol("F")
    y0 = _consistent(d, S.u0, S.v0, F, 0)
    exact = _consistent(d, S.u0 + S.v0 * S.dt + F * S.dt**2 / 2, S.v0 + F * S.dt, F, 0)
    first_order = d.expected.get("order") == 1
    for A, B, what in _steps(d):
        A0 = A.applyfunc(lambda e: _at_zero(e, S.Omega))
        B0 = B.applyfunc(lambda e: _at_zero(e, S.Omega))
        for i, e in enumerate(_step(d, y0, F, A0, B0) - exact):
            if _zero(e):
                continue
            c = sp.cancel(e / (F * S.dt**2))
            if first_order and d.states[i] == "u" and c.is_number and not _zero(c):
                continue
            _fail(d, "with omega = 0 a constant force is not integrated exactly" + what, i, e)


def _laurent(expr, x, upto: int) -> dict:
    """``{k: c_k}`` with ``expr = sum_k c_k x**k`` near ``x = 0``, for every ``k < upto``
    (``expr`` a rational function of ``x``): exact, by division of the coefficient lists."""
    num, den = sp.fraction(sp.cancel(sp.together(expr)))

    def coefficients(p):
        cs = list(reversed(sp.Poly(sp.expand(p), x).all_coeffs()))
        k = 0
        while k < len(cs) and _zero(cs[k]):
            k += 1
        return k, cs[k:]

    a, P = coefficients(num)
    if not P:
        return {}
    b, Q = coefficients(den)
    out, series = {}, []
    for j in range(upto - (a - b)):
        s = (P[j] if j < len(P) else 0) - sum(Q[i] * series[j - i] for i in range(1, min(j, len(Q) - 1) + 1))
        series.append(sp.cancel(s / Q[0]))
        out[a - b + j] = series[-1]
    return out


def _series_of(entries: list, x, upto: int) -> dict:
    """``{k: c_k}`` of ``sum_i w_i e_i`` for ``entries = [(w_i, e_i)]``, ``w_i`` free of ``x``."""
    out: dict = {}
    for w, e in entries:
        for k, c in _laurent(e, x, upto).items():
            out[k] = out.get(k, 0) + w * c
    return out


def consistency(d: DerivedMethod) -> None:
    """Consistency as ``dt -> 0`` with ``omega`` fixed, for any number of states.

    From a consistent state ``y = [u, v(, a)]`` under a constant force ``F``
    (``a = F - 2 xi omega v - omega**2 u``), one step

    1. reproduces the state to O(dt): ``A y + B F - y -> 0`` (for a state
       ``(u, v)`` this is ``A -> I`` with ``B -> 0``);
    2. advances displacement and velocity to first order:
       ``(u_1 - u)/dt -> v`` and ``(v_1 - v)/dt -> a``.

    For a state ``(u, v, a)`` the a-row of ``A`` need not tend to the
    identity's. With ``p = lim A[a, a]`` (dt -> 0):

    3. if ``p = 1`` the acceleration is a slow state and must be advanced to
       first order as well, ``(a_1 - a)/dt -> da/dt = -2 xi omega a - omega**2 v``
       (a method that never updates ``a`` fails here);
    4. otherwise it is slaved to equilibrium (generalized-alpha:
       ``p = -alpha_m/(1 - alpha_m)``): an inconsistent ``a`` must not grow,
       ``|p| <= 1`` (at the parameters' defaults where ``p`` has parameters).

    A method the registry declares to ignore damping (``expected={"damping": "ignored"}``) must
    have no ``xi`` in its step and is held to the undamped equation.
    """
    if d.history:
        for A, B, what in _steps(d):
            _consistency_history(d, A, B, what)
        return
    F, u, v = sp.symbols("F u v")
    w, x = S.omega, S.dt
    if d.expected.get("damping") == "ignored":
        # a method that integrates u'' + omega**2 u = f whatever xi (OpenSees' CentralDifferenceNoDamping):
        # consistent with the undamped equation, and its step has no xi
        if any(S.xi in e.free_symbols for e in list(d.A) + list(d.B)):
            raise DerivationCheckError(f"{d.name}: declared to ignore damping, but its step depends on xi")
        d = DerivedMethod(name=d.name, states=d.states, parameters=d.parameters, A=d.A, B=d.B, samples=d.samples)
        y = _consistent(d, u, v, F, w).subs(S.xi, 0)
        rates = {0: v, 1: F - w**2 * u}
    else:
        y = _consistent(d, u, v, F, w)
        rates = None
    sub = {S.Omega: w * x}
    rates = rates or {0: v, 1: F - 2 * S.xi * w * v - w**2 * u}
    if d.n_states == 3:
        p = _laurent(d.A[2, 2].subs(sub), x, 1)
        if any(k < 0 and not _zero(c) for k, c in p.items()):
            raise DerivationCheckError(f"{d.name}: A[a, a] is unbounded as dt -> 0")
        p = p.get(0, sp.Integer(0))
        if _zero(p - 1):
            rates[2] = -2 * S.xi * w * y[2] - w**2 * v
        else:
            p_default = sp.cancel(p.subs(d.defaults()))
            if p_default.free_symbols or not bool(sp.Abs(p_default) <= 1):
                raise DerivationCheckError(
                    f"{d.name}: an inconsistent acceleration grows as dt -> 0: lim A[a, a] = {sp.factor(p)}"
                    + (f" = {p_default} at the defaults" if d.parameters else "")
                )
    for i in range(d.n_states):
        entries = [(y[j], d.A[i, j].subs(sub)) for j in range(d.n_states)]
        entries += [(F, d.B[i, l].subs(sub)) for l in range(d.B.shape[1])]
        entries.append((-y[i], sp.Integer(1)))
        rate = rates.get(i)
        upto = 1 if rate is None else 2
        _check_advance(d, d.states[i], _series_of(entries, x, upto), rate, upto)  # of y1[i] - y[i]


def _check_advance(d: DerivedMethod, q: str, series: dict, rate, upto: int, what: str = "") -> None:
    """The series ``{k: coefficient of dt**k}`` of ``y_1[q] - y[q]`` from a consistent state is
    ``rate dt + O(dt**2)`` (``upto = 2``), or ``O(dt)`` (``upto = 1``, ``rate`` None), or a
    DerivationCheckError naming the state and the first term that is not."""
    for k in sorted(set(series) | ({1} if rate is not None else set())):
        c = series.get(k, 0) - (rate if k == 1 and rate is not None else 0)
        if k < upto and not _zero(c):
            if k < 1:
                why = f"a consistent state's {q} is not reproduced as dt -> 0 (dt**{k} term)"
            else:
                why = f"d{q}/dt does not tend to the equation of motion's as dt -> 0"
            raise DerivationCheckError(f"{d.name}: {why}{what}: {sp.factor(c)}")


def _consistency_history(d: DerivedMethod, A, B, what: str) -> None:
    """:func:`consistency` for a state with history (u_k, v_k, ...: the solution k steps
    back, :func:`_consistent`): every row but the acceleration's advances to first
    order, ``(y_1 - y)/dt -> y'``; the acceleration is slaved to equilibrium (its
    column may be zero, as in Houbolt's step) or advanced like the others when
    ``lim A[a, a] = 1``."""
    F, u, v = sp.symbols("F u v")
    w, x = S.omega, S.dt
    y = _consistent(d, u, v, F, w)
    sub = {S.Omega: w * x}
    acc = F - 2 * S.xi * w * v - w**2 * u
    derivative = {"u": v, "v": acc, "a": -2 * S.xi * w * acc - w**2 * v}
    y1 = (A.subs(sub) * y + B.subs(sub) * sp.ones(B.shape[1], 1) * F)
    for i, q in enumerate(d.states):
        base, lag = state_label(q)
        rate = derivative[base]
        if q == "a":
            p = _laurent(A[i, i].subs(sub), x, 1)
            if any(k < 0 and not _zero(c) for k, c in p.items()):
                raise DerivationCheckError(f"{d.name}: A[a, a] is unbounded as dt -> 0{what}")
            if not _zero(p.get(0, sp.Integer(0)) - 1):
                rate = None  # slaved to equilibrium: reproduced to O(dt) only
        upto = 1 if rate is None else 2
        _check_advance(d, q, _laurent(sp.expand(y1[i] - y[i]), x, upto), rate, upto, what)


def newmark_parameters(d: DerivedMethod) -> dict:
    """The beta and gamma of a Newmark-family scheme, read off its load matrix.

    With ``r = [f_n, f_{n+1}]`` (eq. 14), ``B[0,1] -> beta*dt**2`` and
    ``B[1,1] -> gamma*dt`` as ``Omega -> 0`` (undamped).
    """
    B0 = d.B.subs(S.xi, 0)
    beta = sp.simplify(sp.limit(B0[0, 1] / S.dt**2, S.Omega, 0))
    gamma = sp.simplify(sp.limit(B0[1, 1] / S.dt, S.Omega, 0))
    return {"beta": beta, "gamma": gamma}


def expected_parameters(d: DerivedMethod) -> None:
    """Each Newmark member (state ``(u, v)``, samples ``f_n, f_{n+1}``) has the beta and
    gamma the registry says (read back from B by :func:`newmark_parameters`)."""
    # "order": free_fall and the analysis; "damping": consistency
    expected = {k: v for k, v in d.expected.items() if k not in ("order", "damping")}
    if not expected:
        return
    unknown = sorted(set(expected) - {"beta", "gamma"})
    if unknown:
        raise DerivationCheckError(f"{d.name}: no check for the expected values {unknown}")
    if d.n_states != 2 or tuple(d.samples) != (0, 1):
        raise DerivationCheckError(
            f"{d.name}: expected Newmark parameters, but the states are {d.states} and the samples {d.samples}, "
            "not (u, v) with f_n, f_n+1"
        )
    got = newmark_parameters(d)
    for key, want in expected.items():
        if not _zero(got[key] - sp.sympify(want)):
            raise DerivationCheckError(f"{d.name}: derived {key} = {got[key]}, the registry says {want}")


ALL_CHECKS = (static_fixed_point, free_fall, consistency, expected_parameters)


def run_checks(d: DerivedMethod) -> None:
    """Run every check; raise :class:`DerivationCheckError` on the first failure."""
    for check in ALL_CHECKS:
        check(d)

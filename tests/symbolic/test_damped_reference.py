"""Every registered method against the exact damped solution, by exact series in dt.

Independent of the derivation: the reference is the exact solution of
``u'' + 2 xi omega u' + omega**2 u = f`` (eq. 4) written from its Taylor
coefficients, ``u^(j+2)(0) = -2 xi omega u^(j+1)(0) - omega**2 u^(j)(0)`` (the
series of the matrix exponential of the first-order system), not from any
interpolant or quadrature rule. For each method of ``derivations/registry.py``
its record ``generated/derived/<m>.json`` gives ``A``, ``B``, the samples, the
states and the order k, and with xi, omega and the forcing rate kappa symbolic:

- homogeneous part: ``y(dt) - A y(0) = O(dt**(k+1))`` for ``y`` the exact
  damped free solution from ``(u0, v0)``;
- forced part, ``f = exp(kappa t)``: ``y_p(dt) - A y_p(0) - B r = O(dt**(k+1))``
  for the exact particular solution ``u_p = exp(kappa t) / P``,
  ``P = kappa**2 + 2 xi omega kappa + omega**2``, and ``r`` the samples of f
  (the sign of ``B r`` as in eq. 10; erratum sec4-lte-sign);

and the ``dt**(k+1)`` term is not zero for every state (the order is not
understated). States are labelled ``u`` (u), ``v`` (u'), ``a`` (u'', for a method
that carries the acceleration; it starts from equilibrium), and a history state ``x_k``
is the same ``k`` steps back (``u_2`` is ``u(t - 2 dt)``): its exact value at ``t_n = 0`` is
a series in dt too, and its row (the shift, new ``x_k`` = old ``x_{k-1}``) must have no
error at all; the record gives powers for ``u``, ``v`` and ``a`` only. The negative
controls show that the test discriminates: a damping term changed in A, and
PI3 derived with its damping velocity interpolated linearly (consistent, and
exact when undamped), both fail it.
"""

from __future__ import annotations

import functools
import json

import pytest
import sympy as sp
from repo_paths import ROOT

from derivations.registry import METHODS
from postint.symbolic import symbols as S

DERIVED = ROOT / "generated" / "derived"

dt, omega, xi = S.dt, S.omega, S.xi
kappa = sp.Symbol("kappa")
U0, V0 = sp.symbols("U0 V0")
#: the derivative each state label stands for
DERIVATIVE = {"u": 0, "v": 1, "a": 2}


def record(name: str) -> dict:
    path = DERIVED / f"{name}.json"
    if not path.exists():
        pytest.fail(f"{path} is missing: run `make derive`")
    return json.loads(path.read_text())


def state_parts(label: str) -> tuple:
    """``(derivative, lag)`` of a state label: ``"v"`` is ``(1, 0)``, ``"u_2"`` is ``(0, 2)``."""
    base, _, lag = label.partition("_")
    return DERIVATIVE[base], int(lag) if lag else 0


def states_of(rec: dict) -> tuple:
    states = tuple(rec.get("states", ("u", "v")))
    unknown = [s for s in states if s.partition("_")[0] not in DERIVATIVE or not (s.partition("_")[2] or "0").isdigit()]
    assert not unknown, f"{rec['method']}: unknown state labels {unknown}"
    return states


def matrices(rec: dict):
    """A, B (in dt, omega, xi and the method's parameters) and the samples, from a record."""
    A = sp.Matrix([[S.parse(e) for e in row] for row in rec["A"]]).subs(S.Omega, omega * dt)
    B = sp.Matrix([[S.parse(e) for e in row] for row in rec["B"]]).subs(S.Omega, omega * dt)
    return A, B, [S.parse(c) for c in rec["samples"]]


# ------------------------------------------------------------------ truncated power series in dt
#
# The coefficients are polynomials in omega, xi, kappa, U0 and V0 over the field of the method's
# parameters (rational functions over QQ, or over the number field of irrational constants such as a
# Gauss rule's sqrt(3)): SymPy's sparse polynomials, whose arithmetic and zero test are exact and
# need no simplification of expression trees. dt is the series variable.

RING_SYMBOLS = (dt, omega, xi, kappa, U0, V0)


class Series:
    """The exact arithmetic of :func:`lte` for the entries of ``parts`` (matrices, lists, expressions)."""

    def __init__(self, *parts):
        exprs = [sp.sympify(e) for p in parts for e in (p if isinstance(p, (list, tuple, sp.MatrixBase)) else [p])]
        self.params = sorted(set().union(*(e.free_symbols for e in exprs)) - set(RING_SYMBOLS), key=lambda s: s.name)
        constants = sorted({p for e in exprs for p in e.atoms(sp.Pow) if p.is_number and not p.is_Rational},
                           key=sp.default_sort_key)
        ground = sp.QQ.algebraic_field(*constants) if constants else sp.QQ
        self.G = ground.frac_field(*self.params) if self.params else ground
        self.R = self.G[RING_SYMBOLS].ring
        self.zero, self.one = self.R.zero, self.R.one
        # an expression is read over ZZ with each irrational constant (a radical) as a generator of its
        # own, in the field of everything; the constants' values in the number field are found once each
        # (SymPy otherwise finds every coefficient's, sqrt(21)*sqrt(7 - 2*sqrt(7))/42, by a field
        # isomorphism of its own: seconds each)
        dums = [sp.Dummy(f"r{i}") for i in range(len(constants))]
        self.dummy_of = dict(zip(constants, dums))
        self.everything = sp.ZZ.frac_field(*RING_SYMBOLS, *self.params, *dums)
        self.values = [self.G.from_sympy(q) for q in self.params] + [self.G.from_sympy(a) for a in constants]

    def _ring(self, p):
        """A polynomial of the field of everything as one of R (the parameters and the constants into
        the coefficients)."""
        n, out = len(RING_SYMBOLS), {}
        for monom, c in p.terms():
            g = self.G.convert(int(c))
            for v, k in zip(self.values, monom[n:]):
                if k:
                    g = g * v**k
            key = monom[:n]
            out[key] = out.get(key, self.G.zero) + g
        return self.R.from_dict({k: v for k, v in out.items() if v})

    def element(self, expr):
        """``(numerator, denominator)`` of an expression, polynomials of R."""
        F = self.everything
        # numerator and denominator read apart: the fraction need not be in lowest terms (series()
        # cancels powers of dt), and reading it whole would cost a multivariate gcd
        n, d = (F.from_sympy(part.xreplace(self.dummy_of)) for part in sp.fraction(sp.sympify(expr)))
        return self._ring(F.numer(n) * F.denom(d)), self._ring(F.denom(n) * F.numer(d))

    def constant(self, expr):
        """A number (or a function of the parameters only) as a constant polynomial of R."""
        return self.R.ground_new(self.G.from_sympy(sp.sympify(expr)))

    def series(self, expr, n: int, shift: int = 0) -> list:
        """The coefficients of dt**0 ... dt**(n-1) of ``dt**shift * expr`` (analytic at dt = 0)."""
        num, den = self.element(expr)
        a, b = self._by_power(num, shift), self._by_power(den, 0)
        m = min(b)
        assert all(k >= m for k in a), f"{expr} times dt**{shift} has a pole at dt = 0"
        a = {k - m: c for k, c in a.items()}
        b = {k - m: c for k, c in b.items()}
        assert b[0].is_ground, f"{expr}: the denominator at dt = 0, {b[0].as_expr()}, is not a constant of the parameters"
        inv = self.R.domain.quo(self.R.domain.one, b[0].LC)
        out = []
        for k in range(n):
            s = a.get(k, self.zero) - sum((b[j] * out[k - j] for j in range(1, k + 1) if j in b), self.zero)
            out.append(s * inv)
        return out

    def _by_power(self, p, shift: int) -> dict:
        """``{k: coefficient of dt**k}`` of ``dt**shift * p`` (dt-free polynomials of R)."""
        out = {}
        for monom, coeff in p.terms():
            out.setdefault(monom[0] + shift, {})[(0,) + monom[1:]] = coeff
        return {k: self.R.from_dict(terms) for k, terms in out.items()}


def nonzero(c) -> bool:
    return bool(c)


def shown(c):
    """A coefficient as an expression, factored, for a message."""
    return sp.factor(c.as_expr())


def mul(p: list, q: list) -> list:
    return [sum((p[j] * q[k - j] for j in range(k + 1)), p[0].ring.zero) for k in range(len(p))]


def add(*ps) -> list:
    return [sum(c[1:], c[0]) for c in zip(*ps)]


def scale(c, p: list) -> list:
    return [c * x for x in p]


def exp_series(rate, n: int) -> list:
    """exp(rate * dt): ``rate`` a polynomial of R."""
    out = [rate.ring.one]
    while len(out) < n:
        out.append(out[-1] * rate.ring.domain.quo(rate.ring.domain.one, rate.ring.domain.convert(len(out))) * rate)
    return out


def taylor_free(S_, n: int, z) -> list:
    """u(0), u'(0), u''(0), ... of the free solution from (U0, V0) at damping ratio ``z`` (in R)."""
    w = S_.R(omega)
    c = [S_.R(U0), S_.R(V0)]
    while len(c) < n:
        c.append(-2 * z * w * c[-1] - w**2 * c[-2])
    return c


# ------------------------------------------------------------------ the local truncation errors


def lte(A, B, samples, states, n: int, z=xi, forced: bool = True) -> dict:
    """Series (n terms) of the homogeneous and the (P-scaled) forced local truncation error, per state,
    against the exact solution at damping ratio ``z`` (symbolic by default; 0 for an undamped scheme).

    Worked out on the states scaled by ``dt**d`` (d the derivative of the state: ``D A D**-1``,
    ``D B``), where no entry has a pole at ``dt = 0`` (a multistep method's v and a are differences
    of displacements over dt, dt**2), then scaled back: the error of the state at dt**(j - d) is
    that of the scaled state at dt**j, and a term below dt**0 (an inconsistent scheme) fails here.
    The coefficients are polynomials of :class:`Series` (exact; ``bool(c)`` is the zero test).
    ``forced=False``: the homogeneous part alone, in the field of A's entries (B and the samples may
    hold a number field A does not: a Pade member's Lobatto nodes)."""
    ar = Series(A, B, list(samples)) if forced else Series(A)
    R = ar.R
    z = R(z)
    parts = [state_parts(s) for s in states]
    top = max(d for d, _ in parts)
    m = n + top
    sA = [[ar.series(A[i, j], m, parts[i][0] - parts[j][0]) for j in range(A.shape[1])] for i in range(A.shape[0])]
    sB = [[ar.series(B[i, j], m, parts[i][0]) for j in range(B.shape[1])] for i in range(B.shape[0])] if forced else []
    c = taylor_free(ar, m + top, z)
    K = R(kappa)

    def scaled(d, coeffs):  # dt**d times a series in dt
        return ([ar.zero] * d + list(coeffs))[:m]

    def free_at(d, shift):  # dt**d u^(d)(shift * dt) of the free solution
        return scaled(d, [c[d + j] * ar.constant(sp.Integer(shift) ** j / sp.factorial(j)) for j in range(m)])

    def forced_at(d, shift):  # dt**d P y_p^(d)(shift * dt) = dt**d kappa**d exp(kappa shift dt)
        return scaled(d, scale(K**d, exp_series(K * shift, m)))

    hom, part_forced = {}, {}
    P = K**2 + 2 * z * R(omega) * K + R(omega) ** 2
    r = [exp_series(K * ar.constant(cj), m) for cj in samples] if forced else []
    old_free = [free_at(d, -lag) for d, lag in parts]  # y_j(0): x_k is k steps back, at -k dt
    old_forced = [forced_at(d, -lag) for d, lag in parts]
    for i, s in enumerate(states):
        d, lag = parts[i]
        h = add(free_at(d, 1 - lag), *[scale(-1, mul(sA[i][j], old_free[j])) for j in range(len(states))])
        parts_i = [("homogeneous", h)]
        if forced:
            # P * (y_p(dt) - A y_p(0) - B r), y_p^(m) = kappa**m exp(kappa t) / P
            f = add(forced_at(d, 1 - lag), *[scale(-1, mul(sA[i][j], old_forced[j])) for j in range(len(states))],
                    *[scale(-P, mul(sB[i][j], r[j])) for j in range(len(samples))])
            parts_i.append(("forced", f))
            part_forced[s] = f[d:d + n]
        for part, cs in parts_i:
            low = [j - d for j in range(d) if nonzero(cs[j])]
            assert not low, f"{part} {s}: a dt**{low[0]} error term (inconsistent)"
        hom[s] = h[d:d + n]
    return {"homogeneous": hom, "forced": part_forced} if forced else {"homogeneous": hom}


def order_problems(A, B, samples, states, order: int, z=xi, forced: bool = True) -> list:
    """What keeps the scheme from order ``order``: nonzero terms below dt**(order+1); empty if none
    (``forced=False``: of the homogeneous part alone)."""
    out = []
    for part, rows in lte(A, B, samples, states, order + 1, z, forced).items():
        for s, coeffs in rows.items():
            for p, cf in enumerate(coeffs):
                if nonzero(cf):
                    out.append(f"{part} {s}: dt**{p} term {shown(cf)}")
                    break
    return out


# ------------------------------------------------------------------ every registered method


@functools.cache
def _loaded(name):
    rec = record(name)
    A, B, c = matrices(rec)
    return rec, A, B, c, states_of(rec)


#: a family whose A has entries of a higher degree than this in Omega is checked at members
SYMBOLIC_DEGREE = 4


def members(name) -> list:
    """``[(label, A, B, samples)]`` to check: the method itself, its parameters symbolic; or, for a
    family with entries of degree > :data:`SYMBOLIC_DEGREE` in Omega (the mixed Pade members, degree
    2M: with rho_inf symbolic their series run over the field of rational functions of rho_inf, 7
    minutes for pade_mixed_44 against under a second per member), three members: the default and
    two inside the declared range at 1/3 and 27/32 of it, each exact."""
    rec, A, B, c, _ = _loaded(name)
    params = [S.BY_NAME[q["name"]] for q in rec["parameters"]]
    if not params:
        return [("", A, B, c)]
    degree = max(sp.degree(sp.fraction(sp.together(e))[0], dt) for e in A if e.has(dt))
    if degree <= SYMBOLIC_DEGREE:
        return [("", A, B, c)]
    out = []
    for frac in (None, sp.Rational(1, 3), sp.Rational(27, 32)):
        at = {}
        for q, sym in zip(rec["parameters"], params):
            lo = sp.Rational(q["low"]) if q["low"] is not None else sp.Rational(q["default"]) - 1
            hi = sp.Rational(q["high"]) if q["high"] is not None else sp.Rational(q["default"]) + 1
            at[sym] = sp.Rational(q["default"]) if frac is None else lo + frac * (hi - lo)
        label = ", ".join(f"{k} = {v}" for k, v in at.items())
        out.append((f"at {label}: ", A.subs(at), B.subs(at), [x.subs(at) for x in c]))
    return out


def test_members_keep_the_parameters_symbolic_except_for_high_degree_families():
    assert [m[0] for m in members("newmark")] == [""] and members("bathe")[0][0] == ""
    labels = [m[0] for m in members("pade_mixed_44")] if "pade_mixed_44" in METHODS else []
    assert not labels or labels == ["at rho_inf = 0: ", "at rho_inf = 1/3: ", "at rho_inf = 27/32: "]


@pytest.mark.parametrize("name", list(METHODS))
def test_damped_lte_has_the_records_order(name):
    """Each state's one-step LTE, damped, has exactly the power the record gives it (``lte_homogeneous``,
    ``lte_particular``): every lower term vanishes and that one does not; and the order is not
    understated (some dt**(k+1) term is nonzero). Where the record defines the
    order by the one-step LTE of (u, v) the lowest of their powers is ``order + 1``; a three-state method
    defines it from the recurrence of u and v (``order_definition``: a one-step LTE of v or a may be lower,
    as HHT's v at dt**2 with order 2), which the observed convergence of the kernels checks instead.

    The record's powers are those of the undamped scheme (CONTRACT: Tables 1 and 2). u and v must keep
    them damped; ``a`` is checked against them undamped, and damped only not to fall below the lowest
    of the record's powers of u, v and a: a method that takes ``a_{n+1}`` from equilibrium at ``t_{n+1}`` (Houbolt, OpenSees'
    BackwardEuler) has the error ``-2 xi omega e_v - omega**2 e_u`` in it, undamped e_u's power (the
    record's), damped e_v's (Houbolt: dt**4 undamped, 85 xi omega**5 u0/72 dt**3 damped)."""
    rec, A, B, c, states = _loaded(name)
    k = int(rec["order"])
    assert A.shape == (len(states), len(states)) and B.shape == (len(states), len(c))
    z = xi
    if METHODS[name].expected.get("damping") == "ignored":
        # declared to integrate the undamped equation whatever xi (OpenSees' CentralDifferenceNoDamping):
        # no xi in its step, and its record's powers are those against the undamped solution (against the
        # damped one its v is off by dt 2 xi omega v: not consistent)
        assert xi not in A.free_symbols, f"{name}: declared to ignore damping, but A depends on xi"
        z = 0
    else:
        assert xi in A.free_symbols, f"{name}: A does not depend on the damping ratio"
    current = [s for s in states if not state_parts(s)[1]]  # u, v (a): the record's powers
    powers = {part: {s: int(rec[key][s]["power"]) for s in current}
              for part, key in (("homogeneous", "lte_homogeneous"), ("forced", "lte_particular"))}
    if rec["order_definition"].startswith("one-step local truncation error of (u, v)"):
        assert min(powers[part][s] for part in powers for s in ("u", "v")) == k + 1, (name, powers)
    # up to dt**(k+1) at least: the order is not understated (some dt**(k+1) term is nonzero)
    n = max(max(p for ps in powers.values() for p in ps.values()) + 1, k + 2)
    problems = []

    def exact_power(where, part, s, coeffs, p):
        low = next((j for j in range(p) if nonzero(coeffs[j])), None)
        if low is not None:
            problems.append(f"{where}{part} {s}: dt**{low} term {shown(coeffs[low])} below the record's dt**{p}")
        elif not nonzero(coeffs[p]):
            problems.append(f"{where}{part} {s}: no dt**{p} term: the record's power is too low")

    for at, A, B, c in members(name):
        res = lte(A, B, c, states, n, z)
        for part, rows in res.items():
            for s, coeffs in rows.items():
                if s not in powers[part]:  # a history row: the shift of an exact earlier value, exact itself
                    wrong = [j for j, cf in enumerate(coeffs) if nonzero(cf)]
                    if wrong:
                        problems.append(f"{at}{part} {s}: the shift has a dt**{wrong[0]} error term")
                elif s in ("u", "v"):
                    exact_power(at, part, s, coeffs, powers[part][s])
                else:
                    floor = min(powers[part].values())
                    low = next((j for j in range(floor) if nonzero(coeffs[j])), None)
                    if low is not None:
                        problems.append(f"{at}{part} {s}: dt**{low} term {shown(coeffs[low])} below the record's "
                                        f"lowest dt**{floor}")
        # the order is not understated: the LTE is not O(dt**(k+2)) in every part and state
        if not any(nonzero(coeffs[k + 1]) for rows in res.values() for coeffs in rows.values()):
            problems.append(f"{at}the LTE is O(dt**{k + 2}); the record says order {k}")
        if "a" in states:
            for part, rows in lte(A.subs(xi, 0), B.subs(xi, 0), c, states, n, z=0).items():
                exact_power(f"{at}undamped ", part, "a", rows["a"], powers[part]["a"])
    assert not problems, f"{name} (order {k}, damped, xi symbolic): " + "; ".join(problems)


def test_newmark_order_conditions_raise_the_order():
    """The record's order conditions (gamma = 1/2 for order 2), checked on the damped LTE."""
    rec, A, B, c, states = _loaded("newmark")
    conds = [x for x in rec["order_conditions"] if x["solutions"]]
    assert conds
    params = {p: S.BY_NAME[p] for p in rec["params"]}
    for cond in conds:
        for sol in cond["solutions"]:
            at = {params[p]: S.parse(v) for p, v in sol.items()}
            problems = order_problems(A.subs(at), B.subs(at), c, states, int(cond["order"]))
            assert not problems, (cond, sol, problems)


# ------------------------------------------------------------------ the test can fail


@pytest.mark.parametrize("name", list(METHODS))
def test_control_wrong_damping_factor_fails(name):
    """The damping term of A halved (xi -> xi/2 in A only): the same check must fail, in its
    homogeneous part (the free vibration, which A alone steps)."""
    rec, _, _, _, states = _loaded(name)
    for at, A, B, c in members(name):
        problems = order_problems(A.subs(xi, xi / 2), B, c, states, int(rec["order"]), forced=False)
        assert any(p.startswith("homogeneous") for p in problems), f"{name} {at}: a wrong damping term passed"


def _engine():
    from postint.symbolic.methods.interpolants import CubicHermite, QuinticHermite
    from postint.symbolic.methods.postintegration import SAMPLED, Scheme, derive
    from postint.symbolic.methods.quadrature import gauss_lobatto, simpson

    return CubicHermite, QuinticHermite, gauss_lobatto, simpson, SAMPLED, Scheme, derive


def _derived(scheme):
    d = _engine()[-1](scheme)
    sub = {S.Omega: omega * dt}
    return d.A.subs(sub), d.B.subs(sub), list(d.samples)


def test_control_pi3_with_a_linearly_interpolated_damping_velocity_fails():
    """PI3 whose damping term uses u' interpolated linearly between v_n and v_{n+1} instead of the
    Hermite derivative: exact when undamped, consistent when damped, and not fourth order."""
    CubicHermite, _, _, simpson, SAMPLED, Scheme, _ = _engine()

    class LinearDampingVelocity(CubicHermite):
        name = "cubic_hermite_linear_velocity"

        def velocity(self, s, n):
            return (1 - s) * n.v0 + s * n.v1

    A, B, c = _derived(Scheme("pi3_wrong_damping", LinearDampingVelocity(), simpson(), simpson(), SAMPLED))
    states = ("u", "v")
    assert not order_problems(A.subs(xi, 0), B.subs(xi, 0), c, states, 4, z=0)  # undamped: PI3 exactly
    assert not order_problems(A, B, c, states, 1)  # consistent
    assert order_problems(A, B, c, states, 4), "a wrong damped scheme passed the fourth-order check"


def test_quintic_hermite_member_keeps_its_order_when_damped():
    """A family member off the registry whose interpolant uses the end accelerations from the equation of
    motion: quintic Hermite with 4-point Gauss-Lobatto. Its undamped order (measured here) must hold damped."""
    _, QuinticHermite, gauss_lobatto, _, SAMPLED, Scheme, _ = _engine()
    A, B, c = _derived(Scheme("quintic_lobatto4", QuinticHermite(), gauss_lobatto(4), gauss_lobatto(4), SAMPLED))
    states = ("u", "v")
    A0, B0 = A.subs(xi, 0), B.subs(xi, 0)
    k = 1
    while not order_problems(A0, B0, c, states, k + 1, z=0):
        k += 1
    assert k >= 4, f"quintic Hermite with Lobatto(4): undamped order {k}"
    problems = order_problems(A, B, c, states, k)
    assert not problems, f"damped, order {k}: " + "; ".join(problems)

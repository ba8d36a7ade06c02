"""A method given as a rational approximation of the exponential of the step's operator.

The Padé-based schemes of Song, Eisenträger & Zhang (CMAME 390, 2022, 114436:
the diagonal ``[M/M]`` expansion, order ``2M``) and of Song, Zhang, Eisenträger
& Kumar (Computers & Structures 285, 2023, 107071: the mixed-order expansion,
``w [M/M] + (1 - w) [M-1/M]``, order ``2M - 1`` and spectral radius ``w`` at
infinity), derived exactly as their code (github.com/ChongminSong/
HighOrderTimeIntegration, ``PTIM_Matlab/src``) runs them.

In the local time ``t = t_n + tau dt`` the equation of motion (eq. 4) is the
first-order system ``y' = Z y + dt e_v f``, ``y = (u, v)``,
``Z = dt [[0, 1], [-omega**2, -2 xi omega]]``, ``e_v = (0, 1)``. One step is

    Q(Z) y_{n+1} = P(Z) y_n + sum_k a_k H_k(Z) dt e_v,

with ``R = P/Q`` the rational approximation of ``exp`` (``TimeIntgCoeff.m``:
numerator and denominator each the weighted sum of the ``[M/M]`` and
``[M-1/M]`` ones, both scaled to the constant term ``(2M - i)!/(M - i)!``-type
coefficients of their code) and the load as their code treats it
(``ForcePTIM.m``): the polynomial of degree ``M`` through the force at the
``M + 1`` Gauss-Lobatto-Legendre points of the step, ``f = sum_k a_k s**k`` in
``s = tau - 1/2``. ``H_k = Q X_k(1) - P X_k(0)`` with ``X_k`` the exact
polynomial particular solution for the load ``s**k`` (``X_k = Z^-1 (k X_{k-1} -
s**k)``), so that

    y_{n+1} = R(Z) (y_n - X(0)) + X(1):

the particular solution is exact for the interpolated load and only the
homogeneous part is approximated. ``H_k`` is a polynomial in ``Z`` (the
recursion ``H_k = Z^-1 (k H_{k-1} + (-1/2)**k (P - (-1)**k Q))`` divides
exactly because ``R`` matches ``exp`` to at least order ``M``); it is their
``C_i`` matrices' coefficients.

:func:`step_system` writes the same step as linear equations for the matrix
form (Horner's scheme on the known side, the powers of ``Z`` applied to the
new state on the unknown side), so that ``solve_direct`` and the scalar A, B
come from one definition.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from math import factorial

import sympy as sp

from postint.symbolic import symbols as S
from postint.symbolic.methods.derived import (
    DerivedMethod,
    NotDerivableError,
    exact_samples,
    param_fingerprint,
    to_Omega,
)
from postint.symbolic.methods.quadrature import gauss_lobatto
from postint.symbolic.methods.step_equations import NEW, OLD, force

z = sp.Symbol("z")


def pade_exp(L: int, M: int) -> tuple:
    """``(p, q)``: numerator and denominator coefficients (ascending powers of ``z``) of the [L/M]
    Pade approximant of ``exp(z)``, ``q_0 = p_0 = 1`` (exact):
    ``p_j = (L + M - j)! L!/((L + M)! j! (L - j)!)``, ``q_j = (-1)**j (L + M - j)! M!/((L + M)! j! (M - j)!)``."""
    top = factorial(L + M)
    p = tuple(sp.Rational(factorial(L + M - j) * factorial(L), top * factorial(j) * factorial(L - j)) for j in range(L + 1))
    q = tuple(sp.Rational((-1) ** j * factorial(L + M - j) * factorial(M), top * factorial(j) * factorial(M - j))
              for j in range(M + 1))
    return p, q


def pade_coefficients(m: int, w=1) -> tuple:
    """``(p, q)``: numerator and denominator coefficients (in ascending powers of ``z``) of
    ``w [M/M] + (1 - w) [M-1/M]`` as ``TimeIntgCoeff.m`` forms them (exact).

    Each expansion is scaled as their code scales it: ``[L/M]`` has
    ``p_i = (M + L - i)!/(i! (L - i)!)`` and
    ``q_i = (-1)**i (M + L - i)! M!/(i! (M - i)! L!)``.
    """
    w = sp.sympify(w)

    def expansion(L):  # pade_exp(L, m) times (m + L)!/L!
        scale = sp.Rational(factorial(m + L), factorial(L))
        p, q = pade_exp(L, m)
        return [scale * c for c in p] + [sp.Integer(0)] * (m - L), [scale * c for c in q]

    p1, q1 = expansion(m)
    if w == 1:
        return tuple(p1), tuple(q1)
    p2, q2 = expansion(m - 1)
    return (tuple(sp.expand(w * a + (1 - w) * b) for a, b in zip(p1, p2)),
            tuple(sp.expand(w * a + (1 - w) * b) for a, b in zip(q1, q2)))


def load_polynomials(p: tuple, q: tuple) -> tuple:
    """``H_0, ..., H_M`` (polynomials in ``z``): the load ``s**k`` enters as ``H_k(Z) dt e_v``.

    Raises :class:`NotDerivableError` where a division by ``z`` leaves a remainder (a
    rational function that does not match ``exp`` to the order the load needs)."""
    m = len(q) - 1
    P = sum(c * z**i for i, c in enumerate(p))
    Q = sum(c * z**i for i, c in enumerate(q))
    H, prev = [], sp.Integer(0)
    for k in range(m + 1):
        top = sp.expand(k * prev + sp.Rational(-1, 2) ** k * (P - (-1) ** k * Q))
        quo, rem = sp.div(sp.Poly(top, z), sp.Poly(z, z))
        if not rem.is_zero:
            raise NotDerivableError(f"Pade [{len(p) - 1}/{m}]: the load term s**{k} leaves a remainder {rem.as_expr()}")
        prev = quo.as_expr()
        H.append(prev)
    return tuple(H)


def gll_samples(m: int) -> tuple:
    """The ``M + 1`` Gauss-Lobatto-Legendre points of the step, exact (``ForcePTIM.m``)."""
    return gauss_lobatto(m + 1).nodes


def monomial_coefficients(samples: tuple) -> list:
    """``coef[i][k]``: the coefficient of ``s**k`` (``s = tau - 1/2``) in the Lagrange basis
    polynomial of sample ``i``, exactly (their ``A_M`` matrices: the inverse Vandermonde).

    ``l_i(s) = w(s)/((s - s_i) w'(s_i))`` with ``w`` the node polynomial (rational
    coefficients); each coefficient is reduced in the field ``Q(s_i)`` (modulo the minimal
    polynomial of ``s_i``), so that nested radicals (M = 5) stay short.
    """
    s, y = sp.symbols("_s _y")
    nodes = [sp.radsimp(sp.expand(c - sp.Rational(1, 2))) for c in samples]
    w = sp.Poly(sp.expand(sp.prod([s - c for c in nodes])), s)
    if not all(c.is_Rational for c in w.all_coeffs()):
        w = sp.Poly([sp.nsimplify(sp.radsimp(c)) for c in w.all_coeffs()], s)
    if not all(c.is_Rational for c in w.all_coeffs()):
        raise NotDerivableError(f"samples {samples}: the node polynomial has irrational coefficients")
    out = []
    for c in nodes:
        mp = sp.Poly(sp.minimal_polynomial(c, y), y) if not c.is_Rational else sp.Poly(y - c, y)
        quotient = sp.Poly(sp.cancel((w.as_expr() - w.as_expr().subs(s, y)) / (s - y)), s, y)
        inv = sp.Poly(sp.invert(sp.diff(w.as_expr(), s).subs(s, y), mp.as_expr(), y), y)
        row = []
        for k in range(len(nodes)):
            qk = sp.Poly(quotient.as_expr().coeff(s, k), y)
            r = (qk * inv).rem(mp)
            row.append(sp.expand(r.as_expr().subs(y, c)))
        out.append(row)
    return out


def operator() -> sp.Matrix:
    """``Z = dt [[0, 1], [-omega**2, -2 xi omega]]`` in ``Omega`` and ``dt``."""
    return sp.Matrix([[0, S.dt], [-S.Omega**2 / S.dt, -2 * S.xi * S.Omega]])


def _matrix_polynomial(c: list, Z: sp.Matrix) -> sp.Matrix:
    """``sum_i c_i Z**i`` by Horner's scheme, entries expanded."""
    out = sp.zeros(*Z.shape)
    for a in reversed(c):
        out = (out * Z + a * sp.eye(Z.shape[0])).applyfunc(sp.expand)
    return out


@dataclass(frozen=True)
class PadeMethod:
    """A Padé-type step (see the module docstring).

    Parameters
    ----------
    name : the method's name, shared by its record, kernel module and tests.
    m : the degree ``M`` of the denominator (1 to 5 in their code; order ``2M`` for
        ``weight = 1``, ``2M - 1`` otherwise).
    weight : ``w`` of ``w [M/M] + (1 - w) [M-1/M]``: 1 (diagonal) or an expression in the
        parameters (``rho_inf``: the spectral radius at infinity is ``w``).
    params : the method's parameters (:class:`~.derived.Param`).
    description, equations, note, expected : as in :class:`~.derived.DerivedMethod`.
    """

    name: str
    m: int
    weight: object = 1
    params: tuple = ()
    description: str = ""
    equations: dict = field(default_factory=dict)
    note: str = ""
    expected: dict = field(default_factory=dict)

    def __post_init__(self):
        if not isinstance(self.m, int) or self.m < 1:
            raise NotDerivableError(f"Pade method {self.name!r}: M must be an integer >= 1, got {self.m!r}")
        stray = sp.sympify(self.weight).free_symbols - {p.symbol for p in self.params}
        if stray:
            raise NotDerivableError(f"Pade method {self.name!r}: the weight has undeclared symbols {sorted(map(str, stray))}")

    def fingerprint(self) -> str:
        """Canonical text of every input (no hash or set order)."""
        return "|".join([
            "pade", self.name, str(self.m), sp.srepr(sp.sympify(self.weight)),
            ";".join(param_fingerprint(p) for p in self.params),
            self.description, repr(sorted(self.equations.items())), self.note,
            repr(sorted((k, sp.srepr(sp.sympify(v))) for k, v in self.expected.items())),
        ])

    def coefficients(self) -> tuple:
        """``(p, q, H)``: numerator, denominator and load polynomials' coefficients."""
        p, q = pade_coefficients(self.m, self.weight)
        H = load_polynomials(p, q)
        return p, q, tuple(tuple(sp.Poly(h, z).all_coeffs()[::-1]) if h != 0 else (sp.Integer(0),) for h in H)

    def samples(self) -> tuple:
        return gll_samples(self.m)

    def load_coefficients(self) -> list:
        """``d[j][i]``: coefficient of ``z**j`` in the load polynomial of sample ``i``,
        ``sum_k coef[i][k] H_k(z)``."""
        _, _, H = self.coefficients()
        coef = monomial_coefficients(self.samples())
        out = []
        for j in range(self.m + 1):
            out.append([sp.radsimp(sp.expand(sum(coef[i][k] * (H[k][j] if j < len(H[k]) else 0)
                                                 for k in range(self.m + 1))))
                        for i in range(len(coef))])
        return out

    def rational_step(self) -> dict:
        """The record key ``rational_step``: ``Q(Z) y_{n+1} = P(Z) y_n + sum_j Z**j l_j`` with
        ``l_j = dt e_v sum_i d_ji f_i`` as exact strings (``p``, ``q`` ascending in ``z``,
        ``load`` the rows ``d_j``), for a solver that factors ``Q`` itself."""
        from postint.symbolic.records import expr_text

        p, q, _ = self.coefficients()
        return {
            "convention": "Q(Z) y_{n+1} = P(Z) y_n + sum_j Z**j dt e_v sum_i load[j][i] f_i, "
                          "Z = dt [[0, 1], [-omega**2, -2 xi omega]], y = (u, v); p, q ascending in Z",
            "m": self.m,
            "p": [expr_text(c) for c in p],
            "q": [expr_text(c) for c in q],
            "load": [[expr_text(c) for c in row] for row in self.load_coefficients()],
        }

    def derive(self) -> DerivedMethod:
        """The exact A, B and samples: :func:`derive`."""
        return derive(self)

    def step_system(self) -> tuple:
        """The step as linear equations: :func:`step_system`."""
        return step_system(self)


def derive(defn: PadeMethod) -> DerivedMethod:
    """``A = Q(Z)^-1 P(Z)``, ``B = Q(Z)^-1 [sum_j d_ji Z**j dt e_v]_i`` exactly (eqs. 10-11)."""
    what = f"Pade method {defn.name!r}"
    p, q, _ = defn.coefficients()
    samples = exact_samples(defn.samples(), defn.params, what=what)
    d = defn.load_coefficients()
    Z = operator()
    Qm, Pm = _matrix_polynomial(list(q), Z), _matrix_polynomial(list(p), Z)
    e = sp.Matrix([0, S.dt])
    det = sp.expand(Qm.det())
    if det == 0:
        raise NotDerivableError(f"{what}: Q(Z) is singular")
    adj = Qm.adjugate()
    # rational parts first (Q^-1 P and Q^-1 Z**j dt e_v), the sample weights d_ji (radicals) last
    A = sp.Matrix(2, 2, lambda i, j: to_Omega((adj * Pm)[i, j] / det))
    G, Zj = [], e
    for _ in range(defn.m + 1):
        G.append((adj * Zj).applyfunc(sp.expand))
        Zj = (Z * Zj).applyfunc(sp.expand)

    def entry(r, i):
        num = sp.expand(sum(d[j][i] * G[j][r] for j in range(defn.m + 1)))
        num = sp.Add(*[sp.radsimp(c) * t for t, c in sp.collect(num, [S.Omega, S.dt, S.xi], evaluate=False).items()])
        # the radicals as symbols while cancelling (exact: an identity in them), as step_equations does
        numbers = sorted({a for a in num.atoms(sp.Pow) if a.base.is_number and not a.exp.is_Integer},
                         key=sp.default_sort_key)
        to_symbols = {c: sp.Symbol(f"_algebraic_{k}") for k, c in enumerate(numbers)}
        back = {v: k for k, v in to_symbols.items()}
        return to_Omega(num.xreplace(to_symbols) / det).xreplace(back)

    B = sp.Matrix(2, len(samples), entry)
    return DerivedMethod.of(defn, "pade", A, B, samples)


def step_system(defn: PadeMethod) -> tuple:
    """The step as linear equations: ``(unknowns, knowns, forces, residuals)``.

    With ``g_j`` the displacement row of ``Z**j y_{n+1}`` (``g_0 = u_{n+1}``,
    ``g_1 = dt v_{n+1}``; the velocity row of ``Z**j y`` is ``g_{j+1}/dt``), the powers
    of ``Z`` obey ``g_{j+2} + 2 xi omega dt g_{j+1} + omega**2 dt**2 g_j = 0`` and the step
    is ``sum_j q_j g_j = r_u``, ``sum_j q_j g_{j+1} = dt r_v``. The right-hand side
    ``r = P(Z) y_n + sum_j Z**j l_j`` (``l_j = dt e_v sum_i d_ji f_i``) by Horner's
    scheme in its velocity rows ``r_j`` (the displacement rows ``p_j u_n + dt r_{j+1}``
    substituted). Every equation is affine in ``omega**2`` and ``2 xi omega``.
    """
    p, q, _ = defn.coefficients()
    d = defn.load_coefficients()
    m = defn.m
    k_, c_ = S.omega**2, 2 * S.xi * S.omega
    h = S.dt
    f = [force(i) for i in range(len(d[0]))]
    un, vn, un1, vn1 = OLD["u"], OLD["v"], NEW["u"], NEW["v"]
    g = [un1, h * vn1] + [sp.Symbol(f"_g{j}", real=True) for j in range(2, m + 2)]
    r = [sp.Symbol(f"_r{j}", real=True) for j in range(m + 1)]

    def r_u(j):  # displacement row of the Horner partial sum r_j
        return p[j] * un + (h * r[j + 1] if j < m else 0)

    eqs = []
    for j in range(m, -1, -1):
        load = h * sum(d[j][i] * f[i] for i in range(len(f)))
        rhs = p[j] * vn + load
        if j < m:
            rhs -= h * (k_ * r_u(j + 1) + c_ * r[j + 1])
        eqs.append(r[j] - rhs)
    for j in range(m):
        eqs.append(g[j + 2] + h * c_ * g[j + 1] + h**2 * k_ * g[j])
    eqs.append(sum(q[j] * g[j] for j in range(m + 1)) - r_u(0))
    eqs.append(sum(q[j] * g[j + 1] for j in range(m + 1)) - h * r[0])
    unknowns = (un1, vn1) + tuple(g[2:]) + tuple(r)
    return unknowns, (un, vn), tuple(f), tuple(sp.expand(e) for e in eqs)

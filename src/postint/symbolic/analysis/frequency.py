"""Frequency-domain analysis of a time advance scheme (section 4.2, eqs. 25-33).

Following Preumont, the response of ``y_{n+1} = A y_n + B r_n`` (eq. 10) to
``f(t) = exp(I nu t)`` is ``y_n = H exp(I nu n dt)`` with
``H = [x I - A]^{-1} B r`` (eqs. 26-27), ``x = exp(I nu dt) = exp(I Omega eps)``,
``eps = nu/omega`` and ``r`` the forcing samples of one step divided by
``f(t_n)`` (``[1, x]`` for the Newmark family, ``[1, x**(1/2), x]`` for PI3).
The exact transfer function is ``H_u* = 1/(omega**2 - nu**2)`` (eq. 25),
``H_v* = I nu H_u*``.

The denominator of ``|H_u|/|H_u*|`` vanishes where ``det(x I - A) = 0``; cleared
of denominators this is the resonance polynomial of eqs. (28)-(29). Its root
``x = exp(I Omega eps)`` with positive argument gives ``eps(Omega)`` of
eqs. (30)-(31), the principal value ``atan2(b, a)/Omega``, whose Taylor series
are eqs. (32)-(33).

Everything here is undamped (``xi = 0``), as in the paper.

For ``n`` states (``u, v, a``) the resonance polynomial has degree ``n``;
``eps`` belongs to the principal roots, the quadratic factor of
:mod:`.characteristic`: closed form (eqs. 30-31) where that factor is exact,
otherwise only its series (eqs. 32-33). Samples may be irrational (Gauss
nodes): then ``r_j = exp(I Omega eps s_j)`` are kept as exponentials.
"""

from __future__ import annotations

import functools

import sympy as sp

from postint.symbolic import symbols as S
from postint.symbolic.analysis import characteristic as ch
from postint.symbolic.analysis.characteristic import per_derivation
from postint.symbolic.methods.derived import DerivedMethod
from postint.symbolic.taylor import Taylor, field_matrix

Omega, dt, eps, x = S.Omega, S.dt, S.eps, S.x

#: why ``resonance_eps`` is ``None`` for a method whose principal roots do not split off exactly
NO_CLOSED_FORM = (
    "no closed form: the principal roots are a quadratic factor of the characteristic polynomial only "
    "as power series in Omega (Hensel lifting); eps(Omega) is the argument of the principal root over "
    "Omega, to be computed numerically from the roots of the resonance polynomial"
)


def _undamped(m: sp.Matrix) -> sp.Matrix:
    return m.subs(S.xi, 0)


def _generators(d: DerivedMethod) -> tuple:
    """Polynomial generators, in a fixed order: x, Omega, then the method's parameters."""
    return ch.generators(d)


def _primitive(expr: sp.Expr, gens: tuple) -> sp.Poly:
    """The primitive integer polynomial of ``expr``, leading coefficient positive (:func:`.characteristic.primitive`)."""
    return ch.primitive(expr, gens)


def _resonance_poly(d: DerivedMethod) -> sp.Poly:
    return ch.char_poly(d, False)


def resonance_polynomial(d: DerivedMethod) -> sp.Expr:
    """The resonance polynomial of eqs. (28)-(29), in ``x`` and ``Omega``.

    ``det(x I - A)`` (undamped) cleared of its denominator: the primitive
    integer polynomial whose ``x**n`` coefficient is the common denominator
    ``d`` of ``A`` (``Omega**4 + 12 Omega**2 + 144`` for PI3, ``Omega**2 + 4``
    for the trapezoidal rule). For the symbolic Newmark family the
    coefficients are integer polynomials in ``beta`` and ``gamma`` and the
    ``x**2`` coefficient is ``2 (1 + beta Omega**2)``, twice the ``d`` of
    eq. (12), because ``A[1,1]`` carries a factor 1/2. For ``n`` states the
    degree in ``x`` is ``n``; with irrational constants in ``A`` the
    coefficients are coprime integer coordinates in the number field.

    Parameters
    ----------
    d : the derived scheme (``A`` in ``Omega``, ``dt``, ``xi``, parameters).

    Returns
    -------
    sympy.Expr
        Polynomial in ``x`` (degree n), ``Omega`` and the method's parameters.
    """
    return sp.collect(_resonance_poly(d).as_expr(), x)


def is_pade_root(P, L: int, M: int) -> bool:
    """Exact: ``x = P_LM(I Omega)/Q_LM(I Omega)``, the [L/M] Pade approximant of ``exp(I Omega)``
    (:func:`postint.symbolic.methods.pade.pade_exp`), is a root of the polynomial ``P`` in ``x`` (with
    coefficients in ``Omega``) for every ``Omega``: the numerator of ``P`` at that ``x`` vanishes identically.
    """
    from postint.symbolic.methods.pade import pade_exp

    P = sp.Poly(P, x)
    p, q = pade_exp(L, M)
    z = sp.I * Omega
    num = sp.Add(*[c * z**j for j, c in enumerate(p)])
    den = sp.Add(*[c * z**j for j, c in enumerate(q)])
    return sp.expand(sp.Add(*[c * num**k * den ** (P.degree() - k) for (k,), c in P.terms()])) == 0


def _principal_coeffs(d: DerivedMethod) -> tuple:
    """``(c2, c1, c0)`` of the exact principal quadratic factor (undamped); ``NotImplementedError`` if none."""
    F = ch.principal_factor(d, False)
    if F is None:
        raise NotImplementedError(f"{d.name}: {NO_CLOSED_FORM}")
    c0, c1, c2 = (sp.expand(c) for c in ch.x_coeffs(F))
    return c2, c1, c0


def _definite_sign(expr):
    """``+1`` or ``-1`` when ``expr`` (in the method's parameters) is a constant times a product of
    even powers, so that its sign is that constant's wherever it does not vanish; else None."""
    const, factors = sp.factor_list(sp.expand(expr))
    if not sp.sympify(const).is_number or any(k % 2 for _, k in factors):
        return None
    return sp.Integer(1) if const > 0 else sp.Integer(-1)


def _square_root(expr: sp.Expr, gens: tuple, domain=sp.QQ) -> tuple:
    """``sqrt(expr) = s * sqrt(R)`` with every square factor of ``expr`` in ``s``, exactly.

    The sign of ``s`` is chosen positive as ``Omega -> 0+`` (the branch of the
    paper's eqs. 30-31). Returns ``(s, R)``, polynomials.
    """
    if domain is sp.QQ:
        const, factors = sp.factor_list(sp.expand(expr), *gens[1:])
    else:
        const, factors = sp.Poly(sp.expand(expr), *gens[1:], domain=domain).factor_list()
        const, factors = sp.sympify(const), [(f.as_expr(), k) for f, k in factors]
    out, rad = sp.Integer(1), sp.Integer(1)
    for f, k in factors:
        out *= f ** (k // 2)
        rad *= f ** (k % 2)
    root = sp.sqrt(const)  # a rational times the square root of a square-free integer
    c_out, c_rad = root.as_coeff_Mul()
    out, rad = sp.expand(c_out * out), sp.expand(c_rad**2 * rad)
    # sign: the lowest-order term in Omega of the extracted factor must be positive
    low = sp.Poly(out, Omega).terms()[-1][1] if out.has(Omega) else out
    if not low.is_number:
        low = _definite_sign(low)
        if low is None:
            raise ValueError(f"cannot fix the sign of the square root factor {out} for small Omega")
    if low < 0:
        out = -out
    return out, rad


@per_derivation
def _eps_parts(d: DerivedMethod) -> tuple:
    """``(s, R, a)`` with ``b = s sqrt(R)``: the arguments of eqs. (30)-(31) in parts.

    From the principal quadratic factor ``c2 x**2 + c1 x + c0`` of the
    resonance polynomial (the whole polynomial for two states).
    """
    gens = _generators(d)
    c2, c1, c0 = _principal_coeffs(d)
    dom = ch.number_domain(d)
    # roots x = (-c1 +- I sqrt(4 c0 c2 - c1**2)) / (2 c2); 2 c2 > 0 drops out of the argument
    s, R = _square_root(4 * c0 * c2 - c1**2, gens, dom)
    a = -c1
    if dom is not sp.QQ:
        return s, R, a
    # divide the common integer content (eqs. 30-31 print the reduced arguments)
    ca = sp.Poly(a, *gens[1:]).primitive()[0]
    cs = sp.Poly(s, *gens[1:]).primitive()[0]
    g = sp.gcd(sp.Integer(ca), sp.Integer(cs))
    return sp.expand(s / g), R, sp.expand(a / g)


@per_derivation
def _eps_args(d: DerivedMethod) -> tuple:
    s, R, a = _eps_parts(d)
    return sp.expand(s * sp.sqrt(R)), a


def resonance_eps_args(d: DerivedMethod) -> tuple:
    """The arguments ``(b, a)`` of eqs. (30)-(31): ``eps = atan2(b, a)/Omega``.

    The root ``x = (a + I b)/c`` (``c > 0``) of the resonance polynomial with
    ``b > 0`` for small ``Omega``; ``b`` is the square root of the
    discriminant with its square factors taken out, with the sign that is
    positive as ``Omega -> 0+`` (as the paper does: for PI3
    ``b = 144 Omega - 12 Omega**3``, negative beyond ``Omega**2 = 12``).

    For the symbolic Newmark family the radical does not simplify:
    ``b = Omega sqrt(16 + (16 beta - (2 gamma + 1)**2) Omega**2)`` (expanded),
    ``a = 4 + (4 beta - 2 gamma - 1) Omega**2``; ``b`` is real where the roots
    are complex (always when ``16 beta >= (2 gamma + 1)**2``), and for
    ``gamma != 1/2`` the root is off the unit circle, so ``eps`` is the
    argument of the root over ``Omega`` (the position of the spurious peak),
    not a real solution of the resonance condition.

    More than two states: the same from the exact principal quadratic factor
    (three-state Newmark: the two-state polynomial); ``NotImplementedError``
    when the principal roots split off only as power series
    (:data:`NO_CLOSED_FORM`).

    Returns
    -------
    (b, a) : tuple of sympy.Expr in ``Omega`` (and the method's parameters).
    """
    return _eps_args(d)


def resonance_eps(d: DerivedMethod) -> sp.Expr:
    """``eps(Omega) = atan2(b, a)/Omega`` of eqs. (30)-(31), principal value in (-pi, pi]."""
    b, a = _eps_args(d)
    return sp.atan2(b, a) / Omega


@per_derivation
def eps_series(d: DerivedMethod, max_power: int = 16) -> tuple:
    """Taylor series of ``eps(Omega)`` about 0, eqs. (32)-(33).

    ``eps = 1 + c Omega**p + o(Omega**(p+1))``: ``eps`` is even in ``Omega``
    (``b`` odd, ``a`` even), so the term after the leading shift is at least
    ``Omega**(p+2)``; this is checked, not assumed. With an exact principal
    factor from ``atan(b/a)/Omega``; otherwise ``arg(lambda)/Omega`` of the
    principal root from the lifted factor ``x**2 - 2 p x + q``:
    ``arg(lambda) = atan(sqrt(q - p**2)/p)``.

    Returns
    -------
    (expression, k) : ``1 + c Omega**p`` and ``k = p + 1`` of ``o(Omega**k)``.
    """
    K = ch.field(d, *d.params)
    exact = d.n_states == 2 or ch.principal_factor(d, False) is not None
    if exact:
        s, R, a = _eps_parts(d)
    for n in range(4, max_power + 3, 2):
        if exact:
            # atan(b/a)/Omega; a > 0 near 0 so atan2 is atan there
            b = Taylor.of(s, Omega, n + 1, K) * Taylor.of(R, Omega, n + 1, K).sqrt()
            u = b * Taylor.of(a, Omega, n + 1, K).inverse()
            e = u.atan().shift(-1)
        else:
            e = _phase_series(d, n + 2).sqrt().shift(-1)
        coeffs = [e.expr(k) for k in range(n)]
        if coeffs[0] != 1:
            raise ValueError(f"{d.name}: eps(0) = {coeffs[0]}, not 1")
        lead = next((p for p in range(1, n) if coeffs[p] != 0), None)
        if lead is not None and lead + 1 < n:
            if coeffs[lead + 1] != 0:
                raise ValueError(f"{d.name}: eps has an Omega**{lead + 1} term")
            return 1 + sp.factor(coeffs[lead]) * Omega**lead, lead + 1
    raise ValueError(f"{d.name}: no shift of the resonance found up to Omega**{max_power}")


def phase_squared(P: Taylor, Q: Taylor) -> Taylor:
    """``phi**2``, ``phi = arg(lambda)`` of the root ``lambda = p + I sqrt(q - p**2)`` of ``x**2 - 2 p x + q``.

    ``phi = atan(u)``, ``u = sqrt(q - p**2)/p`` (``p > 0`` for small ``Omega``),
    so ``phi**2 = u**2 F(u**2)**2`` with ``F(y) = sum (-y)**k/(2k+1)`` and
    ``u**2 = (q - p**2)/p**2``: no radical enters the coefficients.
    """
    u2 = (Q - P * P) / (P * P)
    F = u2.compose(lambda k: sp.Rational((-1) ** k, 2 * k + 1))
    return u2 * F * F


def _phase_series(d: DerivedMethod, prec: int) -> Taylor:
    """``phi**2`` of the principal root (undamped) to ``O(Omega**prec)``, coefficients in ``QQ(params)``."""
    P, Q = ch.principal_pq(d, prec + 1, False)
    return phase_squared(P, Q).truncate(prec)


# --- transfer functions, eqs. (25)-(27) ---------------------------------------


def _rational_samples(d: DerivedMethod) -> bool:
    return all(sp.sympify(c).is_Rational for c in d.samples)


def _sample_lcm(d: DerivedMethod) -> int:
    return int(functools.reduce(sp.ilcm, [sp.Rational(c).q for c in d.samples], 1))


def transfer_functions(d: DerivedMethod) -> tuple:
    """``(H_u, H_v)`` of eq. (27), undamped, in ``Omega``, ``eps`` and ``dt``.

    ``H = (x I - A)^{-1} B r`` (the first two components), ``x = exp(I Omega eps)``,
    the samples ``r_j = exp(I Omega eps s_j)`` (eqs. 14, 24). Rational samples:
    written in ``z = exp(I Omega eps / L)``, ``L`` the common denominator of
    the sample fractions, the result is a rational function of ``z``; it is
    returned with ``z`` substituted back. Irrational samples (Gauss-Legendre
    nodes) are no powers of one ``z``: then ``H = sum_j G_j(x) r_j`` with
    ``G = (x I - A)^{-1} B`` rational in ``x``.

    Returns
    -------
    (H_u, H_v) : sympy.Expr; units s**2 (``H_u``) and s (``H_v``) per unit force.
    """
    if not _rational_samples(d):
        G = _transfer_in_x(d)
        back = {x: sp.exp(sp.I * Omega * eps)}
        r = [sp.exp(sp.I * Omega * eps * c) for c in d.samples]
        return tuple(sp.Add(*[G[i, j].subs(back) * r[j] for j in range(len(r))]) for i in range(2))
    Hu, Hv, z, L = _transfer_in_z(d)
    back = sp.exp(sp.I * Omega * eps / L)
    return Hu.subs(z, back), Hv.subs(z, back)


@per_derivation
def _transfer_in_z(d: DerivedMethod) -> tuple:
    if not _rational_samples(d):
        raise ValueError(f"{d.name}: irrational samples are no powers of one z = exp(I Omega eps / L)")
    L = _sample_lcm(d)
    z = sp.Symbol("z")
    A, B = _undamped(d.A), _undamped(d.B)
    r = sp.Matrix([z ** int(c * L) for c in d.samples])
    M = z**L * sp.eye(d.n_states) - A
    H = _solve(M, B * r)
    if H is None:
        det = sp.cancel(sp.together(M.det(method="berkowitz")))
        H = (M.adjugate() * B * r) / det
    Hu = sp.factor(sp.cancel(sp.together(H[0])))
    Hv = sp.factor(sp.cancel(sp.together(H[1])))
    return Hu, Hv, z, L


def _solve(M: sp.Matrix, rhs: sp.Matrix):
    """``M^{-1} rhs`` over the fraction field of the entries (``DomainMatrix``), or ``None`` where they
    need SymPy's expression domain (irrational constants). Exact; the callers ``factor`` each entry,
    which makes the result the same as ``adjugate(M) rhs / det(M)``, at a fraction of its cost."""
    dM = field_matrix(M.row_join(rhs))
    if dM is None:
        return None
    n = M.shape[0]
    return dM[:, :n].lu_solve(dM[:, n:]).to_Matrix()


@per_derivation
def _transfer_in_x(d: DerivedMethod) -> sp.Matrix:
    """``G = (x I - A)^{-1} B`` (undamped), rows u and v: each entry a rational function of ``x``."""
    A, B = _undamped(d.A), _undamped(d.B)
    M = x * sp.eye(d.n_states) - A
    G = _solve(M, B)
    if G is None:
        det = sp.cancel(sp.together(M.det(method="berkowitz")))
        G = (M.adjugate() * B) / det
    return G[:2, :].applyfunc(lambda e: sp.factor(sp.cancel(sp.together(e))))


def exact_transfer_functions() -> tuple:
    """``(H_u*, H_v*)`` of eq. (25) and ``H_v* = I nu H_u*``, in ``Omega``, ``eps``, ``dt``.

    ``omega = Omega/dt``, ``nu = eps Omega/dt``.
    """
    Hu = dt**2 / (Omega**2 * (1 - eps**2))
    return Hu, sp.I * eps * Omega / dt * Hu


def transfer_ratio(d: DerivedMethod) -> sp.Expr:
    """``H_u / H_u*`` (complex), undamped; its modulus is the ratio of Figs. 1-2.

    A function of ``Omega`` and ``eps`` only (``dt`` cancels).
    """
    Hs, _ = exact_transfer_functions()
    if not _rational_samples(d):
        G = _transfer_in_x(d)
        back = {x: sp.exp(sp.I * Omega * eps)}
        return sp.Add(*[sp.factor(sp.cancel(G[0, j] / Hs)).subs(back) * sp.exp(sp.I * Omega * eps * c)
                        for j, c in enumerate(d.samples)])
    Hu, _, z, L = _transfer_in_z(d)
    ratio = sp.factor(sp.cancel(Hu / Hs))
    return ratio.subs(z, sp.exp(sp.I * Omega * eps / L))


def transfer_denominator(d: DerivedMethod) -> sp.Expr:
    """The denominator of ``H_u`` as a polynomial in ``x`` (the route of section 4.2).

    A second route to the resonance polynomial: for two states it must equal
    :func:`resonance_polynomial` (which is ``det(x I - A)`` cleared); with more
    states a spurious factor may cancel against the numerator (it divides the
    resonance polynomial). Rational samples: the denominator of ``H_u`` written
    in ``z = x**(1/L)``; irrational samples: the common denominator in ``x`` of
    the ``G_j`` of ``H_u = sum_j G_j(x) r_j``.
    """
    if _rational_samples(d):
        Hu, _, z, L = _transfer_in_z(d)
        _, den = sp.fraction(sp.cancel(Hu))
        den = sp.expand(den)
        poly = sp.Poly(den, z)
        terms = {}
        for (k,), c in poly.terms():
            if k % L:
                raise ValueError(f"{d.name}: denominator of H_u has z**{k}, not a power of x = z**{L}")
            terms[k // L] = c
        expr = sp.Add(*[c * x**k for k, c in sorted(terms.items())])
    else:
        G = _transfer_in_x(d)
        den = sp.Integer(1)
        for j in range(G.shape[1]):
            den = sp.lcm(den, sp.fraction(sp.cancel(G[0, j]))[1])
        expr = sp.expand(den)
    if expr.has(dt):  # dt sits in the numerator of H_u (a factor dt**2), never here
        raise ValueError(f"{d.name}: denominator of H_u depends on dt")
    return ch.primitive(expr, _generators(d), ch.number_domain(d)).as_expr()

"""Stability of a time advance scheme (section 4) and its spectral radius, exact (SymPy), from the
derived ``A``: the spectral radius of ``A`` (undamped) as a function of ``Omega``, its limit as
``Omega -> oo``, and whether ``rho(A) <= 1`` for every ``Omega > 0``, from the Schur-Cohn (Jury)
conditions on the characteristic polynomial of ``A`` (the resonance polynomial of eqs. 28-29).
For the Newmark family these give the parameter conditions; nothing about ``beta`` and ``gamma``
is typed in. Two states without parameters: the exact windows of :mod:`.two_state` (their first
end is the stability limit). More states (or irrational constants): the exact unit-circle scan (:mod:`.circle`),
a one-parameter family's exact stable set (:mod:`.family_stability`), Routh-Hurwitz for several
parameters and a cubic.
"""

from __future__ import annotations

import sympy as sp

from postint.symbolic import symbols as S
from postint.symbolic.analysis import admissible, circle, family_stability, frequency, two_state
from postint.symbolic.analysis import characteristic as ch
from postint.symbolic.analysis.adr_rpe import _char
from postint.symbolic.analysis.characteristic import per_derivation
from postint.symbolic.methods.derived import DerivedMethod

Omega, dt, omega, nu, xi = S.Omega, S.dt, S.omega, S.nu, S.xi


def _w_poly(expr: sp.Expr, params: tuple):
    """``expr`` (even in Omega) as a polynomial in ``w = Omega**2``."""
    return sp.Poly(two_state.in_w(expr), two_state.W), two_state.W


def _interval_points(roots: list) -> list:
    """``[(lo, point)]``: the edges ``0 < r_1 < r_2 < ...`` and a rational point strictly inside each
    interval ``(lo, next edge)``, the last one unbounded. Exact comparisons with the (algebraic) roots."""
    edges = [sp.Integer(0)] + sorted(set(roots), key=lambda r: float(r))
    out = []
    for i, lo in enumerate(edges):
        if i + 1 == len(edges):
            out.append((lo, sp.Integer(int(float(lo))) + 1))
            continue
        hi = edges[i + 1]
        q = sp.nsimplify((float(lo) + float(hi)) / 2, rational=True)
        if not (bool(lo < q) and bool(q < hi)):
            raise ValueError("could not separate two roots of a stability polynomial")
        out.append((lo, q))
    return out


def _positive_roots(g: sp.Poly) -> list:
    return [] if g.is_zero or g.degree() < 1 else [r for r in g.real_roots() if r > 0]


def _nonneg_on_positive_axis(g: sp.Poly, w: sp.Symbol) -> bool:
    """Exact: ``g(w) >= 0`` for every ``w > 0`` (numeric coefficients)."""
    if g.is_zero:
        return True
    return all(g.eval(point) >= 0 for _, point in _interval_points(_positive_roots(g)))


def _jury(d: DerivedMethod) -> list:
    """The Schur-Cohn (Jury) polynomials of ``c2 x**2 + c1 x + c0`` (``c2 > 0``).

    Both roots in the closed unit disk iff ``c2 - c0 >= 0``, ``c2 + c1 + c0 >= 0``
    and ``c2 - c1 + c0 >= 0`` (with ``c2 > 0``). Returns
    ``[(name, polynomial in Omega)]``, ``c2`` first.
    """
    P = sp.Poly(frequency.resonance_polynomial(d), S.x)
    return list(zip(_JURY_NAMES, two_state.polynomials(*P.all_coeffs())))


#: the names of :func:`.two_state.polynomials` in the stability entries
_JURY_NAMES = ("c2 > 0", "|det A| <= 1", "P(1) >= 0", "P(-1) >= 0")


def _factor_jury(d: DerivedMethod) -> list:
    """The Schur-Cohn polynomials of every factor of the characteristic polynomial (degree <= 2 in ``x``).

    A quadratic factor as in :func:`_jury`; a linear one ``c1 x + c0`` has its
    root in the closed disk iff ``c1**2 - c0**2 >= 0`` (``c1 != 0``). Raises
    ``ValueError`` if a factor has higher degree or irrational coefficients.
    """
    if not ch.is_rational(d):
        raise ValueError(f"{d.name}: irrational constants")
    out = []
    for F, _k in ch.factors(d, False):
        out += _factor_jury_of(F, d.name)
    return out


def _factor_jury_of(F: sp.Poly, name: str = "") -> list:
    """The Schur-Cohn polynomials of one factor of degree <= 2 in ``x`` (see :func:`_factor_jury`)."""
    cs = [sp.expand(c) for c in ch.x_coeffs(F)]
    if len(cs) == 2:
        c0, c1 = cs
        return [("c2 > 0", sp.expand(c1**2)), ("|root| <= 1", sp.expand(c1**2 - c0**2))]
    if len(cs) == 3:
        c0, c1, c2 = cs
        if sp.sympify(c2).subs(Omega, 0).is_number and sp.sympify(c2).subs(Omega, 0) < 0:
            c0, c1, c2 = -c0, -c1, -c2
        return list(zip(_JURY_NAMES, two_state.polynomials(c2, c1, c0)))
    raise ValueError(f"{name}: a factor of degree {len(cs) - 1} in x")


def _factor_hurwitz(d: DerivedMethod) -> tuple:
    """Stability polynomials of every factor: Schur-Cohn for degree <= 2 (:func:`_factor_jury`), Routh-Hurwitz
    for a cubic (:func:`_hurwitz_cubic`). Returns ``(polynomials, certified)``: whether every cubic's
    non-strict conditions are certified sufficient. Raises ``ValueError`` for degree > 3 or irrational
    constants."""
    if not ch.is_rational(d):
        raise ValueError(f"{d.name}: irrational constants")
    out, certified = [], True
    for F, _k in ch.factors(d, False):
        if sp.degree(F.as_expr(), S.x) == 3:
            polys, ok = _hurwitz_cubic(F)
            out += polys
            certified = certified and ok
        else:
            out += _factor_jury_of(F)
    return out, certified


def _param_rel(c: sp.Expr, params: tuple, op: str):
    """``c op 0`` normalised: ``c`` as a primitive integer polynomial in the parameters (sign moved into ``op``)."""
    c = sp.expand(c)
    rel = {">": c > 0, ">=": c >= 0, "<=": c <= 0, "<": c < 0}[op]
    if rel in (sp.true, sp.false):
        return rel
    content, prim = sp.Poly(c, *params).primitive()
    e = prim.as_expr()
    if content < 0:
        op = {">": "<", ">=": "<=", "<=": ">=", "<": ">"}[op]
    return {">": e > 0, ">=": e >= 0, "<=": e <= 0, "<": e < 0}[op]


def _params_condition(g: sp.Poly, params: tuple, strict: bool) -> tuple:
    """Conditions on ``params`` for ``g(w) >= 0`` (``> 0`` if strict) on ``w > 0``.

    Exact when ``g`` has degree <= 2 in ``w``: ``g(0) >= 0`` (``w -> 0+``), the
    leading coefficient ``>= 0`` (``w -> oo``) and, for a quadratic
    ``p0 + p1 w + p2 w**2``, no positive double-sided root: ``p1 >= 0`` or
    ``p1**2 <= 4 p0 p2``; with ``g(0) > 0`` (and ``p1**2 < 4 p0 p2``) when
    strict. Returns ``(conditions, exact)``; for higher degree the coefficient
    signs are a sufficient condition only (``exact = False``).
    """
    coeffs = list(reversed(g.all_coeffs()))  # ascending in w
    conds = []

    def add(rel):
        if rel is sp.true:
            return True
        conds.append(rel)
        return rel is not sp.false

    if len(coeffs) == 3:
        p0, p1, p2 = (sp.expand(c) for c in coeffs)
        if not add(_param_rel(p0, params, ">" if strict else ">=")) or not add(_param_rel(p2, params, ">=")):
            return [sp.false], True
        slope = _param_rel(p1, params, ">=")
        disc = _param_rel(p1**2 - 4 * p0 * p2, params, "<" if strict else "<=")
        either = sp.Or(slope, disc)
        if either is not sp.true:
            conds.append(either)
        return ([sp.false] if sp.false in conds else conds), True
    for k, c in enumerate(coeffs):
        rel = _param_rel(c, params, ">" if (strict and k == 0) else ">=")
        if rel is sp.false:
            return [sp.false], True
        if rel is not sp.true:
            conds.append(rel)
    return conds, g.degree() <= 1


def _conditions(polys: list, params: tuple, strict: tuple = ()) -> tuple:
    """``(conditions, exact)`` on ``params`` for every named polynomial (in Omega) to be ``>= 0`` for
    ``Omega > 0`` (``> 0`` at ``Omega -> 0`` for the names in ``strict``), without repeats
    (:func:`_params_condition`)."""
    conds, exact = [], True
    for name, g in polys:
        c, ex = _params_condition(_w_poly(g, params)[0], params, strict=name in strict)
        exact = exact and ex
        for rel in c:
            if rel not in conds:
                conds.append(rel)
    return conds, exact


def _hurwitz_cubic(F: sp.Poly) -> tuple:
    """The Routh-Hurwitz polynomials of a cubic factor ``F(x)`` after ``x = (1 + z)/(1 - z)``.

    The disk ``|x| < 1`` maps to ``Re z < 0``; ``(1 - z)**3 F`` has coefficients
    ``b_0 .. b_3`` and all its roots there iff the ``b_k`` share a sign and
    ``b_2 b_1 - b_3 b_0`` has it too (the Hurwitz determinant). Returns
    ``([(name, polynomial in Omega)], certified)``, the polynomials oriented so
    that each must be ``>= 0`` (``b_0``, ``8 F(1)`` up to sign, fixes the
    orientation).

    Non-strict, these conditions are necessary for every root in the closed
    disk (limits of strictly stable polynomials). ``certified``: they are also
    sufficient, with every root on the circle simple, because ``b_0`` is free
    of the parameters and positive for ``Omega > 0`` and ``b_2`` is a positive
    number at ``Omega = 0`` and (by its own condition) linear in ``Omega**2``:
    then ``b_1 = 0`` or ``b_2 = 0`` would make the determinant ``-b_3 b_0 < 0``;
    with ``b_3 > 0`` and determinant 0 the cubic is
    ``(b_3 z + b_2)(z**2 + b_1/b_3)``, roots ``-b_2/b_3`` and a simple pair on
    the axis; ``b_3`` vanishing (a root ``x = -1``) leaves ``b_2 > 0``, so
    ``-1`` is simple.
    """
    z = sp.Symbol("z")
    Q = sp.expand(sp.cancel((1 - z) ** 3 * F.as_expr().subs(S.x, (1 + z) / (1 - z))))
    b = [sp.expand(Q.coeff(z, k)) for k in range(4)]
    lead = sp.Poly(b[0], Omega)
    sign = 1 if lead.LC().is_number and lead.LC() > 0 else -1
    if not lead.LC().is_number:
        raise ValueError("the orientation of the Hurwitz polynomials depends on the parameters")
    b = [sign * c for c in b]
    w = sp.Symbol("w", positive=True)
    b0w, b2w = (sp.Poly(sp.expand(c.subs(Omega, sp.sqrt(w))), w) for c in (b[0], b[2]))
    certified = (
        b0w.free_symbols <= {w} and not b0w.is_zero  # free of the parameters, not identically 0
        and _nonneg_on_positive_axis(b0w, w) and not _positive_roots(b0w)
        and b2w.degree() <= 1 and sp.sympify(b2w.eval(0)).is_number and b2w.eval(0) > 0
    )
    return [
        ("b3 >= 0 (leading)", b[3]),
        ("b2 >= 0", b[2]),
        ("b1 >= 0", b[1]),
        ("b0 >= 0", b[0]),
        ("b2 b1 - b3 b0 >= 0 (Hurwitz)", sp.expand(b[2] * b[1] - b[3] * b[0])),
    ], bool(certified)


def _family_one_parameter(d: DerivedMethod) -> dict:
    """The exact stable set of a one-parameter family (:mod:`.family_stability`) as a stability entry."""
    res = family_stability.stable_set(d)
    (par,) = d.parameters
    # a value left undecided outside the admissible range does not touch the admissible members
    inside = [r for r in res["undecided"] if par.admits(r)]
    outside = [r for r in res["undecided"] if r not in inside]
    out = {
        "conditions": family_stability.conditions(par.symbol, res["intervals"]),
        # exact on the admissible range where nothing there is undecided (the method text names the
        # values left undecided outside it, which the conditions exclude)
        "exact": not inside,
        "kind": "necessary and sufficient" if not inside else "undecided",
        # True: every admissible member in the exact stable set; False: an admissible interval outside
        # it (its members proved unstable); None: inside but with undecided critical values
        "unconditionally_stable": (None if inside else True)
        if family_stability.admissible_within(par, res["intervals"]) else False,
        "method": res["method"] + (
            f"; undecided at {', '.join(sp.sstr(r) for r in inside)}" if inside else ""
        ) + (
            f"; necessary and sufficient on the admissible range {par.range_text()}, undecided outside it at "
            f"{', '.join(f'{sp.sstr(r)} ~ {sp.N(r, 6)}' for r in outside)}" if outside else ""
        ),
    }
    return out


def reparametrised_stability(d: DerivedMethod) -> list:
    """For each one-parameter reparametrisation (e.g. generalized-alpha's ``rho_inf``): its exact stable set.

    Returns ``[(reparametrisation name, entry of :func:`_family_one_parameter`)]``;
    reparametrisations of more parameters are skipped.
    """
    out = []
    for rp in d.reparametrisations:
        if len(rp.parameters) != 1:
            continue
        try:
            out.append((rp.name, _family_one_parameter(family_stability.reparametrised(d, rp))))
        except family_stability.NotDecided:
            continue
    return out


@per_derivation
def stability(d: DerivedMethod) -> dict:
    """Stability of the undamped scheme for every ``Omega > 0`` (section 4).

    Two states with rational coefficients: the Schur-Cohn (Jury) conditions on
    eqs. (28)-(29), exact (with parameters: the conditions on them). Otherwise
    (more states, irrational constants, or where the Jury route does not apply)
    the exact scan of :mod:`.circle` (boundary candidates from the resultant of
    the characteristic polynomial and its reciprocal); where that does not
    apply either, the dense 30-digit sweep of ``rho(A)``.

    Returns
    -------
    dict with
        ``unconditionally_stable`` : bool, ``rho(A) <= 1`` for all ``Omega > 0``
            (for a method with free parameters: for all parameter values, so
            ``False``; see ``conditions``);
        ``conditions`` : list of sympy relationals in the parameters, all of
            which together are necessary and sufficient (``exact``) for
            unconditional stability; empty without parameters;
        ``exact`` : whether the conditions are necessary as well as sufficient;
        ``stability_limit`` : the largest ``Omega`` up to which ``rho <= 1``
            (``oo`` when unconditionally stable), methods without parameters;
        ``windows`` : stable intervals ``(lo, hi)`` beyond the limit (``None``
            where not computed);
        ``method`` : how it was decided;
        ``spectral_radius`` : ``rho(A)`` as a function of ``Omega`` (Piecewise
            where the eigenvalues turn real; ``None`` where no closed form);
        ``spectral_radius_infinity`` : ``rho(A)`` as ``Omega -> oo``.
    """
    params = tuple(d.params)
    out: dict = {"windows": None}
    jury_route = d.n_states == 2 and ch.is_rational(d)
    jury = None
    if params:
        try:
            jury = _jury(d) if jury_route else _factor_jury(d)
            for _, g in jury:
                _w_poly(g, params)
        except ValueError:
            jury = None
    family = None
    # one parameter: the exact family decision where Schur-Cohn does not apply, or where its polynomials
    # in Omega**2 are of degree > 2 and their coefficient signs are only sufficient (the mixed Pade
    # members: such a sign fails on rho_inf in [0, 1], while every member is stable); kept only if decided
    jury_exact = jury is not None and _conditions(jury, params, strict=("c2 > 0",))[1]
    if params and len(params) == 1 and not jury_exact:
        try:
            family = _family_one_parameter(d)
        except family_stability.NotDecided:
            family = None
        if family is not None and jury is not None and family["unconditionally_stable"] is None:
            family = None
    hurwitz = None
    if params and jury is None and family is None:
        try:
            hurwitz = _factor_hurwitz(d)
        except ValueError:
            hurwitz = None
    if family is not None:
        out.update(family)
        out["stability_limit"] = None
    elif params and jury is not None:
        conds, exact = _conditions(jury, params, strict=("c2 > 0",))
        out["conditions"] = conds
        out["exact"] = exact
        out["kind"] = "necessary and sufficient" if exact else "sufficient"
        out["unconditionally_stable"] = admissible.family_flag(d.parameters, conds, out["kind"])
        out["stability_limit"] = None
        where = "eqs. (28)-(29)" if jury_route else "each factor of the characteristic polynomial"
        out["method"] = f"Schur-Cohn conditions on {where}, " + ("exact" if exact else "sufficient only")
    elif hurwitz is not None:
        polys, certified = hurwitz
        conds, exact = _conditions(polys, params)
        if not exact:
            raise ValueError(f"{d.name}: a Hurwitz polynomial of degree > 2 in Omega**2")
        out["conditions"] = conds
        out["exact"] = certified
        out["kind"] = "necessary and sufficient" if certified else "necessary"
        out["unconditionally_stable"] = admissible.family_flag(d.parameters, conds, out["kind"])
        out["stability_limit"] = None
        out["method"] = (
            "Routh-Hurwitz conditions (non-strict) on every factor after x = (1 + z)/(1 - z), for every Omega > 0: "
            "necessary (limits of strictly stable polynomials)"
            + ("; sufficient, with the roots on the unit circle simple, as b0 is positive and free of the "
               "parameters and b2 a positive number at Omega = 0 (see accuracy._hurwitz_cubic)" if certified else
               "; not certified sufficient (a double root on the circle may be defective): recorded as necessary")
        )
    elif params:
        out["unconditionally_stable"] = None
        out["conditions"] = []
        out["exact"] = False
        out["kind"] = "undecided"
        out["stability_limit"] = None
        out["method"] = (
            "not decided: a family of several parameters whose characteristic polynomial has a factor of "
            "degree > 3 in x, or irrational constants (evaluate a member)"
        )
    else:
        decided = False
        if jury_route:
            try:
                ok, limit = _exact_unconditional(d)
                out["method"] = "Schur-Cohn conditions on eqs. (28)-(29), exact"
                limit = sp.oo if ok else sp.nsimplify(limit)
                decided = True
            except ValueError:
                pass
        scan = None
        try:
            scan = circle.scan(d)
        except (circle.NotDecided, ValueError, NotImplementedError):
            scan = None
        if scan is not None:
            out["windows"] = scan["windows"]
            if not decided:
                ok, limit = scan["stable"], scan["limit"]
                out["method"] = scan["method"]
                decided = True
        if not decided:  # no exact decision: the dense 30-digit sweep of section 4
            _, rhos = spectral_radius_sweep(d)
            ok, limit = sweep_stable(rhos), None
            out["method"] = "numeric sweep, Omega in [1e-6, 1e6], 2001 points, 30 digits"
            out["kind"] = "sweep"  # not a proof: the record says so
        out["unconditionally_stable"] = ok
        out["conditions"] = []
        out["exact"] = decided
        out["stability_limit"] = sp.oo if ok else limit
    try:
        out["spectral_radius"] = spectral_radius(d)
    except ValueError:
        out["spectral_radius"] = None
    try:
        out["spectral_radius_infinity"] = spectral_radius_infinity(d)
    except ValueError:
        out["spectral_radius_infinity"] = None
    if jury_route and (out["spectral_radius"] is None or out["spectral_radius_infinity"] is None):
        out["spectral_radius"] = out["spectral_radius_infinity"] = None  # as before: both or neither
    return out


def _exact_unconditional(d: DerivedMethod) -> tuple:
    """``(rho <= 1 for all Omega > 0, largest Omega up to which rho <= 1)``, two states, no parameters.

    Exact: the end of the first stability window in ``w = Omega**2``
    (:func:`.two_state.windows`: the positive real roots of the Schur-Cohn
    polynomials split ``w > 0`` into intervals, each tested at a rational point
    strictly inside it, each root decided exactly; a zero of ``c2``, an
    eigenvalue through infinity, and a defective double eigenvalue on the unit
    circle also end the stable range).
    """
    P = sp.Poly(frequency.resonance_polynomial(d), S.x)
    c2, c1, c0 = (two_state.in_w(c) for c in P.all_coeffs())
    ok, lim = two_state.limit(two_state.windows(c2, c1, c0, d.A.subs(xi, 0)))
    return ok, sp.oo if ok else sp.sqrt(lim)


def _defective_unit_roots(d: DerivedMethod) -> list:
    """``Omega > 0`` where A has a double eigenvalue ``+-1`` but is not ``+-I`` (linear growth)."""
    P = sp.Poly(frequency.resonance_polynomial(d), S.x)
    A0 = d.A.subs(xi, 0)
    bad = []
    for x0 in (1, -1):
        val = sp.expand(P.as_expr().subs(S.x, x0))
        der = sp.expand(sp.diff(P.as_expr(), S.x).subs(S.x, x0))
        g = sp.gcd(sp.Poly(val, Omega), sp.Poly(der, Omega))
        if g.degree() <= 0:
            continue
        # A = x0 I at a root r exactly when r**2's minimal polynomial divides the numerator of every
        # entry of A - x0 I in w = Omega**2 (no root of a denominator: A is finite for Omega > 0)
        for r in g.real_roots():
            if r > 0 and (A0.shape != (2, 2) or not two_state.scalar_at(A0, x0, r**2)):
                bad.append(r)
    return bad


def spectral_radius(d: DerivedMethod) -> sp.Expr:
    """``rho(A)`` (undamped) in ``Omega``: ``sqrt(det A)`` while the eigenvalues are complex.

    Where they are real (the radicand ``R`` of eqs. 30-31 negative),
    ``|p| + sqrt(p**2 - q)`` with ``p = trace(A)/2``, ``q = det(A)``. More
    states (or irrational constants): the largest of the root moduli of the
    factors of the characteristic polynomial when each has degree <= 2 in
    ``x``; ``None`` otherwise (no closed form).
    """
    if d.n_states > 2 or not ch.is_rational(d):
        mods = []
        for F, _k in ch.factors(d, False):
            m = ch._modulus_expr(F)
            if m is None:
                return None
            if m != 0:
                mods.append(m)
        if not mods:
            return sp.Integer(0)
        return mods[0] if len(mods) == 1 else sp.Max(*mods)
    p, q = _char(d, damped=False)
    _, R, _ = frequency._eps_parts(d)
    rho_c = sp.sqrt(sp.factor(q))
    rho_r = sp.Abs(sp.factor(p)) + sp.sqrt(sp.factor(p**2 - q))
    if not d.params:
        Rw, w = _w_poly(R, ())
        if _nonneg_on_positive_axis(Rw, w):
            return sp.simplify(rho_c)
    return sp.Piecewise((rho_c, sp.factor(R) >= 0), (rho_r, True))


def spectral_radius_infinity(d: DerivedMethod) -> sp.Expr:
    """``lim rho(A)`` as ``Omega -> oo`` (undamped), from the leading coefficients of eqs. (28)-(29).

    More states: the largest root modulus of the leading-coefficient
    polynomial (:func:`.characteristic.leading_radius`), exact,
    parameters kept symbolic (generalized-alpha: ``rho_inf`` itself). ``oo``
    where an eigenvalue grows without bound (the leading coefficient of x**n vanishes).
    """
    if d.n_states > 2 or not ch.is_rational(d):
        return ch.leading_radius(d)
    P = frequency.resonance_polynomial(d)
    coeffs = [sp.expand(c) for c in sp.Poly(P, S.x).all_coeffs()]
    m = max(sp.degree(c, Omega) for c in coeffs)
    lead = [sp.Poly(c, Omega).coeff_monomial(Omega**m) for c in coeffs]
    c2, c1, c0 = lead
    if c2 == 0:  # an eigenvalue of A grows without bound (explicit: central difference, a family's too)
        return sp.oo
    if not d.params:
        return two_state.radius_at_infinity(*coeffs, Omega)
    disc = sp.expand(c1**2 - 4 * c0 * c2)
    complex_rho = sp.sqrt(sp.factor(c0 / c2))
    real_rho = (sp.Abs(c1) + sp.sqrt(disc)) / (2 * sp.Abs(c2))
    return sp.Piecewise((complex_rho, disc <= 0), (real_rho, True))


def spectral_radius_sweep(d: DerivedMethod, n: int = 2001, lo: float = 1e-6, hi: float = 1e6, dps: int = 30, values=None):
    """``rho(A)`` on a log-spaced grid of ``Omega`` in ``[lo, hi]`` at ``dps`` digits (mpmath).

    For methods without a symbolic result (and as independent evidence in the
    tests). ``values`` maps the method's parameters to numbers.

    Returns
    -------
    (Omegas, rhos) : lists of ``mpmath.mpf``, length ``n``.
    """
    import mpmath

    if d.n_states > 2:
        return _sweep_roots(d, n, lo, hi, dps, values)
    p, q = _char(d, damped=False)
    subs = {k: sp.nsimplify(v) for k, v in (values or {}).items()}
    p, q = sp.sympify(p).subs(subs), sp.sympify(q).subs(subs)
    disc = sp.cancel(sp.together(p**2 - q))  # exact: no cancellation in p**2 - q near Omega = 0
    fp = sp.lambdify(Omega, p, modules="mpmath")
    fq = sp.lambdify(Omega, q, modules="mpmath")
    fdisc = sp.lambdify(Omega, disc, modules="mpmath")
    with mpmath.workdps(dps):
        Os = _sweep_grid(lo, hi, n)
        rhos = []
        for O in Os:
            pv, qv = mpmath.mpf(fp(O)), mpmath.mpf(fq(O))
            root = mpmath.sqrt(mpmath.mpc(fdisc(O)))
            big = pv + root if mpmath.re(pv) >= 0 else pv - root  # no cancellation in the larger root
            small = qv / big if big != 0 else pv - root
            rhos.append(max(abs(big), abs(small)))
    return Os, rhos


def _sweep_grid(lo: float, hi: float, n: int) -> list:
    """``n`` values of ``Omega`` evenly spaced in ``log10`` from ``lo`` to ``hi`` (mpmath, at the working precision)."""
    import mpmath

    a, b = mpmath.log10(mpmath.mpf(lo)), mpmath.log10(mpmath.mpf(hi))
    return [mpmath.mpf(10) ** (a + (b - a) * k / (n - 1)) for k in range(n)]


def _sweep_roots(d: DerivedMethod, n: int, lo: float, hi: float, dps: int, values=None):
    """``rho(A)`` on the grid of :func:`spectral_radius_sweep`: eigenvalues of ``A`` (``dt = 1``; similar for any dt).

    A multiple eigenvalue is found to about ``dps/m`` digits only (``m`` its
    multiplicity); the sweep is the fallback where the exact scan does not apply.
    """
    import mpmath

    subs = {k: sp.nsimplify(v) for k, v in (values or {}).items()}
    A = d.A.subs(xi, 0).subs(subs).subs(dt, 1)
    fA = sp.lambdify(Omega, A, modules="mpmath")
    with mpmath.workdps(dps):
        Os = _sweep_grid(lo, hi, n)
        rhos = []
        for O in Os:
            M = mpmath.matrix(fA(O).tolist() if hasattr(fA(O), "tolist") else fA(O))
            ev = mpmath.eig(M, left=False, right=False)
            rhos.append(max(abs(e) for e in ev))
    return Os, rhos


def sweep_stable(rhos, dps: int = 30) -> bool:
    """``max(rho) <= 1`` up to the sweep's precision (``10**(5 - dps)``: a few digits for round-off)."""
    import mpmath

    with mpmath.workdps(dps):
        return bool(max(rhos) <= 1 + mpmath.mpf(10) ** (5 - dps))

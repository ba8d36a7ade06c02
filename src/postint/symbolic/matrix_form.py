"""The matrix form of a method's step: its equations for ``M u'' + C u' + K u = p(t)`` (eq. 1).

A method's step equations, as its producer writes them before solving
(:func:`step_system`: eqs. 15-16 for postintegration, the given equations for
step equations), are linear in the unknowns, and ``omega`` and ``xi`` enter
them only through ``omega**2`` (stiffness per unit mass) and ``2 xi omega``
(damping per unit mass). With ``k = omega**2`` and ``c = 2 xi omega`` as
symbols each coefficient must be affine in ``k`` and ``c`` (no ``k*c``,
``k**2``: checked exactly, refused with :class:`MatrixFormError`); then, for
matrices, ``k -> M^-1 K``, ``c -> M^-1 C`` and every row multiplied by ``M``,
each equation is exactly

    sum_j (a_j M + b_j dt C + c_j dt**2 K) z_j
        = sum_l (a_l M + b_l dt C + c_l dt**2 K) y_l + sum_i d_i dt**2 p_i

in the scaled variables ``z = dt**s x`` (``s`` = 0 for a displacement, 1 for a
velocity, 2 for an acceleration, found from the equations' dimensions for an
intermediate), ``y`` the state at ``t_n`` and ``p_i`` the load at the method's
``i``-th sample. The block coefficients ``(a, b, c)`` and ``d`` are exact
numbers, or expressions in the method's parameters. For one degree of freedom
(``M = 1``, ``C = 2 xi omega``, ``K = omega**2``) they give the scalar A and B
of eqs. (10)-(11) exactly (tests/test_matrix_form.py checks that for every
registered method).

How the step is solved (:func:`solve_plan`), exactly, here, once per method:

1. Kinematic elimination. A combination of rows with no ``C``, ``K`` or load
   term (the left null space of those coefficients) is a relation between the
   unknowns and the old state alone, ``M (sum alpha_j z_j - sum alpha_l y_l) = 0``
   with ``M`` invertible: Newmark's displacement and velocity updates, the
   trapezoidal rule's ``u_{n+1} = u_n + dt (v_n + v_{n+1})/2``. Each such
   relation is solved for one unknown and substituted: no matrix solve. Of the
   possible choices of the eliminated unknowns the plan takes the one whose
   remaining system is cheapest (smallest coupled blocks, fewest solves and
   factorisations, pivots that are numbers, fewest matrix products). What
   remains is ``r`` blocks of ``N`` unknowns: ``r = 1`` for the trapezoidal rule
   and for generalized-alpha, HHT and WBZ in the state ``(u, v, a)``
   (``(1 - alpha_m) M + (1 - alpha_f) gamma dt C + (1 - alpha_f) beta dt**2 K``).
2. Block triangular order. The remaining rows and unknowns are ordered into
   diagonal blocks solved one after the other (the strongly connected
   components of the pattern): a method of state ``(u, v)`` whose step needs the
   acceleration at ``t_n`` solves ``M a_n = p_n - C v_n - K u_n`` first (a block
   of ``M`` alone; central differences, then ``M + dt C/2``); rho_inf-Bathe
   solves ``M``, then each sub-step's effective matrix.
   Where kinematics leave a coupled block, a combination of rows whose unknowns
   carry ``M`` alone, ``M (sum kz_j z_j) = r`` (a mass relation: any right-hand
   side), gives a new unknown ``m = sum kz_j z_j`` solved with ``M``, and the
   relation ``m = sum kz_j z_j`` is eliminated like a kinematic one. Newmark's
   family in ``(u, v)`` (linear acceleration, ``newmark``): ``M m = ...`` with
   ``m = gamma u_{n+1} - beta dt v_{n+1}``, then ``M + gamma dt C + beta dt**2 K``
   for ``v_{n+1}`` (the state carries no acceleration, so ``M`` is solved every
   step; the plan divides by ``gamma``, listed under ``nonzero``).
3. A coupled block of two unknowns ``(x, x')`` (PI3: ``u_{n+1}, v_{n+1}``) is
   tested for the first-order structure: with ``F = [[0, I], [-M^-1 K, -M^-1 C]]``
   the rows are, up to an invertible numeric combination ``S``, those of
   ``diag(M) T Q(dt F)`` for a quadratic ``Q(z) = 1 + q1 z + q2 z**2`` and
   ``T = [[I, 0], [M^-1 C, I]]``, namely
   ``[(M - q2 dt**2 K) x + (q1 M - q2 dt C) x', (dt C - q1 dt**2 K) x + (M - q2 dt**2 K) x']``
   (the extra factor ``T`` removes the products ``M^-1 C M^-1 K`` that ``F**2``
   has, so that the rows stay linear in M, C, K). Solved exactly for ``S``,
   ``q1``, ``q2``. Then ``Q(z) = (1 - theta1 z)(1 - theta2 z)`` with ``theta`` the
   roots of ``theta**2 + q1 theta + q2 = 0``, and by partial fractions
   ``Q(dt F)^-1 = (theta1 (I - theta1 dt F)^-1 - theta2 (I - theta2 dt F)^-1) / (theta1 - theta2)``
   (polynomials in the one matrix ``F`` commute: this holds for matrices, not
   only for one degree of freedom). Each factor reduces to one ``N x N`` system,
   ``(M + theta dt C + theta**2 dt**2 K) w = s1 + theta s2`` with ``s = S b``
   the combined right-hand sides, and the solution is
   ``x = (theta1 w1 - theta2 w2)/(theta1 - theta2)``,
   ``x' = (w1 - w2)/(theta1 - theta2)`` (the terms in ``M^-1`` cancel). For
   complex conjugate roots (PI3: ``Q = 1 - z/2 + z**2/12``, the (2,2) Pade
   denominator of ``exp(z)``, ``theta = (3 +- i sqrt(3))/12``) and real data
   ``w2 = conj(w1)``: one complex factorisation and one complex solve per step,
   ``x = Im(theta1 w1)/Im(theta1)``, ``x' = Im(w1)/Im(theta1)`` (Song,
   Eisentraeger & Zhang 2022 factor Pade-type schemes this way). Real distinct
   roots: two real factorisations and solves.
4. Any other coupled block is solved as one sparse system of its ``r N``
   unknowns, interleaved per degree of freedom (``coupled``).

Every step of this is exact (rational functions of the parameters over the
algebraic numbers); a pivot or determinant that depends on the parameters is
listed under ``nonzero`` so that the run side can refuse a parameter value
where it vanishes. :func:`record_entry` writes it all as strings (the record
key ``matrix_form``, emitted as ``MATRIX_FORM`` in the kernel module).
"""

from __future__ import annotations

import itertools
from dataclasses import dataclass, field

import sympy as sp

from postint.symbolic import symbols as S
from postint.symbolic.methods.derived import NotDerivableError, exact_zero
from postint.symbolic.records import expr_text, parameter_record

#: omega**2 and 2 xi omega as symbols (stiffness and damping per unit mass)
K_SYM = sp.Symbol("_stiffness", positive=True)
C_SYM = sp.Symbol("_damping", nonnegative=True)
#: the three matrices of a block coefficient, in the order of a triple (a, b, c)
MATRICES = ("M", "C", "K")
#: time dimension (power of seconds) of each state; a force per unit mass is an acceleration
STATE_DIM = {"u": 0, "v": -1, "a": -2}


class MatrixFormError(NotDerivableError):
    """A method's step equations have no matrix form (the message names the method and why)."""


def step_system(definition, startup: int | None = None) -> tuple:
    """``(unknowns, knowns, forces, residuals)`` of a registry definition (its producer's hook);
    ``startup``: of that start-up step of a multistep method instead of its own step."""
    if startup is None:
        return definition.step_system()
    return definition.step_system(startup=startup)


def _dim(label: str) -> int:
    """The time dimension of a state label (a history state's is its base's: ``u_2`` is a displacement)."""
    return STATE_DIM[label.partition("_")[0]]


# ------------------------------------------------------------------ exact arithmetic

def _simp(e) -> sp.Expr:
    e = sp.cancel(sp.together(sp.sympify(e)))
    return sp.Integer(0) if e != 0 and exact_zero(e) else e


def _is_zero(e) -> bool:
    return e == 0 or exact_zero(e)


def _tidy(e) -> sp.Expr:
    """A readable exact form: factored, radicals rationalised."""
    e = _simp(e)
    if e.is_number:
        return sp.nsimplify(sp.radsimp(e)) if not e.is_Rational else e
    return sp.factor(e)


class Field:
    """Exact arithmetic in the smallest SymPy domain holding the given numbers and expressions
    (``QQ``, ``QQ<sqrt(3)>``, ``ZZ(beta, gamma)``, the rational functions over an algebraic
    field such as ``QQ<sqrt(5)>(rho_inf)``, else ``EX``): canonical elements, so that a zero
    test is exact and cheap."""

    def __init__(self, exprs):
        exprs = [sp.sympify(e) for e in exprs] + [sp.Integer(1)]
        self.K, _ = sp.construct_domain(exprs, field=True, extension=True)
        if getattr(self.K, "is_EX", False):
            # parameters over radicals (a mixed Pade member's rho_inf with its Lobatto nodes):
            # the rational functions over the algebraic field, where EX would cancel expressions
            symbols = sorted(set().union(*(e.free_symbols for e in exprs)), key=sp.default_sort_key)
            radicals = sorted({a for e in exprs for a in e.atoms(sp.Pow)
                               if a.base.is_number and a.exp.is_Rational and not a.exp.is_Integer}, key=sp.default_sort_key)
            if symbols and radicals:
                K = sp.QQ.algebraic_field(*radicals).frac_field(*symbols)
                try:
                    [K.from_sympy(e) for e in exprs]
                except (sp.CoercionFailed, sp.PolynomialError):
                    pass  # not rational in the symbols over those radicals: EX stays
                else:
                    self.K = K
        self.zero, self.one = self.K.zero, self.K.one
        self._denominators = {}

    def __call__(self, e):
        return self.K.from_sympy(sp.sympify(e))

    def sympy(self, x) -> sp.Expr:
        return self.K.to_sympy(x)

    def is_zero(self, x) -> bool:
        return self.K.is_zero(x)

    def is_const(self, x) -> bool:
        """Free of the parameters (a number of the domain)."""
        if getattr(self.K, "is_FractionField", False):
            return x.numer.is_ground and x.denom.is_ground
        if getattr(self.K, "is_EX", False) or getattr(self.K, "is_EXRAW", False):
            return self.sympy(x).is_number
        return True

    def cost(self, x) -> tuple:
        """Pivot preference: a number first, then the shortest."""
        return (0 if self.is_const(x) else 1, len(str(x)))

    def rref(self, rows: list, ncols: int) -> tuple:
        """Reduced row echelon form: ``(rows, pivot columns)``, numbers preferred as pivots."""
        R = [list(row) for row in rows]
        pivots, r = [], 0
        for j in range(ncols):
            cand = [i for i in range(r, len(R)) if not self.is_zero(R[i][j])]
            if not cand:
                continue
            i = min(cand, key=lambda i: (self.cost(R[i][j]), i))
            R[r], R[i] = R[i], R[r]
            inv = self.one / R[r][j]  # one inversion per pivot (in an algebraic field each is a gcdex)
            R[r] = [e if self.is_zero(e) else e * inv for e in R[r]]
            for k in range(len(R)):
                if k != r and not self.is_zero(R[k][j]):
                    f = R[k][j]
                    R[k] = [x if self.is_zero(y) else x - f * y for x, y in zip(R[k], R[r])]
            pivots.append(j)
            r += 1
            if r == len(R):
                break
        return R, pivots

    def left_nullspace(self, rows: list) -> list:
        """A basis of ``{w : sum_i w_i rows[i] = 0}``."""
        m = len(rows)
        if m == 0:
            return []
        p = len(rows[0])
        if p == 0:
            return [[self.one if i == k else self.zero for i in range(m)] for k in range(m)]
        R, piv = self.rref([[rows[i][j] for i in range(m)] for j in range(p)], m)
        basis = []
        for f in (j for j in range(m) if j not in piv):
            w = [self.zero] * m
            w[f] = self.one
            for r, pc in enumerate(piv):
                w[pc] = -R[r][f]
            basis.append(self.primitive(w))
        return basis

    def primitive(self, w: list) -> list:
        """``w`` times a common factor that clears the parameters from its denominators
        (a relation then divides only where it has to)."""
        if not getattr(self.K, "is_FractionField", False):
            return w
        den = self.one
        for x in w:
            if not self.is_zero(x) and not x.denom.is_ground:
                d = self.K.from_sympy(sp.factor(self.sympy(x)).as_numer_denom()[1])
                den = den * d / self.K.from_sympy(sp.gcd(self.sympy(den), self.sympy(d)))
        return [x * den for x in w]

    def denominators(self, x) -> dict:
        """The parameter-dependent irreducible factors of ``x``'s denominator, by their text."""
        if self.is_zero(x) or self.is_const(x):
            return {}
        key = str(x)
        if key not in self._denominators:
            if getattr(self.K, "is_FractionField", False):
                found = {str(f): f.as_expr() for f, _ in x.denom.factor_list()[1] if not f.is_ground}
            else:
                den = sp.fraction(sp.cancel(self.sympy(x)))[1]
                found = {str(f): f for f, _ in sp.factor_list(den)[1] if not f.is_number}
            self._denominators[key] = found
        return self._denominators[key]

    def inverse(self, A: list) -> list | None:
        n = len(A)
        R, piv = self.rref([list(A[i]) + [self.one if i == j else self.zero for j in range(n)] for i in range(n)], n)
        return [R[i][n:] for i in range(n)] if piv == list(range(n)) else None

    def det(self, A: list):
        """The determinant, by elimination (the product of the pivots)."""
        R = [list(row) for row in A]
        n, out = len(R), self.one
        for j in range(n):
            i = next((i for i in range(j, n) if not self.is_zero(R[i][j])), None)
            if i is None:
                return self.zero
            if i != j:
                R[i], R[j] = R[j], R[i]
                out = -out
            out = out * R[j][j]
            inv = self.one / R[j][j]
            for k in range(j + 1, n):
                f = R[k][j] * inv
                R[k] = [x - f * y for x, y in zip(R[k], R[j])]
        return out

    def solve(self, eqs: list, n: int) -> list | None:
        """The unique solution of the linear equations ``row[:n] . x = row[n]``, or None."""
        R, piv = self.rref([list(e) for e in eqs], n + 1)
        if n in piv or piv != list(range(n)):
            return None
        return [R[i][n] for i in range(n)]


# ------------------------------------------------------------------ the matrix form

Triple = tuple  # (a, b, c): a M + b dt C + c dt**2 K


def _zero_triple() -> Triple:
    return (sp.Integer(0),) * 3


def _add(t: Triple, u: Triple, f=1) -> Triple:
    return tuple(_simp(a + f * b) for a, b in zip(t, u))


def _scale(t: Triple, f) -> Triple:
    return tuple(_simp(f * a) for a in t)


def _nonzero_triple(t: Triple) -> bool:
    return any(not _is_zero(a) for a in t)


@dataclass
class Row:
    """One block row: ``sum lhs[z] z = sum rhs[y] y + sum load[i] dt**2 p_i`` (triples by name)."""

    lhs: dict
    rhs: dict
    load: list


@dataclass
class MatrixForm:
    """The exact block coefficients of one method's step (module docstring).

    ``unknowns`` and ``knowns`` are names with their scale powers (``z = dt**s x``);
    the unknowns start with the new state, the knowns are the old state, in the
    order of ``states``; ``samples`` are the method's sample fractions.
    """

    name: str
    states: tuple
    unknowns: tuple
    knowns: tuple
    scale: dict
    samples: tuple
    rows: list
    parameters: tuple = ()
    reparametrisations: tuple = ()
    params: tuple = field(default_factory=tuple)

    @property
    def new_state(self) -> tuple:
        return self.unknowns[: len(self.states)]

    def scalar_step(self) -> tuple:
        """``(A, B)`` of eqs. (10)-(11) for one degree of freedom: ``M = 1``,
        ``C = 2 xi omega``, ``K = omega**2``, in the unscaled states; exact, in
        ``omega``, ``xi``, ``dt`` and the parameters."""
        w, xi, h = S.omega, S.xi, S.dt
        val = lambda t: t[0] + t[1] * h * 2 * xi * w + t[2] * h**2 * w**2  # noqa: E731
        m = len(self.unknowns)
        L = sp.Matrix(m, m, lambda i, j: val(self.rows[i].lhs.get(self.unknowns[j], _zero_triple())))
        R = sp.Matrix(m, len(self.knowns), lambda i, j: val(self.rows[i].rhs.get(self.knowns[j], _zero_triple())))
        D = sp.Matrix(m, len(self.samples), lambda i, j: self.rows[i].load[j])
        X = L.LUsolve(R.row_join(D))
        n = len(self.states)
        A = sp.Matrix(n, n, lambda i, j: X[i, j] * h ** (self.scale[self.knowns[j]] - self.scale[self.unknowns[i]]))
        B = sp.Matrix(n, len(self.samples), lambda i, j: X[i, len(self.knowns) + j] * h ** (2 - self.scale[self.unknowns[i]]))
        return A, B


def _dims(what: str, terms: list, known_dims: dict, unknown_names: set) -> tuple:
    """Time dimensions of the intermediates and of each row, from the terms' dimensions.

    ``terms[r]``: ``[(var, dt power, k degree, c degree)]``; a term's dimension is
    ``dim(var) + p - 2 i - j``, equal for every term of a row.
    """
    dims = dict(known_dims)
    row_dim = [None] * len(terms)
    changed = True
    while changed:
        changed = False
        for r, ts in enumerate(terms):
            for var, p, i, j in ts:
                if var in dims:
                    d = dims[var] + p - 2 * i - j
                    if row_dim[r] is None:
                        row_dim[r], changed = d, True
                    elif row_dim[r] != d:
                        raise MatrixFormError(f"{what}: equation {r} is not homogeneous in time (terms of dimension s**{row_dim[r]} and s**{d})")
            if row_dim[r] is not None:
                for var, p, i, j in ts:
                    if var not in dims:
                        dims[var] = row_dim[r] - p + 2 * i + j
                        changed = True
    missing = sorted(v for v in unknown_names if v not in dims)
    if missing or any(d is None for d in row_dim):
        raise MatrixFormError(f"{what}: the time dimension of {', '.join(missing) or 'an equation'} is not determined")
    return dims, row_dim


def matrix_form(d, startup: int | None = None) -> MatrixForm:
    """The exact matrix form of a derived method ``d`` (its ``source`` gives the step equations).

    Raises
    ------
    MatrixFormError
        An equation that is not linear in the unknowns, not affine in
        ``omega**2`` and ``2 xi omega`` (a product of the two, a power), a force
        multiplied by them, an equation that is not homogeneous in time.
    """
    what = f"matrix form of {d.name!r}" + ("" if startup is None else f", start-up step {startup}")
    unknowns, knowns, forces, eqs = step_system(d.source, startup)
    if len(forces) != len(d.samples):
        raise MatrixFormError(f"{what}: {len(forces)} force symbols for {len(d.samples)} samples")
    n = len(d.states)
    names_u = tuple(str(x) for x in unknowns)
    names_k = tuple(str(x) for x in knowns)
    variables = list(unknowns) + list(knowns) + list(forces)
    name_of = {x: str(x) for x in variables}
    known_dims = {str(x): _dim(q) for x, q in zip(knowns, d.states)}
    known_dims.update({str(x): _dim(q) for x, q in zip(unknowns[:n], d.states)})
    known_dims.update({str(f): -2 for f in forces})

    gens = variables + [K_SYM, C_SYM]
    per_row = []  # [(var name, dt power, i, j, coefficient without dt)]
    for r, e in enumerate(eqs):
        e = sp.expand(sp.sympify(e).subs(S.xi, C_SYM / (2 * S.omega)))
        e = sp.expand(e.subs(S.omega, sp.sqrt(K_SYM)))
        if S.omega in e.free_symbols or S.xi in e.free_symbols or any(
            a.base == K_SYM and not a.exp.is_Integer for a in e.atoms(sp.Pow)
        ):
            raise MatrixFormError(f"{what}: equation {r}: omega enters otherwise than through omega**2 and 2 xi omega")
        try:
            poly = sp.Poly(e, *gens)
        except sp.PolynomialError as exc:
            raise MatrixFormError(f"{what}: equation {r} is not polynomial in the unknowns, omega**2 and 2 xi omega ({exc})") from None
        terms = []
        for monom, coeff in poly.terms():
            vdeg, (i, j) = monom[: len(variables)], monom[len(variables):]
            if sum(vdeg) != 1:
                raise MatrixFormError(f"{what}: equation {r} is not linear and homogeneous in the unknowns, old state and forces")
            if i + j > 1:
                kind = "a product of omega**2 and 2 xi omega" if i and j else ("omega**2 squared" if i else "(2 xi omega)**2")
                raise MatrixFormError(f"{what}: equation {r} has {kind}: not linear in M, C, K")
            var = variables[vdeg.index(1)]
            c, p = sp.sympify(coeff).as_coeff_exponent(S.dt)
            if S.dt in c.free_symbols or not p.is_Integer:
                raise MatrixFormError(f"{what}: equation {r}: the coefficient {coeff} of {var} is not a power of dt times a constant")
            if var in forces and (i or j):
                raise MatrixFormError(f"{what}: equation {r}: a force multiplied by omega**2 or 2 xi omega")
            terms.append((name_of[var], int(p), int(i), int(j), c))
        per_row.append(terms)

    dims, _ = _dims(what, [[t[:4] for t in ts] for ts in per_row], known_dims, set(names_u))
    scale = {v: -dims[v] for v in names_u + names_k}
    force_names = [str(f) for f in forces]
    rows = []
    for terms in per_row:
        lhs, rhs, load = {}, {}, [sp.Integer(0)] * len(forces)
        for var, p, i, j, c in terms:
            comp = 2 if i else (1 if j else 0)
            if var in force_names:
                load[force_names.index(var)] = _simp(load[force_names.index(var)] - c)
                continue
            target, sign = (lhs, 1) if var in names_u else (rhs, -1)
            t = list(target.get(var, _zero_triple()))
            t[comp] = _simp(t[comp] + sign * c)
            target[var] = tuple(t)
        rows.append(Row(lhs={k: v for k, v in lhs.items() if _nonzero_triple(v)},
                        rhs={k: v for k, v in rhs.items() if _nonzero_triple(v)}, load=load))
    return MatrixForm(
        name=d.name,
        states=tuple(d.states),
        unknowns=names_u,
        knowns=names_k,
        scale=scale,
        samples=tuple(d.samples),
        rows=rows,
        parameters=tuple(d.parameters),
        reparametrisations=tuple(getattr(d, "reparametrisations", ()) or ()),
        params=tuple(d.params),
    )


# ------------------------------------------------------------------ the first-order structure

def _first_order_target(tau: int) -> list:
    """The rows of ``diag(M) T**tau Q(dt F)`` on the scaled ``(x, x')`` (module docstring,
    step 3): per row, unknown and matrix, the entry as ``(constant, q1 coefficient, q2
    coefficient)``. Row 1 ``[(M - q2 K), (q1 M - q2 C)]``, row 2
    ``[(tau C - q1 K), (M + (tau - 1) q1 C - q2 K)]`` (``dt`` powers in the triples); with
    ``tau = 0`` it is linear in M, C, K only for ``q2 = 0``."""
    z = (0, 0, 0)
    return [
        [[(1, 0, 0), z, (0, 0, -1)], [(0, 1, 0), (0, 0, -1), z]],
        [[z, (tau, 0, 0), (0, -1, 0)], [(1, 0, 0), (0, tau - 1, 0), (0, 0, -1)]],
    ]


def first_order(F: Field, L: list, R: list | None = None, tau: int = 1) -> dict | None:
    """``S``, ``Q`` (and ``P``) with ``S L = diag(M) T**tau Q(dt F)`` (and, with the same
    ``S``, ``S R = diag(M) T**tau P(dt F)``), exactly in the field ``F``.

    ``L`` (and ``R``): 2 x 2 lists of triples of ``F`` elements, rows by columns
    ``(x, x')``. Returns ``{"S": 2 x 2, "Q": [1, q1, q2], "P": [1, p1, p2] or None}``
    (``P`` None when ``R`` has not that form with the same ``S``), or None if no
    invertible ``S`` gives ``L`` that form.
    """
    target = _first_order_target(tau)

    def equations(X, offset, n):
        # unknowns: s00 s01 s10 s11, then (q1, q2) at offset; n unknowns in all
        eqs = []
        for i in range(2):
            for j in range(2):
                for c in range(3):
                    row = [F.zero] * (n + 1)
                    for k in range(2):
                        row[2 * i + k] = X[k][j][c]
                    const, a1, a2 = target[i][j][c]
                    row[offset] = F(-a1)
                    row[offset + 1] = F(-a2)
                    row[n] = F(const)
                    eqs.append(row)
        if tau == 0:
            row = [F.zero] * (n + 1)
            row[offset + 1] = F.one
            eqs.append(row)
        return eqs

    sol = F.solve(equations(L, 4, 6), 6)
    if sol is None:
        return None
    S_ = [sol[0:2], sol[2:4]]
    if F.is_zero(F.det(S_)):
        return None
    out = {"S": S_, "Q": [F.one, sol[4], sol[5]], "P": None}
    if R is not None:
        both = F.solve([r[:6] + [F.zero, F.zero] + r[6:] for r in equations(L, 4, 6)] + equations(R, 6, 8), 8)
        if both is not None:
            out["P"] = [F.one, both[6], both[7]]
    return out


# ------------------------------------------------------------------ the solve plan

@dataclass
class Block:
    """One diagonal block of the reduced system: its unknowns, rows and how it is solved
    (entries are exact SymPy expressions)."""

    kind: str  # "factor", "first_order" or "coupled"
    unknowns: tuple
    rows: list  # Row: lhs on this block's unknowns, rhs on knowns and earlier unknowns
    matrix: object = None  # factor: a triple; coupled: rows x unknowns of triples
    theta: tuple = ()  # first_order: (re, im) of theta1 (complex pair), or the two real roots
    complex_pair: bool = False
    inputs: list = field(default_factory=list)  # first_order: the solver's right-hand sides (Rows)


@dataclass
class Plan:
    """How one step is solved: eliminations, then blocks in order (module docstring)."""

    eliminated: dict  # unknown -> {var: coefficient} over kept unknowns and knowns
    blocks: list
    nonzero: list  # expressions in the parameters that must not vanish
    cost: tuple = ()


class _Algebra:
    """Triples and rows over a :class:`Field` (the plan's exact arithmetic)."""

    def __init__(self, F: Field):
        self.F = F
        self.z3 = (F.zero,) * 3

    def add(self, t, u, f=None):
        f = self.F.one if f is None else f
        return tuple(a + f * b for a, b in zip(t, u))

    def scale(self, t, f):
        return tuple(f * a for a in t)

    def nonzero(self, t) -> bool:
        return any(not self.F.is_zero(a) for a in t)

    def clean(self, d: dict) -> dict:
        return {k: v for k, v in d.items() if self.nonzero(v)}

    def substitute(self, rows: list, elim: dict) -> list:
        """The rows with the eliminated unknowns replaced by their kinematic expressions
        (an expression's knowns are prefixed ``@``)."""
        out = []
        for row in rows:
            lhs = {k: v for k, v in row.lhs.items() if k not in elim}
            rhs = dict(row.rhs)
            for e, expr in elim.items():
                t = row.lhs.get(e)
                if t is None:
                    continue
                for var, coef in expr.items():
                    if var.startswith("@"):
                        rhs[var[1:]] = self.add(rhs.get(var[1:], self.z3), self.scale(t, -coef))
                    else:
                        lhs[var] = self.add(lhs.get(var, self.z3), self.scale(t, coef))
            out.append(Row(lhs=self.clean(lhs), rhs=self.clean(rhs), load=list(row.load)))
        return out

    def vector(self, row: Row, unknowns, knowns) -> list:
        vec = []
        for v in unknowns:
            vec += list(row.lhs.get(v, self.z3))
        for v in knowns:
            vec += list(row.rhs.get(v, self.z3))
        return vec + list(row.load)

    def independent_rows(self, rows: list, unknowns, knowns) -> list:
        """A maximal set of independent rows, greedily in order (each row reduced against
        the echelon basis of those kept)."""
        F = self.F
        chosen, basis = [], []  # basis: (pivot column, vector with 1 there)
        for row in rows:
            vec = self.vector(row, unknowns, knowns)
            for col, b in basis:
                if not F.is_zero(vec[col]):
                    f = vec[col]
                    vec = [x if F.is_zero(y) else x - f * y for x, y in zip(vec, b)]
            col = next((j for j, x in enumerate(vec) if not F.is_zero(x)), None)
            if col is None:
                continue
            inv = F.one / vec[col]
            basis.append((col, [x if F.is_zero(x) else x * inv for x in vec]))
            chosen.append(row)
        return chosen

    def kinematic(self, rows: list, unknowns, knowns) -> list:
        """The M-only combinations of the rows, ``[coefficients on unknowns + on knowns]``:
        ``sum kz z = sum ky y``."""
        X = []
        for row in rows:
            x = []
            for v in unknowns:
                x += list(row.lhs.get(v, self.z3)[1:])
            for v in knowns:
                x += list(row.rhs.get(v, self.z3)[1:])
            X.append(x + list(row.load))
        rels = []
        F = self.F
        for w in F.left_nullspace(X):
            used = [(wi, row) for wi, row in zip(w, rows) if not F.is_zero(wi)]
            kz = [sum((wi * row.lhs[v][0] for wi, row in used if v in row.lhs), F.zero) for v in unknowns]
            ky = [sum((wi * row.rhs[v][0] for wi, row in used if v in row.rhs), F.zero) for v in knowns]
            rels.append(kz + ky)
        return rels

    def block_rows(self, rows: list, block_unknowns: list) -> list:
        """The block's rows with every other unknown moved to the right-hand side."""
        out = []
        for row in rows:
            lhs = {k: v for k, v in row.lhs.items() if k in block_unknowns}
            rhs = dict(row.rhs)
            for k, v in row.lhs.items():
                if k not in block_unknowns:
                    rhs[k] = self.add(rhs.get(k, self.z3), self.scale(v, -self.F.one))
            out.append(Row(lhs=lhs, rhs=self.clean(rhs), load=list(row.load)))
        return out

    def combine(self, rows: list, weights: list) -> Row:
        """``sum weights[i] rows[i]`` (right-hand sides and loads)."""
        rhs, load = {}, [self.F.zero] * len(rows[0].load)
        for w, row in zip(weights, rows):
            for k, v in row.rhs.items():
                rhs[k] = self.add(rhs.get(k, self.z3), self.scale(v, w))
            load = [a + w * b for a, b in zip(load, row.load)]
        return Row(lhs={}, rhs=self.clean(rhs), load=load)


def _perfect_matching(pattern: list) -> list | None:
    """The lexicographically first permutation ``sigma`` with ``pattern[i][sigma[i]]`` for every
    row ``i``, or None: row by row the smallest column that still leaves a perfect matching of
    the rows after it (augmenting paths), so ``r**2`` matchings instead of ``r!`` permutations."""
    r = len(pattern)

    def completes(fixed: list) -> bool:
        owner: dict = {}  # column -> row, for the rows after ``fixed``

        def augment(i: int, seen: set) -> bool:
            for j in range(r):
                if pattern[i][j] and j not in fixed and j not in seen:
                    seen.add(j)
                    if j not in owner or augment(owner[j], seen):
                        owner[j] = i
                        return True
            return False

        return all(augment(i, set()) for i in range(len(fixed), r))

    sigma: list = []
    for i in range(r):
        j = next((j for j in range(r) if pattern[i][j] and j not in sigma and completes(sigma + [j])), None)
        if j is None:
            return None
        sigma.append(j)
    return sigma


def _blocks_in_order(rows: list, unknowns: list) -> list | None:
    """Diagonal blocks ``[(row indices, unknown indices)]`` of the block lower triangular
    form, in solving order (strongly connected components), or None if the pattern is
    structurally singular."""
    r = len(rows)
    pattern = [[u in row.lhs for u in unknowns] for row in rows]
    sigma = _perfect_matching(pattern)
    if sigma is None:
        return None
    # row i solves unknown sigma[i]; it needs the rows solving the other unknowns it holds
    reach = [[j == i or pattern[i][sigma[j]] for j in range(r)] for i in range(r)]
    for k in range(r):
        for i in range(r):
            if reach[i][k]:
                for j in range(r):
                    if reach[k][j]:
                        reach[i][j] = True
    comps, seen = [], set()
    for i in range(r):
        if i not in seen:
            comp = [j for j in range(r) if reach[i][j] and reach[j][i]]
            seen |= set(comp)
            comps.append(comp)
    order, placed = [], set()
    while comps:  # a component whose dependencies are all placed goes next
        for c in comps:
            if {j for i in c for j in range(r) if reach[i][j]} - set(c) <= placed:
                order.append(c)
                placed |= set(c)
                comps.remove(c)
                break
    return [(c, [sigma[i] for i in c]) for c in order]


def _make_block(alg: _Algebra, rows: list, unknowns: list, scale: dict, nonzero: list) -> dict:
    """One diagonal block (over the field): ``factor`` (one unknown), ``first_order`` (a pair
    ``(x, x')`` of that structure with numeric distinct roots), else ``coupled``. Appends to
    ``nonzero`` the parameter-dependent determinants it needs."""
    F = alg.F
    if len(unknowns) == 1:
        return {"kind": "factor", "unknowns": tuple(unknowns), "rows": rows, "matrix": rows[0].lhs[unknowns[0]]}
    pair = sorted(unknowns, key=lambda v: (scale.get(v) is None, scale.get(v) or 0))
    if len(unknowns) == 2 and None not in (scale.get(pair[0]), scale.get(pair[1])) and scale[pair[1]] == scale[pair[0]] + 1:
        fo = first_order(F, [[row.lhs.get(v, alg.z3) for v in pair] for row in rows])
        if fo is not None:
            q1, q2 = F.sympy(fo["Q"][1]), F.sympy(fo["Q"][2])
            disc = _simp(q1**2 - 4 * q2)
            if disc.is_number and not _is_zero(q2) and not _is_zero(disc):
                det = F.det(fo["S"])
                if not F.is_const(det):
                    nonzero.append(F.sympy(det))
                s_rows = [alg.combine(rows, fo["S"][i]) for i in range(2)]
                if disc < 0:  # theta = re +- i im, the roots of theta**2 + q1 theta + q2
                    theta = (_tidy(-q1 / 2), _tidy(sp.sqrt(-disc) / 2))
                    weights = [[1, theta[0]], [0, theta[1]]]
                else:
                    theta = (_tidy((-q1 + sp.sqrt(disc)) / 2), _tidy((-q1 - sp.sqrt(disc)) / 2))
                    weights = [[1, theta[0]], [1, theta[1]]]
                return {"kind": "first_order", "unknowns": tuple(pair), "rows": rows, "theta": theta,
                        "complex_pair": bool(disc < 0), "s_rows": s_rows, "weights": weights}
    matrix = [[row.lhs.get(v, alg.z3) for v in unknowns] for row in rows]
    return {"kind": "coupled", "unknowns": tuple(unknowns), "rows": rows, "matrix": matrix}


def _plan_coefficients(eliminated: dict, blocks: list) -> list:
    """Every coefficient a plan uses (field elements)."""
    out = [c for expr in eliminated.values() for c in expr.values()]
    for b in blocks:
        if b["kind"] == "factor":
            out += list(b["matrix"])
        elif b["kind"] == "coupled":
            out += [a for row in b["matrix"] for t in row for a in t]
        for row in b.get("s_rows") or b["rows"]:
            out += [a for t in row.rhs.values() for a in t] + list(row.load)
    return out


def _plan_cost(F: Field, eliminated: dict, blocks: list, nonzero: list) -> tuple:
    """Smaller is cheaper: largest block, coupled blocks, solves per step, matrices to
    factor, parameter values where it divides by zero, matrix products for the right-hand
    sides."""
    biggest = max((len(b["unknowns"]) for b in blocks), default=0)
    coupled = sum(1 for b in blocks if b["kind"] == "coupled")
    solves = sum(2 if b["kind"] == "first_order" and not b["complex_pair"] else 1 for b in blocks)
    mats = set()
    for i, b in enumerate(blocks):
        if b["kind"] == "factor":
            t = b["matrix"]
            mats.add(tuple(str(F.sympy(a / t[0] if not F.is_zero(t[0]) else a)) for a in t))
        else:
            mats.add((b["kind"], i))
    dens = set()
    for c in _plan_coefficients(eliminated, blocks):
        if not F.is_const(c):
            dens |= set(F.denominators(c))
    products = 0
    for b in blocks:
        for row in b.get("s_rows") or b["rows"]:
            products += sum(1 for c in range(3) if any(not F.is_zero(t[c]) for t in row.rhs.values()))
    return (biggest, coupled, solves, len(mats), len(dens | {str(e) for e in nonzero}), products)


def _mass_relations(alg: _Algebra, rows: list, unknowns) -> list:
    """Combinations of the rows whose unknowns carry M alone (any right-hand side):
    ``[(weights, M coefficients on the unknowns)]``, those with two unknowns or more."""
    F = alg.F
    X = [[a for v in unknowns for a in row.lhs.get(v, alg.z3)[1:]] for row in rows]
    out = []
    for w in F.left_nullspace(X):
        kz = [sum((wi * row.lhs.get(v, alg.z3)[0] for wi, row in zip(w, rows)), F.zero) for v in unknowns]
        if sum(1 for c in kz if not F.is_zero(c)) >= 2:
            out.append((w, kz))
    return out


def _plans(alg: _Algebra, rows, unknowns, knowns, scale, eliminated, nonzero, depth=0, mass=False, later=None):
    """Every plan: each choice of the unknowns the kinematic relations eliminate, recursively;
    and, where rows combine into ``M (sum kz z) = r`` (a mass relation, Newmark's family in
    ``(u, v)``), the same with ``m = sum kz z`` as a new unknown solved with M alone.

    Without ``mass``, the points where mass relations would branch off are appended to ``later``
    (if given), in the order the plans reach them: :func:`_mass_plans` of each, in that order, then
    yields what ``mass=True`` would have yielded beyond the plans without mass relations."""
    F = alg.F
    nu = len(unknowns)
    RR, piv = F.rref(alg.kinematic(rows, unknowns, knowns), nu + len(knowns))
    if any(j >= nu for j in piv):
        return  # a relation among the old state alone: not a step
    rels = RR[: len(piv)]
    if not rels:
        square = alg.independent_rows(rows, unknowns, knowns)
        if len(square) != nu:
            return
        order = _blocks_in_order(square, unknowns)
        if order is None:
            return
        blocks, nz = [], list(nonzero)
        for ri, ui in order:
            names = [unknowns[j] for j in ui]
            blocks.append(_make_block(alg, alg.block_rows([square[i] for i in ri], names), names, scale, nz))
        yield eliminated, blocks, nz
        if depth < len(unknowns) and any(len(b["unknowns"]) > 1 for b in blocks):
            if mass:
                yield from _mass_plans(alg, square, unknowns, knowns, scale, eliminated, nonzero, depth)
            elif later is not None:
                later.append((square, unknowns, knowns, scale, eliminated, nonzero, depth))
        return
    q = len(rels)
    for E in itertools.combinations(range(nu), q):
        sub = [[rel[j] for j in E] for rel in rels]
        inv = F.inverse(sub)
        if inv is None:
            continue
        det = F.det(sub)
        keep = [j for j in range(nu) if j not in E]
        new = {}
        for a, e in enumerate(E):
            expr = {}
            for j in keep:
                c = -sum((inv[a][i] * rels[i][j] for i in range(q)), F.zero)
                if not F.is_zero(c):
                    expr[unknowns[j]] = c
            for l, name in enumerate(knowns):
                c = sum((inv[a][i] * rels[i][nu + l] for i in range(q)), F.zero)
                if not F.is_zero(c):
                    expr["@" + name] = c
            new[unknowns[e]] = expr
        done = {}
        for k, expr in eliminated.items():  # earlier eliminations may hold unknowns eliminated now
            out = {}
            for var, c in expr.items():
                for v2, c2 in (new[var].items() if var in new else [(var, F.one)]):
                    out[v2] = out.get(v2, F.zero) + c * c2
            done[k] = {v: c for v, c in out.items() if not F.is_zero(c)}
        done.update(new)
        # the pivot must not vanish: the parameter-dependent factors of its numerator
        extra = [] if F.is_const(det) else [f for f, _ in sp.factor_list(sp.fraction(sp.cancel(F.sympy(det)))[0])[1]
                                           if not f.is_number]
        yield from _plans(alg, alg.substitute(rows, new), [unknowns[j] for j in keep], knowns, scale, done,
                          nonzero + extra, depth, mass, later)


def _mass_plans(alg: _Algebra, square, unknowns, knowns, scale, eliminated, nonzero, depth):
    """The plans through each mass relation of the square system ``square`` (see :func:`_plans`)."""
    F = alg.F
    for w, kz in _mass_relations(alg, square, unknowns):
        aux = f"_m{depth}"
        star = next(i for i, wi in enumerate(w) if not F.is_zero(wi))
        relation = Row(lhs={**{v: (c, F.zero, F.zero) for v, c in zip(unknowns, kz) if not F.is_zero(c)},
                            aux: (-F.one, F.zero, F.zero)},
                       rhs={}, load=[F.zero] * len(square[0].load))
        combined = alg.combine(square, w)
        combined.lhs = {aux: (F.one, F.zero, F.zero)}
        new_rows = [r for i, r in enumerate(square) if i != star] + [relation, combined]
        yield from _plans(alg, new_rows, unknowns + [aux], knowns, {**scale, aux: None}, eliminated,
                          nonzero, depth + 1, True)


def _to_sympy_row(F: Field, row: Row) -> Row:
    t = lambda x: tuple(_tidy(F.sympy(a)) for a in x)  # noqa: E731
    return Row(lhs={k: t(v) for k, v in row.lhs.items()}, rhs={k: t(v) for k, v in row.rhs.items()},
               load=[_tidy(F.sympy(a)) for a in row.load])


def _combine_sympy(rows: list, weights: list) -> Row:
    """``sum weights[i] rows[i]`` (right-hand sides and loads) in SymPy (the weights may hold
    a root outside the rows' field, such as PI3's sqrt(3))."""
    rhs, load = {}, [sp.Integer(0)] * len(rows[0].load)
    for w, row in zip(weights, rows):
        for k, v in row.rhs.items():
            rhs[k] = _add(rhs.get(k, _zero_triple()), _scale(v, w))
        load = [_simp(a + w * b) for a, b in zip(load, row.load)]
    return Row(lhs={}, rhs={k: tuple(_tidy(a) for a in v) for k, v in rhs.items() if _nonzero_triple(v)},
               load=[_tidy(a) for a in load])


def solve_plan(mf: MatrixForm) -> Plan:
    """The cheapest exact plan for one step (module docstring): eliminations, then blocks."""
    what = f"matrix form of {mf.name!r}"
    exprs = [a for row in mf.rows for part in (row.lhs, row.rhs) for t in part.values() for a in t]
    exprs += [a for row in mf.rows for a in row.load]
    F = Field(exprs)
    alg = _Algebra(F)
    rows = [Row(lhs={k: tuple(F(a) for a in v) for k, v in r.lhs.items()},
                rhs={k: tuple(F(a) for a in v) for k, v in r.rhs.items()},
                load=[F(a) for a in r.load]) for r in mf.rows]
    best = None
    later: list = []

    def consider(plans):
        nonlocal best
        for eliminated, blocks, nonzero in plans:
            cost = _plan_cost(F, eliminated, blocks, nonzero)
            if best is None or cost < best[0]:
                best = (cost, eliminated, blocks, nonzero)

    consider(_plans(alg, rows, list(mf.unknowns), list(mf.knowns), mf.scale, {}, [], later=later))
    if best is None or best[0][0] != 1:  # mass relations only where kinematics alone leave a coupled block
        for point in later:
            consider(_mass_plans(alg, *point))
    if best is None:
        raise MatrixFormError(f"{what}: no elimination leaves a regular system (singular step)")
    cost, eliminated, blocks, nonzero = best
    conditions = {str(e): e for e in nonzero}
    for c in _plan_coefficients({k: v for k, v in eliminated.items() if k in mf.new_state}, blocks):
        conditions.update(F.denominators(c))
    nonzero = [conditions[k] for k in sorted(conditions)]
    out_blocks = []
    for b in blocks:
        conv = lambda t: tuple(_tidy(F.sympy(a)) for a in t)  # noqa: E731
        matrix = b.get("matrix")
        if b["kind"] == "factor":
            matrix = conv(matrix)
        elif b["kind"] == "coupled":
            matrix = [[conv(t) for t in row] for row in matrix]
        out_blocks.append(Block(
            kind=b["kind"], unknowns=b["unknowns"], rows=[_to_sympy_row(F, r) for r in b["rows"]], matrix=matrix,
            theta=b.get("theta", ()), complex_pair=b.get("complex_pair", False),
            inputs=[_combine_sympy([_to_sympy_row(F, r) for r in b["s_rows"]], w) for w in b.get("weights", [])],
        ))
    # of the eliminated unknowns only the new state is needed
    elim = {k: {v: _tidy(F.sympy(c)) for v, c in expr.items()} for k, expr in eliminated.items() if k in mf.new_state}
    return Plan(eliminated=elim, blocks=out_blocks, nonzero=[_tidy(e) for e in nonzero], cost=cost)


# ------------------------------------------------------------------ the record entry

def _triple_text(t) -> list:
    return [expr_text(_tidy(a)) for a in t]


def _row_text(row: Row, with_lhs: bool = True) -> dict:
    out = {
        "rhs": {k: _triple_text(v) for k, v in sorted(row.rhs.items())},
        "load": [expr_text(_tidy(a)) for a in row.load],
    }
    if with_lhs:
        out["lhs"] = {k: _triple_text(v) for k, v in sorted(row.lhs.items())}
    return out


def _block_text(b: Block) -> dict:
    out = {"kind": b.kind, "unknowns": list(b.unknowns)}
    if b.kind == "factor":
        out["matrix"] = _triple_text(b.matrix)
        out["rhs"] = [_row_text(r, with_lhs=False) for r in b.rows]
    elif b.kind == "first_order":
        out["roots"] = "complex_pair" if b.complex_pair else "real"
        out["theta"] = [expr_text(t) for t in b.theta]
        out["rhs"] = [_row_text(r, with_lhs=False) for r in b.inputs]
    else:
        out["matrix"] = [[_triple_text(t) for t in row] for row in b.matrix]
        out["rhs"] = [_row_text(r, with_lhs=False) for r in b.rows]
    return out


def first_order_form(mf: MatrixForm) -> tuple:
    """The whole step as ``Q(dt F) y_{n+1} = P(dt F) y_n + loads`` if it is one (a method of
    state ``(u, v)`` without intermediates): ``({"S", "Q", "P"} in SymPy, tau)``, or
    ``(None, None)``. ``tau`` is 1 when the rows carry the factor ``T`` (a quadratic ``Q``)."""
    exprs = [a for row in mf.rows for part in (row.lhs, row.rhs) for t in part.values() for a in t]
    F = Field(exprs)
    z3 = (F.zero,) * 3
    conv = lambda t: tuple(F(a) for a in t)  # noqa: E731
    L = [[conv(row.lhs.get(v, z3)) if v in row.lhs else z3 for v in mf.unknowns] for row in mf.rows]
    R = [[conv(row.rhs.get(v, z3)) if v in row.rhs else z3 for v in mf.knowns] for row in mf.rows]
    for tau in (1, 0):
        got = first_order(F, L, R, tau)
        if got is not None:
            back = lambda xs: None if xs is None else [_tidy(F.sympy(a)) for a in xs]  # noqa: E731
            return {"S": [back(r) for r in got["S"]], "Q": back(got["Q"]), "P": back(got["P"])}, tau
    return None, None


def record_entry(d, mf: MatrixForm | None = None) -> dict:
    """The record key ``matrix_form``: the block coefficients, the first-order form where the
    step has one, the parameters, and the solve plan, all as exact strings (JSON-able)."""
    entry = _entry(mf or matrix_form(d))
    if getattr(d, "startup", ()):
        entry["startup"] = [{**_entry(matrix_form(d, i)), "steps": int(st.steps)} for i, st in enumerate(d.startup)]
    return entry


def _entry(mf: MatrixForm) -> dict:
    plan = solve_plan(mf)
    n = len(mf.states)
    fo = None
    if n == 2 and len(mf.unknowns) == 2:
        got, tau = first_order_form(mf)
        if got is not None and got["P"] is not None:
            fo = {"Q": [expr_text(a) for a in got["Q"]], "P": [expr_text(a) for a in got["P"]], "T": bool(tau)}
    reps = []
    for rp in mf.reparametrisations:
        reps.append({
            "name": rp.name,
            "parameters": [parameter_record(p) for p in rp.parameters],
            "values": {str(k): expr_text(_tidy(v)) for k, v in sorted(rp.values.items(), key=lambda kv: str(kv[0]))},
        })
    return {
        "convention": (
            "row: sum_z (a M + b dt C + c dt**2 K) z = sum_y (a M + b dt C + c dt**2 K) y + sum_i d_i dt**2 p_i, "
            "triples [a, b, c]; z, y scaled: dt**scale times the displacement, velocity or acceleration"
        ),
        "states": list(mf.states),
        "unknowns": list(mf.unknowns),
        "knowns": list(mf.knowns),
        "scale": {k: int(v) for k, v in sorted(mf.scale.items())},
        "samples": [expr_text(c) for c in mf.samples],
        "rows": [_row_text(r) for r in mf.rows],
        "first_order": fo,
        "parameters": [parameter_record(p) for p in mf.parameters],
        "reparametrisations": reps,
        "solve": {
            "eliminated": {k: {(v[1:] if v.startswith("@") else v): expr_text(_tidy(c)) for v, c in sorted(expr.items())}
                           for k, expr in sorted(plan.eliminated.items())},
            "blocks": [_block_text(b) for b in plan.blocks],
            "nonzero": [expr_text(_tidy(e)) for e in plan.nonzero],
        },
    }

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
of eqs. (10)-(11) exactly (tests/symbolic/test_matrix_form.py checks that for every
registered method).
"""

from __future__ import annotations

from dataclasses import dataclass

import sympy as sp
from sympy.polys.matrices import DomainMatrix

from postint.symbolic import symbols as S
from postint.symbolic.matrix_form.field import _is_zero, _simp
from postint.symbolic.methods.derived import NotDerivableError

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

    ``method`` is the derived method (its name, states, samples, parameters and
    reparametrisations are read from it). ``unknowns`` and ``knowns`` are names with their
    scale powers (``z = dt**s x``); the unknowns start with the new state, the knowns are the
    old state, in the order of ``states``.
    """

    method: object
    unknowns: tuple
    knowns: tuple
    scale: dict
    rows: list

    @property
    def name(self) -> str:
        return self.method.name

    @property
    def states(self) -> tuple:
        return tuple(self.method.states)

    @property
    def samples(self) -> tuple:
        """The method's sample fractions."""
        return tuple(self.method.samples)

    @property
    def parameters(self) -> tuple:
        return tuple(self.method.parameters)

    @property
    def reparametrisations(self) -> tuple:
        return tuple(getattr(self.method, "reparametrisations", ()) or ())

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
        # L is usually polynomial in omega, xi, dt (and rational in the parameters), while the
        # loads carry the rules' irrational nodes: L**-1 = adj / det, fraction-free over that
        # domain, keeps every entry one fraction (an LU solve of expressions nests one per pivot)
        Ld = DomainMatrix.from_Matrix(L)
        if Ld.domain.is_EX:
            X = L.LUsolve(R.row_join(D))
        else:
            adj, det = Ld.inv_den()
            X = adj.to_Matrix() * R.row_join(D) / Ld.domain.to_sympy(det)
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
                        raise MatrixFormError(f"{what}: equation {r} is not homogeneous in time "
                                              f"(terms of dimension s**{row_dim[r]} and s**{d})")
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
        for var, _p, i, j, c in terms:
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
    return MatrixForm(method=d, unknowns=names_u, knowns=names_k, scale=scale, rows=rows)


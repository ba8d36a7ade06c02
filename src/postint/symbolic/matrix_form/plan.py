"""How a step in matrix form is solved (:func:`solve_plan`), exactly, here, once per method.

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
   tested for the first-order structure and, where it has it, split into one
   ``N x N`` system per root of its quadratic (one complex system for a
   complex pair): :mod:`postint.symbolic.matrix_form.split`.
4. Any other coupled block is solved as one sparse system of its ``r N``
   unknowns, interleaved per degree of freedom (``coupled``).

Every step of this is exact (rational functions of the parameters over the
algebraic numbers); a pivot or determinant that depends on the parameters is
listed under ``nonzero`` so that the run side can refuse a parameter value
where it vanishes.
"""

from __future__ import annotations

import itertools
from dataclasses import dataclass, field

import sympy as sp

from postint.symbolic.matrix_form.field import Field, _is_zero, _simp, _tidy
from postint.symbolic.matrix_form.form import (
    MatrixForm,
    MatrixFormError,
    Row,
    _add,
    _nonzero_triple,
    _scale,
    _zero_triple,
)
from postint.symbolic.matrix_form.split import first_order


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

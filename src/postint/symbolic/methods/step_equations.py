"""A method given by its defining step equations, derived exactly (eqs. 10-11).

A :class:`StepMethod` writes one step of a method as SymPy equations in

- the old and new states :data:`u_n`, :data:`v_n`, :data:`a_n`,
  :data:`u_n1`, :data:`v_n1`, :data:`a_n1` (``a`` the acceleration u''),
- the force samples :func:`force` ``(i)``, ``f_i = f(t_n + c_i dt)`` for the
  ``i``-th of the method's sample fractions ``c_i``,
- ``omega``, ``xi``, ``dt`` (:mod:`postint.symbolic.symbols`), the method's
  parameters, and intermediate unknowns it declares (a sub-step's state, or
  the accelerations of a method whose state is ``(u, v)``).

The unknowns are the new state and the intermediates; the knowns are the old
state, the force samples, ``omega``, ``xi``, ``dt`` and the parameters. The
equations must be linear in the unknowns, and the new state linear and
homogeneous in the old state and the forces; row reduction over the
rational functions of ``omega, dt, xi`` and the parameters (with algebraic
numbers as coefficients) then gives
``y_{n+1} = A y_n + B r_n`` exactly, in the normal form of
:func:`~.derived.to_Omega` (``Omega = omega*dt``, ``dt``), the same as
:mod:`.postintegration`. A definition that breaks any of this (a stray
symbol, a nonlinear term, a source term, too few or too many equations, a
singular system) raises :class:`~.derived.NotDerivableError` naming the method.

For a state ``(u, v)`` the old acceleration is not a state: it is an
intermediate unknown that the equations determine (equilibrium at ``t_n``).
For a state ``(u, v, a)`` it is known, and the kernel starts from
equilibrium at ``t = 0``.

A linear multistep method carries earlier steps' values as history states,
labelled ``u_1``, ``u_2``, ``v_1``, ... (``u_k`` is ``u_{n-k}``, see
:func:`~.derived.check_states`); its equations read them as :data:`u_nm1`,
:data:`u_nm2`, :data:`v_nm1`, :data:`v_nm2` (:func:`old`), and the shift of
the history (the new ``u_1`` is the old ``u``, ...) is added here, not written
by the method. Its first steps, before enough history exists, are
:class:`Startup` steps on the same states (OpenSees starts Houbolt's method
with two trapezoidal steps).
"""

from __future__ import annotations

from dataclasses import dataclass, field

import sympy as sp
from sympy.polys.matrices import DomainMatrix

from postint.symbolic import symbols as S
from postint.symbolic.methods import opensees as _opensees
from postint.symbolic.methods.derived import (
    DerivedMethod,
    NotDerivableError,
    StartupStep,
    check_states,
    exact_samples,
    exact_zero,
    history_label,
    param_fingerprint,
    same_sample,
    state_label,
    to_Omega,
)

#: old state (at t_n) and new state (at t_{n+1}): displacement, velocity, acceleration
u_n, v_n, a_n = sp.symbols("u_n v_n a_n", real=True)
u_n1, v_n1, a_n1 = sp.symbols("u_n1 v_n1 a_n1", real=True)
OLD = {"u": u_n, "v": v_n, "a": a_n}
NEW = {"u": u_n1, "v": v_n1, "a": a_n1}


def old(label: str) -> sp.Symbol:
    """The old state's symbol of a label: ``u_n`` for ``u``, ``u_nm1`` (``u_{n-1}``) for
    ``u_1``, ``v_nm2`` (``v_{n-2}``) for ``v_2``, ..."""
    base, lag = state_label(label)
    return OLD[base] if lag == 0 else sp.Symbol(f"{base}_nm{lag}", real=True)


def new(label: str) -> sp.Symbol:
    """The new state's symbol of a label: ``u_n1`` for ``u``; for a history label an
    unknown that the shift equation sets (the new ``u_1`` is :data:`u_n`)."""
    base, lag = state_label(label)
    return NEW[base] if lag == 0 else sp.Symbol(f"{base}_n1m{lag}", real=True)


#: the history states' symbols in the old state: u_{n-1}, u_{n-2}, v_{n-1}, v_{n-2}
u_nm1, u_nm2, v_nm1, v_nm2 = old("u_1"), old("u_2"), old("v_1"), old("v_2")


def _shifts(states) -> list:
    """The history's shift equations: the new ``x_k`` is the old ``x_{k-1}``."""
    out = []
    for q in states:
        base, lag = state_label(q)
        if lag:
            out.append(new(q) - old(history_label(base, lag - 1)))
    return out


def force(i: int) -> sp.Symbol:
    """The force sample ``f_i = f(t_n + c_i dt)`` at the method's ``i``-th sample fraction."""
    return sp.Symbol(f"f_{int(i)}", real=True)


def equilibrium(a, v, u, f) -> sp.Expr:
    """The residual of the equation of motion (eq. 4), ``a + 2 xi omega v + omega**2 u - f``."""
    return a + 2 * S.xi * S.omega * v + S.omega**2 * u - f


def _residual(eq) -> sp.Expr:
    return eq.lhs - eq.rhs if isinstance(eq, sp.Equality) else sp.sympify(eq)


@dataclass(frozen=True)
class Startup:
    """Steps a multistep method takes first, written like :class:`StepMethod`'s ``step``
    on the same states and samples (the history shift is added), taken ``steps`` times."""

    step: tuple
    intermediates: tuple = ()
    steps: int = 1
    doc: str = ""

    def fingerprint(self) -> str:
        return "|".join([
            ";".join(sp.srepr(_residual(e)) for e in self.step),
            ";".join(sp.srepr(x) for x in self.intermediates),
            str(self.steps),
            self.doc,
        ])


@dataclass(frozen=True)
class StepMethod:
    """A method written as its defining step equations (see the module docstring).

    Parameters
    ----------
    name : the method's name, shared by its record, kernel module and tests.
    states : ``("u", "v")``, ``("u", "v", "a")``, or with history states
        (:func:`~.derived.check_states`): ``("u", "v", "a", "u_1", "u_2")``.
    samples : the force sample fractions ``c_i`` of a step, exact, sorted,
        in [0, 1]; they may contain the parameters (a sub-step's position).
    step : the equations, each a ``sympy.Eq`` or an expression equal to 0.
    intermediates : the unknowns besides the new state, as symbols.
    params : the method's parameters (:class:`~.derived.Param`).
    reparametrisations : other ways to give the parameters
        (:class:`~.derived.Reparametrisation`).
    description, equations, note, expected : as in :class:`~.derived.DerivedMethod`.
    startup : the :class:`Startup` steps taken before ``step`` (a method with history).
    opensees : the OpenSees integrator this method is, and its arguments in the
        method's parameters (:mod:`.opensees`), or ``None``.
    same_as : ``((definition, {its parameter: expression in these}), ...)``: methods to
        compare this one with exactly (:mod:`postint.symbolic.analysis.identity`).
    """

    name: str
    states: tuple
    samples: tuple
    step: tuple
    intermediates: tuple = ()
    params: tuple = ()
    reparametrisations: tuple = ()
    description: str = ""
    equations: dict = field(default_factory=dict)
    note: str = ""
    expected: dict = field(default_factory=dict)
    startup: tuple = ()
    opensees: dict | None = None
    same_as: tuple = ()

    def __post_init__(self):
        why = check_states(self.states, f"step method {self.name!r}")
        if why:
            raise NotDerivableError(why)
        object.__setattr__(self, "opensees", _opensees.opensees_entry(self.opensees, self.params, f"step method {self.name!r}"))
        object.__setattr__(self, "same_as", _opensees.same_as_entries(self.same_as, f"step method {self.name!r}"))

    def fingerprint(self) -> str:
        """Canonical text of every input (``srepr``, in the order given: no hash or set order)."""
        parts = [
            self.name,
            ",".join(self.states),
            ";".join(sp.srepr(sp.sympify(c)) for c in self.samples),
            ";".join(sp.srepr(_residual(e)) for e in self.step),
            ";".join(sp.srepr(x) for x in self.intermediates),
            ";".join(param_fingerprint(p) for p in self.params),
            ";".join(rp.fingerprint() for rp in self.reparametrisations),
            self.description,
            repr(sorted(self.equations.items())),
            self.note,
            repr(sorted((k, sp.srepr(sp.sympify(v))) for k, v in self.expected.items())),
        ]
        if self.startup:
            parts.append("startup:" + "/".join(st.fingerprint() for st in self.startup))
        if self.opensees is not None:
            parts.append(_opensees.fingerprint(self.opensees))
        if self.same_as:
            parts.append(_opensees.same_as_fingerprint(self.same_as))
        return "|".join(parts)

    def derive(self) -> DerivedMethod:
        """The exact A, B and samples: :func:`derive`."""
        return derive(self)

    def step_system(self, startup: int | None = None) -> tuple:
        """The given equations, unsolved: :func:`step_system`."""
        return step_system(self, startup)


# ------------------------------------------------------------------ exact linear algebra

def _irrational_atoms(M: list) -> set:
    """The algebraic numbers in the entries (sqrt(2), sqrt(15 - 2 sqrt(30)), CRootOf)."""
    found = set()
    for row in M:
        for e in row:
            found |= {a for a in e.atoms(sp.Pow) if a.base.is_number and a.exp.is_Rational and not a.exp.is_Integer}
            found |= set(e.atoms(sp.CRootOf))
    return found


def _solve(M: list, m: int, what: str, names: list) -> list:
    """The rows ``[coefficients of the m unknowns | coefficients of the knowns]`` of a
    linear system solved for the unknowns: ``X`` with ``unknowns = X @ knowns``, exactly.

    Reduced row echelon form by SymPy's ``DomainMatrix`` over the field of
    rational functions with rational coefficients (canonical reduced
    fractions). Algebraic numbers in the coefficients (sqrt(2), ...) are first
    replaced by symbols: the solution is then a rational identity in those,
    and evaluating it at the numbers gives the solution there exactly, as long
    as the system is regular there (its determinant, evaluated at the
    numbers, is decided exactly).
    """
    numbers = sorted(_irrational_atoms(M), key=sp.default_sort_key)
    to_symbols = {c: sp.Symbol(f"_algebraic_{i}") for i, c in enumerate(numbers)}
    back = {s: c for c, s in to_symbols.items()}
    dM = DomainMatrix.from_Matrix(sp.Matrix([[e.xreplace(to_symbols) for e in row] for row in M]))
    if dM.domain.is_EX:
        raise NotDerivableError(f"{what}: the coefficients are not rational functions over the algebraic numbers")
    dM = dM.to_field()
    R, pivots = dM.rref()
    if tuple(pivots[:m]) != tuple(range(m)):
        left = ", ".join(names[j] for j in range(m) if j not in pivots)
        raise NotDerivableError(f"{what}: singular step: the equations do not determine {left}")
    if numbers:
        det = dM.extract(list(range(m)), list(range(m))).det()
        if exact_zero(dM.domain.to_sympy(det).xreplace(back)):
            raise NotDerivableError(f"{what}: singular step: the equations are singular at {', '.join(map(str, numbers))}")
    R = R.to_Matrix()
    return [[-R[j, m + l].xreplace(back) for l in range(R.shape[1] - m)] for j in range(m)]


def derive(defn: StepMethod) -> DerivedMethod:
    """Solve a method's step equations for the new state: exact A (n x n) and B (n x k)."""
    what = f"step method {defn.name!r}"
    given = [sp.sympify(c) for c in defn.samples]
    samples = exact_samples(given, defn.params, what=what)
    if len(samples) != len(given) or not all(same_sample(a, b, defn.params) for a, b in zip(samples, given)):
        raise NotDerivableError(f"{what}: samples {tuple(given)} must be distinct and sorted, as {samples}")
    A, B = _solve_step(defn, defn.step, defn.intermediates, len(samples), what)
    startup = []
    for i, st in enumerate(defn.startup):
        As, Bs = _solve_step(defn, st.step, st.intermediates, len(samples), f"{what}, start-up step {i}")
        startup.append(StartupStep(As, Bs, int(st.steps), st.doc))
    return DerivedMethod.of(defn, "step_equations", A, B, samples, states=defn.states,
                            reparametrisations=tuple(defn.reparametrisations), startup=tuple(startup),
                            opensees=defn.opensees)


def _solve_step(defn: StepMethod, step: tuple, intermediates: tuple, k: int, what: str) -> tuple:
    """A and B of one set of step equations (with the history's shift added), exactly."""
    n = len(defn.states)
    olds = [old(q) for q in defn.states]
    news = [new(q) for q in defn.states]
    forces = [force(i) for i in range(k)]
    unknowns = news + list(intermediates)
    knowns = olds + forces
    constants = {S.omega, S.xi, S.dt} | {p.symbol for p in defn.params}
    if len(set(unknowns)) != len(unknowns) or set(unknowns) & (set(knowns) | constants):
        raise NotDerivableError(f"{what}: the intermediates {intermediates} repeat or shadow a state, force or constant")

    eqs = [sp.expand(_residual(e)) for e in step] + _shifts(defn.states)
    if len(eqs) != len(unknowns):
        raise NotDerivableError(
            f"{what}: {len(eqs)} equations for {len(unknowns)} unknowns ({', '.join(map(str, unknowns))})"
        )
    allowed = set(unknowns) | set(knowns) | constants
    variables = unknowns + knowns
    M = []
    for r, e in enumerate(eqs):
        stray = e.free_symbols - allowed
        if stray:
            raise NotDerivableError(
                f"{what}: equation {r} has symbols that are neither unknowns nor knowns: "
                f"{', '.join(sorted(map(str, stray)))}"
            )
        row = []
        for x in variables:
            c = sp.cancel(sp.diff(e, x))
            if c.free_symbols & set(variables):
                kind = "unknowns" if x in unknowns else "old state and forces"
                raise NotDerivableError(f"{what}: equation {r} is not linear in the {kind} (d/d{x} = {c})")
            row.append(c)
        rest = sp.cancel(e.subs({x: 0 for x in variables}))
        if not exact_zero(rest):
            raise NotDerivableError(f"{what}: equation {r} has a term without state or force ({rest})")
        M.append(row)

    m = len(unknowns)
    sol = _solve(M, m, what, [str(x) for x in unknowns])[:n]
    A = sp.Matrix(n, n, lambda i, j: to_Omega(sol[i][j]))
    B = sp.Matrix(n, k, lambda i, j: to_Omega(sol[i][n + j]))
    return A, B


def step_system(defn: StepMethod, startup: int | None = None) -> tuple:
    """The given step equations, unsolved: ``(unknowns, knowns, forces, residuals)``.

    Unknowns: the new state, then the intermediates; knowns: the old state;
    forces: :func:`force` ``(i)`` for each sample; each residual ``= 0``, as
    given (:func:`derive` checks that they are linear and determine the step),
    then the history's shift. ``startup``: the equations of that start-up step.
    """
    step, intermediates = (defn.step, defn.intermediates) if startup is None else (
        defn.startup[startup].step, defn.startup[startup].intermediates)
    unknowns = tuple(new(q) for q in defn.states) + tuple(intermediates)
    knowns = tuple(old(q) for q in defn.states)
    forces = tuple(force(i) for i in range(len(defn.samples)))
    return unknowns, knowns, forces, tuple(sp.expand(_residual(e)) for e in step) + tuple(_shifts(defn.states))

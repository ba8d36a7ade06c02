"""A derived method, independent of how it was made (eqs. 10-11).

Every producer (postintegration in :mod:`.postintegration`, step equations in
:mod:`.step_equations`) returns a :class:`DerivedMethod`: the exact
amplification matrix ``A`` (n x n) and load matrix ``B`` (n x k) of
``y_{n+1} = A y_n + B r_n`` with the state labels, the forcing samples and the
method's parameters. Everything downstream (checks, analyses, records,
codegen) reads only this object.

Shared by the producers: :class:`NotDerivableError` (a definition that cannot
be derived, raised before anything is written), :func:`to_Omega` (the one
normal form of A and B) and :func:`exact_samples` (sample fractions sorted and
deduplicated exactly).
"""

from __future__ import annotations

from dataclasses import dataclass, field

import sympy as sp

from postint.symbolic import symbols as S


class NotDerivableError(ValueError):
    """A registry definition that cannot be derived: the message names it and says why."""


def to_Omega(expr: sp.Expr) -> sp.Expr:
    """Write an expression in ``Omega = omega*dt`` and ``dt``, as one cancelled fraction.

    The normal form of every entry of A and B, whichever producer derived it.
    """
    return sp.factor_terms(sp.cancel(sp.together(sp.sympify(expr).subs(S.omega, S.Omega / S.dt))))


#: the state labels of a one-step method, in this order: displacement, velocity, acceleration
STATE_LABELS = ("u", "v", "a")


def state_label(label: str) -> tuple:
    """``(base, lag)`` of a state label: ``"u"`` is ``("u", 0)``, the displacement at
    ``t_n``; ``"u_2"`` is ``("u", 2)``, the displacement two steps back, ``u_{n-2}``
    (a history state of a linear multistep method). ValueError for another label."""
    base, _, lag = label.partition("_")
    if base not in STATE_LABELS or (lag and not (lag.isdigit() and lag[0] != "0")):
        raise ValueError(f"state label {label!r}: must be u, v or a, optionally with _k (k >= 1 steps back)")
    return base, int(lag) if lag else 0


def history_label(base: str, lag: int) -> str:
    """The label of ``base`` (u, v or a) ``lag`` steps back: ``u``, ``u_1``, ``u_2``, ..."""
    return base if lag == 0 else f"{base}_{lag}"


def check_states(states, what: str) -> str:
    """Why ``states`` is not a valid tuple of state labels (empty text when it is).

    Valid: ``u``, ``v`` first (``integrate`` returns them), then any of ``a`` and the
    history labels (:func:`state_label`), each once, every ``x_k`` with ``x_{k-1}``
    (``x`` for ``k = 1``) present: the state at ``t_{n+1}`` holds ``x_k`` as the old
    ``x_{k-1}``. ``("u", "v")``, ``("u", "v", "a")``, ``("u", "v", "a", "u_1", "u_2")``.
    """
    states = tuple(states)
    if states[:2] != ("u", "v"):
        return f"{what}: states must start with ('u', 'v'), got {states}"
    if len(set(states)) != len(states):
        return f"{what}: states repeat a label: {states}"
    for q in states:
        try:
            base, lag = state_label(q)
        except ValueError as exc:
            return f"{what}: {exc}"
        if lag and history_label(base, lag - 1) not in states:
            return f"{what}: state {q} needs {history_label(base, lag - 1)} (it is the old one shifted)"
    return ""


@dataclass(frozen=True)
class Param:
    """One parameter of a method: a symbol with its default, admissible range and a line of doc.

    ``low``/``high`` are exact bounds (``None``: unbounded on that side);
    ``low_open``/``high_open`` exclude the bound itself.
    """

    symbol: sp.Symbol
    default: sp.Expr
    low: sp.Expr | None = None
    high: sp.Expr | None = None
    low_open: bool = False
    high_open: bool = False
    doc: str = ""

    def __post_init__(self):
        object.__setattr__(self, "default", sp.sympify(self.default))
        if not self.admits(self.default):
            raise ValueError(f"parameter {self.name}: default {self.default} is outside {self.range_text()}")

    @property
    def name(self) -> str:
        return self.symbol.name

    def admits(self, value) -> bool:
        """Exact: ``value`` lies in the admissible range."""
        v = sp.sympify(value)
        if self.low is not None:
            if bool(v < self.low) or (self.low_open and bool(sp.Eq(v, self.low))):
                return False
        if self.high is not None:
            if bool(v > self.high) or (self.high_open and bool(sp.Eq(v, self.high))):
                return False
        return True

    def range_text(self) -> str:
        """The range as text: ``[0, 1/2]``, ``(0, 1)``, ``<= 0``, ``any real``."""
        lo, hi = self.low, self.high
        if lo is None and hi is None:
            return "any real"
        if lo is None:
            return f"{'<' if self.high_open else '<='} {sp.sstr(hi)}"
        if hi is None:
            return f"{'>' if self.low_open else '>='} {sp.sstr(lo)}"
        return f"{'(' if self.low_open else '['}{sp.sstr(lo)}, {sp.sstr(hi)}{')' if self.high_open else ']'}"


@dataclass(frozen=True)
class Reparametrisation:
    """Another way to give a method's parameters (e.g. generalized-alpha's ``rho_inf``).

    ``parameters`` are the new :class:`Param` s; ``values`` gives every parameter of the
    method as an exact expression in them, ``{method parameter symbol: expression}``.
    A kernel accepts either the method's own parameters or these.
    """

    name: str
    parameters: tuple
    values: dict
    doc: str = ""

    def fingerprint(self) -> str:
        """Canonical text of every input (deterministic: no hash or set order)."""
        values = ";".join(f"{sp.srepr(k)}={sp.srepr(sp.sympify(v))}" for k, v in self.values.items())
        return f"{self.name}|{'|'.join(param_fingerprint(p) for p in self.parameters)}|{values}|{self.doc}"


def param_fingerprint(p: Param) -> str:
    """Canonical text of a :class:`Param` (symbol with its assumptions, default, range, doc)."""
    bound = lambda b: "None" if b is None else sp.srepr(sp.sympify(b))  # noqa: E731
    return (
        f"{sp.srepr(p.symbol)},{sp.srepr(p.default)},{bound(p.low)},{bound(p.high)},"
        f"{p.low_open},{p.high_open},{p.doc}"
    )


# ------------------------------------------------------------------ exact zero and sign

def _irrational_numbers(e) -> bool:
    """True when ``e`` has a number that is not rational (sqrt(3), a CRootOf, pi)."""
    return any(a.is_number and not a.is_Rational for a in e.atoms(sp.Pow, sp.Function, sp.NumberSymbol))


def exact_zero(e) -> bool:
    """Exactly: ``e`` (a rational function of symbols over the algebraic numbers) is 0.

    After ``cancel`` a rational function with rational coefficients is 0 only
    if it is the literal 0; with algebraic coefficients each coefficient of the
    numerator is decided exactly (:func:`_sign`).
    """
    e = sp.cancel(sp.together(sp.sympify(e)))
    if e == 0:
        return True
    num = sp.fraction(e)[0]
    if not _irrational_numbers(num):
        return False
    gens = sorted(num.free_symbols, key=sp.default_sort_key)
    coeffs = sp.Poly(sp.expand(num), *gens).coeffs() if gens else [num]
    return all(_sign(c, {}) == 0 for c in coeffs)


# ------------------------------------------------------------------ exact sample fractions

def _check_exact(c, what: str) -> sp.Expr:
    c = sp.sympify(c)
    if c.atoms(sp.Float):
        raise NotDerivableError(f"{what}: sample {c} is a float; samples must be exact numbers or expressions")
    if c.is_number and not c.is_real:
        raise NotDerivableError(f"{what}: sample {c} is not real")
    return c if c.is_Rational else sp.radsimp(sp.expand(c))


def _interior(parameters) -> dict:
    """Each bounded parameter written through a positive symbol ``p`` so that every ``p > 0``
    is an interior point of its range: ``low + (high - low) p/(1 + p)``, ``low + p``, ``high - p``.
    Used only to decide signs, never in a result."""
    sub = {}
    for par in parameters:
        p = sp.Symbol(f"_{par.name}_interior", positive=True)
        if par.low is not None and par.high is not None:
            sub[par.symbol] = par.low + (par.high - par.low) * p / (1 + p)
        elif par.low is not None:
            sub[par.symbol] = par.low + p
        elif par.high is not None:
            sub[par.symbol] = par.high - p
    return sub


def _sign(d: sp.Expr, interior: dict) -> int | None:
    """The exact sign of ``d`` (0, 1 or -1), for every admissible parameter value where ``d``
    has parameters; ``None`` if it cannot be decided."""
    d = sp.sympify(d)
    if d.is_Rational:
        return int(sp.sign(d))
    if d.is_number:
        approx = d.evalf(30)
        if abs(approx) > sp.Float(10) ** -20:
            return 1 if approx > 0 else -1  # evalf carries a certified 30 digits
        # numerically tiny: decide exactly, an algebraic number is 0 iff its minimal polynomial is x
        z = sp.Symbol("z")
        if sp.minimal_polynomial(d, z) == z:
            return 0
        return 1 if d.evalf(200) > 0 else -1
    e = sp.factor(sp.cancel(sp.together(d.subs(interior))))
    if e == 0:
        return 0
    if e.is_positive:
        return 1
    if e.is_negative:
        return -1
    return None


def exact_samples(values, parameters=(), what: str = "method") -> tuple:
    """Sample fractions of a step, exact, in [0, 1], sorted and deduplicated exactly.

    ``values``: exact numbers (rationals, radicals, roots of polynomials) or
    expressions in the method's ``parameters`` (:class:`Param`). Equal numbers
    are merged exactly (minimal polynomial of the difference), the order is
    decided exactly (certified digits once a difference is known to be
    nonzero); a sample with parameters must have the same position relative to
    0, 1 and the other samples for every admissible parameter value (checked on
    the open interior of the ranges), else :class:`NotDerivableError`.
    """
    interior = _interior(parameters)
    out = []
    for c in values:
        c = _check_exact(c, what)
        for bound, want in ((0, (0, 1)), (1, (0, -1))):
            sgn = _sign(c - bound, interior)
            if sgn not in want:
                raise NotDerivableError(
                    f"{what}: sample {sp.sstr(c)} is not in [0, 1]"
                    + (" for every admissible parameter value" if sgn is None else "")
                )
        if not any(_sign(c - o, interior) == 0 for o in out):
            out.append(c)
    # insertion sort with the exact comparison (few samples)
    ordered = []
    for c in out:
        k = len(ordered)
        while k > 0:
            sgn = _sign(ordered[k - 1] - c, interior)
            if sgn is None:
                raise NotDerivableError(
                    f"{what}: the order of samples {sp.sstr(ordered[k - 1])} and {sp.sstr(c)} depends on the parameters"
                )
            if sgn < 0:
                break
            k -= 1
        ordered.insert(k, c)
    return tuple(ordered)


def same_sample(a, b, parameters=()) -> bool:
    """Exact equality of two sample fractions (as :func:`exact_samples` decides it)."""
    return _sign(sp.sympify(a) - sp.sympify(b), _interior(parameters)) == 0


@dataclass(frozen=True)
class StartupStep:
    """A step a multistep method takes before its own (e.g. OpenSees' trapezoidal steps
    that start Houbolt's method): exact ``A``, ``B`` on the method's states and
    samples, taken ``steps`` times; ``doc`` says what it is."""

    A: sp.Matrix
    B: sp.Matrix
    steps: int = 1
    doc: str = ""


@dataclass
class DerivedMethod:
    """The exact result of a derivation: eqs. (10)-(11) for one method.

    Parameters
    ----------
    name : the method's name, shared by its record, kernel module and tests.
    states : state labels, ``("u", "v")``, ``("u", "v", "a")`` or with history states
        (:func:`check_states`): ``("u", "v", "a", "u_1", "u_2")`` for Houbolt.
    parameters : the method's free parameters (:class:`Param`), in order.
    A : sympy.Matrix, n x n, in ``Omega``, ``dt``, ``xi`` and the parameters.
    B : sympy.Matrix, n x len(samples).
    samples : exact sample fractions of a step in [0, 1], sorted (eqs. 14, 24):
        rationals, algebraic numbers, or expressions in the parameters whose
        order holds over the whole parameter range (rho_inf-Bathe's ``gamma``);
        see :func:`exact_samples`.
    description : one line.
    equations : where the paper prints this method's results, for docstrings:
        keys ``"A"``, ``"B"``, ``"samples"``, ``"eps"`` (e.g. ``"eq. (22)"``).
    note : a remark carried into the kernel's docstring (e.g. an erratum).
    expected : exact values the derivation must reproduce (checked before writing).
    producer : ``"postintegration"``, ``"step_equations"`` or ``"pade"``.
    source : the definition it was derived from (a registry entry).
    reparametrisations : other ways to give the parameters
        (:class:`Reparametrisation`, e.g. generalized-alpha's ``rho_inf``).
    undefined_at : parameter values (one-parameter families) where the method is
        not defined although ``A`` has a finite limit there: the poles of a
        reparametrisation's map (generalized-alpha's ``rho_inf = -1``).
    startup : the steps a method with history states takes first, in order
        (:class:`StartupStep`: its own A and B on the same states and samples, taken
        ``steps`` times); ``A`` and ``B`` are the steps after them. Empty for a
        one-step method.
    opensees : the OpenSees integrator this method is, with its arguments in the
        parameters (:func:`.opensees.opensees_entry`'s canonical dict), or ``None``.
    """

    name: str
    states: tuple
    parameters: tuple
    A: sp.Matrix
    B: sp.Matrix
    samples: tuple
    description: str = ""
    equations: dict = field(default_factory=dict)
    note: str = ""
    expected: dict = field(default_factory=dict)
    producer: str = ""
    source: object = None
    reparametrisations: tuple = ()
    undefined_at: tuple = ()
    startup: tuple = ()
    opensees: dict | None = None

    def __post_init__(self):
        n = len(self.states)
        why = check_states(self.states, self.name)
        if why:
            raise ValueError(why)
        if self.A.shape != (n, n):
            raise ValueError(f"{self.name}: A is {self.A.shape}, expected ({n}, {n}) for states {self.states}")
        if self.B.shape != (n, len(self.samples)):
            raise ValueError(f"{self.name}: B is {self.B.shape}, expected ({n}, {len(self.samples)})")
        for rp in self.reparametrisations:
            self._check_reparametrisation(rp)
        for st in self.startup:
            if st.A.shape != self.A.shape or st.B.shape != self.B.shape or st.steps < 1:
                raise ValueError(f"{self.name}: a start-up step must have A {self.A.shape}, B {self.B.shape}, steps >= 1")

    @classmethod
    def of(cls, definition, producer: str, A: sp.Matrix, B: sp.Matrix, samples: tuple, states=("u", "v"),
           **more) -> DerivedMethod:
        """The derived method of a registry ``definition``, by its ``producer``: the definition's
        name, parameters, description, equations, note and expected values, the definition
        itself as ``source``; ``more``, the fields a producer adds (``reparametrisations``,
        ``startup``, ``opensees``)."""
        return cls(
            name=definition.name,
            states=tuple(states),
            parameters=tuple(definition.params),
            A=A,
            B=B,
            samples=samples,
            description=definition.description,
            equations=dict(definition.equations),
            note=definition.note,
            expected=dict(definition.expected),
            producer=producer,
            source=definition,
            **more,
        )

    @property
    def history(self) -> bool:
        """Some state is an earlier step's (a linear multistep method)."""
        return any(state_label(q)[1] for q in self.states)

    def _check_reparametrisation(self, rp: "Reparametrisation") -> None:
        """Every parameter given, in the new parameters only; the new defaults give the defaults."""
        if set(rp.values) != set(self.params) or len(rp.values) != len(self.params):
            raise ValueError(f"{self.name}: reparametrisation {rp.name!r} must give exactly {[p.name for p in self.parameters]}")
        new = {p.symbol for p in rp.parameters}
        at_default = {p.symbol: p.default for p in rp.parameters}
        for par in self.parameters:
            v = sp.sympify(rp.values[par.symbol])
            if not v.free_symbols <= new:
                raise ValueError(f"{self.name}: reparametrisation {rp.name!r}: {par.name} = {v} has other symbols")
            if sp.simplify(v.subs(at_default) - par.default) != 0:
                raise ValueError(
                    f"{self.name}: reparametrisation {rp.name!r} at its defaults gives {par.name} = "
                    f"{sp.simplify(v.subs(at_default))}, not the default {par.default}"
                )

    @property
    def params(self) -> tuple:
        """The parameters' symbols, in order."""
        return tuple(p.symbol for p in self.parameters)

    @property
    def n_states(self) -> int:
        return len(self.states)

    def defaults(self) -> dict:
        """``{symbol: default}`` for every parameter."""
        return {p.symbol: p.default for p in self.parameters}


def bare_method(A: sp.Matrix, params=(), name: str = "A") -> DerivedMethod:
    """An amplification matrix alone as a method, for the analyses that read only ``A``.

    The characteristic polynomial, stability and the homogeneous local truncation error depend on
    ``A`` only; a family given by its ``A`` (the moment families of :mod:`postint.design.families`)
    reaches them through this. ``params``: the free symbols of ``A`` taken as its parameters
    (unbounded, default 0); two states ``(u, v)`` or three ``(u, v, a)``; no forcing (``B`` has no
    columns, no samples).
    """
    n = A.shape[0]
    return DerivedMethod(name=name, states=("u", "v", "a")[:n], parameters=tuple(Param(p, 0) for p in params),
                         A=sp.Matrix(A), B=sp.zeros(n, 0), samples=())

"""A derived method, independent of how it was made (eqs. 10-11).

Every producer (postintegration in :mod:`.postintegration`, step equations in
:mod:`.step_equations`) returns a :class:`DerivedMethod`: the exact
amplification matrix ``A`` (n x n) and load matrix ``B`` (n x k) of
``y_{n+1} = A y_n + B r_n`` with the state labels, the forcing samples and the
method's parameters. Everything downstream (checks, analyses, records,
codegen) reads only this object.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import sympy as sp

#: the state labels a method may carry, in this order: displacement, velocity, acceleration
STATE_LABELS = ("u", "v", "a")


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


@dataclass
class DerivedMethod:
    """The exact result of a derivation: eqs. (10)-(11) for one method.

    Parameters
    ----------
    name : the method's name, shared by its record, kernel module and tests.
    states : state labels, ``("u", "v")`` or ``("u", "v", "a")``.
    parameters : the method's free parameters (:class:`Param`), in order.
    A : sympy.Matrix, n x n, in ``Omega``, ``dt``, ``xi`` and the parameters.
    B : sympy.Matrix, n x len(samples).
    samples : exact sample fractions of a step in [0, 1], sorted (eqs. 14, 24).
    description : one line.
    equations : where the paper prints this method's results, for docstrings:
        keys ``"A"``, ``"B"``, ``"samples"``, ``"eps"`` (e.g. ``"eq. (22)"``).
    note : a remark carried into the kernel's docstring (e.g. an erratum).
    expected : exact values the derivation must reproduce (checked before writing).
    producer : ``"postintegration"`` or ``"step_equations"``.
    source : the definition it was derived from (a registry entry).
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

    def __post_init__(self):
        n = len(self.states)
        if tuple(self.states) != STATE_LABELS[:n] or n < 2:
            raise ValueError(f"{self.name}: states must be {STATE_LABELS[:2]} or {STATE_LABELS}, got {self.states}")
        if self.A.shape != (n, n):
            raise ValueError(f"{self.name}: A is {self.A.shape}, expected ({n}, {n}) for states {self.states}")
        if self.B.shape != (n, len(self.samples)):
            raise ValueError(f"{self.name}: B is {self.B.shape}, expected ({n}, {len(self.samples)})")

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

"""Whether a family's stability conditions hold over its whole admissible parameter range.

The record flag ``unconditionally_stable`` of a method with parameters is

- ``True`` when every admissible member is proved stable: the conditions are
  sufficient (or necessary and sufficient) and :func:`holds_everywhere` proves them
  on the whole admissible box;
- ``False`` when an admissible member is proved unstable: the conditions are
  necessary (or necessary and sufficient) and one fails at an admissible rational
  member (:func:`violation`), exactly;
- ``None`` otherwise (neither proof found, or the conditions undecided).

The proof over a box is exact: each condition's expression is factored; a factor
of even multiplicity is nonnegative everywhere, and every other factor's sign is
bounded by interval arithmetic in rationals (each monomial's range on the box,
summed), bisecting the box until every piece is decided (or a budget of pieces
runs out: then no proof, ``None``). A disjunction (``|``) may be proved by
different disjuncts on different pieces. Unbounded ranges are not boxed: no proof
of ``True`` there (a violation can still be found).
"""

from __future__ import annotations

import itertools
from fractions import Fraction

import sympy as sp

#: pieces of the box that the bisection may look at per condition before it gives up
MAX_PIECES = 4000
#: values tried per parameter in the search for a violating member
TRIES = (sp.Rational(1, 8), sp.Rational(1, 4), sp.Rational(3, 8), sp.Rational(1, 2), sp.Rational(5, 8),
         sp.Rational(3, 4), sp.Rational(7, 8))


def family_flag(parameters: tuple, conditions: list, kind: str) -> bool | None:
    """``unconditionally_stable`` of a family (module docstring): True, False or None."""
    if kind not in ("necessary and sufficient", "sufficient", "necessary"):
        return None
    if not conditions:
        return True if kind in ("necessary and sufficient", "sufficient") else None
    if violation(parameters, conditions) is not None:
        return False if kind in ("necessary and sufficient", "necessary") else None
    if kind in ("necessary and sufficient", "sufficient") and holds_everywhere(parameters, conditions):
        return True
    return None


# ---------------------------------------------------------------- a violating member


def _values(p) -> list:
    """Admissible rational values of parameter ``p`` (a ``Param``): its closed ends and interior points."""
    lo, hi = p.low, p.high
    out = []
    if lo is not None and hi is not None:
        lo, hi = sp.nsimplify(lo), sp.nsimplify(hi)
        out = [lo + (hi - lo) * t for t in TRIES]
        out += [b for b, is_open in ((lo, p.low_open), (hi, p.high_open)) if not is_open]
    elif lo is not None:
        lo = sp.nsimplify(lo)
        out = [lo + d for d in (sp.Rational(1, 8), sp.Rational(1, 2), 1, 2, 8, 64)] + ([] if p.low_open else [lo])
    elif hi is not None:
        hi = sp.nsimplify(hi)
        out = [hi - d for d in (sp.Rational(1, 8), sp.Rational(1, 2), 1, 2, 8, 64)] + ([] if p.high_open else [hi])
    else:
        out = [sp.Integer(k) for k in (-64, -8, -1, 0, 1, 8, 64)] + [sp.Rational(1, 2), sp.Rational(-1, 2)]
    return [v for v in out if p.admits(v)] + [p.default]


def violation(parameters: tuple, conditions: list) -> dict | None:
    """An admissible member (exact values) where some condition fails, or None if none of the
    tried members (every combination of :func:`_values`) violates one."""
    syms = [p.symbol for p in parameters]
    nodes = [_atoms(c, syms) for c in conditions]
    for combo in itertools.product(*(_values(p) for p in parameters)):
        point = [Fraction(int(sp.numer(v)), int(sp.denom(v))) for v in combo]
        if not all(_holds_at(node, point) for node in nodes):
            return dict(zip(syms, combo))
    return None


def _holds_at(node, point) -> bool:
    """A condition at one point, exactly (rational arithmetic on its factors)."""
    if isinstance(node, _Atom):
        return node.holds_at(point)
    kind, parts = node
    got = [_holds_at(p, point) for p in parts]
    return any(got) if kind == "or" else all(got)


# ---------------------------------------------------------------- a proof over the box


def _box(parameters) -> list | None:
    box = []
    for p in parameters:
        if p.low is None or p.high is None:
            return None
        box.append((Fraction(str(sp.nsimplify(p.low))), Fraction(str(sp.nsimplify(p.high)))))
    return box


def _power(iv, e: int):
    lo, hi = iv
    if e == 0:
        return (Fraction(1), Fraction(1))
    a, b = lo**e, hi**e
    if e % 2 == 0 and lo < 0 < hi:
        return (Fraction(0), max(a, b))
    return (min(a, b), max(a, b))


def _monomial(exps, point) -> Fraction:
    out = Fraction(1)
    for v, e in zip(point, exps):
        out *= v**e
    return out


def _range(terms: list, box: list):
    """``(lo, hi)`` bounding the polynomial ``terms`` ``[(coefficient, exponents)]`` on ``box``."""
    lo = hi = Fraction(0)
    for c, exps in terms:
        plo = phi = Fraction(1)
        for iv, e in zip(box, exps):
            if e:
                a, b = _power(iv, e)
                cands = (plo * a, plo * b, phi * a, phi * b)
                plo, phi = min(cands), max(cands)
        if c >= 0:
            lo, hi = lo + c * plo, hi + c * phi
        else:
            lo, hi = lo + c * phi, hi + c * plo
    return lo, hi


class _Atom:
    """One comparison ``g rel 0`` as its factors: ``want`` is the sign g must have
    (+1 or -1), ``strict`` whether 0 is excluded."""

    def __init__(self, rel, syms):
        g = sp.together(rel.lhs - rel.rhs)
        num, den = sp.fraction(g)
        self.want = 1 if isinstance(rel, (sp.StrictGreaterThan, sp.GreaterThan)) else -1
        self.strict = isinstance(rel, (sp.StrictGreaterThan, sp.StrictLessThan))
        self.factors = []  # (terms, multiplicity): a denominator's factor counts as its sign
        self.is_den = []
        self.sign = 1
        for part, is_den in ((num, False), (den, True)):
            c, facs = sp.factor_list(sp.expand(part), *syms)
            if c < 0:
                self.sign = -self.sign
            for f, k in facs:
                poly = sp.Poly(f, *syms)
                terms = [(Fraction(int(sp.numer(a)), int(sp.denom(a))), m) for m, a in poly.terms()]
                self.factors.append((terms, k))
                self.is_den.append(is_den)

    def holds_at(self, point) -> bool:
        value = Fraction(self.sign)
        for (terms, k), is_den in zip(self.factors, self.is_den):
            f = sum((c * _monomial(m, point) for c, m in terms), Fraction(0))
            if f == 0 and is_den:
                return False  # the expression is not defined there
            value *= f**k
        return value * self.want > 0 or (value == 0 and not self.strict)

    def decide(self, box) -> int:
        """1: holds on the whole box; -1: fails on the whole box; 0: not decided here."""
        sign, maybe_zero = self.sign, False
        for terms, k in self.factors:
            lo, hi = _range(terms, box)
            if lo > 0:
                continue
            if hi < 0:
                sign = sign if k % 2 == 0 else -sign
                continue
            if k % 2 == 0 or lo >= 0 or hi <= 0:  # of one sign or zero on the box (an even power: >= 0)
                maybe_zero = True
                if k % 2 and hi <= 0 and lo < 0:
                    sign = -sign
                continue
            return 0
        if sign == self.want:
            return 0 if (maybe_zero and self.strict) else 1
        return 0 if maybe_zero else -1


def _atoms(cond, syms):
    """A condition as ``("or", [parts])``, ``("and", [parts])`` or an :class:`_Atom`."""
    cond = sp.sympify(cond)
    if isinstance(cond, sp.Or):
        return ("or", [_atoms(a, syms) for a in cond.args])
    if isinstance(cond, sp.And):
        return ("and", [_atoms(a, syms) for a in cond.args])
    if isinstance(cond, (sp.StrictGreaterThan, sp.GreaterThan, sp.StrictLessThan, sp.LessThan)):
        return _Atom(cond, syms)
    if cond is sp.true:
        return ("and", [])
    raise ValueError(f"not a comparison: {cond}")


def _decide(node, box) -> int:
    if isinstance(node, _Atom):
        return node.decide(box)
    kind, parts = node
    got = [_decide(p, box) for p in parts]
    if kind == "or":
        return 1 if 1 in got else (-1 if got and all(g == -1 for g in got) else 0)
    return -1 if -1 in got else (1 if all(g == 1 for g in got) else 0)


def holds_everywhere(parameters: tuple, conditions: list) -> bool:
    """Every condition holds at every point of the closed admissible box (bounded ranges),
    proved by the factored interval bounds of the module docstring; False if not proved."""
    box = _box(parameters)
    if box is None:
        return False
    syms = [p.symbol for p in parameters]
    for cond in conditions:
        node = _atoms(cond, syms)
        pending, seen = [box], 0
        while pending:
            piece = pending.pop()
            seen += 1
            if seen > MAX_PIECES:
                return False
            got = _decide(node, piece)
            if got == 1:
                continue
            if got == -1:
                return False
            i = max(range(len(piece)), key=lambda j: piece[j][1] - piece[j][0])
            lo, hi = piece[i]
            mid = (lo + hi) / 2
            pending += [piece[:i] + [(lo, mid)] + piece[i + 1:], piece[:i] + [(mid, hi)] + piece[i + 1:]]
    return True

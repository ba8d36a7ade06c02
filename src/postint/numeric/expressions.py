"""Numbers from the derived records' expression strings, without SymPy.

The records (``generated/derived/<method>.json``) write every expression in
SymPy's syntax. The run side needs a few of them as numbers at given
parameter values: a stability limit (``"2*sqrt(3)"``), a stability condition
(``"2*beta - gamma >= 0"``), the value an order condition asks for
(``"1/2"``), a leading coefficient (``"(2*gamma - 1)/4"``). :func:`evaluate`
reads that arithmetic subset from the expression's syntax tree: numbers,
names the caller binds, ``+ - * / **``, comparisons, ``sqrt``, ``Abs`` and the
constants ``oo``, ``pi``. Rational arithmetic stays exact (``Fraction``), so
the sign of a condition at float parameters is decided without rounding.
An irrational value (``sqrt`` of a non-square, ``pi``) is carried in 50
significant decimal digits and rounded to a float once, at the end: a nested
radical such as ``sqrt(66 - 2*sqrt(789))`` (a stability limit) comes out as
the float nearest the exact value, as SymPy's evaluation of the record gives
it, where float arithmetic throughout is an ulp off (the cancellation in
``66 - 2*sqrt(789)``).

Anything else (``Piecewise``, a symbol left free such as ``Omega``) raises
``ValueError``: the record does not give a number there.
"""

from __future__ import annotations

import ast
import decimal
import math
import operator
from decimal import Decimal
from fractions import Fraction

Number = Fraction | Decimal

_BINARY = {ast.Add: operator.add, ast.Sub: operator.sub, ast.Mult: operator.mul, ast.Div: operator.truediv}
_COMPARE = {ast.GtE: operator.ge, ast.LtE: operator.le, ast.Gt: operator.gt, ast.Lt: operator.lt,
            ast.Eq: operator.eq, ast.NotEq: operator.ne}
#: 50 digits: an irrational value, rounded once to a float at the end, is the float nearest the exact
#: value unless it lies within 1e-50 (relative) of a midpoint between two floats
_CONTEXT = decimal.Context(prec=50)
_CONSTANTS = {"oo": Decimal("Infinity"),
              "pi": Decimal("3.14159265358979323846264338327950288419716939937510582097494")}


def _dec(x: Number) -> Decimal:
    """``x`` as a Decimal of the current (50-digit) context."""
    if isinstance(x, Fraction):
        return Decimal(x.numerator) / Decimal(x.denominator)
    return +x  # rounded to the context


def _sqrt(x: Number) -> Number:
    if x < 0:
        raise ValueError(f"sqrt of a negative number ({x})")
    if isinstance(x, Fraction):
        n, d = math.isqrt(x.numerator), math.isqrt(x.denominator)
        if n * n == x.numerator and d * d == x.denominator:
            return Fraction(n, d)
    return _dec(x).sqrt()


_FUNCTIONS = {"sqrt": _sqrt, "Abs": abs}


def _number(x) -> Number:
    """An exact Fraction for ints, floats and Fractions (a float is taken at its exact binary value)."""
    if isinstance(x, bool):
        raise ValueError(f"not a number: {x!r}")
    if isinstance(x, (int, Fraction)):
        return Fraction(x)
    if isinstance(x, float):
        return Fraction(x) if math.isfinite(x) else Decimal(x)
    raise ValueError(f"not a number: {x!r}")


def _power(base: Number, exp: Number) -> Number:
    if isinstance(exp, Fraction) and exp.denominator == 1 and isinstance(base, Fraction):
        if base == 0 and exp < 0:
            raise ValueError("0 to a negative power")
        return base ** int(exp)
    if exp == Fraction(1, 2):
        return _sqrt(base)
    return _dec(base) ** _dec(exp)


def _arithmetic(op, a: Number, b: Number) -> Number:
    """``a op b``: exact for two Fractions, in the 50-digit context once a Decimal enters."""
    if isinstance(a, Decimal) or isinstance(b, Decimal):
        return op(_dec(a), _dec(b))
    return op(a, b)


def _eval(node, names: dict):
    if isinstance(node, ast.Expression):
        return _eval(node.body, names)
    if isinstance(node, ast.Constant) and isinstance(node.value, (int, float)) and not isinstance(node.value, bool):
        return _number(node.value)
    if isinstance(node, ast.Name):
        if node.id in names:
            return _number(names[node.id])
        if node.id in _CONSTANTS:
            return _CONSTANTS[node.id]
        raise ValueError(f"the expression leaves {node.id!r} free")
    if isinstance(node, ast.UnaryOp) and isinstance(node.op, (ast.USub, ast.UAdd)):
        v = _eval(node.operand, names)
        return -v if isinstance(node.op, ast.USub) else v
    if isinstance(node, ast.BinOp) and isinstance(node.op, (ast.BitOr, ast.BitAnd)):
        # SymPy prints Or(a, b) as "(a) | (b)" and And(a, b) as "(a) & (b)": only between comparisons
        a, b = _eval(node.left, names), _eval(node.right, names)
        if not (isinstance(a, bool) and isinstance(b, bool)):
            raise ValueError("| and & join comparisons only")
        return (a or b) if isinstance(node.op, ast.BitOr) else (a and b)
    if isinstance(node, ast.BinOp):
        a, b = _eval(node.left, names), _eval(node.right, names)
        if isinstance(node.op, ast.Pow):
            return _power(a, b)
        op = _BINARY.get(type(node.op))
        if op is None:
            raise ValueError(f"operator {type(node.op).__name__} is not arithmetic")
        if isinstance(node.op, ast.Div) and b == 0:
            raise ValueError("division by zero")
        return _arithmetic(op, a, b)
    if isinstance(node, ast.Compare):
        left = _eval(node.left, names)
        for op, right_node in zip(node.ops, node.comparators):
            fn = _COMPARE.get(type(op))
            if fn is None:
                raise ValueError(f"comparison {type(op).__name__} is not supported")
            right = _eval(right_node, names)
            if not fn(left, right):
                return False
            left = right
        return True
    if isinstance(node, ast.Call) and isinstance(node.func, ast.Name) and node.func.id in _FUNCTIONS \
            and not node.keywords:
        if len(node.args) != 1:
            raise ValueError(f"{node.func.id} takes one argument")
        return _FUNCTIONS[node.func.id](_eval(node.args[0], names))
    raise ValueError(f"not plain arithmetic: {ast.dump(node)[:80]}")


def evaluate(text: str, names: dict | None = None):
    """The value of a record's expression string at the given names.

    Parameters
    ----------
    text : an expression in SymPy's syntax, e.g. ``"2*sqrt(3)"``, ``"2*beta - gamma >= 0"``.
    names : name -> number (int, float or Fraction), e.g. a method's parameters.

    Returns
    -------
    Fraction (exact rational arithmetic), float (where ``sqrt``, ``pi`` or ``oo``
    entered: the float nearest the 50-digit value) or bool (a comparison).

    Raises
    ------
    ValueError
        The expression is not plain arithmetic in the given names.
    """
    try:
        tree = ast.parse(str(text).strip(), mode="eval")
    except SyntaxError as exc:
        raise ValueError(f"cannot read {text!r}: {exc.msg}") from None
    with decimal.localcontext(_CONTEXT):
        try:
            value = _eval(tree, dict(names or {}))
        except decimal.DecimalException as exc:  # e.g. oo - oo, a negative number to a fractional power
            raise ValueError(f"{text!r} has no real value here ({type(exc).__name__})") from None
    return float(value) if isinstance(value, Decimal) else value


def same_value(a, b) -> bool:
    """Whether two numbers are equal to within float rounding (4 ulp): a parameter given as the
    float 1/12 is the rational 1/12 of a record, rounded once."""
    a, b = float(a), float(b)
    return a == b or abs(a - b) <= 4 * 2.0**-52 * max(abs(a), abs(b))

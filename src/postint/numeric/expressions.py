"""Numbers from the derived records' expression strings, without SymPy.

The records (``generated/derived/<method>.json``) write every expression in
SymPy's syntax. The run side needs a few of them as numbers at given
parameter values: a stability limit (``"2*sqrt(3)"``), a stability condition
(``"2*beta - gamma >= 0"``), the value an order condition asks for
(``"1/2"``), a leading coefficient (``"(2*gamma - 1)/4"``). :func:`evaluate`
reads that arithmetic subset from the expression's syntax tree: numbers,
names the caller binds, ``+ - * / **``, comparisons, ``sqrt``, ``Abs`` and the
constants ``oo``, ``pi``. Rational arithmetic stays exact (``Fraction``), so
the sign of a condition at float parameters is decided without rounding;
``sqrt`` and ``pi`` give floats.

Anything else (``Piecewise``, a symbol left free such as ``Omega``) raises
``ValueError``: the record does not give a number there.
"""

from __future__ import annotations

import ast
import math
import operator
from fractions import Fraction

Number = Fraction | float

_BINARY = {ast.Add: operator.add, ast.Sub: operator.sub, ast.Mult: operator.mul, ast.Div: operator.truediv}
_COMPARE = {ast.GtE: operator.ge, ast.LtE: operator.le, ast.Gt: operator.gt, ast.Lt: operator.lt,
            ast.Eq: operator.eq, ast.NotEq: operator.ne}
_CONSTANTS = {"oo": math.inf, "pi": math.pi}


def _sqrt(x: Number) -> Number:
    if x < 0:
        raise ValueError(f"sqrt of a negative number ({x})")
    if isinstance(x, Fraction):
        n, d = math.isqrt(x.numerator), math.isqrt(x.denominator)
        if n * n == x.numerator and d * d == x.denominator:
            return Fraction(n, d)
    return math.sqrt(x)


_FUNCTIONS = {"sqrt": _sqrt, "Abs": abs}


def _number(x) -> Number:
    """An exact Fraction for ints, floats and Fractions (a float is taken at its exact binary value)."""
    if isinstance(x, bool):
        raise ValueError(f"not a number: {x!r}")
    if isinstance(x, (int, Fraction)):
        return Fraction(x)
    if isinstance(x, float):
        return Fraction(x) if math.isfinite(x) else x
    raise ValueError(f"not a number: {x!r}")


def _power(base: Number, exp: Number) -> Number:
    if isinstance(exp, Fraction) and exp.denominator == 1 and isinstance(base, Fraction):
        if base == 0 and exp < 0:
            raise ValueError("0 to a negative power")
        return base ** int(exp)
    return float(base) ** float(exp)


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
    if isinstance(node, ast.BinOp):
        a, b = _eval(node.left, names), _eval(node.right, names)
        if isinstance(node.op, ast.Pow):
            return _power(a, b)
        op = _BINARY.get(type(node.op))
        if op is None:
            raise ValueError(f"operator {type(node.op).__name__} is not arithmetic")
        if isinstance(node.op, ast.Div) and b == 0:
            raise ValueError("division by zero")
        return op(a, b)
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
    entered) or bool (a comparison).

    Raises
    ------
    ValueError
        The expression is not plain arithmetic in the given names.
    """
    try:
        tree = ast.parse(str(text).strip(), mode="eval")
    except SyntaxError as exc:
        raise ValueError(f"cannot read {text!r}: {exc.msg}") from None
    return _eval(tree, dict(names or {}))


def same_value(a, b) -> bool:
    """Whether two numbers are equal to within float rounding (4 ulp): a parameter given as the
    float 1/12 is the rational 1/12 of a record, rounded once."""
    a, b = float(a), float(b)
    return a == b or abs(a - b) <= 4 * 2.0**-52 * max(abs(a), abs(b))

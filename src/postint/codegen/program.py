"""Straight-line double-word programs for the entries of a matrix, and their exact check.

A :class:`Program` evaluates a list of :class:`~postint.codegen.forms.Form`
entries at float inputs: the coefficient polynomials (in xi and the method's
parameters) once, by canonical CSE with the fixed symbol stream ``_tmp0, _tmp1, ...``;
then, in each of two branches, Horner's rule in ``Omega`` (``Omega <= 1``) or
in ``w = 1/Omega`` (``Omega > 1``), one division, and the scale factors
``dt**k`` and ``Omega**p`` (or ``w**-p``): a dt factor and an Omega factor
together as one (``dt*w = 1/omega``, ``Omega/dt = omega``, ...), the rest one
factor at a time, so that no intermediate overflows where the entry does not. Every operation is double-word (``_dd.py``);
each entry is rounded to a double once, at the end.

Constants: integers are exact doubles; any other number in a coefficient (an
algebraic number such as ``36*sqrt(3) + 108`` or a root of a Legendre
polynomial) is one double-word constant, its exact value rounded once to the
nearest double ``hi`` and the rest ``lo`` rounded once (:func:`double_word`).

The same program is printed as numpy (:mod:`.python`) and as C (:mod:`.c`),
with the one expression printer :func:`render`; before anything is printed it
is interpreted exactly, with SymPy, constants as their exact values, and
compared with the entry it stands for (:func:`verify`).
"""

from __future__ import annotations

from dataclasses import dataclass, field
from fractions import Fraction

import mpmath
import sympy as sp

from postint.codegen.forms import CodegenError, Form, is_zero

D, DD = "d", "dd"  # a node is a double or a double-word


@dataclass(frozen=True)
class Node:
    """One operation; ``op`` is an input (``in``), a constant, a variable or a ``_dd`` function."""

    op: str
    args: tuple
    kind: str


def inp(name: str) -> Node:
    return Node("in", (name,), D)


def const(n) -> Node:
    n = int(n)
    if abs(n) >= 2**53:
        raise CodegenError(f"integer constant {n} is not exact in double precision")
    return Node("const", (n,), D)


#: the precisions (decimal digits) at which a constant is evaluated; all must round alike
_DIGITS = (60, 100)


def correctly_rounded(c) -> float:
    """The double nearest to the exact number ``c`` (rational or algebraic).

    A rational converts exactly (``Fraction`` to ``float`` rounds correctly); any
    other number is evaluated at each of :data:`_DIGITS` digits and must round to
    the same double at all of them (an evaluation too close to a rounding
    boundary to decide raises :class:`CodegenError`)."""
    c = sp.sympify(c)
    if c.has(sp.Float):
        raise CodegenError(f"constant {c} holds a float: the derivation must be exact")
    if c.is_Rational:
        return float(Fraction(int(c.p), int(c.q)))
    if not (c.is_number and c.is_real):
        raise CodegenError(f"constant {c} is not a real number")
    vals = set()
    for n in _DIGITS:
        with mpmath.workdps(n + 10):
            vals.add(float(mpmath.mpf(sp.N(c, n))))  # mpf -> float rounds to nearest
    if len(vals) != 1:
        raise CodegenError(f"constant {c}: {_DIGITS} digits round to different doubles {sorted(vals)}")
    return vals.pop()


def double_word(c) -> tuple:
    """``(hi, lo)``: ``hi`` the double nearest to ``c``, ``lo`` the double nearest to ``c - hi``."""
    hi = correctly_rounded(c)
    return hi, correctly_rounded(sp.sympify(c) - sp.Rational(Fraction(hi)))


def const_dd(c) -> Node:
    """The number ``c`` (not an integer) as a double-word constant; ``args`` = (hi, lo, c exact)."""
    hi, lo = double_word(c)
    return Node("const_dd", (hi, lo, sp.sympify(c)), DD)


def var(name: str, kind: str) -> Node:
    return Node("var", (name,), kind)


def as_dd(x: Node) -> Node:
    return x if x.kind == DD else Node("from_d", (x,), DD)


def _commutative(op: str, exact: str, x: Node, y: Node) -> Node:
    """``x op y`` for a commutative ``op``: ``exact`` (the error-free transformation) of two
    doubles, else the double-word operand first and ``op_d`` where the other is a double."""
    if x.kind == D and y.kind == D:
        return Node(exact, (x, y), DD)
    if x.kind == D:
        x, y = y, x
    return Node(op + "_d" if y.kind == D else op, (x, y), DD)


def add(x: Node, y: Node) -> Node:
    return _commutative("add", "two_sum", x, y)


def mul(x: Node, y: Node) -> Node:
    return _commutative("mul", "two_prod", x, y)


def div(x: Node, y: Node) -> Node:
    return Node("div_d" if y.kind == D else "div", (as_dd(x), y), DD)


def neg(x: Node) -> Node:
    return Node("negd" if x.kind == D else "neg", (x,), x.kind)


@dataclass(frozen=True)
class Stmt:
    """``name = node``; ``new`` is False for an update of an existing variable (Horner)."""

    name: str
    node: Node
    new: bool = True
    comment: str = ""


@dataclass
class Branch:
    condition: str  # "small" (Omega <= 1) or "large"
    stmts: list = field(default_factory=list)
    outputs: list = field(default_factory=list)  # variable names, or None for an exact zero
    #: per output, (p, k): its value is the output variable times 2**(p e_Omega + k e_dt)
    scales: list = field(default_factory=list)

    def exponents(self) -> tuple:
        """The inputs whose frexp exponent an output's final scaling needs."""
        return tuple(x for j, x in enumerate(("Omega", "dt")) if any(sc[j] for sc in self.scales))


@dataclass
class Program:
    """Entries of one matrix: ``inputs`` (Omega, dt, xi, params...), shared coefficient
    statements, and the two branches."""

    inputs: tuple
    coeffs: list
    small: Branch
    large: Branch
    labels: tuple  # per output, e.g. "A[0,1]"
    forms: tuple
    constants: tuple = ()  # (exact value as text, hi, lo) of each double-word constant

    def branches(self):
        return (self.small, self.large)


# ---------------------------------------------------------------- expressions -> nodes


def _sort(args):
    return sorted(args, key=sp.default_sort_key)


class _Translator:
    """SymPy polynomial expressions (integer coefficients) -> nodes."""

    def __init__(self, inputs: tuple, constants: dict | None = None):
        self.inputs = set(inputs)
        self.kinds: dict[str, str] = {}
        self.constants = {} if constants is None else constants  # placeholder name -> const_dd node (see _Constants)

    def node(self, e: sp.Expr) -> Node:
        if e.is_Symbol:
            if e.name in self.inputs:
                return inp(e.name)
            if e.name in self.constants:
                return self.constants[e.name]
            if e.name in self.kinds:
                return var(e.name, self.kinds[e.name])
            raise CodegenError(f"unknown symbol {e.name} in a coefficient")
        if e.is_Integer:
            return const(e)
        if e.is_number:
            return const_dd(e)
        if e.is_Add:
            terms = [self.node(a) for a in _sort(e.args)]
            acc = terms[0]
            for t in terms[1:]:
                acc = add(acc, t)
            return acc
        if e.is_Mul:
            c, rest = e.as_coeff_Mul()
            if c == -1:
                return neg(self.node(rest))
            factors = []
            for a in _sort(e.args):
                if a.is_Pow:
                    factors += [a.base] * self._exponent(a)
                else:
                    factors.append(a)
            nodes = [self.node(f) for f in factors]
            acc = nodes[0]
            for f in nodes[1:]:
                acc = mul(acc, f)
            return acc
        if e.is_Pow:
            b = self.node(e.base)
            acc = b
            for _ in range(self._exponent(e) - 1):
                acc = mul(acc, b)
            return acc
        raise CodegenError(f"cannot emit {e!r} ({type(e).__name__}) in a coefficient")

    @staticmethod
    def _exponent(p) -> int:
        if not (p.exp.is_Integer and p.exp >= 1):
            raise CodegenError(f"only positive integer powers in coefficients, got {p}")
        return int(p.exp)


def _trivial(e: sp.Expr) -> bool:
    return bool(e.is_Symbol or e.is_Integer)


def _has_constant(e: sp.Expr) -> bool:
    """``e`` holds a number other than an integer (a rational, a radical, ...)."""
    return any(a.is_number and not a.is_Integer for a in sp.preorder_traversal(e))


class _Constants:
    """Every number of a coefficient that is not an integer becomes one placeholder
    symbol ``_k0, _k1, ...`` (one per distinct exact value), so that canonical CSE
    keeps it whole: it is then one double-word constant, rounded once."""

    def __init__(self):
        self.names: dict = {}  # exact value -> placeholder symbol
        self.nodes: dict[str, Node] = {}
        self.values: dict = {}  # exact value -> its value to 40 digits, or None

    @staticmethod
    def _value(c: sp.Expr):
        """``c`` to 40 correct digits (evalf's error control, ``strict``), or None where evalf
        cannot certify them."""
        try:
            return c.evalf(40, strict=True)
        except (sp.core.evalf.PrecisionExhausted, TypeError, ValueError):
            return None

    def symbol(self, c: sp.Expr) -> sp.Symbol:
        # Equality is decided by the exact zero test only. The 40-digit values only skip that
        # test for a pair that clearly differs (by more than 1e-25 relative, where each value is
        # certified to 1e-40): nested radicals' exact test costs seconds, and every new constant
        # meets every known one. A value evalf cannot certify skips nothing.
        v = self._value(c)
        for known, sym in self.names.items():
            w = self.values[known]
            if v is not None and w is not None and abs(w - v) > sp.Float(10, 40) ** -25 * (1 + abs(v)):
                continue
            if is_zero(known - c):
                return sym
        sym = sp.Symbol(f"_k{len(self.names)}")
        self.names[c] = sym
        self.values[c] = v
        self.nodes[sym.name] = const_dd(c)
        return sym

    def atomize(self, e: sp.Expr) -> sp.Expr:
        """``e`` with its numbers (a product's or a sum's numeric part taken together) replaced."""
        if not _has_constant(e):
            return e
        if e.is_number:
            return e if e.is_Integer else self.symbol(e)
        if e.is_Add or e.is_Mul:
            nums = [a for a in e.args if a.is_number]
            rest = [self.atomize(a) for a in e.args if not a.is_number]
            op = sp.Add if e.is_Add else sp.Mul
            if nums:
                rest.append(self.atomize(op(*nums)))
            return op(*rest)
        if e.is_Pow:
            return self.atomize(e.base) ** e.exp
        raise CodegenError(f"cannot emit {e!r} ({type(e).__name__}) in a coefficient")


def build(forms: list, labels: list, inputs: tuple, large_forms: list | None = None) -> Program:
    """The double-word program of ``forms`` (one per output, in order).

    ``inputs`` are the argument names in order: ``("Omega", "dt", "xi", *params)``.
    ``large_forms``: other forms for ``Omega > 1`` (the same polynomials, other
    powers of Omega), for outputs only defined up to a common positive factor.
    """
    syms = {n: sp.Symbol(n) for n in inputs}
    constants = _Constants()
    tr = _Translator(inputs, constants.nodes)

    def plain(c):  # assumption-free symbols named like the inputs; numbers as placeholders
        c = sp.sympify(c)
        return constants.atomize(c.xreplace({s: syms[s.name] for s in c.free_symbols}))

    forms = [Form(f.k, f.m, tuple(plain(c) for c in f.num), tuple(plain(c) for c in f.den)) for f in forms]
    large_forms = forms if large_forms is None else [
        Form(f.k, f.m, tuple(plain(c) for c in f.num), tuple(plain(c) for c in f.den)) for f in large_forms
    ]
    # distinct polynomials (numerators and denominators), in order of first use
    polys: list[tuple] = []
    for f in forms + large_forms:
        if f.zero:
            continue
        for p in (f.den, f.num):
            if p not in polys:
                polys.append(p)
    # distinct non-trivial coefficients, in order of first use, then canonical CSE
    coeff_exprs: list = []
    for p in polys:
        for c in p:
            if c != 0 and not _trivial(c) and c not in coeff_exprs:
                coeff_exprs.append(c)
    repl, reduced = sp.cse(coeff_exprs, symbols=sp.numbered_symbols("_tmp"), order="canonical") if coeff_exprs else ([], [])

    coeffs: list[Stmt] = []
    for s, e in repl:
        n = tr.node(e)
        tr.kinds[s.name] = n.kind
        coeffs.append(Stmt(s.name, n))
    coeff_node: dict = {}
    for j, (c, r) in enumerate(zip(coeff_exprs, reduced)):
        n = tr.node(r)
        if n.op in ("var", "in", "const"):
            coeff_node[c] = n
        else:
            coeffs.append(Stmt(f"_c{j}", n))
            coeff_node[c] = var(f"_c{j}", n.kind)

    def cnode(c):
        return coeff_node.get(c) or tr.node(c)

    small = Branch("small")
    large = Branch("large")
    w = var("_w", DD)
    large.stmts.append(Stmt("_w", Node("recip_d", (inp("Omega"),), DD)))
    for br, arg, order, bforms in ((small, inp("Omega"), 1, forms), (large, w, -1, large_forms)):
        pvars = []
        for i, p in enumerate(polys):
            name = f"_p{i}"
            cs = list(p) if order == 1 else list(reversed(p))  # coefficient of z**j is cs[j]
            top = cnode(cs[-1])
            if len(cs) == 1:
                pvars.append(top)
                continue
            br.stmts.append(Stmt(name, as_dd(top)))
            h = var(name, DD)
            for c in reversed(cs[:-1]):
                step = mul(h, arg)
                if c != 0:
                    step = add(step, cnode(c))
                br.stmts.append(Stmt(name, step, new=False))
            pvars.append(h)
        for idx, (f, label) in enumerate(zip(bforms, labels)):
            if f.zero:
                br.outputs.append(None)
                br.scales.append((0, 0))
                continue
            N = pvars[polys.index(f.num)]
            Dn = pvars[polys.index(f.den)]
            q = N if (Dn.op == "const" and Dn.args[0] == 1) else div(N, Dn)
            q = as_dd(q)
            k, p = f.k, (f.m if br is small else f.m_large)
            # the factor dt**k * Omega**p is applied once, at the end: the quotient times the
            # mantissas' powers (frexp: dt = m_dt 2**e_dt, Omega = m_O 2**e_O, m in [1/2, 1)),
            # which neither overflow nor underflow, rounded to a double, then scaled by
            # 2**(p e_O + k e_dt) (exact wherever the result is a normal double)
            for x, e in (("Omega", p), ("dt", k)):
                if e:
                    m = _mantissa(br, x)
                    for _ in range(abs(e)):
                        q = mul(q, m) if e > 0 else div(q, m)
            name = f"_e{idx}"
            br.scales.append((p, k))
            br.stmts.append(Stmt(name, q, comment=_describe(label, f, br is small, _name(N), _name(Dn))))
            br.outputs.append(name)
    consts = tuple((sp.sstr(c), *constants.nodes[sym.name].args[:2]) for c, sym in constants.names.items())
    return Program(tuple(inputs), coeffs, small, large, tuple(labels), tuple(forms), consts)


#: the symbols standing for 2**-e of an input's frexp exponent e in the exact check
_SCALE = {x: sp.Symbol(f"_T_{x}", positive=True) for x in ("Omega", "dt")}


def _mantissa(br: Branch, x: str) -> Node:
    """The frexp mantissa of input ``x`` (``Omega`` or ``dt``), emitted at first use in the branch."""
    name = f"_m{x}"
    if not any(s.name == name for s in br.stmts):
        br.stmts.append(Stmt(name, Node("mant", (inp(x),), D), comment=f"{x} = {name} * 2**_x{x}, {name} in [1/2, 1)"))
    return var(name, D)


def render(n: Node, call: str, dd_literal) -> str:
    """One node as an expression of double-word calls ``{call}{op}(...)`` (``_dd.`` in
    Python, ``dd_`` in C); ``dd_literal(hi, lo)`` prints a double-word constant."""
    op, a = n.op, n.args
    if op in ("in", "var"):
        return a[0]
    if op == "const":
        return f"{float(a[0])!r}"
    if op == "const_dd":
        return dd_literal(a[0], a[1])
    if op == "negd":
        return f"(-{render(a[0], call, dd_literal)})"
    return f"{call}{op}({', '.join(render(x, call, dd_literal) for x in a)})"


def _name(n: Node) -> str:
    if n.op == "const":
        return str(n.args[0])
    if n.op == "const_dd":
        return f"({sp.sstr(n.args[2])})"
    return n.args[0] if n.op in ("var", "in") else "?"


def _describe(label: str, f: Form, small: bool, num: str, den: str) -> str:
    """``A[1,0] = _p3/_p0 * dt**-1 * Omega**2``: the form the statement evaluates."""
    parts = [num if den == "1" else f"{num}/{den}"]
    p = f.m if small else f.m_large
    if f.k:
        parts.append(f"dt**{f.k}" if f.k != 1 else "dt")
    if p:
        z = "Omega" if (small or p > 0) else "w"
        parts.append(f"{z}**{abs(p)}" if abs(p) != 1 else z)
    return f"{label} = " + " * ".join(parts)


# ---------------------------------------------------------------- the exact check


def _interpret(node: Node, env: dict):
    op, a = node.op, node.args
    if op == "in":
        return env[a[0]]
    if op == "var":
        return env[a[0]]
    if op == "const":
        return sp.Integer(a[0])
    if op == "const_dd":
        return a[2]  # the exact value the double-word constant stands for
    x = [_interpret(n, env) for n in a]
    if op in ("two_sum", "add", "add_d"):
        return x[0] + x[1]
    if op in ("two_prod", "mul", "mul_d"):
        return x[0] * x[1]
    if op in ("div", "div_d"):
        return x[0] / x[1]
    if op in ("neg", "negd"):
        return -x[0]
    if op == "from_d":
        return x[0]
    if op == "recip_d":
        return 1 / x[0]
    if op == "mant":
        return x[0] * _SCALE[a[0].args[0]]
    raise CodegenError(f"unknown operation {op}")


def _rational_field(exprs: list, symbols: dict):
    """``(K, entries in K)``: the field of rational functions over QQ in every symbol of ``exprs``,
    the inputs and the scale factors, or ``(None, None)`` where an entry has irrational numbers."""
    exprs = [sp.sympify(e) for e in exprs]
    if any(a.is_number for e in exprs for a in e.atoms(sp.Pow, sp.CRootOf)):
        return None, None
    gens = set(symbols.values()) | set(_SCALE.values())
    for e in exprs:
        gens |= e.free_symbols
    K = sp.QQ.frac_field(*sorted(gens, key=sp.default_sort_key))
    try:
        return K, [K.from_sympy(e) for e in exprs]
    except (sp.CoercionFailed, sp.PolynomialError):
        return None, None


def _interpret_in(K, node: Node, env: dict):
    """:func:`_interpret` in the field ``K`` (canonical elements: no expression trees to cancel)."""
    op, a = node.op, node.args
    if op in ("in", "var"):
        return env[a[0]]
    if op == "const":
        return K.from_sympy(sp.Integer(a[0]))
    if op == "const_dd":
        return K.from_sympy(sp.sympify(a[2]))
    x = [_interpret_in(K, n, env) for n in a]
    if op in ("two_sum", "add", "add_d"):
        return x[0] + x[1]
    if op in ("two_prod", "mul", "mul_d"):
        return x[0] * x[1]
    if op in ("div", "div_d", "recip_d"):
        num, den = (K.one, x[0]) if op == "recip_d" else (x[0], x[1])
        if not den:
            raise CodegenError("the emitted program divides by zero")
        return num / den
    if op in ("neg", "negd"):
        return -x[0]
    if op == "from_d":
        return x[0]
    if op == "mant":
        return x[0] * K.from_sympy(_SCALE[a[0].args[0]])
    raise CodegenError(f"unknown operation {op}")


def _verify_in(K, prog: Program, want_small: list, want_large: list, symbols: dict) -> None:
    env = {name: K.from_sympy(sym) for name, sym in symbols.items()}
    for s in prog.coeffs:
        env[s.name] = _interpret_in(K, s.node, env)
    T_O, T_dt = (K.from_sympy(_SCALE[x]) for x in ("Omega", "dt"))
    for br in prog.branches():
        benv = dict(env)
        for s in br.stmts:
            benv[s.name] = _interpret_in(K, s.node, benv)
        want = want_small if br is prog.small else want_large
        for label, out, (p, k), e in zip(prog.labels, br.outputs, br.scales, want):
            got = K.zero if out is None else benv[out] / (T_O**p * T_dt**k)
            if got != e:
                raise CodegenError(f"{label} ({br.condition} Omega branch): the emitted program gives "
                                   f"{K.to_sympy(got)}, not {K.to_sympy(e)}")


def verify(prog: Program, exprs: list, symbols: dict, large_exprs: list | None = None) -> None:
    """Interpret both branches exactly and compare each output with its entry.

    ``symbols`` maps the input names to the SymPy symbols of ``exprs``. Raises
    :class:`CodegenError` on any difference: the emitted arithmetic is then wrong.
    Entries with rational coefficients are compared in the field of rational
    functions (the program interpreted there, every step canonical); entries
    with irrational numbers as SymPy expressions, by :func:`is_zero`.
    """
    K, small = _rational_field(exprs, symbols)
    large = small
    if K is not None and large_exprs is not None:
        K2, large = _rational_field(exprs + list(large_exprs), symbols)
        K, small, large = (K2, large[: len(exprs)], large[len(exprs):]) if K2 is not None else (None, None, None)
    if K is not None:
        _verify_in(K, prog, small, large, symbols)
        return
    env = dict(symbols)
    for s in prog.coeffs:
        env[s.name] = _interpret(s.node, env)
    for br in prog.branches():
        benv = dict(env)
        for s in br.stmts:
            benv[s.name] = sp.expand(_interpret(s.node, benv)) if s.name.startswith("_p") else _interpret(s.node, benv)
        want = exprs if (br is prog.small or large_exprs is None) else large_exprs
        T_O, T_dt = _SCALE["Omega"], _SCALE["dt"]
        for label, out, (p, k), e in zip(prog.labels, br.outputs, br.scales, want):
            got = sp.Integer(0) if out is None else benv[out] * T_O**-p * T_dt**-k
            if not is_zero(got - e):
                raise CodegenError(f"{label} ({br.condition} Omega branch): the emitted program gives {got}, not {e}")

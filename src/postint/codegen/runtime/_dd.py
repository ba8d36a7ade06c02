"""Double-word ("double-double") arithmetic on numpy arrays or floats.

A value is a pair ``(hi, lo)`` of doubles with ``hi = fl(hi + lo)``, about 106
bits. The kernels evaluate every entry of A and B in it, then round once, so
they are accurate to about one ulp even where an entry nearly cancels (a root of
its numerator) or where a coefficient such as ``2*beta - gamma`` is small.

Algorithms and error bounds: Joldes, Muller, Popescu, "Tight and rigorous error
bounds for basic building blocks of double-word arithmetic", ACM TOMS 44 (2017):
Algorithms 4 (dw + fp), 6 (dw + dw), 7 (dw * fp), 10 (dw * dw), 15 (dw / fp),
17 (dw / dw); products of doubles by Dekker's TwoProduct with Veltkamp's split
(no FMA, so that numpy and the C accelerator give the same bits).
Only ``+ - * /`` are used, so every function works elementwise on arrays.
Valid while magnitudes stay below about 1e300 (the split multiplies by 2**27).
"""

import numpy as _np

_SPLIT = 134217729.0  # 2**27 + 1, Veltkamp's constant


def two_sum(a, b):
    """a + b exactly, as (sum, error) (Knuth)."""
    s = a + b
    ap = s - b
    bp = s - ap
    return s, (a - ap) + (b - bp)


def fast_two_sum(a, b):
    """a + b exactly when |a| >= |b| (Dekker)."""
    s = a + b
    return s, b - (s - a)


def _split(a):
    c = _SPLIT * a
    hi = c - (c - a)
    return hi, a - hi


def two_prod(a, b):
    """a * b exactly, as (product, error) (Dekker's TwoProduct)."""
    p = a * b
    ah, al = _split(a)
    bh, bl = _split(b)
    return p, ((ah * bh - p) + ah * bl + al * bh) + al * bl


def from_d(a):
    """The double a as a double-word (a, +0)."""
    return a, a - a


def neg(x):
    return -x[0], -x[1]


def add_d(x, b):
    """Double-word + double (Algorithm 4)."""
    sh, sl = two_sum(x[0], b)
    return fast_two_sum(sh, x[1] + sl)


def add(x, y):
    """Double-word + double-word, accurate also under cancellation (Algorithm 6)."""
    sh, sl = two_sum(x[0], y[0])
    th, tl = two_sum(x[1], y[1])
    vh, vl = fast_two_sum(sh, sl + th)
    return fast_two_sum(vh, tl + vl)


def mul_d(x, b):
    """Double-word * double (Algorithm 7)."""
    ch, cl1 = two_prod(x[0], b)
    th, tl1 = fast_two_sum(ch, x[1] * b)
    return fast_two_sum(th, tl1 + cl1)


def mul(x, y):
    """Double-word * double-word (Algorithm 10)."""
    ch, cl1 = two_prod(x[0], y[0])
    cl2 = x[0] * y[1] + x[1] * y[0]
    return fast_two_sum(ch, cl1 + cl2)


def div_d(x, b):
    """Double-word / double (Algorithm 15)."""
    th = x[0] / b
    ph, pl = two_prod(th, b)
    d = ((x[0] - ph) - pl) + x[1]
    return fast_two_sum(th, d / b)


def div(x, y):
    """Double-word / double-word (Algorithm 17)."""
    th = x[0] / y[0]
    rh, rl = mul_d(y, th)
    ph, pl = two_sum(x[0], -rh)
    d = ph + ((pl - rl) + x[1])
    return fast_two_sum(th, d / y[0])


def recip_d(b):
    """1/b as a double-word."""
    return div_d((1.0, 0.0), b)


def mant(a):
    """The frexp mantissa of the double ``a``: ``a = mant(a) * 2**expo(a)``, in [1/2, 1) (0 at 0)."""
    return _np.frexp(a)[0]


def expo(a):
    """The frexp exponent of the double ``a`` (an integer, or an integer array)."""
    return _np.frexp(a)[1]


def ldexp(x, e):
    """``x * 2**e``: exact unless the result is subnormal (then rounded once) or overflows."""
    return _np.ldexp(x, e)

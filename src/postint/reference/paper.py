"""The paper's printed equations and tables, transcribed once.

"Spurious resonances in numerical time integration methods for linear
dynamics". These are what the paper *prints*, typos included; where the
derivation disagrees, the item is in ``postint.reference.errata`` with the
evidence of which is right.

Each equation is written once, as a function of the paper's symbols whose
arithmetic works on numbers, numpy arrays and SymPy symbols alike (the
functions it needs, ``atan2``, ``sin``, ..., are arguments with numpy
defaults). So the run side evaluates the print with numpy and never imports
SymPy: ``eq12_A(Omega, dt, beta, gamma)`` gives the rows of eq. (12), and
:func:`matrix` stacks them into an array of shape ``Omega.shape + (2, 2)``.
The SymPy forms the symbolic checks compare (``EQ12_A``, ``EQ30``,
``TABLE1``, ...) are built from the same functions on first access, which
imports SymPy then.
"""

from __future__ import annotations

from fractions import Fraction

import numpy as np

# ------------------------------------------------------------ the printed equations


def eq12_A(Omega, dt, beta, gamma):
    """eq. (12), the Newmark amplification matrix as printed (A[2,2]: erratum ``eq12-A22``), rows of entries."""
    d = 1 + beta * Omega**2
    return [
        [(2 - Omega**2 + 2 * Omega**2 * beta) / 2 / d, dt / d],
        [-(Omega**2) * (-gamma * Omega**2 + 2 + 2 * beta * Omega**2) / (2 * dt) / d,
         (gamma * Omega**2 + 1 + Omega**2 * beta) / d],
    ]


def eq13_B(Omega, dt, beta, gamma):
    """eq. (13), the Newmark load matrix as printed, rows of entries."""
    d = 1 + beta * Omega**2
    return [
        [-dt**2 * (-1 + 2 * beta) / 2 / d, dt**2 * beta / d],
        [dt * (-gamma * Omega**2 + 2 + 2 * beta * Omega**2 - 2 * gamma) / 2 / d, gamma * dt / d],
    ]


#: eq. (14) and eq. (24): the sample fractions of r_n
SAMPLES14 = (Fraction(0), Fraction(1))
SAMPLES24 = (Fraction(0), Fraction(1, 2), Fraction(1))


def eq22_A(Omega, dt):
    """eq. (22), the PI3 amplification matrix (d = 144 + 12 Omega**2 + Omega**4), rows of entries."""
    d = 144 + 12 * Omega**2 + Omega**4
    return [
        [(144 - 60 * Omega**2 + Omega**4) / d, 12 * dt * (12 - Omega**2) / d],
        [12 * Omega**2 * (-12 + Omega**2) / dt / d, (144 - 60 * Omega**2 + Omega**4) / d],
    ]


def eq23_B(Omega, dt):
    """eq. (23), the PI3 load matrix, rows of entries."""
    c = dt / (144 + 12 * Omega**2 + Omega**4)
    return [
        [c * (-dt * (-24 + Omega**2)), c * (48 * dt), c * (dt * Omega**2)],
        [c * (-8 * (-3 + Omega**2)), c * (-8 * (-12 + Omega**2)), c * (4 * (6 + Omega**2))],
    ]


def eq25(omega, nu):
    """eq. (25), the exact transfer function H_u* = 1/(omega**2 - nu**2)."""
    return 1 / (omega**2 - nu**2)


def eq28(x, Omega):
    """eq. (28), PI3's resonance polynomial in x = exp(I Omega eps)."""
    return (x**2 * (Omega**4 + 12 * Omega**2 + 144) + x * (120 * Omega**2 - 2 * Omega**4 - 288)
            + Omega**4 + 12 * Omega**2 + 144)


def eq29(x, Omega):
    """eq. (29), the trapezoidal rule's resonance polynomial in x."""
    return x**2 * (Omega**2 + 4) + x * (2 * Omega**2 - 8) + Omega**2 + 4


def eq30(Omega, atan2=np.arctan2):
    """eq. (30), PI3's eps(Omega); atan2(b, a) the principal argument of a + I b."""
    return atan2(144 * Omega - 12 * Omega**3, 144 - 60 * Omega**2 + Omega**4) / Omega


def eq31(Omega, atan2=np.arctan2):
    """eq. (31), the trapezoidal rule's eps(Omega)."""
    return atan2(4 * Omega, -(Omega**2) + 4) / Omega


#: eqs. (32)-(33): the Taylor series of eps(Omega) as {power: coefficient}, up to o(Omega**order)
EQ32_TERMS, EQ32_ORDER = {0: Fraction(1), 4: Fraction(-1, 720)}, 5
EQ33_TERMS, EQ33_ORDER = {0: Fraction(1), 2: Fraction(-1, 12)}, 3


def eq9_up(omega, nu, t, cos=np.cos, sin=np.sin, I=1j):
    """eq. (9), the particular solution for f = exp(I nu t) from rest."""
    return (-omega * cos(nu * t) + omega * cos(omega * t) - I * omega * sin(nu * t) + I * nu * sin(omega * t)) / (
        omega * (nu**2 - omega**2)
    )


def eq34(omega, nu, t, sin=np.sin):
    """eq. (34), the response to f = sin(nu t) from rest."""
    return (-omega * sin(nu * t) + nu * sin(omega * t)) / (omega * (nu**2 - omega**2))


def table1(omega, u0, v0):
    """Table 1, PI3's homogeneous solution: LTE (coefficient, power of dt) of u and v, adr and rpe (power of Omega)."""
    return {
        "u": (v0 * omega**4 / 720, 5),
        "v": (-u0 * omega**6 / 720, 5),
        "adr": (0, None),
        "rpe": (Fraction(1, 720), 4),
    }


def table2(omega, nu, I=1j):
    """Table 2, PI3's local truncation error of the particular solution, f = exp(I nu t)."""
    return {
        "u": (-I * nu * (omega**2 + nu**2) / 720, 5),
        "v": (omega**2 * nu**2 / 720 - nu**4 / 2880 + omega**4 / 720, 5),
    }


#: the method whose eps(Omega) each of eqs. (30)-(31) prints, and the Taylor series of eqs. (32)-(33)
RESONANCE_EPS = {"pi3": ("eq. (30)", eq30), "trapezoidal": ("eq. (31)", eq31)}
EPS_SERIES = {"pi3": ("eq. (32)", EQ32_TERMS, EQ32_ORDER), "trapezoidal": ("eq. (33)", EQ33_TERMS, EQ33_ORDER)}


def shift_leading_term(terms: dict) -> tuple[int, Fraction]:
    """The leading term ``c Omega**p`` of ``1 - eps(Omega)`` for a series of :data:`EPS_SERIES`: ``(p, c)``."""
    p = min(k for k, c in terms.items() if k > 0 and c != 0)
    return p, -terms[p]


def matrix(rows) -> np.ndarray:
    """Rows of entries (numbers or arrays, broadcast) as an ndarray of shape ``broadcast + (n_rows, n_cols)``."""
    flat = np.broadcast_arrays(*[np.asarray(e, dtype=float) for row in rows for e in row])
    return np.stack(flat, axis=-1).reshape(flat[0].shape + (len(rows), len(rows[0])))


# ------------------------------------------------------------ the SymPy forms, built on first access


def _symbolic() -> dict:
    import sympy as sp

    from postint.symbolic.symbols import Omega, beta, dt, gamma, nu, omega, u0, v0, x

    t = sp.Symbol("t", real=True)

    def series(terms, order):
        return sum((sp.Rational(c.numerator, c.denominator) * Omega**k for k, c in sorted(terms.items())),
                   sp.Integer(0)), order

    def entries(table):
        return {k: (sp.sympify(c), p) for k, (c, p) in table.items()}

    return {
        "I": sp.I,
        "half": sp.Rational(1, 2),
        "t": t,
        "EQ12_A": sp.Matrix(eq12_A(Omega, dt, beta, gamma)),
        "EQ13_B": sp.Matrix(eq13_B(Omega, dt, beta, gamma)),
        "EQ14_SAMPLES": tuple(sp.Rational(c.numerator, c.denominator) for c in SAMPLES14),
        "EQ24_SAMPLES": tuple(sp.Rational(c.numerator, c.denominator) for c in SAMPLES24),
        "EQ22_A": sp.Matrix(eq22_A(Omega, dt)),
        "EQ23_B": sp.Matrix(eq23_B(Omega, dt)),
        "EQ25": eq25(omega, nu),
        "EQ28": eq28(x, Omega),
        "EQ29": eq29(x, Omega),
        "EQ30": eq30(Omega, sp.atan2),
        "EQ31": eq31(Omega, sp.atan2),
        "EQ32": series(EQ32_TERMS, EQ32_ORDER),
        "EQ33": series(EQ33_TERMS, EQ33_ORDER),
        "EQ9_UP": eq9_up(omega, nu, t, sp.cos, sp.sin, sp.I),
        "EQ34": eq34(omega, nu, t, sp.sin),
        "TABLE1": entries(table1(omega, u0, v0)),
        "TABLE2": entries(table2(omega, nu, sp.I)),
    }


_SYMBOLIC_NAMES = ("I", "half", "t", "EQ12_A", "EQ13_B", "EQ14_SAMPLES", "EQ24_SAMPLES", "EQ22_A", "EQ23_B", "EQ25",
                   "EQ28", "EQ29", "EQ30", "EQ31", "EQ32", "EQ33", "EQ9_UP", "EQ34", "TABLE1", "TABLE2")


def __getattr__(name: str):
    if name in _SYMBOLIC_NAMES:
        globals().update(_symbolic())
        return globals()[name]
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")


def __dir__():
    return sorted(set(globals()) | set(_SYMBOLIC_NAMES))

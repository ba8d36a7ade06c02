"""The paper's printed equations and tables, transcribed as SymPy expressions.

"Spurious resonances in numerical time integration methods for linear
dynamics" (text in ``shared/seeds``). These are what the paper *prints*,
typos included; tests compare them with the derivation, and where the two
disagree the item is in ``postint.reference.errata`` with the evidence of which is right.
"""

from __future__ import annotations

import sympy as sp

from postint.symbolic.symbols import Omega, beta, dt, gamma, nu, omega, u0, v0, x

I = sp.I
half = sp.Rational(1, 2)

# eq. (12), Newmark amplification matrix, as printed (d = 1 + beta Omega**2)
_d12 = 1 + beta * Omega**2
EQ12_A = sp.Matrix(
    [
        [half * (2 - Omega**2 + 2 * Omega**2 * beta), dt],
        [-(Omega**2) * (-gamma * Omega**2 + 2 + 2 * beta * Omega**2) / (2 * dt), gamma * Omega**2 + 1 + Omega**2 * beta],
    ]
) / _d12

# eq. (13), Newmark load matrix, as printed
EQ13_B = sp.Matrix(
    [
        [-half * dt**2 * (-1 + 2 * beta), dt**2 * beta],
        [half * dt * (-gamma * Omega**2 + 2 + 2 * beta * Omega**2 - 2 * gamma), gamma * dt],
    ]
) / _d12

# eq. (14) and eq. (24): the sample fractions of r_n
EQ14_SAMPLES = (sp.Integer(0), sp.Integer(1))
EQ24_SAMPLES = (sp.Integer(0), half, sp.Integer(1))

# eq. (22), PI3 amplification matrix (d = 144 + 12 Omega**2 + Omega**4)
_d22 = 144 + 12 * Omega**2 + Omega**4
EQ22_A = sp.Matrix(
    [
        [144 - 60 * Omega**2 + Omega**4, 12 * dt * (12 - Omega**2)],
        [12 * Omega**2 * (-12 + Omega**2) / dt, 144 - 60 * Omega**2 + Omega**4],
    ]
) / _d22

# eq. (23), PI3 load matrix
EQ23_B = (dt / _d22) * sp.Matrix(
    [
        [-dt * (-24 + Omega**2), 48 * dt, dt * Omega**2],
        [-8 * (-3 + Omega**2), -8 * (-12 + Omega**2), 4 * (6 + Omega**2)],
    ]
)

# eqs. (28)-(29): resonance polynomials in x = exp(I Omega eps)
EQ28 = x**2 * (Omega**4 + 12 * Omega**2 + 144) + x * (120 * Omega**2 - 2 * Omega**4 - 288) + Omega**4 + 12 * Omega**2 + 144
EQ29 = x**2 * (Omega**2 + 4) + x * (2 * Omega**2 - 8) + Omega**2 + 4

# eqs. (30)-(31): eps(Omega), atan2(b, a) the principal argument of a + I b
EQ30 = sp.atan2(144 * Omega - 12 * Omega**3, 144 - 60 * Omega**2 + Omega**4) / Omega
EQ31 = sp.atan2(4 * Omega, -(Omega**2) + 4) / Omega

# eqs. (32)-(33): Taylor series of eps(Omega), (expression, o(Omega**k))
EQ32 = (1 - Omega**4 / 720, 5)
EQ33 = (1 - Omega**2 / 12, 3)

# Table 1: PI3, homogeneous solution: (coefficient, power of dt) and adr, rpe in Omega
TABLE1 = {
    "u": (v0 * omega**4 / 720, 5),
    "v": (-u0 * omega**6 / 720, 5),
    "adr": (sp.Integer(0), None),
    "rpe": (sp.Rational(1, 720), 4),
}

# Table 2: PI3, local truncation error of the particular solution, f = exp(I nu t)
TABLE2 = {
    "u": (-I * nu * (omega**2 + nu**2) / 720, 5),
    "v": (omega**2 * nu**2 / 720 - nu**4 / 2880 + omega**4 / 720, 5),
}

# eq. (9): particular solution for f = exp(I nu t), zero initial conditions
t = sp.Symbol("t", real=True)
EQ9_UP = (-omega * sp.cos(nu * t) + omega * sp.cos(omega * t) - I * omega * sp.sin(nu * t) + I * nu * sp.sin(omega * t)) / (
    omega * (nu**2 - omega**2)
)

# eq. (34): response to f = sin(nu t), u0 = v0 = 0
EQ34 = (-omega * sp.sin(nu * t) + nu * sp.sin(omega * t)) / (omega * (nu**2 - omega**2))

# eq. (25): exact transfer function
EQ25 = 1 / (omega**2 - nu**2)

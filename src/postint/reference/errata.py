"""Errata: where the paper's text as supplied disagrees with the derivation, and why the
derivation is right.

The paper is read from a text rendering of the print: a sign or symbol lost there
(a minus sign dropped in transcription) reads exactly like one lost in the print,
and the evidence below cannot tell the two apart. An erratum says what the supplied
text states, what is right, and how that is known; not where the slip arose.

Each entry names the item (``eq12``, ``table1``, ...), what is printed, what
is right and the evidence, established by a check independent of the
derivation being compared (spectral radius, consistency, a second derivation
route). A test asserts each entry's evidence (``tests/test_errata.py``,
``test_tables.py``, ``test_frequency.py``); the report lists them.
"""

from __future__ import annotations

from dataclasses import dataclass


@dataclass(frozen=True)
class Erratum:
    """One item of the supplied text the derivation shows wrong (``printed``: as the text has it);
    ``item`` names it as a claim id does (``eq12``)."""

    id: str
    item: str
    printed: str
    correct: str
    evidence: str


ERRATA: tuple[Erratum, ...] = (
    Erratum(
        id="eq12-A22",
        item="eq12",
        printed="A[2,2] = (gamma*Omega**2 + 1 + Omega**2*beta)/d",
        correct="A[2,2] = (1 + beta*Omega**2 - gamma*Omega**2)/d, d = 1 + beta*Omega**2",
        evidence=(
            "Sign of gamma*Omega**2 (lost in the print or in the supplied text: the evidence cannot tell "
            "which). The textbook Newmark step (Hughes 1987, eqs. 9.1.5-9.1.6), "
            "solved independently of the postintegration engine, gives the corrected entry, and so "
            "does the engine. For the trapezoidal rule (beta = 1/4, gamma = 1/2) the printed matrix "
            "has det A = (16 + 24*Omega**2 - 3*Omega**4)/(4 + Omega**2)**2 and spectral radius sqrt(1.48) = 1.2166 at "
            "Omega = 1 (unstable, growing without bound), whereas the corrected one has det A = 1 and "
            "spectral radius 1 for every Omega, as the paper itself states for this unconditionally "
            "stable member; the printed v-row is only first-order consistent for gamma = 1/2."
        ),
    ),
    Erratum(
        id="sec4-lte-sign",
        item="lte_definition",
        printed="tau(t_n) = y(t_{n+1}) - A y(t_n) + L_n",
        correct="tau(t_n) = y(t_{n+1}) - A y(t_n) - L_n",
        evidence=(
            "Sign of the load term (lost in the print or in the supplied text: the evidence cannot tell "
            "which). With eq. (10), y_{n+1} = A y_n + L_n, the exact solution put into "
            "the step leaves the residual y(t_{n+1}) - A y(t_n) - L_n. With the printed + L_n the error "
            "of the particular solution (eq. 9, y_p(0) = 0, f = exp(I nu t)) is y_p(dt) + B r_0, whose "
            "leading terms are 1*dt**2 (u) and 2*dt (v) for PI3 and the trapezoidal rule alike (the load "
            "counted twice instead of cancelled): not even consistent, contradicting Table 2's dt**5 and "
            "the paper's own statement that the particular solution has the order of the homogeneous one. "
            "With - L_n Table 2 is reproduced exactly, coefficient by coefficient (exact series), and a "
            "30-digit mpmath evaluation of y_p(dt) - A y_p(0) - B r_0 for PI3 at dt = 1e-2 ... 1e-3 "
            "scales as dt**5 with the Table 2 coefficients. The homogeneous part (L_n = 0, Table 1) does "
            "not depend on the sign."
        ),
    ),
    Erratum(
        id="sec4-spectral-radius",
        item="spectral_radius_stability",
        printed="The integration scheme is unconditionally stable if, and only if, the spectral radius of the "
                "amplification matrix A satisfies rho(A) <= 1 for all dt",
        correct=(
            "stable at a dt if and only if rho(A) <= 1 and every eigenvalue of modulus 1 is semisimple (no Jordan "
            "block); unconditionally stable if that holds for every dt. rho(A) <= 1 alone is necessary, not "
            "sufficient (the textbook's simplification)"
        ),
        evidence=(
            "The Newmark member beta = 0, gamma = 1/2 (central differences) at Omega = 2: A = [[-1, dt], [0, -1]] "
            "exactly (trace -2, det 1: the double eigenvalue -1, defective), rho(A) = 1, and A**n = (-1)**n "
            "[[1, -n dt], [0, 1]] grows linearly: ||A**n|| = 10.1, 100, 1000 at n = 10, 100, 1000 (dt = 1). At the "
            "same Omega the trapezoidal rule and PI3 have distinct eigenvalues on the unit circle and bounded "
            "powers. A two-state method has the same Jordan block at Omega = 0 (A = [[1, dt], [0, 1]]), where the "
            "linear growth is the exact rigid-body motion u0 + v0 t."
        ),
    ),
    Erratum(
        id="sec42-numerator-zeros",
        item="transfer_numerator",
        printed="for both the Newmark method and the PI3 algorithm the numerator of |H_u|/|H_u*| is equal to zero only if eps = 1",
        correct=(
            "a scope overstatement: the numerator is (1 - eps**2) N(x) and N also vanishes for real eps. "
            "For the paper's two methods the other zeros lie at or beyond the aliasing limit Omega*eps = pi and "
            "outside Figure 1's range eps in [0, 2]: the trapezoidal rule at x = -1, eps = (2m+1)*pi/Omega "
            "(2.5 at Omega = 0.4*pi, the Omega of Figure 1), PI3 where 48*(1 + 2*cos(theta)) = "
            "4*Omega**2*sin(theta)**2, theta = Omega*eps/2 (eps = 3.2382 at Omega = 0.4*pi; Omega*eps -> 4*pi/3 "
            "as Omega -> 0); for them the statement holds on the plotted range and below the aliasing limit. "
            "For the Newmark family with gamma = 1/2 and beta > 1/4 it is false even there: N vanishes at "
            "cos(Omega*eps) = (2*beta - 1)/(2*beta), Omega*eps < pi (beta = 1/2: Omega*eps = pi/2, eps = 1.25 "
            "at Figure 1's Omega, where the kernel's |H_u|/|H_u*| is 3e-17, the round-off of an exact zero)"
        ),
        evidence=(
            "Exact factorisation of H_u/H_u* from eq. (27): N(z) = 2*beta*(z - 1)**2 + 2*gamma*(z - 1) + z + 1 "
            "(Newmark, z = x), whose roots have |z|**2 = (2*beta - 2*gamma + 1)/(2*beta), 1 for gamma = 1/2, and "
            "are complex for beta >= 1/4; for PI3, z = exp(I*Omega*eps/2), N(z) = Omega**2*(z**2 - 1)**2 + "
            "48*z*(z**2 + z + 1), which on |z| = 1 is z**2 times the real 48*(1 + 2*cos(theta)) - "
            "4*Omega**2*sin(theta)**2: 144 at theta = 0, -3*Omega**2 at theta = 2*pi/3, so it has a root "
            "between. Independently of the transfer-function algebra: for the trapezoidal rule at nu*dt = pi "
            "the samples are f_n = (-1)**n and the two columns of B (eq. 13, beta = 1/4) are equal, so "
            "L_n = B r_n = 0 for every n and the numerical forced response from rest is identically zero, "
            "while |H_u*| = 1/|omega**2 - nu**2| is not; for PI3 a 30-digit evaluation of "
            "[x I - A]^(-1) B r at the root gives |H_u| < 1e-25."
        ),
    ),
)


def by_item(item: str) -> list[Erratum]:
    """The errata of one printed item (a claim id such as ``eq12``)."""
    return [e for e in ERRATA if e.item == item]

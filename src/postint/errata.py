"""Errata: where the printed paper disagrees with the derivation, and why the
derivation is right.

Each entry names the item (``eq12``, ``table1``, ...), what is printed, what
is right and the evidence, established by a check independent of the
derivation being compared (spectral radius, consistency, a second derivation
route). ``tests/test_errata.py`` asserts every entry; the report lists them.
"""

from __future__ import annotations

from dataclasses import asdict, dataclass


@dataclass(frozen=True)
class Erratum:
    id: str
    item: str
    printed: str
    correct: str
    evidence: str

    def as_dict(self) -> dict:
        return asdict(self)


ERRATA: tuple[Erratum, ...] = (
    Erratum(
        id="eq12-A22",
        item="eq12",
        printed="A[2,2] = (gamma*Omega**2 + 1 + Omega**2*beta)/d",
        correct="A[2,2] = (1 + beta*Omega**2 - gamma*Omega**2)/d, d = 1 + beta*Omega**2",
        evidence=(
            "Sign of gamma*Omega**2. The textbook Newmark step (Hughes 1987, eqs. 9.1.5-9.1.6), "
            "solved independently of the postintegration engine, gives the corrected entry, and so "
            "does the engine. For the trapezoidal rule (beta = 1/4, gamma = 1/2) the printed matrix "
            "has det A = (16 + 24*Omega**2 - 3*Omega**4)/(4 + Omega**2)**2 and spectral radius sqrt(1.48) = 1.2166 at "
            "Omega = 1 (unstable, growing without bound), whereas the corrected one has det A = 1 and "
            "spectral radius 1 for every Omega, as the paper itself states for this unconditionally "
            "stable member; the printed v-row is only first-order consistent for gamma = 1/2."
        ),
    ),
)


def by_item(item: str) -> list[Erratum]:
    return [e for e in ERRATA if e.item == item]

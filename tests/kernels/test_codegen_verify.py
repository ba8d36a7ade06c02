"""The exact check of every emitted program (``codegen.program.verify``) fails on a wrong program.

``make derive`` interprets each branch of each generated kernel exactly and compares it with the
record's entry: in the field of rational functions where the entries have rational coefficients,
as SymPy expressions where they hold irrational numbers (a Pade member's Lobatto nodes). Both
routes must accept the program of the entries and refuse the same program held against other
entries (what an emitted formula that does not reproduce its entry looks like to the check).
"""

from __future__ import annotations

import pytest
import sympy as sp

from postint.codegen.forms import CodegenError, rational_form
from postint.codegen.program import build, verify
from postint.symbolic import symbols as S

RATIONAL = [(4 + S.Omega**2) / (4 + 2 * S.xi * S.Omega + S.Omega**2), S.dt * S.Omega**2 / (3 + S.Omega**2),
            -S.Omega**2 / (S.dt * (12 + S.Omega**2 * S.xi))]
ALGEBRAIC = [sp.sqrt(21) * S.Omega / (7 + S.Omega**2), (1 + sp.sqrt(5)) * S.dt / (2 + S.Omega**2),
             sp.Integer(1) / (3 + sp.sqrt(3) * S.Omega**2)]


def _program(entries):
    gens = (S.xi,)
    forms = [rational_form(e, S.Omega, S.dt, gens, f"entry {i}") for i, e in enumerate(entries)]
    labels = [f"E[{i}]" for i in range(len(entries))]
    return build(forms, labels, ("Omega", "dt", "xi"))


SYMBOLS = {"Omega": S.Omega, "dt": S.dt, "xi": S.xi}


@pytest.mark.parametrize("entries", [RATIONAL, ALGEBRAIC], ids=["rational", "algebraic"])
def test_verify_accepts_the_program_of_its_entries(entries):
    verify(_program(entries), entries, SYMBOLS)


@pytest.mark.parametrize("entries", [RATIONAL, ALGEBRAIC], ids=["rational", "algebraic"])
def test_verify_refuses_a_program_of_other_entries(entries):
    prog = _program(entries)
    with pytest.raises(CodegenError, match="the emitted program gives"):
        verify(prog, entries[1:] + entries[:1], SYMBOLS)
    # one entry off by a factor that is 1 to double precision
    off = [entries[0] * (1 + sp.Rational(1, 10**30))] + entries[1:]
    with pytest.raises(CodegenError, match="the emitted program gives"):
        verify(prog, off, SYMBOLS)

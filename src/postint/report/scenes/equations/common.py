"""What the scenes of :mod:`postint.report.scenes.equations` share: their common inputs, SymPy
imported on demand, the exact zero test, the claim for one printed item (:func:`compare`) and the
text of expressions.
"""

from __future__ import annotations

from postint.report.claims import claim

#: SymPy is imported inside the functions below, and only the scenes that declare
#: ``needs_sympy=True`` (tables, items, section3) import this module
NEEDS_SYMPY = True

#: the inputs every scene of the package shares (beside its own module)
SOURCES = ("postint.reference.paper", "postint.reference.errata", "postint.symbolic.symbols",
           "postint.report.scenes.printed", "postint.numeric.convergence", "postint.report.scenes.equations.common")


def _sp():
    import sympy as sp

    from postint.reference import paper
    from postint.symbolic import symbols

    return sp, paper, symbols


def _is_zero(expr) -> bool:
    sp, _, _ = _sp()
    e = sp.cancel(sp.together(expr))
    return e == 0 or sp.simplify(e) == 0


def _errata_for(item: str):
    from postint.reference.errata import by_item

    return by_item(item)


def compare(cid: str, what: str, equal: bool, derived_txt: str, printed_txt: str, extra: str = "",
            equal_txt: str = "the derivation equals the print.", *, criterion: str, control: str,
            control_fails: bool | None, check: str | None = None) -> dict:
    """A claim for one printed item: reproduced / erratum (if listed) / not reproduced."""
    kw = dict(criterion=criterion, control=control, control_fails=control_fails, check=check)
    if equal:
        return claim(cid, True, f"{what}: {equal_txt} {extra}".strip(), **kw)
    errs = _errata_for(cid)
    if errs:
        ev = " ".join(f"[{e.id}] printed {e.printed}; correct {e.correct}. {e.evidence}" for e in errs)
        return claim(cid, None, f"{what}: the print differs from the derivation. {ev} {extra}".strip(),
                     erratum=True, **kw)
    return claim(cid, False, f"{what}: derived {derived_txt}, printed {printed_txt}; no erratum recorded. "
                             f"{extra}".strip(), **kw)


EXACT = ("derived minus printed simplifies to 0 exactly, entry by entry (SymPy); a difference is an erratum "
         "only where postint.reference.errata lists it with evidence independent of the derivation")


def _matrix(rec: dict, key: str, xi0: bool = True):
    sp, _, S = _sp()
    m = sp.Matrix([[S.parse(c) for c in row] for row in rec[key]])
    return m.subs(S.xi, 0) if xi0 else m


def _expr_txt(e) -> str:
    sp, _, _ = _sp()
    return sp.sstr(e)


def _order(var: str, p) -> str:
    """``Δt^5`` as markdown math; empty when there is no order."""
    if p is None:
        return ""
    sym = "\\Delta t" if var == "Δt" else "\\Omega"
    return "$" + sym + "^{" + str(p) + "}$"


def _tex(e) -> str:
    sp, _, _ = _sp()
    return "$" + sp.latex(e) + "$"

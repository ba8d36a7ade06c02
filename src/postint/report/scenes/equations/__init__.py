"""The printed equations and Tables 1-2 against the derived records and the kernels.

Symbolic items (eqs. 12-14, 22-24, 28-34, Tables 1-2) compare the derived
record (``generated/derived/<m>.json``, parsed with SymPy) with what the paper
prints (``postint.reference.paper``): equal -> reproduced; different and listed in
``postint.reference.errata`` -> erratum (its evidence quoted); different otherwise ->
not reproduced, both shown. Numeric items rest on references independent of
the kernels' own A and B: eqs. (10)-(11) on each method run one implicit step
at a time (PI3 from eqs. 15-18, the trapezoidal rule as the textbook Newmark
step), eqs. (26)-(27) on the steady state H solved in mpmath from the printed
matrices, eq. (25) on the limit Omega -> 0. Every claim names its criterion and
runs it on a negative control (the other method, a wrong formula). The
kernels' agreement with themselves (integrate against their own A and B) is a
consistency table, not a claim. The scenes declare ``needs_sympy``; SymPy is
imported inside ``run`` only.

The package, a module per group of printed items: :mod:`.common` (what they share),
:mod:`.tables` (Tables 1-2), :mod:`.steps` (eqs. 10-11 and the step-by-step references),
:mod:`.matrices` (eqs. 12-14, 22-24), :mod:`.transfer` (eqs. 25-27, the LTE's definition),
:mod:`.resonance` (eqs. 28-33), :mod:`.exact` (eqs. 9, 34), :mod:`.section3` (section 3's
identities). :data:`SCENES` lists their scenes in the report's order.
"""

from __future__ import annotations

from postint.presentation.markdown import table
from postint.report.scene import Result, Scene
from postint.report.scenes.equations.exact import exact_solution_claims
from postint.report.scenes.equations.matrices import matrix_claims
from postint.report.scenes.equations.resonance import resonance_claims
from postint.report.scenes.equations.section3 import run_section3
from postint.report.scenes.equations.steps import newmark_steps, pi3_steps, step_claims
from postint.report.scenes.equations.tables import run_tables
from postint.report.scenes.equations.transfer import lte_definition_claim, transfer_claims

_HERE = "postint.report.scenes.equations"
SOURCES = ("postint.reference.paper", "postint.reference.errata", "postint.symbolic.symbols",
           "postint.report.scenes.printed", "postint.numeric.convergence", f"{_HERE}.common")
#: the equations scene's own modules (its run is here)
_ITEMS = tuple(f"{_HERE}.{m}" for m in ("exact", "matrices", "resonance", "steps", "transfer"))


def run_equations(ctx):
    """Eqs. (9)-(34), one claim per printed item, in the paper's order (see the package docstring)."""
    rec = {m: ctx.record(m) for m in ctx.scene.methods}
    claims, consistency = step_claims(ctx)
    ctx.progress(1, 6, "eqs. 12-14, 22-24")
    claims += matrix_claims(rec)
    ctx.progress(2, 6, "eqs. 25-27")
    more, rows = transfer_claims(ctx)
    claims += more
    consistency += rows
    claims.append(lte_definition_claim(ctx))
    ctx.progress(3, 6, "eqs. 28-33")
    claims += resonance_claims(ctx, rec)
    ctx.progress(4, 6, "eqs. 9, 34")
    claims += exact_solution_claims()
    ctx.progress(6, 6, "done")
    rows = [[c["id"], c["status"], c["detail"][:160] + ("..." if len(c["detail"]) > 160 else "")] for c in claims]
    data = {"statuses": {c["id"]: c["status"] for c in claims}} if ctx.wants("statuses") else {}
    return Result(data=data, claims=claims, tables={
        "Equations checked (the full evidence is in the claims table)": table(
            ["equation", "status", "evidence (abridged)"], rows),
        "Consistency checks (the kernels against themselves; not counted as claims)": table(
            ["check", "measured", "criterion", "holds"], consistency)})



SCENES = [
    Scene("tables", "Tables 1 and 2: derived against the paper", ("pi3", "trapezoidal", "linear_acceleration"),
          {}, ("tables",), run_tables, order=1, needs_sympy=True, sources=SOURCES),
    Scene("equations", "Equations (9)-(34): derived and generated against the paper",
          ("newmark", "pi3", "trapezoidal"), {}, ("statuses",), run_equations, order=2, needs_sympy=True,
          sources=SOURCES + _ITEMS),
    Scene("section3", "Section 3: the Newmark members as postintegration methods", (), {}, (), run_section3,
          order=3, needs_sympy=True,
          sources=SOURCES + ("postint.symbolic.methods.postintegration", "postint.symbolic.methods.step_equations",
                             "postint.symbolic.methods.quadrature", "postint.symbolic.methods.interpolants")),
]

__all__ = ["SCENES", "SOURCES", "newmark_steps", "pi3_steps", "run_equations", "run_section3", "run_tables"]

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

The package, a module per scene: :mod:`.tables` (Tables 1-2), :mod:`.items` (eqs. 9-34, one
function per group of printed items), :mod:`.section3` (section 3's identities); :mod:`.steps`
(the step-by-step references of eqs. 10-11, numpy only) and :mod:`.common` (what the scenes
share). :data:`SCENES` lists their scenes in the report's order.
"""

from __future__ import annotations

from postint.report.scenes.equations import items, section3, tables
from postint.report.scenes.equations.items import run_equations
from postint.report.scenes.equations.section3 import run_section3
from postint.report.scenes.equations.steps import newmark_steps, pi3_steps
from postint.report.scenes.equations.tables import run_tables

SCENES = [*tables.SCENES, *items.SCENES, *section3.SCENES]

__all__ = ["SCENES", "newmark_steps", "pi3_steps", "run_equations", "run_section3", "run_tables"]

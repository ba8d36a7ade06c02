"""Section 5: f = sin(nu t), nu = 1 rad/s, u0 = v0 = 0, dt = T/20, t_f = 20 T, omega = nu/eps.

Figures 3-6 (displacement errors of the trapezoidal rule and PI3 at eps = 0.5,
0.9, 0.99; both at eps = 0.9; the velocity errors), the exact resonance eps = 1
that the paper omits, the table of maximum errors and the claims of section 5,
and the observed orders of convergence. Errors are exact minus numerical
(section 5); the exact solution is eq. (34), at eps = 1 its limit
(:func:`postint.numeric.exact.sine_response`). Forces are per unit mass: f in m/s**2,
u in m, v in m/s.

The package, a module per scene or figure group: :mod:`.common` (the problem and one run),
:mod:`.figures` (Figures 3-6), :mod:`.resonance` (eps = 1), :mod:`.maximum_errors` (the table and
the claims), :mod:`.rows` and :mod:`.every_method` (every registered method), :mod:`.convergence`
and :mod:`.long_run`. :data:`SCENES` lists their scenes in the report's order.
"""

from __future__ import annotations

from postint.report.scenes.section5 import convergence, every_method, figures, long_run, maximum_errors, resonance
from postint.report.scenes.section5.common import (
    BOTH,
    CONTROL,
    PANEL,
    SECTION5,
    TWO_ORDERS,
    accumulation_rate,
    simulate,
    summary,
)
from postint.report.scenes.section5.every_method import (
    LOWEST_JUDGED,
    PER_TWO_ORDERS,
    SAME,
    displacement_order,
    stability,
)
from postint.report.scenes.section5.rows import NAMED, method_rows, registered_methods, row_label

__all__ = [
    "SCENES", "BOTH", "CONTROL", "TWO_ORDERS", "SECTION5", "PANEL", "simulate", "accumulation_rate", "summary",
    "NAMED", "method_rows", "registered_methods", "row_label", "PER_TWO_ORDERS", "LOWEST_JUDGED", "SAME",
    "displacement_order", "stability",
]

SCENES = [*figures.SCENES, *resonance.SCENES, *maximum_errors.SCENES, *every_method.SCENES, *convergence.SCENES,
          *long_run.SCENES]

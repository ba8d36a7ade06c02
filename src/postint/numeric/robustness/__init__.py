"""Stiff, extreme and long: the robustness cases of the generated kernels.

Each case is a function that runs kernels (``postint_kernels.<method>`` modules,
passed in, or their names) and returns the numbers it measured together with
``passed`` and the ``criterion`` it was judged by, so that the report scene
(:mod:`postint.report.scenes.stiff`) and the tests use the same definitions.
What a method should show (its order, whether it conserves energy, its
stability limit) comes from its derived record (:mod:`postint.numeric.method_facts`).

- :mod:`.structures`: MDOF models (a small Rayleigh-damped chain, a rigid
  free-free one, a chain over 12 decades of stiffness) against the first-order
  system's 40-digit matrix exponential, and the eigensolver's accuracy.
- :mod:`.long_runs`: 1e6 steps of free vibration per Omega, and the energy
  growth from ``det A != 1`` over 1e7 steps against exact rational propagation.
- :mod:`.resonance`: at and next to ``eps = 1``, the reference checked against
  eq. (34) in 50 digits.
- :mod:`.damping`: stability and observed order from ``xi = 0`` to ``xi = 5``.
- :mod:`.extremes`: time units, step sizes and loads over hundreds of decades.
- :mod:`.common`: what every case shares.

The run flow: numpy, scipy, mpmath; never sympy.
"""

from postint.numeric.models import chain
from postint.numeric.robustness.common import DRIFT_TOL, EPS, nominal_order
from postint.numeric.robustness.damping import damping_case, damping_case_above_rounding, rounding_floor
from postint.numeric.robustness.extremes import scale_load, scale_step, scale_time
from postint.numeric.robustness.long_runs import (_power_exact, det_growth, exact_det, free_vibration, invariant_form,
                                                  quadratic, run_free, used_matrix)
from postint.numeric.robustness.resonance import resonance, resonance_above_rounding, resonance_reference_error
from postint.numeric.robustness.structures import (decades_model, eigen_accuracy, eigen_case, first_order_reference,
                                                   mdof_decades, mdof_small, small_model)

#: the modules whose code decides a case's result (a scene's ``sources``)
MODULES = tuple(f"{__name__}.{m}" for m in ("common", "damping", "extremes", "long_runs", "resonance",
                                            "structures", "conditional")) + (
    __name__, "postint.numeric.amplification", "postint.numeric.expressions", "postint.numeric.mdof",
    "postint.numeric.method_facts", "postint.numeric.models", "postint.numeric.convergence")

__all__ = [
    "DRIFT_TOL", "EPS", "MODULES", "chain", "damping_case", "damping_case_above_rounding", "rounding_floor", "decades_model", "det_growth", "eigen_accuracy",
    "eigen_case", "exact_det", "first_order_reference", "free_vibration", "invariant_form", "mdof_decades",
    "mdof_small", "nominal_order", "quadratic", "resonance", "resonance_above_rounding", "resonance_reference_error",
    "run_free", "scale_load",
    "scale_step", "scale_time", "small_model", "used_matrix", "_power_exact",
]

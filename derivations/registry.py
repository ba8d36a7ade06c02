"""The one registry of methods: :data:`METHODS`, every method by its name, in the order listed here.

A method is given by what defines it, never by typed-in A and B. The definitions live in one
module per kind, each a dict ``DEFINITIONS``; :data:`LISTED` names every method of each:

- ``derivations/postintegration.py``: the paper's methods (section 3) as interpolant x
  quadrature rules x forcing treatment
  (:class:`~postint.symbolic.methods.postintegration.Scheme`), and the design space's best;
- ``derivations/step_equations.py``: the industry methods as their defining step equations
  (:class:`~postint.symbolic.methods.step_equations.StepMethod`): Newmark's
  updates with equilibrium at the generalized-alpha points (generalized-alpha,
  HHT, WBZ), the two sub-steps of rho_inf-Bathe, and central differences;
- ``derivations/pade.py``: the Pade steps (:class:`~postint.symbolic.methods.pade.PadeMethod`);
- ``derivations/opensees.py``: OpenSees' integrators as OpenSees applies them (step equations).

A method's record and kernel come from its definition alone (its fingerprint is the derive
key), so moving a definition between these modules re-derives nothing. Each registered method gets
its derived record, its kernel module (``postint_kernels.<name>``) and its tests.

Parametrisations:

- ``generalized_alpha`` is derived in its four parameters ``alpha_m``,
  ``alpha_f``, ``beta``, ``gamma`` (Chung & Hulbert 1993, with
  ``x_{n+1-a} = (1-a) x_{n+1} + a x_n``); the one-parameter optimal family
  in ``rho_inf`` is carried as a
  :class:`~postint.symbolic.methods.derived.Reparametrisation`
  (``alpha_m = (2 rho_inf - 1)/(rho_inf + 1)``, ``alpha_f = rho_inf/(rho_inf + 1)``,
  ``gamma = 1/2 - alpha_m + alpha_f``, ``beta = (1 - alpha_m + alpha_f)**2/4``),
  so a kernel accepts ``rho_inf`` or all four; the four's defaults are the
  map at ``rho_inf = 1``. ``hht`` and ``wbz`` are derived in their own
  ``alpha``, from the same equations.
- ``bathe`` keeps ``gamma`` a parameter: its second sample, ``t_n + gamma dt``,
  is the symbol ``gamma`` (samples ``(0, gamma, 1)``, ordered for every
  ``gamma`` in (0, 1)), so that ``gamma = 2 - sqrt(2)`` is the exact
  substitution into one derivation.
- Ranges are where the step is defined: the implicit step's determinant is
  positive for every ``Omega > 0`` and ``xi >= 0`` (Newmark: ``beta >= 0``,
  ``gamma >= 0``; generalized-alpha: ``alpha_m < 1``, ``alpha_f <= 1``,
  ``beta >= 0``, ``gamma >= 0``), or where the method's author defines it
  (HHT's ``alpha`` in [-1/3, 0], rho_inf in [0, 1], Bathe's gamma in (0, 1)).
"""

from __future__ import annotations

from derivations import opensees, pade, postintegration, step_equations

# the step-equation helpers, importable from the registry as before
from derivations.opensees import houbolt_step, opensees_trapezoidal_startup
from derivations.step_equations import bathe_step, generalized_alpha_step, newmark_step, newmark_updates

#: every registered method, by module: a method's definition is in its module's ``DEFINITIONS``
#: and its name here (the import fails, naming it, where the two disagree)
LISTED = (
    # the paper's methods (section 3); the design space's best members
    (postintegration, ("trapezoidal", "linear_acceleration", "newmark", "pi3", "quintic_lobatto4", "cubic_gl2")),
    # generalized-alpha (and HHT, WBZ), rho_inf-Bathe, central differences
    (step_equations, ("generalized_alpha", "hht", "wbz", "bathe", "central_difference")),
    # the [M/M] Pade steps and the mixed-order members
    (pade, ("pade_22", "pade_33", "pade_44", "pade_55", "pade_mixed_22", "pade_mixed_33", "pade_mixed_44")),
    # OpenSees' integrators: linear multistep with the trapezoidal start-up, then the others
    (opensees, (
        "houbolt", "park_lms3", "backward_euler",
        "newmark_explicit", "hht_explicit", "central_difference_no_damping", "hht_generalized",
        "alpha_os", "alpha_os_generalized", "trbdf2", "trbdf3", "collocation", "wilson_theta",
        "hht_generalized_explicit",
    )),
)


def _methods() -> dict:
    out = {}
    for module, names in LISTED:
        defined = module.DEFINITIONS
        if set(names) != set(defined) or len(names) != len(set(names)):
            raise ImportError(f"derivations/registry.py: {module.__name__} defines "
                              f"{sorted(set(defined) - set(names))} not listed, and the list names "
                              f"{sorted(set(names) - set(defined))} not defined (or a name twice)")
        for name in names:
            if name in out:
                raise ImportError(f"derivations/registry.py: {name!r} is registered twice")
            out[name] = defined[name]
    return out


METHODS: dict = _methods()

__all__ = ["LISTED", "METHODS", "bathe_step", "generalized_alpha_step", "houbolt_step", "newmark_step",
           "newmark_updates", "opensees_trapezoidal_startup"]

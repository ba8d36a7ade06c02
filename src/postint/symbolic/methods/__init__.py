"""Method producers: each turns a registry definition into a :class:`DerivedMethod`.

- :mod:`.postintegration`: interpolant x quadrature rules x forcing (eqs. 15-21),
  :class:`~.postintegration.Scheme`;
- :mod:`.step_equations`: a method given by its defining step equations,
  :class:`~.step_equations.StepMethod`;
- :mod:`.pade`: a rational approximation of the exponential of the step's first-order
  operator with the load as Song, Eisentraeger & Zhang's code treats it,
  :class:`~.pade.PadeMethod`.

A definition has ``name``, ``params`` (:class:`~.derived.Param`), ``fingerprint()``
and ``derive()``; :func:`derive` calls the latter. A definition that cannot be
derived raises :class:`~.derived.NotDerivableError` (a ``ValueError``) naming it.
"""

from __future__ import annotations

from postint.symbolic.methods.derived import DerivedMethod, NotDerivableError, Param, Reparametrisation


def derive(definition) -> DerivedMethod:
    """The exact :class:`DerivedMethod` of a registry definition, whatever produced it."""
    return definition.derive()


__all__ = ["DerivedMethod", "NotDerivableError", "Param", "Reparametrisation", "derive"]

"""The Pade-type steps of Song, Eisentraeger & Zhang (2022) and their mixed-order members
(Song, Zhang, Eisentraeger & Kumar 2023) (:class:`~postint.symbolic.methods.pade.PadeMethod`).
Part of the registry (:mod:`derivations.registry`, which lists every method).
"""

from __future__ import annotations

from postint.symbolic import symbols as S
from postint.symbolic.methods.derived import Param
from postint.symbolic.methods.pade import PadeMethod

DEFINITIONS: dict[str, PadeMethod] = {
    # Song, Eisentraeger & Zhang (2022): the [M/M] Pade step of the first-order form with the load
    # interpolated at M + 1 Gauss-Lobatto-Legendre points (their PTIM code); order 2M.
    # pade_22 is pi3 exactly (A and B: tests/symbolic/test_pade.py).
    **{
        f"pade_{m}{m}": PadeMethod(
            f"pade_{m}{m}",
            m,
            description=f"[{m}/{m}] Pade step (Song, Eisentraeger & Zhang 2022), order {2 * m}",
        )
        for m in (2, 3, 4, 5)
    },
    # Song, Zhang, Eisentraeger & Kumar (2023): rho_inf [M/M] + (1 - rho_inf) [M-1/M] (their
    # TimeIntgCoeff.m), order 2M - 1 for rho_inf < 1, spectral radius rho_inf at infinity;
    # named by their code's order argument (22, 33, ...).
    **{
        f"pade_mixed_{m}{m}": PadeMethod(
            f"pade_mixed_{m}{m}",
            m,
            weight=S.rho_inf,
            params=(Param(S.rho_inf, 0, 0, 1, doc="spectral radius at Omega -> infinity (the weight of [M/M])"),),
            description=f"mixed-order [{m - 1}/{m}] + [{m}/{m}] Pade step (Song, Zhang, Eisentraeger & Kumar 2023), "
                        f"order {2 * m - 1} (rho_inf < 1)",
        )
        for m in (2, 3, 4)
    },
}

"""Eqs. (9) and (34): the printed exact solutions solve eq. (4) from rest, and
:func:`postint.numeric.exact.sine_response` equals eq. (34)."""

from __future__ import annotations

import numpy as np

from postint.report.scenes.equations.common import _expr_txt, _sp, compare


def exact_solution_claims() -> list:
    """eq9 and eq34."""
    sp, paper, S = _sp()
    claims = []
    t = paper.t

    def solves(u, f, complex_):
        res = sp.diff(u, t, 2) + S.omega**2 * u - f
        res = sp.simplify(sp.expand_complex(res) if complex_ else res)
        ic = [sp.simplify(u.subs(t, 0)), sp.simplify(sp.diff(u, t).subs(t, 0))]
        return res, ic, res == 0 and ic == [0, 0]

    for cid, u, f, name, particular in (
            ("eq9", paper.EQ9_UP, sp.exp(sp.I * S.nu * t), "eq. (9), f = exp(iνt)", sp.exp(sp.I * S.nu * t)
             / (S.omega**2 - S.nu**2)),
            ("eq34", paper.EQ34, sp.sin(S.nu * t), "eq. (34), f = sin(νt)", sp.sin(S.nu * t) / (S.omega**2 - S.nu**2))):
        res, ic, ok = solves(u, f, cid == "eq9")
        pres, pic, pok = solves(particular, f, cid == "eq9")
        extra = ""
        if cid == "eq34":
            from postint.numeric.exact import sine_response

            fn = sp.lambdify((S.omega, S.nu, t), u, "numpy")
            tt = np.linspace(0.0, 60.0, 601)
            dmax = max(float(np.max(np.abs(sine_response(1.0 / e, 1.0, tt)[0] - fn(1.0 / e, 1.0, tt))))
                       for e in (0.5, 0.9, 0.99))
            ok = ok and dmax < 1e-11
            extra = (f" postint.numeric.exact.sine_response equals the printed formula to {dmax:.1e} at ε = 0.5, 0.9, 0.99 "
                     "(t in [0, 60] s) and, at ε = 1, uses its limit (sin ωt - ωt cos ωt)/(2ω²) (scene eps1).")
        claims.append(compare(
            cid, f"{name}: u'' + ω² u - f simplifies to {res}, u(0), u'(0) = {ic}", ok, str(res), "0", extra,
            equal_txt="the printed solution solves eq. (4) from rest.",
            criterion="u'' + ω² u - f simplifies to 0 exactly and u(0) = u'(0) = 0 (SymPy)"
                      + ("; postint.numeric.exact.sine_response within 1e-11 of the printed formula" if cid == "eq34" else ""),
            control=f"the particular solution alone, {_expr_txt(particular)}, which solves the equation but not from "
                    f"rest: residual {pres}, u(0), u'(0) = {pic}.",
            control_fails=not pok))
    return claims

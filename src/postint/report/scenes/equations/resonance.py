"""Eqs. (28)-(33): the resonance polynomials, eps(Omega) and its series, derived (exactly) and from
the kernels (their eigenvalues and ``resonance_eps``) against the print."""

from __future__ import annotations

import numpy as np

from postint.report.claims import claim
from postint.report.scenes.equations.common import SWAP, _expr_txt, _is_zero, _sp, compare


def resonance_claims(ctx, rec: dict) -> list:
    """eq28 to eq33 (``rec``: the scene's records by method)."""
    sp, paper, S = _sp()
    claims = []
    swap = SWAP

    def root_residual(m, pfun, cfun):
        """max |p(lambda)| / sum |coefficients| over the eigenvalues of the kernel's A, 41 values of Omega."""
        worst = 0.0
        for o in np.geomspace(1e-2, 1e2, 41):
            lam = np.linalg.eigvals(np.asarray(ctx.kernel(m).amplification(o, 1.0)))
            worst = max(worst, float(np.max(np.abs(pfun(lam, o)))) / float(cfun(o)))
        return worst

    for cid, m, printed_p, name in (("eq28", "pi3", paper.EQ28, "eq. (28), PI3"),
                                    ("eq29", "trapezoidal", paper.EQ29, "eq. (29), trapezoidal rule")):
        # numeric, from the kernels: the eigenvalues of A (the poles of eq. 27) are roots of the printed polynomial
        pfun = sp.lambdify((S.x, S.Omega), printed_p, "numpy")
        coeffs = sp.Poly(printed_p, S.x).all_coeffs()
        cfun = sp.lambdify(S.Omega, sum(abs(c) for c in coeffs), "numpy")
        worst = root_residual(m, pfun, cfun)
        worst_ctl = root_residual(swap[m], pfun, cfun)
        num_ok = worst < 1e-12
        num_txt = (f"The kernels' eigenvalues of A (the poles of eq. 27) are roots of the printed polynomial: "
                   f"max |p(λ)|/Σ|coefficients| = {worst:.1e} over 41 values of Ω in [1e-2, 1e2].")
        got_other = S.parse(rec[swap[m]]["resonance_polynomial"])
        q_other = sp.cancel(got_other / printed_p)
        kw = dict(criterion="the derived polynomial divided by the printed one is free of x (exact), and the "
                            "eigenvalues of the kernel's A are roots of the print: max |p(λ)|/Σ|coefficients| < 1e-12 "
                            "(round-off)",
                  control=f"the same tests with the {swap[m]} method: derived/printed "
                          + ("is free of x" if S.x not in q_other.free_symbols else "depends on x")
                          + f"; eigenvalue residual {worst_ctl:.2g}.",
                  control_fails=S.x in q_other.free_symbols and worst_ctl >= 1e-12)
        txt = rec[m].get("resonance_polynomial")
        if txt is None:
            claims.append(claim(cid, False, f"{name}: {num_txt} The derived record has no resonance_polynomial.",
                                {"max_rel_residual": worst}, **kw))
            continue
        got = S.parse(txt)
        q = sp.cancel(got / printed_p)
        prop = S.x not in q.free_symbols and q != 0
        claims.append(compare(cid, f"{name}: resonance polynomial in x = exp(iΩε) (up to a factor free of x)",
                              prop and num_ok, _expr_txt(sp.expand(got)), _expr_txt(printed_p),
                              (f"Ratio derived/printed: {_expr_txt(q)}. " if prop else "") + num_txt, **kw))
    grid = np.linspace(0.05, 3.0, 60)
    for cid, m, printed_e, name in (("eq30", "pi3", paper.EQ30, "eq. (30), PI3"),
                                    ("eq31", "trapezoidal", paper.EQ31, "eq. (31), trapezoidal rule")):
        kern = np.asarray(ctx.kernel(m).resonance_eps(grid), dtype=float)
        pr = np.array([float(printed_e.subs(S.Omega, sp.Rational(str(o))).evalf(30)) for o in grid])
        # independent of eq. (30)-(31): the phase of A's eigenvalue, arg(lambda)/Omega
        eig = np.array([np.max(np.angle(np.linalg.eigvals(np.asarray(ctx.kernel(m).amplification(o, 1.0))))) / o
                        for o in grid])
        kdiff = float(np.max(np.abs(kern - pr)))
        ediff = float(np.max(np.abs(eig - pr)))
        cdiff = float(np.max(np.abs(np.asarray(ctx.kernel(swap[m]).resonance_eps(grid), dtype=float) - pr)))
        num_ok = kdiff < 1e-13 and ediff < 1e-12
        num_txt = (f"Kernel resonance_eps minus printed: max {kdiff:.1e}; arg(λ(A))/Ω from the kernels' A minus printed: "
                   f"max {ediff:.1e} (60 values of Ω in [0.05, 3]).")
        kw = dict(criterion="the derived ε(Ω) minus the print < 1e-25 at 60 values of Ω in [0.05, 3] (30 digits), "
                            "and, in double precision, the kernel's resonance_eps (< 1e-13) and the phase of the "
                            "eigenvalues of the kernel's A divided by Ω (< 1e-12) equal the print",
                  control=f"the {swap[m]} kernel's resonance_eps against the same print: max difference {cdiff:.2g}.",
                  control_fails=cdiff >= 1e-13)
        txt = rec[m].get("resonance_eps")
        if txt is None:
            claims.append(claim(cid, False, f"{name}: {num_txt} The derived record has no resonance_eps.",
                                {"kernel_diff": kdiff, "eigen_diff": ediff}, **kw))
            continue
        got = S.parse(txt)
        sym_diff = max(abs(float((got - printed_e).subs(S.Omega, sp.Rational(str(o))).evalf(30))) for o in grid)
        claims.append(compare(
            cid, f"{name}: ε(Ω) with the principal value of atan2", sym_diff < 1e-25 and num_ok, _expr_txt(got),
            _expr_txt(printed_e), f"Derived minus printed at 60 values of Ω in [0.05, 3] (30 digits): max "
            f"{sym_diff:.1e}. " + num_txt, **kw))

    def kernel_series(m, ppow, lead):
        o1, o2 = (0.02, 0.04) if ppow == 4 else (0.002, 0.004)
        d1, d2 = (1 - float(np.asarray(ctx.kernel(m).resonance_eps(o))) for o in (o1, o2))
        slope = float(np.log(d2 / d1) / np.log(o2 / o1))
        c_est = d1 / o1**ppow
        return o1, o2, slope, c_est, abs(slope - ppow) < 0.01 and abs(c_est / float(lead) - 1) < 1e-2

    for cid, m, (pexpr, porder), name in (("eq32", "pi3", paper.EQ32, "eq. (32), PI3"),
                                          ("eq33", "trapezoidal", paper.EQ33, "eq. (33), trapezoidal rule")):
        # numeric: leading coefficient and power of 1 - eps(Omega) from the kernel at small Omega
        lead = -sp.Poly(sp.expand(pexpr - 1), S.Omega).terms()[-1][1]
        ppow = sp.Poly(sp.expand(pexpr - 1), S.Omega).terms()[-1][0][0]
        o1, o2, slope, c_est, num_ok = kernel_series(m, ppow, lead)
        _, _, cslope, cc, cok = kernel_series(swap[m], ppow, lead)
        num_txt = (f"From the kernel: 1 - ε(Ω) has slope {slope:.4f} in log-log between Ω = {o1} and {o2} and "
                   f"(1 - ε)/Ω^{ppow} = {c_est:.6g} at Ω = {o1} (printed {float(lead):.6g}).")
        oser = rec[swap[m]]["eps_series"]
        osame = _is_zero(S.parse(oser["expression"]) - pexpr)
        kw = dict(criterion=f"the derived series equals the print exactly (expression and order), and the kernel's "
                            f"1 - ε(Ω) has log-log slope within 0.01 of {ppow} and (1 - ε)/Ω^{ppow} within 1% of the "
                            "printed coefficient (the truncated higher terms)",
                  control=f"the {swap[m]} method against the same print: derived series "
                          + ("equal" if osame else f"{_expr_txt(S.parse(oser['expression']))}, different")
                          + f"; kernel slope {cslope:.3f}, coefficient {cc:.3g}.",
                  control_fails=not (osame or cok))
        ser = rec[m].get("eps_series")
        if not ser:
            claims.append(claim(cid, False, f"{name}: {num_txt} The derived record has no eps_series.",
                                {"slope": slope, "coefficient": c_est}, **kw))
            continue
        got = S.parse(ser["expression"])
        same = _is_zero(got - pexpr) and int(ser["order"]) == porder
        claims.append(compare(cid, f"{name}: Taylor series of ε(Ω)", same and num_ok,
                              f"{_expr_txt(got)} + o(Ω^{ser['order']})", f"{_expr_txt(pexpr)} + o(Ω^{porder})",
                              f"Derived: {_expr_txt(got)} + o(Ω^{ser['order']}). " + num_txt, **kw))
    return claims

"""The ``equations`` scene: eqs. (9)-(34), one claim per printed item, in the paper's order.

Eqs. (10)-(11) on the kernels against the step-by-step references (:mod:`.steps`); eqs. (12)-(14)
and (22)-(24), the printed A, B and samples against the derived records; eqs. (25)-(27) on the
kernels (the transfer ratio's limit, the steady state from the printed matrices) and section 4's
definition of the local truncation error; eqs. (28)-(33), the resonance polynomials, eps(Omega)
and its series; eqs. (9) and (34), the exact solutions. One function per group, called in that
order by :func:`run_equations`.
"""

from __future__ import annotations

import numpy as np

from postint.numeric.convergence import local_orders
from postint.presentation.markdown import table
from postint.report.claims import claim
from postint.report.scene import Result, Scene
from postint.report.scenes.equations.common import (
    EXACT,
    SOURCES,
    _expr_txt,
    _is_zero,
    _matrix,
    _sp,
    compare,
)
from postint.report.scenes.equations.steps import (
    STEP_CASE,
    STEPPERS,
    _numeric_recursion,
    _step_difference,
)

#: the other method of the pair (pi3, trapezoidal): each claim's negative control runs on it
SWAP = {"pi3": "trapezoidal", "trapezoidal": "pi3"}


# ------------------------------------------------------------------ eqs. (10)-(11)

def step_claims(ctx) -> tuple:
    """eq10 and eq11, and the consistency row of the kernels' recursion: ``(claims, rows)``."""
    claims, consistency = [], []
    swap = SWAP
    # eqs. (10)-(11): the kernels' recursion (their A and B) against each method run step by step without A or B
    XIS = (0.0, 0.05)
    step = {m: {str(xi): _step_difference(ctx.kernel(m), STEPPERS[m], xi) for xi in XIS} for m in STEPPERS}
    ctl = {m: _step_difference(ctx.kernel(m), STEPPERS[swap[m]], 0.0) for m in STEPPERS}
    # 200 steps of two floating-point evaluations of one recurrence: a few ulp per step, not amplified (|eig| <= 1)
    STEP_TOL = 1e-12
    okr = all(d <= STEP_TOL for v in step.values() for d in v.values())
    p = STEP_CASE
    step_txt = (f"(ω = {p['omega']} rad/s, Δt = {p['dt']} s, {p['n']} steps, u0 = {p['u0']}, v0 = {p['v0']}, two-tone "
                "force, ξ = 0 and 0.05): max relative difference "
                + "; ".join(f"{m} " + ", ".join(f"{d:.1e} (ξ = {xi})" for xi, d in v.items()) for m, v in step.items()))
    step_kw = dict(
        criterion=f"max |integrate - step-by-step| / max |step-by-step| <= {STEP_TOL:g} for u and v, both methods, "
                  "ξ = 0 and 0.05 (round-off of 200 steps)",
        control="the same comparison with the methods swapped (the PI3 kernel against the textbook trapezoidal step, "
                "the trapezoidal kernel against the PI3 step), ξ = 0: "
                + ", ".join(f"{m} kernel {d:.2g}" for m, d in ctl.items()) + ".",
        control_fails=all(d > STEP_TOL for d in ctl.values()), check="methods_step_by_step")
    claims.append(claim(
        "eq10", okr,
        "eq. (10), y_{n+1} = A y_n + L_n: the kernels' integrate, which applies the derived A and B, equals each "
        "method run one implicit step at a time without A or B (PI3: eqs. 15-18 with the cubic Hermite, Simpson's "
        "rule and the acceleration from eq. 4; the trapezoidal rule: the textbook Newmark step) " + step_txt + ".",
        {"max_rel_diff": step, "control": ctl}, **step_kw))
    claims.append(claim(
        "eq11", okr,
        "eq. (11), L_n = B r_n with r_n the samples of eqs. (14), (24): the load enters the same comparison as eq. (10) "
        "(the step-by-step methods sample f at t_n + c dt themselves) " + step_txt + ".",
        {"max_rel_diff": step}, **step_kw))
    rel = {m: _numeric_recursion(ctx, m) for m in ("pi3", "trapezoidal")}
    consistency.append(["integrate equals the recursion built from the kernel's own amplification and load_matrix",
                        ", ".join(f"{m} {r:.1e}" for m, r in rel.items()), "<= 1e-12 (round-off)",
                        "yes" if all(r <= 1e-12 for r in rel.values()) else "**no**"])
    return claims, consistency


# ------------------------------------------------------------------ eqs. (12)-(14), (22)-(24)

def _samples_of(rec: dict) -> tuple:
    sp, _, S = _sp()
    return tuple(S.parse(c) for c in rec["samples"])


def _same_samples(got, printed) -> bool:
    return len(got) == len(printed) and all(_is_zero(a - b) for a, b in zip(got, printed))


def _samples_claim(cid, rec, printed, eqname, other, b_check):
    """The printed sample fractions: definitional (the registry takes them as the method's forcing
    rule, so the derivation cannot get them wrong), so the claim counts with the B claim
    ``b_check`` whose columns rest on them, not as a check of its own."""
    got, oth = _samples_of(rec), _samples_of(other)
    same, other_same = _same_samples(got, printed), _same_samples(oth, printed)
    return compare(cid, f"{eqname}: sample fractions r_n = {[str(c) for c in printed]}", same,
                   str([str(c) for c in got]), str([str(c) for c in printed]),
                   "Definitional: the samples are an input of the registry (the method's forcing rule), not derived; "
                   f"what rests on them is {b_check}'s B, whose columns are the loads at these samples, and this "
                   f"claim counts with it.",
                   criterion="the derived sample fractions equal the printed ones exactly, in order",
                   control=f"the {other['method']} record's samples {[str(c) for c in oth]} against the same print: "
                           + ("equal." if other_same else "different."),
                   control_fails=not other_same, check=b_check)


def _matrix_diff(rec, key, printed):
    """(derived matrix, entries that differ from the print); all entries differ when the shapes do."""
    sp, _, S = _sp()
    got = _matrix(rec, key)
    if got.shape != printed.shape:
        return got, [(i, j) for i in range(got.shape[0]) for j in range(got.shape[1])]
    diff = (got - printed).applyfunc(lambda e: sp.simplify(sp.cancel(e)))
    return got, [(i, j) for i in range(diff.shape[0]) for j in range(diff.shape[1]) if diff[i, j] != 0]


def _matrix_claim(cid, rec, key, printed, eqname, other):
    sp, _, S = _sp()
    crit = f"{key} of the derived {rec['method']} record at ξ = 0 equals the printed matrix: " + EXACT
    _, obad = _matrix_diff(other, key, printed)
    ctl = dict(criterion=crit, control=f"the same comparison of the print with the {other['method']} record's "
                                       f"{key}: {len(obad)} entries differ.", control_fails=bool(obad))
    try:
        got, bad = _matrix_diff(rec, key, printed)
    except KeyError:
        return claim(cid, False, f"{eqname}: the derived record has no {key}", **ctl)
    extra = "Entries that differ: " + ", ".join(
        f"[{i + 1},{j + 1}] derived {_expr_txt(sp.factor(got[i, j]))} vs printed {_expr_txt(sp.factor(printed[i, j]))}"
        for i, j in bad) + "." if bad else ""
    return compare(cid, f"{eqname} (undamped)", not bad, "see entries", "see entries", extra, **ctl)


def matrix_claims(rec: dict) -> list:
    """eq12, eq13, eq14, eq22, eq23, eq24 (``rec``: the scene's records by method)."""
    _, paper, _ = _sp()
    claims = []
    claims.append(_matrix_claim("eq12", rec["newmark"], "A", paper.EQ12_A, "eq. (12), Newmark A", rec["pi3"]))
    claims.append(_matrix_claim("eq13", rec["newmark"], "B", paper.EQ13_B, "eq. (13), Newmark B", rec["pi3"]))
    claims.append(_samples_claim("eq14", rec["newmark"], paper.EQ14_SAMPLES, "eq. (14)", rec["pi3"], "eq13"))
    claims.append(_matrix_claim("eq22", rec["pi3"], "A", paper.EQ22_A, "eq. (22), PI3 A", rec["trapezoidal"]))
    claims.append(_matrix_claim("eq23", rec["pi3"], "B", paper.EQ23_B, "eq. (23), PI3 B", rec["trapezoidal"]))
    claims.append(_samples_claim("eq24", rec["pi3"], paper.EQ24_SAMPLES, "eq. (24)", rec["trapezoidal"], "eq23"))
    return claims


# ------------------------------------------------------------------ eqs. (25)-(27), the LTE's definition

def _transfer_numpy(k, eps, Omega):
    """eq. (27) in numpy from the kernel's A and B (omega = 1, dt = Omega): H_u and H_v."""
    A = np.asarray(k.amplification(Omega, Omega))
    B = np.asarray(k.load_matrix(Omega, Omega))
    c = np.asarray(k.SAMPLES)
    x = np.exp(1j * Omega * eps)
    return np.linalg.solve(x * np.eye(2) - A, B @ np.exp(1j * Omega * eps * c))


def transfer_claims(ctx) -> tuple:
    """eq25, eq26, eq27 and the consistency row of ``transfer_ratio``: ``(claims, rows)``."""
    from postint.report.scenes import printed

    claims, consistency = [], []
    swap = SWAP
    Om = np.array([0.2, 0.1, 0.05])
    conv, wrong = {}, {}
    e25 = 0.5
    for m in ("pi3", "trapezoidal"):
        k = ctx.kernel(m)
        ratio = [float(np.asarray(k.transfer_ratio(np.array([e25]), o))[0]) for o in Om]
        dev = [abs(r - 1.0) for r in ratio]
        conv[m] = {"deviation": dev, "order": [float(o) for o in local_orders(Om, dev)]}
        # control: the same limit against a wrong exact transfer function, 1/(omega**2 + nu**2)
        wdev = [abs(r * (1 + e25**2) / (1 - e25**2) - 1.0) for r in ratio]
        wrong[m] = {"deviation": wdev, "order": [float(o) for o in local_orders(Om, wdev)]}
    want25 = {"pi3": 4, "trapezoidal": 2}

    def meets25(c):
        return all(abs(c[m]["order"][-1] - want25[m]) < 0.1 for m in want25)

    claims.append(claim(
        "eq25", meets25(conv),
        "eq. (25), H_u* = 1/(ω² - ν²): the kernels' |H_u|/|H_u*| at ε = 0.5 tends to 1 as Ω -> 0: |ratio - 1| at "
        f"Ω = {', '.join(map(str, Om))}: " + "; ".join(
            f"{m} " + ", ".join(f"{d:.2e}" for d in c["deviation"]) + " (observed order "
            + ", ".join(f"{o:.2f}" for o in c["order"]) + ")" for m, c in conv.items()) + ".",
        {"convergence": conv},
        criterion="the observed order of |ratio - 1| between Ω = 0.1 and 0.05 is within 0.1 of 4 (PI3) and 2 "
                  "(trapezoidal): the numerical transfer function converges to eq. (25) at the methods' orders",
        control="the same limit with eq. (25) replaced by the wrong 1/(ω² + ν²): |ratio - 1| = "
                + "; ".join(f"{m} " + ", ".join(f"{d:.3g}" for d in c["deviation"]) + " (order "
                            + ", ".join(f"{o:.2f}" for o in c["order"]) + ")" for m, c in wrong.items()) + ".",
        control_fails=not meets25(wrong)))

    # eqs. (26)-(27): the steady state. From y0 = Re(H), H from the PRINTED matrices (eqs. 22-23, 12-13), forced by
    # cos(nu t), the kernels' integrate must stay on Re(H x^n): eq. (26)'s form with eq. (27)'s value.
    Omega26, eps26, n26 = 0.6, 0.8, 300
    nu26 = eps26  # omega = 1, dt = Omega

    def steady_dev(kern, H):
        t, u, v = kern.integrate(1.0, Omega26, n26, lambda s: np.cos(nu26 * s), u0=H[0].real, v0=H[1].real)
        ref = H[:, None] * np.exp(1j * nu26 * np.asarray(t))[None, :]
        return float(max(np.max(np.abs(u - ref[0].real)), np.max(np.abs(v - ref[1].real))) / np.max(np.abs(H)))

    Hp = {m: np.array(printed.transfer(m, eps26, Omega26, Omega26)) for m in ("pi3", "trapezoidal")}
    stead = {m: steady_dev(ctx.kernel(m), Hp[m]) for m in Hp}
    stead_ctl = {m: steady_dev(ctx.kernel(m), Hp[swap[m]]) for m in Hp}
    # 300 steps from a steady state: round-off of the kernels' entries (an ulp) carried along, 1e-10 leaves 1e4 margin
    ST_TOL = 1e-10
    st_kw = dict(
        criterion=f"max deviation of integrate from Re(H exp(iνnΔt)), relative to |H|, <= {ST_TOL:g} for both "
                  "methods, H solved in 30-digit mpmath from the printed A and B (eqs. 22-23; 12-13 at β = 1/4, "
                  "γ = 1/2 with erratum eq12-A22)",
        control="the same run started on, and compared with, the other method's printed H: deviation "
                + ", ".join(f"{m} kernel {d:.2g}" for m, d in stead_ctl.items()) + ".",
        control_fails=all(d > ST_TOL for d in stead_ctl.values()), check="steady_state_from_print")
    st_txt = (f"(Ω = {Omega26}, ε = {eps26}, {n26} steps): max deviation relative to |H| "
              + ", ".join(f"{m} {s:.1e}" for m, s in stead.items()))
    ok26 = all(s <= ST_TOL for s in stead.values())
    claims.append(claim(
        "eq26", ok26,
        "eq. (26), (u_n, v_n) = (H_u, H_v) exp(iνnΔt): started on Re(H), with H from eq. (27) on the printed "
        "matrices, and forced by cos(νt), the kernels' integrate stays on Re(H exp(iνnΔt)) " + st_txt + ".",
        {"steady_state_deviation": stead, "control": stead_ctl}, **st_kw))
    claims.append(claim(
        "eq27", ok26,
        "eq. (27), (H_u, H_v) = [exp(iνΔt) I - A]^-1 B r: evaluated in mpmath from the printed A and B, it is the "
        "steady state of the kernels' recursion (the comparison of eq. 26) " + st_txt + ".",
        {"steady_state_deviation": stead}, **st_kw))
    tr_diff = {}
    for m in ("pi3", "trapezoidal"):
        k = ctx.kernel(m)
        es = np.linspace(0.03, 1.93, 39)  # avoids eps = 1, where the ratio is 0
        mine = np.array([abs(_transfer_numpy(k, e, Omega26)[0]) * abs(1 - e**2) for e in es])
        tr_diff[m] = float(np.max(np.abs(np.asarray(k.transfer_ratio(es, Omega26)) - mine) / mine))
    consistency.append(["transfer_ratio equals eq. (27) solved in numpy from the kernel's own A and B (Ω = 0.6, "
                        "39 values of ε in [0.03, 1.93])", ", ".join(f"{m} {d:.1e}" for m, d in tr_diff.items()),
                        "<= 1e-12", "yes" if all(d <= 1e-12 for d in tr_diff.values()) else "**no**"])
    return claims, consistency


def lte_definition_claim(ctx) -> dict:
    """Section 4's local truncation error as printed, ``tau = y(t_{n+1}) - A y(t_n) + L_n``: the sign
    of ``L_n``, measured on the kernels with the exact particular solution (eq. 9, from rest,
    ``f = exp(i nu t)``, ``omega = 1``, ``nu = 0.7``)."""
    from postint.numeric.exact import exp_response

    dts = np.array([0.1, 0.05, 0.025])
    slopes = {}
    for m in ("pi3", "trapezoidal"):
        k = ctx.kernel(m)
        c = np.asarray(k.SAMPLES)
        for sign, lab in ((+1, "printed +L_n"), (-1, "-L_n")):
            taus = []
            for h in dts:
                u, v = exp_response(1.0, 0.7, h)
                L = np.asarray(k.load_matrix(h, h)) @ np.exp(1j * 0.7 * c * h)
                taus.append(np.abs(np.array([u, v]) + sign * L))  # y(0) = 0: A y(t_n) drops out
            taus = np.array(taus)
            slopes[f"{m} {lab}"] = [float(local_orders(dts[-2:], taus[-2:, q])[0]) for q in (0, 1)]
    from postint.reference.errata import by_item

    errs = by_item("lte_definition")
    minus_ok = all(abs(slopes[f"{m} -L_n"][q] - (5 if m == "pi3" else 3)) < 0.05 for m in ("pi3", "trapezoidal")
                   for q in (0, 1))
    plus_bad = all(max(slopes[f"{m} printed +L_n"]) < 2.5 for m in ("pi3", "trapezoidal"))
    minus_bad = all(max(slopes[f"{m} -L_n"]) < 2.5 for m in ("pi3", "trapezoidal"))
    txt = ("Section 4, the local truncation error as printed, τ = y(t_{n+1}) - A y(t_n) + L_n. Observed powers of Δt "
           "(Δt = 0.05 -> 0.025) of the particular solution's τ (eq. 9 from rest, ω = 1, ν = 0.7, the kernels' B): "
           + "; ".join(f"{k}: u {v[0]:.2f}, v {v[1]:.2f}" for k, v in slopes.items())
           + ". With the printed sign the error is not even consistent; with -L_n it has Table 2's order.")
    lte_kw = dict(
        criterion="erratum if, with the printed +L_n, the observed power of Δt of τ is below 2.5 (not consistent: "
                  "a consistent one-step method has τ = O(Δt^2) at least) for u and v of both methods, while with "
                  "-L_n it is within 0.05 of the methods' LTE powers (5 for PI3, 3 for the trapezoidal rule)",
        control=f"the same power test on the corrected sign -L_n: max power below 2.5: {minus_bad} (powers "
                + ", ".join(f"{k}: {v[0]:.2f}, {v[1]:.2f}" for k, v in slopes.items() if k.endswith("-L_n")) + ").",
        control_fails=not minus_bad)
    if minus_ok and plus_bad:
        ev = " ".join(f"[{e.id}] correct: {e.correct}. {e.evidence}" for e in errs)
        return claim("lte_definition", None, txt + (" " + ev if errs else " No erratum recorded."),
                     {"observed_power": slopes}, erratum=bool(errs), **lte_kw)
    return claim("lte_definition", not plus_bad, txt, {"observed_power": slopes}, **lte_kw)


# ------------------------------------------------------------------ eqs. (28)-(33)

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


# ------------------------------------------------------------------ eqs. (9), (34)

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


# ------------------------------------------------------------------ the scene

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
    Scene("equations", "Equations (9)-(34): derived and generated against the paper",
          ("newmark", "pi3", "trapezoidal"), {}, ("statuses",), run_equations, order=2, needs_sympy=True,
          sources=SOURCES + ("postint.report.scenes.equations.steps",)),
]

"""Eqs. (25)-(27) on the kernels (the transfer ratio's limit, the steady state from the printed
matrices) and section 4's definition of the local truncation error (the sign of ``L_n``)."""

from __future__ import annotations

import numpy as np

from postint.numeric.convergence import local_orders
from postint.report.claims import claim
from postint.report.scenes.equations.common import SWAP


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

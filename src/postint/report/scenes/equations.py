"""The printed equations and Tables 1-2 against the derived records and the kernels.

Symbolic items (eqs. 12-14, 22-24, 28-34, Tables 1-2) compare the derived
record (``generated/derived/<m>.json``, parsed with SymPy) with what the paper
prints (``postint.reference.paper``): equal -> reproduced; different and listed in
``postint.reference.errata`` -> erratum (its evidence quoted); different otherwise ->
not reproduced, both shown. Numeric items (eqs. 10-11, 25-27) check the
kernels against independent numpy computations of the same equations. Both
scenes declare ``needs_sympy``; SymPy is imported inside ``run`` only.
"""

from __future__ import annotations

import numpy as np

from postint.numeric.convergence import local_orders
from postint.report.claims import claim
from postint.report.markdown import table
from postint.report.scene import Result, Scene

SOURCES = ("postint.reference.paper", "postint.reference.errata", "postint.symbolic.symbols",
           "postint.numeric.convergence")


# ------------------------------------------------------------------ helpers


def _sp():
    import sympy as sp

    from postint.reference import paper

    from postint.symbolic import symbols

    return sp, paper, symbols


def _is_zero(expr) -> bool:
    sp, _, _ = _sp()
    e = sp.cancel(sp.together(expr))
    return e == 0 or sp.simplify(e) == 0


def _errata_for(item: str):
    from postint.reference.errata import by_item

    return by_item(item)


def compare(cid: str, what: str, equal: bool, derived_txt: str, printed_txt: str, extra: str = "",
            equal_txt: str = "the derivation equals the print.") -> dict:
    """A claim for one printed item: reproduced / erratum (if listed) / not reproduced."""
    if equal:
        return claim(cid, True, f"{what}: {equal_txt} {extra}".strip())
    errs = _errata_for(cid)
    if errs:
        ev = " ".join(f"[{e.id}] printed {e.printed}; correct {e.correct}. {e.evidence}" for e in errs)
        return claim(cid, None, f"{what}: the print differs from the derivation. {ev} {extra}".strip(), erratum=True)
    return claim(cid, False, f"{what}: derived {derived_txt}, printed {printed_txt}; no erratum recorded. {extra}".strip())


def _matrix(rec: dict, key: str, xi0: bool = True):
    sp, _, S = _sp()
    m = sp.Matrix([[S.parse(c) for c in row] for row in rec[key]])
    return m.subs(S.xi, 0) if xi0 else m


def _expr_txt(e) -> str:
    sp, _, _ = _sp()
    return sp.sstr(e)


def _order(var: str, p) -> str:
    """``Δt^5`` as markdown math; empty when there is no order."""
    if p is None:
        return ""
    sym = "\\Delta t" if var == "Δt" else "\\Omega"
    return "$" + sym + "^{" + str(p) + "}$"


def _tex(e) -> str:
    sp, _, _ = _sp()
    return "$" + sp.latex(e) + "$"


# ------------------------------------------------------------------ Tables 1 and 2


def _lte_entry(rec: dict, key: str, q: str):
    sp, _, S = _sp()
    ent = rec.get(key, {}).get(q) if key in ("lte_homogeneous", "lte_particular") else rec.get(key)
    if not ent:
        return None, None
    coeff = S.parse(ent["coefficient"]) if ent.get("coefficient") is not None else None
    return coeff, ent.get("power")


def run_tables(ctx):
    sp, paper, S = _sp()
    rec = ctx.record("pi3")
    rows = {"table1": [], "table2": []}
    ok = {"table1": True, "table2": True}
    missing = {"table1": [], "table2": []}
    spec = {
        "table1": [("Displacement", "lte_homogeneous", "u", "Δt"), ("Velocity", "lte_homogeneous", "v", "Δt"),
                   ("adr", "adr", None, "Ω"), ("rpe", "rpe", None, "Ω")],
        "table2": [("Displacement", "lte_particular", "u", "Δt"), ("Velocity", "lte_particular", "v", "Δt")],
    }
    printed_tab = {"table1": {"Displacement": paper.TABLE1["u"], "Velocity": paper.TABLE1["v"],
                              "adr": paper.TABLE1["adr"], "rpe": paper.TABLE1["rpe"]},
                   "table2": {"Displacement": paper.TABLE2["u"], "Velocity": paper.TABLE2["v"]}}
    measured = {}
    for tab, entries in spec.items():
        for label, key, q, var in entries:
            pc, pp = printed_tab[tab][label]
            dc, dp = _lte_entry(rec, key, q)
            if dc is None:
                ok[tab] = False
                missing[tab].append(f"{key}{'.' + q if q else ''}")
                rows[tab].append([label, "(not in the record)", "", _tex(pc), _order(var, pp), "missing"])
                continue
            same_c = _is_zero(dc - pc)
            # a zero coefficient has no order (Table 1 prints none for adr)
            same_p = (pp is None and same_c and pc == 0) or dp == pp
            match = same_c and same_p
            ok[tab] &= match
            rows[tab].append([label, _tex(dc), _order(var, dp), _tex(pc),
                              _order(var, pp), "yes" if match else "**no**"])
            measured[f"{tab}.{label}"] = {"derived": [_expr_txt(dc), dp], "printed": [_expr_txt(pc), pp]}
    tables = {
        "Table 1: PI3, accuracy of the homogeneous solution (derived | paper)": table(
            ["", "derived coefficient", "derived order", "paper coefficient", "paper order", "equal"], rows["table1"]),
        "Table 2: PI3, local truncation error of the particular solution, f = exp(iνt) (derived | paper)": table(
            ["", "derived coefficient", "derived order", "paper coefficient", "paper order", "equal"], rows["table2"]),
    }
    claims = []
    for tab, title in (("table1", "Table 1 (PI3: LTE of the homogeneous solution, adr, rpe)"),
                       ("table2", "Table 2 (PI3: LTE of the particular solution)")):
        if missing[tab]:
            claims.append(claim(tab, False, f"{title}: the derived record lacks {', '.join(missing[tab])} "
                                            "(run `make derive`).", measured or None))
        else:
            txt = "; ".join(f"{k.split('.', 1)[1]}: {v['derived'][0]}"
                            + (f" (order {v['derived'][1]})" if v["derived"][1] is not None else "")
                            for k, v in measured.items() if k.startswith(tab))
            claims.append(compare(tab, title, ok[tab], "see REPORT.md", "see REPORT.md", f"Derived: {txt}."))
    # the other methods, derived only, for comparison (the paper gives PI3 only)
    other_rows = []
    for m in ("trapezoidal", "linear_acceleration"):
        r = ctx.record(m)
        cells = [m]
        for key, q in (("lte_homogeneous", "u"), ("lte_homogeneous", "v"), ("lte_particular", "u"),
                       ("lte_particular", "v"), ("adr", None), ("rpe", None)):
            c, p = _lte_entry(r, key, q)
            var = "Ω" if key in ("adr", "rpe") else "Δt"
            cells.append("(missing)" if c is None else (_tex(c) + (" " + _order(var, p) if p is not None else "")))
        other_rows.append(cells)
    tables["The same measures for the Newmark members (derived; not in the paper)"] = table(
        ["method", "LTE u (hom.)", "LTE v (hom.)", "LTE u (part.)", "LTE v (part.)", "adr", "rpe"], other_rows)
    data = {"tables": measured} if ctx.wants("tables") else {}
    return Result(data=data, tables=tables, claims=claims)


# ------------------------------------------------------------------ equations


def _samples_claim(cid, rec, printed, eqname):
    sp, _, S = _sp()
    got = tuple(S.parse(c) for c in rec["samples"])
    same = len(got) == len(printed) and all(_is_zero(a - b) for a, b in zip(got, printed))
    return compare(cid, f"{eqname}: sample fractions r_n = {[str(c) for c in printed]}", same,
                   str([str(c) for c in got]), str([str(c) for c in printed]))


def _matrix_claim(cid, rec, key, printed, eqname):
    sp, _, S = _sp()
    try:
        got = _matrix(rec, key)
    except KeyError:
        return claim(cid, False, f"{eqname}: the derived record has no {key}")
    diff = (got - printed).applyfunc(lambda e: sp.simplify(sp.cancel(e)))
    bad = [(i, j) for i in range(diff.shape[0]) for j in range(diff.shape[1]) if diff[i, j] != 0]
    extra = "Entries that differ: " + ", ".join(
        f"[{i + 1},{j + 1}] derived {_expr_txt(sp.factor(got[i, j]))} vs printed {_expr_txt(sp.factor(printed[i, j]))}"
        for i, j in bad) + "." if bad else ""
    return compare(cid, f"{eqname} (undamped)", not bad, "see entries", "see entries", extra)


def _numeric_recursion(ctx, method):
    """eqs. (10)-(11): integrate equals y_{n+1} = A y_n + B r_n built from amplification and load_matrix."""
    k = ctx.kernel(method)
    omega, dt, n = 1.3, 0.21, 200
    f = lambda t: np.sin(0.7 * t) + 0.3 * np.cos(2.1 * t)  # noqa: E731
    t, u, v = k.integrate(omega, dt, n, f, u0=0.4, v0=-0.2)
    A = np.asarray(k.amplification(omega * dt, dt))
    B = np.asarray(k.load_matrix(omega * dt, dt))
    c = np.asarray(k.SAMPLES)
    y = np.array([0.4, -0.2])
    ref = [y]
    for j in range(n):
        y = A @ y + B @ f(j * dt + c * dt)
        ref.append(y)
    ref = np.array(ref)
    scale = np.max(np.abs(ref), axis=0)
    return float(max(np.max(np.abs(u - ref[:, 0])) / scale[0], np.max(np.abs(v - ref[:, 1])) / scale[1]))


def _transfer_numpy(k, eps, Omega):
    """eq. (27) in numpy from the kernel's A and B (omega = 1, dt = Omega): H_u and H_v."""
    A = np.asarray(k.amplification(Omega, Omega))
    B = np.asarray(k.load_matrix(Omega, Omega))
    c = np.asarray(k.SAMPLES)
    x = np.exp(1j * Omega * eps)
    H = np.linalg.solve(x * np.eye(2) - A, B @ np.exp(1j * Omega * eps * c))
    return H


def run_equations(ctx):
    sp, paper, S = _sp()
    rec = {m: ctx.record(m) for m in ctx.scene.methods}
    claims = []
    # eqs. (10)-(11): the time advance scheme
    rel = {m: _numeric_recursion(ctx, m) for m in ("pi3", "trapezoidal")}
    okr = all(r <= 1e-12 for r in rel.values())
    for cid, eqn in (("eq10", "eq. (10), y_{n+1} = A y_n + L_n"), ("eq11", "eq. (11), L_n = B r_n")):
        claims.append(claim(
            cid, okr,
            f"{eqn}: the kernels' integrate equals the recursion built from their amplification and load_matrix "
            "(ω = 1.3 rad/s, Δt = 0.21 s, 200 steps, u0 = 0.4, v0 = -0.2, two-tone force): max relative difference "
            + ", ".join(f"{m} {r:.1e}" for m, r in rel.items()) + " (criterion: <= 1e-12, round-off).",
            {"max_rel_diff": rel}))
    ctx.progress(1, 6, "eqs. 12-14, 22-24")
    claims.append(_matrix_claim("eq12", rec["newmark"], "A", paper.EQ12_A, "eq. (12), Newmark A"))
    claims.append(_matrix_claim("eq13", rec["newmark"], "B", paper.EQ13_B, "eq. (13), Newmark B"))
    claims.append(_samples_claim("eq14", rec["newmark"], paper.EQ14_SAMPLES, "eq. (14)"))
    claims.append(_matrix_claim("eq22", rec["pi3"], "A", paper.EQ22_A, "eq. (22), PI3 A"))
    claims.append(_matrix_claim("eq23", rec["pi3"], "B", paper.EQ23_B, "eq. (23), PI3 B"))
    claims.append(_samples_claim("eq24", rec["pi3"], paper.EQ24_SAMPLES, "eq. (24)"))

    # eq. (25): the discrete transfer ratio tends to 1 (H_u -> H_u*) as Omega -> 0, at the method's order
    ctx.progress(2, 6, "eqs. 25-27")
    Om = np.array([0.2, 0.1, 0.05])
    conv = {}
    for m in ("pi3", "trapezoidal"):
        k = ctx.kernel(m)
        dev = [abs(float(np.asarray(k.transfer_ratio(np.array([0.5]), o))[0]) - 1.0) for o in Om]
        conv[m] = {"deviation": dev, "order": [float(o) for o in local_orders(Om, dev)]}
    ok25 = abs(conv["pi3"]["order"][-1] - 4) < 0.1 and abs(conv["trapezoidal"]["order"][-1] - 2) < 0.1
    claims.append(claim(
        "eq25", ok25,
        "eq. (25), H_u* = 1/(ω² - ν²): the kernels' |H_u|/|H_u*| at ε = 0.5 tends to 1 as Ω -> 0: |ratio - 1| at "
        f"Ω = {', '.join(map(str, Om))}: " + "; ".join(
            f"{m} " + ", ".join(f"{d:.2e}" for d in c["deviation"]) + " (observed order "
            + ", ".join(f"{o:.2f}" for o in c["order"]) + ")" for m, c in conv.items())
        + " (criterion: orders 4 and 2).", {"convergence": conv}))
    # eq. (26)-(27): steady state. From y0 = Re(H), forced by cos(nu t), integrate must stay on Re(H x^n).
    stead = {}
    tr_diff = {}
    for m in ("pi3", "trapezoidal"):
        k = ctx.kernel(m)
        Omega, eps, n = 0.6, 0.8, 300
        H = _transfer_numpy(k, eps, Omega)
        nu = eps  # omega = 1, dt = Omega
        t, u, v = k.integrate(1.0, Omega, n, lambda s: np.cos(nu * s), u0=H[0].real, v0=H[1].real)
        ref = H[:, None] * np.exp(1j * nu * np.asarray(t))[None, :]
        stead[m] = float(max(np.max(np.abs(u - ref[0].real)), np.max(np.abs(v - ref[1].real))) / np.max(np.abs(H)))
        es = np.linspace(0.03, 1.93, 39)  # avoids eps = 1, where the ratio is 0
        mine = np.array([abs(_transfer_numpy(k, e, Omega)[0]) * abs(1 - e**2) for e in es])
        tr_diff[m] = float(np.max(np.abs(np.asarray(k.transfer_ratio(es, Omega)) - mine) / mine))
    ok26 = all(s <= 1e-10 for s in stead.values())
    ok27 = all(d <= 1e-12 for d in tr_diff.values())
    claims.append(claim(
        "eq26", ok26,
        "eq. (26), (u_n, v_n) = (H_u, H_v) exp(iνnΔt): started on the steady state Re(H) of eq. (27) and forced by "
        "cos(νt) (Ω = 0.6, ε = 0.8, 300 steps), the kernels' integrate stays on Re(H exp(iνnΔt)): max deviation "
        "relative to |H| " + ", ".join(f"{m} {s:.1e}" for m, s in stead.items()) + " (criterion: <= 1e-10).",
        {"steady_state_deviation": stead}))
    claims.append(claim(
        "eq27", ok27,
        "eq. (27), (H_u, H_v) = [exp(iνΔt) I - A]^-1 B r: solved in numpy from the kernels' A and B at Ω = 0.6, "
        "39 values of ε in [0.03, 1.93], it equals the kernels' transfer_ratio: max relative difference "
        + ", ".join(f"{m} {d:.1e}" for m, d in tr_diff.items()) + " (criterion: <= 1e-12).", {"max_rel_diff": tr_diff}))

    # section 4's LTE definition, tau = y(t_{n+1}) - A y(t_n) + L_n as printed: the sign of L_n, measured on
    # the kernels with the exact particular solution (eq. 9, from rest, f = exp(i nu t), omega = 1, nu = 0.7)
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
    txt = ("Section 4, the local truncation error as printed, τ = y(t_{n+1}) - A y(t_n) + L_n. Observed powers of Δt "
           "(Δt = 0.05 -> 0.025) of the particular solution's τ (eq. 9 from rest, ω = 1, ν = 0.7, the kernels' B): "
           + "; ".join(f"{k}: u {v[0]:.2f}, v {v[1]:.2f}" for k, v in slopes.items())
           + ". With the printed sign the error is not even consistent; with -L_n it has Table 2's order.")
    if minus_ok and plus_bad:
        ev = " ".join(f"[{e.id}] correct: {e.correct}. {e.evidence}" for e in errs)
        claims.append(claim("lte_definition", None, txt + (" " + ev if errs else " No erratum recorded."),
                            {"observed_power": slopes}, erratum=bool(errs)))
    else:
        claims.append(claim("lte_definition", not plus_bad, txt, {"observed_power": slopes}))

    # eqs. (28)-(31): resonance polynomials and eps(Omega)
    ctx.progress(3, 6, "eqs. 28-33")
    for cid, m, printed, name in (("eq28", "pi3", paper.EQ28, "eq. (28), PI3"),
                                  ("eq29", "trapezoidal", paper.EQ29, "eq. (29), trapezoidal rule")):
        # numeric, from the kernels: the eigenvalues of A (the poles of eq. 27) are roots of the printed polynomial
        pfun = sp.lambdify((S.x, S.Omega), printed, "numpy")
        coeffs = sp.Poly(printed, S.x).all_coeffs()
        cfun = sp.lambdify(S.Omega, sum(abs(c) for c in coeffs), "numpy")
        worst = 0.0
        for o in np.geomspace(1e-2, 1e2, 41):
            lam = np.linalg.eigvals(np.asarray(ctx.kernel(m).amplification(o, 1.0)))
            worst = max(worst, float(np.max(np.abs(pfun(lam, o)))) / float(cfun(o)))
        num_ok = worst < 1e-12
        num_txt = (f"The kernels' eigenvalues of A (the poles of eq. 27) are roots of the printed polynomial: "
                   f"max |p(λ)|/Σ|coefficients| = {worst:.1e} over 41 values of Ω in [1e-2, 1e2] (criterion 1e-12).")
        txt = rec[m].get("resonance_polynomial")
        if txt is None:
            claims.append(claim(cid, num_ok, f"{name}: {num_txt} The derived record has no resonance_polynomial yet.",
                                {"max_rel_residual": worst}))
            continue
        got = S.parse(txt)
        q = sp.cancel(got / printed)
        prop = S.x not in q.free_symbols and q != 0
        claims.append(compare(cid, f"{name}: resonance polynomial in x = exp(iΩε) (up to a factor free of x)",
                              prop and num_ok, _expr_txt(sp.expand(got)), _expr_txt(printed),
                              (f"Ratio derived/printed: {_expr_txt(q)}. " if prop else "") + num_txt))
    grid = np.linspace(0.05, 3.0, 60)
    for cid, m, printed, name in (("eq30", "pi3", paper.EQ30, "eq. (30), PI3"),
                                  ("eq31", "trapezoidal", paper.EQ31, "eq. (31), trapezoidal rule")):
        kern = np.asarray(ctx.kernel(m).resonance_eps(grid), dtype=float)
        pr = np.array([float(printed.subs(S.Omega, sp.Rational(str(o))).evalf(30)) for o in grid])
        # independent of eq. (30)-(31): the phase of A's eigenvalue, arg(lambda)/Omega
        eig = np.array([np.max(np.angle(np.linalg.eigvals(np.asarray(ctx.kernel(m).amplification(o, 1.0))))) / o
                        for o in grid])
        kdiff = float(np.max(np.abs(kern - pr)))
        ediff = float(np.max(np.abs(eig - pr)))
        num_ok = kdiff < 1e-13 and ediff < 1e-12
        num_txt = (f"Kernel resonance_eps minus printed: max {kdiff:.1e}; arg(λ(A))/Ω from the kernels' A minus printed: "
                   f"max {ediff:.1e} (60 values of Ω in [0.05, 3]; criteria 1e-13, 1e-12).")
        txt = rec[m].get("resonance_eps")
        if txt is None:
            claims.append(claim(cid, num_ok, f"{name}: {num_txt} The derived record has no resonance_eps yet.",
                                {"kernel_diff": kdiff, "eigen_diff": ediff}))
            continue
        got = S.parse(txt)
        sym_diff = max(abs(float((got - printed).subs(S.Omega, sp.Rational(str(o))).evalf(30))) for o in grid)
        claims.append(compare(
            cid, f"{name}: ε(Ω) with the principal value of atan2", sym_diff < 1e-25 and num_ok, _expr_txt(got),
            _expr_txt(printed), f"Derived minus printed at 60 values of Ω in [0.05, 3] (30 digits): max "
            f"{sym_diff:.1e}. " + num_txt))
    for cid, m, (pexpr, porder), name in (("eq32", "pi3", paper.EQ32, "eq. (32), PI3"),
                                          ("eq33", "trapezoidal", paper.EQ33, "eq. (33), trapezoidal rule")):
        # numeric: leading coefficient and power of 1 - eps(Omega) from the kernel at small Omega
        lead = -sp.Poly(sp.expand(pexpr - 1), S.Omega).terms()[-1][1]
        ppow = sp.Poly(sp.expand(pexpr - 1), S.Omega).terms()[-1][0][0]
        o1, o2 = (0.02, 0.04) if ppow == 4 else (0.002, 0.004)
        d1, d2 = (1 - float(np.asarray(ctx.kernel(m).resonance_eps(o))) for o in (o1, o2))
        slope = float(local_orders([o1, o2], [d1, d2])[0])
        c_est = d1 / o1**ppow
        num_ok = abs(slope - ppow) < 0.01 and abs(c_est / float(lead) - 1) < 1e-2
        num_txt = (f"From the kernel: 1 - ε(Ω) has slope {slope:.4f} in log-log between Ω = {o1} and {o2} and "
                   f"(1 - ε)/Ω^{ppow} = {c_est:.6g} at Ω = {o1} (printed {float(lead):.6g}; criteria 0.01 and 1% "
                   "for the truncated higher terms).")
        ser = rec[m].get("eps_series")
        if not ser:
            claims.append(claim(cid, num_ok, f"{name}: {num_txt} The derived record has no eps_series yet.",
                                {"slope": slope, "coefficient": c_est}))
            continue
        got = S.parse(ser["expression"])
        same = _is_zero(got - pexpr) and int(ser["order"]) == porder
        claims.append(compare(cid, f"{name}: Taylor series of ε(Ω)", same and num_ok,
                              f"{_expr_txt(got)} + o(Ω^{ser['order']})", f"{_expr_txt(pexpr)} + o(Ω^{porder})",
                              f"Derived: {_expr_txt(got)} + o(Ω^{ser['order']}). " + num_txt))

    # eqs. (9) and (34): the exact solutions satisfy eq. (4) with u0 = v0 = 0; postint.numeric.exact equals eq. (34)
    ctx.progress(4, 6, "eqs. 9, 34")
    t = paper.t
    for cid, u, f, name in (("eq9", paper.EQ9_UP, sp.exp(sp.I * S.nu * t), "eq. (9), f = exp(iνt)"),
                            ("eq34", paper.EQ34, sp.sin(S.nu * t), "eq. (34), f = sin(νt)")):
        res = sp.simplify(sp.expand_complex(sp.diff(u, t, 2) + S.omega**2 * u - f)) if cid == "eq9" else \
            sp.simplify(sp.diff(u, t, 2) + S.omega**2 * u - f)
        ic = [sp.simplify(u.subs(t, 0)), sp.simplify(sp.diff(u, t).subs(t, 0))]
        ok = res == 0 and ic == [0, 0]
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
        claims.append(compare(cid, f"{name}: u'' + ω² u - f simplifies to {res}, u(0), u'(0) = {ic}", ok,
                              str(res), "0", extra, equal_txt="the printed solution solves eq. (4) from rest."))
    ctx.progress(6, 6, "done")
    rows = [[c["id"], c["status"], c["detail"][:160] + ("..." if len(c["detail"]) > 160 else "")] for c in claims]
    data = {"statuses": {c["id"]: c["status"] for c in claims}} if ctx.wants("statuses") else {}
    return Result(data=data, claims=claims,
                  tables={"Equations checked (the full evidence is in the claims table)": table(
                      ["equation", "status", "evidence (abridged)"], rows)})


SCENES = [
    Scene("tables", "Tables 1 and 2: derived against the paper", ("pi3", "trapezoidal", "linear_acceleration"),
          {}, ("tables",), run_tables, order=1, needs_sympy=True, sources=SOURCES),
    Scene("equations", "Equations (9)-(34): derived and generated against the paper",
          ("newmark", "pi3", "trapezoidal"), {}, ("statuses",), run_equations, order=2, needs_sympy=True,
          sources=SOURCES),
]

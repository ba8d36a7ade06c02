"""Dissipative methods and the spurious resonance (beyond the paper).

Generalized-alpha (Chung & Hulbert 1993) at rho_inf = 1, 0.9, 0.8, 0.5, 0,
HHT, WBZ and central differences beside the trapezoidal rule and PI3:

- the spectral radius of A (eq. 10) against Omega, its limit rho_inf and how
  fast it gets there (the exponent q of ``|rho - rho_inf| ~ C Omega**-q``,
  fitted at large Omega);
- the height of the spurious peak of ``|H_u|/|H_u*|`` (eqs. 25-27) against
  Omega: the maximum of the kernels' ``transfer_ratio`` over ``0 < eps < 1``,
  a grid crowded at ``resonance_eps(Omega)`` (eqs. 30-31) and refined by golden
  section. A method whose principal roots stay on the unit circle (the
  trapezoidal rule, PI3, generalized-alpha at rho_inf = 1) has a pole on the
  real eps axis: its peak is infinite (a vertical asymptote), drawn as such;
- the cost in accuracy at eps = 0.9 in section 5's problem (nu = 1,
  dt = T/20, t_f = 20 T, from rest, f = sin(nu t)) against the exact eq. (34).

The generated generalized-alpha kernel takes its four parameters (alpha_m,
alpha_f, beta, gamma); rho_inf is mapped here by Chung & Hulbert's eqs. (25)-(27).
"""

from __future__ import annotations

import re
from fractions import Fraction

import numpy as np

from postint.numeric.amplification import kernel_spectral_radius
from postint.presentation.markdown import table
from postint.report.claims import claim
from postint.report.scene import Result, Scene

from .frequency import golden_min

RHOS = (1.0, 0.9, 0.8, 0.5, 0.0)
BESIDE = ("trapezoidal", "pi3")
METHODS = ("generalized_alpha", "hht", "wbz", "central_difference") + BESIDE


def chung_hulbert(rho: float) -> dict:
    """Chung & Hulbert's (1993) optimal family, eqs. (25)-(27): the four parameters at rho_inf."""
    am, af = (2 * rho - 1) / (rho + 1), rho / (rho + 1)
    return {"alpha_m": am, "alpha_f": af, "gamma": 0.5 - am + af, "beta": (1 - am + af) ** 2 / 4}


def members(p) -> list[tuple[str, str, dict, float | None]]:
    """(label, kernel, parameters, rho_inf or None) of every member the scenes draw."""
    out = [(f"gen.-α ρ∞={r:g}", "generalized_alpha", chung_hulbert(r), r) for r in p["rhos"]]
    out += [(f"HHT α={a:.4g}", "hht", {"alpha": a}, (1 + a) / (1 - a)) for a in p["hht"]]
    out += [(f"WBZ α={a:.4g}", "wbz", {"alpha": a}, (1 + a) / (1 - a)) for a in p["wbz"]]
    out += [("trapezoidal", "trapezoidal", {}, 1.0), ("PI3", "pi3", {}, None)]
    return out


def peak(kernel, Omega: float, params) -> tuple[float, float]:
    """(eps, height) of the largest |H_u|/|H_u*| on 0 < eps < 1 at ``Omega``.

    A grid of 4001 points on (0, 1) plus points within 1e-9 ... 1e-1 of
    ``resonance_eps(Omega)``; the grid maximum is refined by golden section of
    1/ratio between its grid neighbours (a pole, or a smooth maximum)."""
    ratio = lambda e: np.asarray(kernel.transfer_ratio(np.asarray(e, dtype=float), Omega, **params), dtype=float)  # noqa: E731
    er = float(np.asarray(kernel.resonance_eps(Omega, **params)))
    crowd = [er + s * np.geomspace(1e-9, 1e-1, 200) for s in (-1, 1)]
    g = np.unique(np.concatenate([np.linspace(1e-6, 1 - 1e-6, 4001), *crowd]))
    g = g[(g > 0) & (g < 1)]
    r = ratio(g)
    k = int(np.argmax(r))
    e = golden_min(lambda x: 1.0 / float(ratio(np.array([x]))[0]), float(g[max(k - 1, 0)]), float(g[min(k + 1, g.size - 1)]))
    return e, float(ratio(np.array([e]))[0])


def fitted_slope(x, y) -> float:
    """Least-squares slope of log y against log x."""
    return float(np.polyfit(np.log(x), np.log(y), 1)[0])


# ------------------------------------------------------------------ spectral radius


def run_radius(ctx):
    from postint.presentation import plots

    p = ctx.params
    Om = np.geomspace(*p["Omega_range"], p["n"])
    big = np.geomspace(*p["fit_range"], 9)
    fig, ax = plots.figure(figsize=(6.8, 4.4))
    rows, rates, limits = [], {}, {}
    for i, (lab, m, par, rho_inf) in enumerate(members(p)):
        ctx.progress(i, len(members(p)), lab)
        k = ctx.kernel(m)
        r = kernel_spectral_radius(k, Om, **par)
        # generalized-alpha as wide pale bands, the others thin and dashed on top: curves that coincide
        # (rho_inf = 1 with the trapezoidal rule and PI3, rho_inf = 0.5 with HHT alpha = -1/3) stay visible
        if m == "generalized_alpha":
            ax.semilogx(Om, r, label=lab, color=f"C{i}", linewidth=4.5, alpha=0.45, solid_capstyle="butt")
        else:
            ax.semilogx(Om, r, label=lab, color=f"C{i}", linewidth=1.5, linestyle=("--" if m in BESIDE else "-."),
                        zorder=3)
        rb = kernel_spectral_radius(k, big, **par)
        if rho_inf is None or rho_inf == 1.0:
            rows.append([lab, "1" if rho_inf else "-", f"{rb[-1]:.15f}", "-", "-"])
            limits[lab] = {"rho_inf": rho_inf, "radius_at_max": float(rb[-1])}
            continue
        d = np.abs(rb - rho_inf)
        q = -fitted_slope(big, d)
        rates[lab] = q
        limits[lab] = {"rho_inf": rho_inf, "radius_at_max": float(rb[-1]), "gap_at_max": float(d[-1]), "q": q}
        rows.append([lab, f"{rho_inf:.6g}", f"{rb[-1]:.12f}", f"{d[-1]:.3g}", f"{q:.3f}"])
    cd = ctx.kernel("central_difference")
    Oc = Om[Om <= 2.0]
    ax.semilogx(Oc, kernel_spectral_radius(cd, Oc), color="k", linestyle=":", label="central difference (Ω ≤ 2)")
    ctx.progress(1, 1, "done")
    ax.set_xlabel("Ω = ωΔt (-)")
    ax.set_ylabel("spectral radius of A (-)")
    ax.set_ylim(-0.03, 1.05)
    ax.legend(fontsize=7, ncol=2, loc="lower left")
    ax.set_title("Spectral radius against Ω")
    Omax = big[-1]
    md = table(["member", "ρ∞", f"ρ(Ω = {Omax:.0e})", "|ρ - ρ∞|", "q in |ρ - ρ∞| ~ Ω^-q"], rows)
    # claim: the radius tends to rho_inf; rate measured
    TOL = p["limit_tol"]
    diss = {k: v for k, v in limits.items() if "gap_at_max" in v}
    ok = all(v["gap_at_max"] <= TOL for v in diss.values())
    # control: each member's radius against the next member's rho_inf
    labs = list(diss)
    ctl = {a: abs(diss[a]["radius_at_max"] - diss[b]["rho_inf"]) for a, b in zip(labs, labs[1:] + labs[:1])
           if abs(diss[a]["rho_inf"] - diss[b]["rho_inf"]) > 1e-12}
    ga_q = {k: v for k, v in rates.items() if k.startswith("gen.")}
    claims = [claim(
        "dissipative_rho_inf", ok,
        f"Spectral radius of the undamped A at Ω = {Omax:.0e} against the parameter ρ∞: "
        + "; ".join(f"{k}: ρ = {v['radius_at_max']:.10f}, ρ∞ = {v['rho_inf']:.6g}, gap {v['gap_at_max']:.2g}, "
                    f"exponent q = {v['q']:.3f}" for k, v in diss.items())
        + ". The gap closes as Ω^-q, q fitted on Ω in "
        f"[{p['fit_range'][0]:.0e}, {p['fit_range'][1]:.0e}]: generalized-alpha's optimal family (and HHT at α = -1/3, "
        "the same member as ρ∞ = 1/2) has q = 2/3 (a triple root -ρ∞ at infinity that splits as Ω^(-2/3)); HHT and WBZ "
        "inside their ranges q = 2 (simple roots).",
        {"limits": limits, "q": rates},
        criterion=f"|ρ(Ω = {Omax:.0e}) - ρ∞| <= {TOL:g} for every dissipative member",
        control="each member's radius against the next member's ρ∞: "
                + ", ".join(f"{k} {v:.3g}" for k, v in ctl.items()) + ".",
        control_fails=all(v > TOL for v in ctl.values()), check="spectral_radius_limit")]
    data = {"radius": limits} if ctx.wants("radius") else {}
    if ctx.wants("rate"):
        data["rate"] = rates
    stem = "dissipative_spectral_radius"
    return Result(data=data, figures={stem: fig}, tables={"Spectral radius at large Ω and its rate": md},
                  claims=claims, captions={stem: "Spectral radius of the undamped amplification matrix against Ω; "
                                                 "generalized-alpha's members are the wide pale bands, the other methods the thin lines "
                                                 "over them (ρ∞ = 1 lies under the trapezoidal rule and PI3, ρ∞ = 0.5 "
                                                 "under HHT α = -1/3, which has the same ρ∞). "
                                                 "Generalized-alpha's approach to ρ∞ is slow (Ω^(-2/3)). "
                                                 f"Generalized-alpha q: {', '.join(f'{k} {v:.3f}' for k, v in ga_q.items())}."})


# ------------------------------------------------------------------ spurious peak height


def strictly_inside(record: dict, rho) -> dict:
    """Exactly: is every eigenvalue of the record's undamped A strictly inside the unit circle for every
    Omega > 0? ``rho``: generalized-alpha's rho_inf (the record's map substituted exactly), or None for a
    record without parameters. The test: the characteristic polynomial P(x) (monic) has all roots inside at
    Omega = 1 (40-digit roots), and the boundary resultant Res_x(P, x^n P(1/x)), zero wherever a root x and
    1/x are both roots (every root on the circle among them), has no positive root Omega; by continuity of
    the roots no root reaches the circle for Omega > 0. ``{"strict": bool, "why": text}``."""
    from fractions import Fraction

    import mpmath
    import sympy as sp

    from postint.symbolic import symbols as S

    A = sp.Matrix([[S.parse(e) for e in row] for row in record["A"]])
    sub = {S.xi: 0, S.dt: 1}
    if rho is not None:
        rp = next(r for r in record["reparametrisations"] if r["name"] == "rho_inf")
        r = sp.Rational(Fraction(str(rho)))
        sub.update({S.parse(k): S.parse(v).subs(S.rho_inf, r) for k, v in rp["values"].items()})
    A = A.subs(sub)
    x = sp.Symbol("x")
    P = sp.Poly(sp.together(A.charpoly(x).as_expr()), x)
    n = P.degree()
    coeffs = [sp.cancel(c) for c in P.all_coeffs()]
    den = sp.lcm([sp.fraction(c)[1] for c in coeffs])
    P = sp.Poly(sum(sp.cancel(c * den) * x ** (n - i) for i, c in enumerate(coeffs)), x)
    R = sp.Poly(sp.expand(x**n * P.as_expr().subs(x, 1 / x)), x)
    Q = sp.factor(sp.resultant(P.as_expr(), R.as_expr(), x))
    if Q == 0:
        return {"strict": False, "why": "P is self-reciprocal (resultant identically 0): roots on the circle at every Ω"}
    num = sp.Poly(sp.fraction(sp.cancel(Q))[0], S.Omega)
    pos = [rt for rt in num.real_roots() if rt > 0]
    with mpmath.workdps(40):
        at1 = [complex(c) for c in sp.Poly(P.as_expr().subs(S.Omega, 1), x).all_coeffs()]
        inside = max(abs(z) for z in mpmath.polyroots(at1, maxsteps=200, extraprec=80)) < 1
    strict = inside and not pos
    why = (f"max |x| at Ω = 1 {'< 1' if inside else '>= 1'}, resultant of degree {num.degree()} in Ω with "
           + (f"{len(pos)} positive root(s)" if pos else "no positive root"))
    return {"strict": bool(strict), "why": why}


def run_peak(ctx):
    from postint.presentation import plots

    p = ctx.params
    Om = np.geomspace(*p["Omega_range"], p["n"])
    fig, (ax, bx) = plots.figure(1, 2, figsize=(11.0, 4.4))
    heights, infinite, circle, refused = {}, {}, {}, {}
    mem = [(lab, m, par) for lab, m, par, _ in members(p) if m in ("generalized_alpha",) + BESIDE]
    n_inf = 0
    for i, (lab, m, par) in enumerate(mem):
        ctx.progress(i, len(mem), lab)
        k = ctx.kernel(m)
        # principal roots on the unit circle: the pole of H_u is on the real eps axis (infinite peak);
        # the kernel refuses eps = resonance_eps there, and the ratio grows as 1/|eps - eps_res| next to it
        rad = kernel_spectral_radius(k, Om, **par)
        on_circle = bool(np.all(np.abs(rad - 1.0) <= 1e-12))
        circle[lab] = float(np.max(np.abs(rad - 1.0)))
        if on_circle:
            for O in Om:
                er = float(np.asarray(k.resonance_eps(float(O), **par)))
                try:
                    k.transfer_ratio(np.array([er]), float(O), **par)
                    refused[lab] = False
                except ValueError:
                    refused.setdefault(lab, True)
            hs = np.full(Om.size, np.inf)
        else:
            hs = np.array([peak(k, float(O), par)[1] for O in Om])
        heights[lab] = hs.tolist() if not on_circle else None
        infinite[lab] = on_circle
        st = {"linestyle": "--", "color": f"C{i}"} if m in BESIDE else {"color": f"C{i}"}
        if on_circle:
            # drawn above the axis' finite range, at the top edge (axes coordinates): infinite, not a value
            ax.plot([0, 1], [0.985 - 0.02 * n_inf, 0.985 - 0.02 * n_inf], transform=ax.transAxes, linewidth=2.5,
                    alpha=0.7, clip_on=False, label=f"{lab}: ∞ at every Ω (pole on the real ε axis)", **st)
            n_inf += 1
        else:
            ax.loglog(Om, hs, label=lab, marker=".", markersize=3, **st)
    ax.set_xscale("log")
    ax.set_yscale("log")
    ax.set_ylim(*p["ylim"])
    ax.text(0.01, 0.90, "↑ ∞", transform=ax.transAxes, fontsize=9)
    ax.set_xlabel("Ω = ωΔt (-)")
    ax.set_ylabel("height of the spurious peak, max |H_u|/|H_u*| (-)")
    ax.set_title("Spurious peak height against Ω")
    ax.legend(fontsize=7, loc="upper right")
    # the curves at the paper's Omega/2pi = 0.2: finite lobes, and the asymptotes of the non-dissipative
    O2 = 2 * np.pi * p["Omega_over_2pi"]
    e = np.linspace(0.5, 1.05, 4001)
    for i, (lab, m, par) in enumerate(mem):
        k = ctx.kernel(m)
        er = float(np.asarray(k.resonance_eps(O2, **par)))
        g = np.unique(np.concatenate([e, (er + np.array([-1.0, 1.0])[:, None] * np.geomspace(1e-9, 1e-2, 60)).ravel()]))
        r = np.asarray(k.transfer_ratio(g, O2, **par), dtype=float)
        st = {"linestyle": "--", "color": f"C{i}"} if m in BESIDE else {"color": f"C{i}"}
        line, = bx.semilogy(g, np.clip(r, 1e-3, 1e5), label=lab, **st)
        if infinite[lab]:
            bx.axvline(er, color=line.get_color(), linestyle=":", linewidth=1.0)
    bx.set_ylim(1e-2, 1e4)
    bx.set_xlabel("ε = ν/ω (-)")
    bx.set_ylabel("|H_u| / |H_u*| (-)")
    bx.set_title(f"Ω/2π = {p['Omega_over_2pi']}: dotted, the asymptotes of the undamped poles")
    ctx.progress(1, 1, "done")
    finite = {k: v for k, v in heights.items() if not infinite[k]}
    small = Om <= p["fit_below"]
    growth = {k: -fitted_slope(Om[small], np.array(v)[small]) for k, v in finite.items()}
    # finite at every Omega > 0: every eigenvalue strictly inside the unit circle, proved from the record;
    # and height x Omega tending to a constant as Omega -> 0 (the smallest Omegas of the grid)
    rhos = {lab: r for lab, m, _, r in members(p) if m == "generalized_alpha" and lab in heights}
    proofs = {lab: strictly_inside(ctx.record("generalized_alpha"), r) for lab, r in rhos.items()}
    proofs.update({lab: strictly_inside(ctx.record(m), None) for lab, m, _ in mem if m in BESIDE})
    lo, hi = p["scaling_range"]
    win = (Om >= lo * (1 - 1e-12)) & (Om <= hi * (1 + 1e-12))
    hO = {k: [h * o for h, o, w in zip(v, Om, win) if w] for k, v in finite.items()}
    # below the window the peak is too narrow for double precision (the ratio's conditioning, ~ the height
    # over the lobe's width): the smallest Omegas of the grid show it, not the law
    noise = {k: [round(h * o, 4) for h, o in zip(v, Om) if o < lo * (1 - 1e-12)] for k, v in finite.items()}
    spread = {k: max(v) / min(v) - 1 for k, v in hO.items()}
    diss = [k for k in finite if proofs.get(k, {}).get("strict") is not None]
    ok = bool(finite) and all(proofs[k]["strict"] for k in diss) and len(diss) == len(finite) and all(
        spread[k] <= p["scaling_tol"] for k in finite)
    # the control, measured: at the non-dissipative members' eps_res the ratio grows as 1/|eps - eps_res|
    O2 = 2 * np.pi * p["Omega_over_2pi"]
    pole = {}
    for lab, m, par in mem:
        if not infinite[lab]:
            continue
        k = ctx.kernel(m)
        er = float(np.asarray(k.resonance_eps(O2, **par)))
        d = np.array([1e-4, 1e-8])
        r = np.asarray(k.transfer_ratio(er - d, O2, **par), dtype=float)
        pole[lab] = {"slope": float(np.diff(np.log(r))[0] / np.diff(np.log(d))[0]), "at_1e-8": float(r[-1])}
    ctl_strict = {k: proofs[k]["strict"] for k in proofs if k not in diss}
    claims = [claim(
        "dissipation_bounds_spurious_peak", ok,
        f"Height of the spurious peak of |H_u|/|H_u*| on Ω in [{Om[0]:g}, {Om[-1]:g}] ({Om.size} points): "
        + "; ".join(f"{k}: {v[0]:.4g} at Ω = {Om[0]:g} ... {v[-1]:.4g} at Ω = {Om[-1]:g}, "
                    f"growing as Ω^-{growth[k]:.2f} below Ω = {p['fit_below']:g}, height x Ω on Ω in [{lo:g}, {hi:g}] "
                    f"{min(hO[k]):.6g} ... {max(hO[k]):.6g}" for k, v in finite.items())
        + f" (below Ω = {lo:g} the measured height x Ω scatters, " + "; ".join(
            f"{k} {', '.join(f'{x:.5g}' for x in v)}" for k, v in noise.items() if v)
        + ": the peak there is narrower than the double-precision ratio resolves)"
        + ". Finite at every Ω > 0, proved from the record (generalized-alpha's A with Chung & Hulbert's map at the "
          "exact ρ∞): " + "; ".join(f"{k}: {proofs[k]['why']}" for k in diss)
        + ". So numerical dissipation bounds the peak at each Ω but does not remove it: it grows as 1/Ω as Ω -> 0, "
          "where dissipation vanishes; no bound holds uniformly in Ω.",
        {"Omega": Om.tolist(), "heights": finite, "growth_exponent": growth, "height_times_Omega": hO,
         "scaling_range": [lo, hi],
         "proofs": {k: v["strict"] for k, v in proofs.items()}, "pole_on_axis": pole},
        criterion="for every dissipative member: every eigenvalue of the undamped A strictly inside the unit circle "
                  "for every Ω > 0 (exact: inside at Ω = 1, and the boundary resultant Res_x(P, x^n P(1/x)) has no root "
                  f"Ω > 0), and height x Ω constant to within {p['scaling_tol']:g} (relative spread) over Ω in "
                  f"[{lo:g}, {hi:g}]: a height growing as 1/Ω, bounded at each Ω but by no bound uniform in Ω",
        control="the non-dissipative members (trapezoidal rule, PI3, ρ∞ = 1): the exact test "
                + ", ".join(f"{k} {proofs[k]['why']}" for k in ctl_strict) + "; measured at Ω/2π = "
                f"{p['Omega_over_2pi']:g}, the ratio at ε_res - δ grows with log-log slope "
                + ", ".join(f"{k} {v['slope']:.3f} (ratio {v['at_1e-8']:.3g} at δ = 1e-8)" for k, v in pole.items())
                + ": a pole, an infinite peak.",
        control_fails=bool(ctl_strict) and not any(ctl_strict.values()), check="spurious_peak_height")]
    # not removed: every dissipative member still amplifies above 1 + tol near the resonance, for Omega <= keep_below
    TOL, KB = p["removed_tol"], p["keep_below"]
    keep = Om <= KB
    least = {k: float(np.min(np.array(v)[keep])) for k, v in finite.items()}
    # control: the same search on eps in (0, eps_res/2), away from the resonance, where no peak is
    away = {}
    O = float(Om[keep][-1])
    for lab, m, par in mem:
        if infinite[lab]:
            continue
        k = ctx.kernel(m)
        er = float(np.asarray(k.resonance_eps(O, **par)))
        g = np.linspace(1e-6, er / 2, 2001)
        away[lab] = float(np.max(np.asarray(k.transfer_ratio(g, O, **par), dtype=float)))
    claims.append(claim(
        "dissipation_keeps_spurious_peak", all(v > 1 + TOL for v in least.values()),
        f"Least peak height over the Ω grid up to Ω = {KB:g} (at least {2 * np.pi / KB:.1f} steps per period): "
        + ", ".join(f"{k} {v:.4g}" for k, v in least.items())
        + f": the spurious peak remains for every ρ∞, including ρ∞ = 0 (at Ω = {Om[-1]:g} it is down to "
        + ", ".join(f"{k} {v[-1]:.4g}" for k, v in finite.items()) + ").",
        {"least_height": least, "away_from_resonance": away},
        criterion=f"every dissipative member's peak height > 1 + {TOL:g} at every Ω <= {KB:g} of the grid",
        control=f"the maximum of the ratio on ε in (0, ε_res/2) at Ω = {O:g}, away from the resonance: "
                + ", ".join(f"{k} {v:.4g}" for k, v in away.items()) + ".",
        control_fails=all(v <= 1 + TOL for v in away.values()), check="spurious_peak_persists"))
    data = {}
    if ctx.wants("peak_height"):
        data["peak_height"] = {"Omega": Om.tolist(), "finite": finite, "infinite": [k for k in infinite if infinite[k]]}
    stem = "dissipative_spurious_peak"
    return Result(data=data, figures={stem: fig}, claims=claims, captions={
        stem: "Left: the height of the spurious peak of |H_u|/|H_u*| against Ω; generalized-alpha for ρ∞ < 1 has a "
              "finite peak, growing as Ω -> 0; the trapezoidal rule, PI3 and ρ∞ = 1 (bands at the top) have a pole on "
              "the real ε axis at every Ω. Right: the ratio at Ω/2π = 0.2; dotted verticals: the asymptotes of the "
              "non-dissipative poles."})


# ------------------------------------------------------------------ accuracy at eps = 0.9


def run_cost(ctx):
    from postint.numeric.exact import sine_response

    p = ctx.params
    nu, e = p["nu"], p["eps"]
    omega = nu / e
    T = 2 * np.pi / omega
    dt = T / p["steps_per_period"]
    n = p["steps_per_period"] * p["periods"]
    mem = members(p) + [("central difference", "central_difference", {}, None)]
    err, rows = {}, []
    for i, (lab, m, par, rho) in enumerate(mem):
        ctx.progress(i, len(mem), lab)
        t, u, v = ctx.kernel(m).integrate(omega, dt, n, lambda s: np.sin(nu * s), **par)
        ue, ve = sine_response(omega, nu, np.asarray(t))
        err[lab] = {"u": float(np.max(np.abs(ue - u))), "v": float(np.max(np.abs(ve - v))),
                    "peak_u": float(np.max(np.abs(ue)))}
    ctx.progress(1, 1, "done")
    base = err["trapezoidal"]["u"]
    for lab, v in err.items():
        rows.append([lab, f"{v['u']:.4g}", f"{v['u'] / v['peak_u']:.3g}", f"{v['u'] / base:.3f}", f"{v['v']:.4g}"])
    md = table(["member", "max |e_u| (m)", "relative to max |u|", "over trapezoidal", "max |e_v| (m/s)"], rows)
    ga = [f"gen.-α ρ∞={r:g}" for r in p["rhos"]]
    cost = {k: err[k]["u"] / base for k in ga}
    TOL = p["cost_tol"]
    diss = [k for k, r in zip(ga, p["rhos"]) if r < 1]
    increasing = all(err[a]["u"] < err[b]["u"] for a, b in zip(ga, ga[1:]))
    ok = increasing and all(cost[k] > 1 + TOL for k in diss)
    ctl = {k: err[k]["u"] / base for k in ("gen.-α ρ∞=1",) if k in err}
    claims = [claim(
        "dissipation_cost_eps09", ok,
        f"Section 5's problem at ε = {e} (Ω = {omega * dt:.4f}, dt = T/{p['steps_per_period']}, t_f = {p['periods']} T): "
        "max |e_u| against eq. (34): " + ", ".join(f"{k} {err[k]['u']:.4g} m ({cost[k]:.3f} x trapezoidal)" for k in ga)
        + f"; trapezoidal {base:.4g} m, PI3 {err['PI3']['u']:.3g} m, of a response peak {err['trapezoidal']['peak_u']:.4g} m. "
        "Dissipation costs accuracy here: the error grows monotonically as ρ∞ decreases.",
        {"max_abs_error": err, "over_trapezoidal": cost},
        criterion=f"max |e_u| increasing as ρ∞ decreases from 1 to 0, and > (1 + {TOL:g}) x the trapezoidal rule's for "
                  "every ρ∞ < 1",
        control="generalized-alpha at ρ∞ = 1 (the trapezoidal rule) against the trapezoidal rule: "
                + ", ".join(f"{v:.12f} x" for v in ctl.values()) + ".",
        control_fails=all(v <= 1 + TOL for v in ctl.values()), check="dissipation_cost")]
    data = {"max_error": err} if ctx.wants("max_error") else {}
    return Result(data=data, tables={f"Accuracy at ε = {e} (section 5's problem)": md}, claims=claims)


# ------------------------------------------------------------------ where the families are unconditionally stable

#: comparisons in a record's stable-set conditions: "alpha >= -1/2", "rho_inf > -1"
_REL = re.compile(r"^\s*([a-z_]+)\s*(>=|>|<=|<)\s*(-?[0-9/]+)\s*$")


def as_generalized_alpha(family: str, value: float) -> dict:
    """The generalized-alpha parameters of a member of ``family`` (hht, wbz: alpha; rho_inf: Chung & Hulbert):
    the three families are generalized-alpha's step equations with these four values (the registry), so the
    generalized-alpha kernel runs members outside the hht and wbz kernels' admissible ranges."""
    if family == "rho_inf":
        return chung_hulbert(value)
    a = value
    am, af = (0.0, -a) if family == "hht" else (a, 0.0)
    return {"alpha_m": am, "alpha_f": af, "beta": (1 - a) ** 2 / 4, "gamma": 0.5 - a}


def stable_set_ends(conditions: list) -> list[tuple[str, float, int]]:
    """``(text, end, side)`` of each comparison: side -1 where the set lies below the end, +1 above."""
    out = []
    for c in conditions:
        m = _REL.match(c)
        if m is None:
            raise ValueError(f"not a simple comparison: {c!r}")
        _, op, num = m.groups()
        out.append((c, float(Fraction(num)), 1 if op.startswith(">") else -1))
    return out


def run_stable_sets(ctx):
    from postint.numeric.method_facts import record

    p = ctx.params
    Om = np.geomspace(*p["Omega_range"], p["n"])
    ga = ctx.kernel("generalized_alpha")
    step = p["step"]

    def max_rho(family, value):
        return float(np.max(kernel_spectral_radius(ga, Om, **as_generalized_alpha(family, value))))

    fams = {"hht": record("hht"), "wbz": record("wbz")}
    sets = {
        "hht": fams["hht"]["stability_conditions"],
        "wbz": fams["wbz"]["stability_conditions"],
        "rho_inf": record("generalized_alpha")["reparametrised_stability"]["rho_inf"]["stability_conditions"],
    }
    rows, checks = [], {}
    for fam, conds in sets.items():
        for text, end, side in stable_set_ends(conds):
            inside = max_rho(fam, end + side * step)
            try:
                outside = max_rho(fam, end - side * step)
            except ValueError as exc:  # beyond the kernel's parameter ranges: the step is not defined there
                outside, why = None, str(exc).split(" (")[0]
            if outside is None:
                ok = inside <= 1 + p["inside_tol"]
                shown, verdict = f"step not defined ({why})", "stable inside" if ok else "no"
            else:
                ok = inside <= 1 + p["inside_tol"] and outside > 1 + p["outside_min"]
                shown, verdict = f"{outside:.6g}", "yes" if ok else "no"
            checks[f"{fam}: {text}"] = {"end": end, "max_rho_inside": inside, "max_rho_outside": outside, "ok": ok}
            rows.append([f"{fam}", f"`{text}`", f"{inside:.12f}", shown, verdict])
    # control: HHT's published range ends at alpha = -1/3; beyond it the members are still stable
    ctl_end = p["control_end"]
    ctl = {"end": ctl_end, "max_rho_inside": max_rho("hht", ctl_end + step),
           "max_rho_outside": max_rho("hht", ctl_end - step)}
    ctl_ok = ctl["max_rho_inside"] <= 1 + p["inside_tol"] and ctl["max_rho_outside"] > 1 + p["outside_min"]
    rows.append(["hht (control)", f"`alpha >= {ctl_end:.6g}` (HHT 1977's range)", f"{ctl['max_rho_inside']:.12f}",
                 f"{ctl['max_rho_outside']:.6g}", "yes" if ctl_ok else "no"])
    ok = all(v["ok"] for v in checks.values())
    md = table(["family", "end of the derived stable set", f"max ρ just inside (±{step:g})",
                "max ρ just outside", "a boundary"], rows)
    note = (f"\n\nmax ρ: the spectral radius of the undamped A over Ω in [{p['Omega_range'][0]:g}, "
            f"{p['Omega_range'][1]:g}] ({p['n']} points), from the generalized-alpha kernel at each member's four "
            "parameters. Derived (exact) stable sets: " + "; ".join(f"{k}: {', '.join(v)}" for k, v in sets.items())
            + f". Generalized-alpha's four parameters: {len(record('generalized_alpha')['stability_conditions'])} "
              "Routh-Hurwitz conditions (necessary and sufficient), which on the second-order surface are Chung & Hulbert's "
              "alpha_m <= alpha_f <= 1/2, beta >= 1/4 + (alpha_f - alpha_m)/2 (tested).")
    claims = [claim(
        "family_stable_sets", ok,
        "The exact stable sets of the one-parameter families, checked at their ends: "
        + "; ".join(f"{k}: inside {v['max_rho_inside']:.12f}, outside "
                    + ("not admissible" if v["max_rho_outside"] is None else f"{v['max_rho_outside']:.6g}")
                    for k, v in checks.items())
        + ". HHT is unconditionally stable on [-1/2, 0], wider than the [-1/3, 0] Hilber, Hughes & Taylor give "
          "(a choice for accuracy and dissipation, not the stability boundary; alpha_f = -alpha <= 1/2 is Chung & "
          "Hulbert's condition); WBZ for every alpha <= 0; the optimal generalized-alpha family for rho_inf in (-1, 1].",
        {"ends": checks, "control": ctl},
        criterion=f"at every finite end: max ρ <= 1 + {p['inside_tol']:g} at {step:g} inside and > 1 + "
                  f"{p['outside_min']:g} at {step:g} outside (where the step is defined there: rho_inf = -1 is a "
                  "pole, alpha_m = (2 rho_inf - 1)/(rho_inf + 1) leaves alpha_m < 1)",
        control=f"HHT's published end alpha = {ctl_end:.6g}: max ρ {ctl['max_rho_inside']:.12f} inside, "
                f"{ctl['max_rho_outside']:.12f} outside (still stable: not a boundary).",
        control_fails=not ctl_ok, check="family_stable_sets")]
    data = {"ends": {**checks, "control (HHT 1977)": ctl}} if ctx.wants("ends") else {}
    return Result(data=data, tables={"Where the families are unconditionally stable": md + note}, claims=claims)


#: the run-side modules the scenes compute with
SOURCES = ("postint.numeric.amplification",)

COMMON = {"rhos": list(RHOS), "hht": [-0.1, -1.0 / 3.0], "wbz": [-0.1]}

SCENES = [
    Scene("dissipative_radius", "Dissipative methods: spectral radius and rho_inf", METHODS,
          {**COMMON, "Omega_range": [1e-2, 1e4], "n": 241, "fit_range": [1e3, 1e7], "limit_tol": 1e-3},
          ("radius", "rate"), run_radius, order=80, sources=SOURCES),
    Scene("dissipative_peak", "Dissipative methods: the height of the spurious peak", METHODS,
          {**COMMON, "hht": [], "wbz": [], "Omega_range": [1e-3, 3.0], "n": 29, "ylim": [1.0, 1e8],
           "fit_below": 0.1, "removed_tol": 0.1, "keep_below": 1.0, "Omega_over_2pi": 0.2,
           "scaling_range": [1e-2, 1e-1], "scaling_tol": 0.02},
          ("peak_height",), run_peak, order=81, needs_sympy=True, sources=SOURCES),
    Scene("dissipative_cost", "Dissipative methods: the cost in accuracy at eps = 0.9", METHODS,
          {**COMMON, "nu": 1.0, "eps": 0.9, "steps_per_period": 20, "periods": 20, "cost_tol": 0.01},
          ("max_error",), run_cost, order=82, sources=SOURCES),
    Scene("dissipative_stability", "Dissipative methods: where the families are unconditionally stable", METHODS,
          {"Omega_range": [1e-3, 1e4], "n": 701, "step": 0.01, "inside_tol": 1e-9, "outside_min": 1e-4,
           "control_end": -1.0 / 3.0},
          ("ends",), run_stable_sets, order=83, sources=SOURCES),
]

"""The design-space table (``generated/design/space.md`` and ``space.tex``) from the member records."""

from __future__ import annotations

import sympy as sp

from postint.symbolic import symbols as S

COLUMNS = (
    "member", "k", "LTE orders (hom u, v; part u, v)", "stability", "rho_inf", "adr", "rpe",
    "1 - eps", "samples", "Pade", "derive s",
)


def _orders(r) -> str:
    def k(part, q):
        p = r[part].get(q, {}).get("power")
        return "-" if p is None else str(p - 1)

    return f"{k('lte_homogeneous', 'u')}, {k('lte_homogeneous', 'v')}; {k('lte_particular', 'u')}, {k('lte_particular', 'v')}"


def _term(entry, var="Omega", latex=False) -> str:
    if entry is None:
        return "-"
    c, p = entry.get("coefficient"), entry.get("power")
    if p is None:
        return "0"
    if latex:
        return f"${sp.latex(S.parse(c))}\\,\\Omega^{{{p}}}$"
    return f"{c} {var}^{p}"


def _stability(r, latex=False) -> str:
    if r.get("unconditionally_stable"):
        return "unconditional"
    lim = r.get("stability_limit")
    if lim in (None, "oo"):
        return "conditions" if r.get("params") else "unstable"
    val = sp.N(S.parse(lim), 6)
    text = f"$\\Omega^* = {sp.latex(S.parse(lim))} \\approx {val}$" if latex else f"Omega* = {lim} ~ {val}"
    windows = r.get("stability_windows") or []
    if windows:
        text += "; stable again on " + ", ".join(f"[{a}, {b}]" for a, b in windows)
    return text


def _rho(r, latex=False) -> str:
    v = r.get("spectral_radius_infinity")
    if v is None:
        return "unbounded"
    return f"${sp.latex(S.parse(v))}$" if latex else v


def rows(records: list, latex: bool = False) -> list:
    out = []
    for r in records:
        name = r.get("spec", r.get("method", "?"))
        if "error" in r:
            out.append([name, "-", "-", "not derivable: " + r["error"], "", "", "", "", "", "", str(r.get("derive_seconds", ""))])
            continue
        pade = r.get("pade")
        out.append([
            name,
            str(r.get("order")),
            _orders(r),
            _stability(r, latex),
            _rho(r, latex),
            _term(r.get("adr"), latex=latex),
            _term(r.get("rpe"), latex=latex),
            _term(r.get("resonance_shift"), latex=latex),
            str(r.get("samples_per_step")),
            "-" if not pade else f"[{pade[0]}/{pade[1]}]",
            str(r.get("derive_seconds")),
        ])
    return out


def markdown(records: list) -> str:
    def cell(x):
        return str(x).replace("|", "\\|").replace("*", "\\*")

    lines = [
        "# The postintegration design space",
        "",
        "One row per member (interpolant x rule(s) x forcing): order k (LTE O(dt^(k+1))), the order of each",
        "LTE component, stability (undamped), rho_inf, leading terms of adr, rpe and the resonance shift",
        "1 - eps(Omega) (eqs. 32-33), distinct force samples per step, the Pade approximant of exp(i Omega)",
        "the principal root equals (if any), and the derive time. Written by `make design`.",
        "",
        "| " + " | ".join(COLUMNS) + " |",
        "|" + "---|" * len(COLUMNS),
    ]
    lines += ["| " + " | ".join(cell(x) for x in row) + " |" for row in rows(records)]
    return "\n".join(lines) + "\n"


def latex(records: list) -> str:
    def esc(x):
        x = str(x)
        return x if x.startswith("$") else x.replace("_", r"\_").replace("&", r"\&").replace("^", r"\^{}")

    lines = [
        "% The postintegration design space (make design)",
        r"\begin{tabular}{" + "l" * len(COLUMNS) + "}",
        " & ".join(esc(c) for c in COLUMNS) + r" \\ \hline",
    ]
    lines += [" & ".join(esc(x) for x in row) + r" \\" for row in rows(records, latex=True)]
    lines.append(r"\end{tabular}")
    return "\n".join(lines) + "\n"

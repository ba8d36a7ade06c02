"""Tables 1 and 2 (PI3's local truncation errors, adr and rpe) against the derived record; the
Newmark members' same measures beside them (derived only)."""

from __future__ import annotations

from postint.presentation.markdown import table
from postint.report.claims import claim
from postint.report.scene import Result, Scene
from postint.report.scenes.equations.common import (
    EXACT,
    SOURCES,
    _expr_txt,
    _is_zero,
    _order,
    _sp,
    _tex,
    compare,
)


def _lte_entry(rec: dict, key: str, q: str):
    sp, _, S = _sp()
    ent = rec.get(key, {}).get(q) if key in ("lte_homogeneous", "lte_particular") else rec.get(key)
    if not ent:
        return None, None
    coeff = S.parse(ent["coefficient"]) if ent.get("coefficient") is not None else None
    return coeff, ent.get("power")


_TABLE_SPEC = {
    "table1": [("Displacement", "lte_homogeneous", "u", "Δt"), ("Velocity", "lte_homogeneous", "v", "Δt"),
               ("adr", "adr", None, "Ω"), ("rpe", "rpe", None, "Ω")],
    "table2": [("Displacement", "lte_particular", "u", "Δt"), ("Velocity", "lte_particular", "v", "Δt")],
}


def _compare_table(rec: dict, tab: str, printed: dict):
    """One table of the paper against a derived record: (all equal, rows, measured, missing keys)."""
    ok, rows, measured, missing = True, [], {}, []
    for label, key, q, var in _TABLE_SPEC[tab]:
        pc, pp = printed[label]
        dc, dp = _lte_entry(rec, key, q)
        if dc is None:
            ok = False
            missing.append(f"{key}{'.' + q if q else ''}")
            rows.append([label, "(not in the record)", "", _tex(pc), _order(var, pp), "missing"])
            continue
        same_c = _is_zero(dc - pc)
        # a zero coefficient has no order (Table 1 prints none for adr)
        same_p = (pp is None and same_c and pc == 0) or dp == pp
        match = same_c and same_p
        ok &= match
        rows.append([label, _tex(dc), _order(var, dp), _tex(pc), _order(var, pp), "yes" if match else "**no**"])
        measured[f"{tab}.{label}"] = {"derived": [_expr_txt(dc), dp], "printed": [_expr_txt(pc), pp]}
    return ok, rows, measured, missing


def run_tables(ctx):
    sp, paper, S = _sp()
    rec = ctx.record("pi3")
    printed_tab = {"table1": {"Displacement": paper.TABLE1["u"], "Velocity": paper.TABLE1["v"],
                              "adr": paper.TABLE1["adr"], "rpe": paper.TABLE1["rpe"]},
                   "table2": {"Displacement": paper.TABLE2["u"], "Velocity": paper.TABLE2["v"]}}
    rows, ok, missing, measured = {}, {}, {}, {}
    for tab in _TABLE_SPEC:
        ok[tab], rows[tab], m, missing[tab] = _compare_table(rec, tab, printed_tab[tab])
        measured.update(m)
    tables = {
        "Table 1: PI3, accuracy of the homogeneous solution (derived | paper)": table(
            ["", "derived coefficient", "derived order", "paper coefficient", "paper order", "equal"], rows["table1"]),
        "Table 2: PI3, local truncation error of the particular solution, f = exp(iνt) (derived | paper)": table(
            ["", "derived coefficient", "derived order", "paper coefficient", "paper order", "equal"], rows["table2"]),
    }
    # negative control: the same comparison on the trapezoidal rule's record, which must not match PI3's tables
    trap = ctx.record("trapezoidal")
    claims = []
    for tab, title in (("table1", "Table 1 (PI3: LTE of the homogeneous solution, adr, rpe)"),
                       ("table2", "Table 2 (PI3: LTE of the particular solution)")):
        c_ok, _, c_meas, _ = _compare_table(trap, tab, printed_tab[tab])
        differ = [k.split(".", 1)[1] for k, v in c_meas.items() if v["derived"] != v["printed"]]
        kw = dict(
            criterion=f"every entry of {tab.replace('table', 'Table ')} (coefficient and power of Δt or Ω) of the "
                      "derived PI3 record equals the print: " + EXACT,
            control=f"the same comparison of the trapezoidal rule's derived record with the printed {title.split(' (')[0]}: "
                    + ("it matches" if c_ok else f"it differs in {', '.join(differ) or 'missing entries'}") + ".",
            control_fails=not c_ok)
        if missing[tab]:
            claims.append(claim(tab, False, f"{title}: the derived record lacks {', '.join(missing[tab])} "
                                            "(run `make derive`).", measured or None, **kw))
        else:
            txt = "; ".join(f"{k.split('.', 1)[1]}: {v['derived'][0]}"
                            + (f" (order {v['derived'][1]})" if v["derived"][1] is not None else "")
                            for k, v in measured.items() if k.startswith(tab))
            claims.append(compare(tab, title, ok[tab], "see REPORT.md", "see REPORT.md", f"Derived: {txt}.", **kw))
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


SCENES = [
    Scene("tables", "Tables 1 and 2: derived against the paper", ("pi3", "trapezoidal", "linear_acceleration"),
          {}, ("tables",), run_tables, order=1, needs_sympy=True, sources=SOURCES),
]

"""The record entry ``matrix_form`` (:func:`record_entry`): the block coefficients, the
first-order form where the step has one, the parameters and the solve plan, all as exact
strings (emitted as ``MATRIX_FORM`` in the kernel module).
"""

from __future__ import annotations

from postint.symbolic.matrix_form.field import _tidy
from postint.symbolic.matrix_form.form import MatrixForm, Row, matrix_form
from postint.symbolic.matrix_form.plan import Block, solve_plan
from postint.symbolic.matrix_form.split import first_order_form
from postint.symbolic.records import expr_text, parameter_record


def _triple_text(t) -> list:
    return [expr_text(_tidy(a)) for a in t]


def _row_text(row: Row, with_lhs: bool = True) -> dict:
    out = {
        "rhs": {k: _triple_text(v) for k, v in sorted(row.rhs.items())},
        "load": [expr_text(_tidy(a)) for a in row.load],
    }
    if with_lhs:
        out["lhs"] = {k: _triple_text(v) for k, v in sorted(row.lhs.items())}
    return out


def _block_text(b: Block) -> dict:
    out = {"kind": b.kind, "unknowns": list(b.unknowns)}
    if b.kind == "factor":
        out["matrix"] = _triple_text(b.matrix)
        out["rhs"] = [_row_text(r, with_lhs=False) for r in b.rows]
    elif b.kind == "first_order":
        out["roots"] = "complex_pair" if b.complex_pair else "real"
        out["theta"] = [expr_text(t) for t in b.theta]
        out["rhs"] = [_row_text(r, with_lhs=False) for r in b.inputs]
    else:
        out["matrix"] = [[_triple_text(t) for t in row] for row in b.matrix]
        out["rhs"] = [_row_text(r, with_lhs=False) for r in b.rows]
    return out



def record_entry(d, mf: MatrixForm | None = None) -> dict:
    """The record key ``matrix_form``: the block coefficients, the first-order form where the
    step has one, the parameters, and the solve plan, all as exact strings (JSON-able)."""
    entry = _entry(mf or matrix_form(d))
    if getattr(d, "startup", ()):
        entry["startup"] = [{**_entry(matrix_form(d, i)), "steps": int(st.steps)} for i, st in enumerate(d.startup)]
    return entry


def _entry(mf: MatrixForm) -> dict:
    plan = solve_plan(mf)
    n = len(mf.states)
    fo = None
    if n == 2 and len(mf.unknowns) == 2:
        got, tau = first_order_form(mf)
        if got is not None and got["P"] is not None:
            fo = {"Q": [expr_text(a) for a in got["Q"]], "P": [expr_text(a) for a in got["P"]], "T": bool(tau)}
    reps = []
    for rp in mf.reparametrisations:
        reps.append({
            "name": rp.name,
            "parameters": [parameter_record(p) for p in rp.parameters],
            "values": {str(k): expr_text(_tidy(v)) for k, v in sorted(rp.values.items(), key=lambda kv: str(kv[0]))},
        })
    return {
        "convention": (
            "row: sum_z (a M + b dt C + c dt**2 K) z = sum_y (a M + b dt C + c dt**2 K) y + sum_i d_i dt**2 p_i, "
            "triples [a, b, c]; z, y scaled: dt**scale times the displacement, velocity or acceleration"
        ),
        "states": list(mf.states),
        "unknowns": list(mf.unknowns),
        "knowns": list(mf.knowns),
        "scale": {k: int(v) for k, v in sorted(mf.scale.items())},
        "samples": [expr_text(c) for c in mf.samples],
        "rows": [_row_text(r) for r in mf.rows],
        "first_order": fo,
        "parameters": [parameter_record(p) for p in mf.parameters],
        "reparametrisations": reps,
        "solve": {
            "eliminated": {k: {(v[1:] if v.startswith("@") else v): expr_text(_tidy(c)) for v, c in sorted(expr.items())}
                           for k, expr in sorted(plan.eliminated.items())},
            "blocks": [_block_text(b) for b in plan.blocks],
            "nonzero": [expr_text(_tidy(e)) for e in plan.nonzero],
        },
    }

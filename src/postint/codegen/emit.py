"""Printers: one :class:`~postint.codegen.program.Program` as numpy and as C.

Both print the same operations in the same order (``_dd.add`` in Python is
``dd_add`` in C), one statement per line, four-space indents, LF; the numpy
fallback and the C accelerator therefore round identically.
"""

from __future__ import annotations

from postint.codegen.program import DD, Node, Program


def _literal(n: int) -> str:
    return f"{float(n)!r}"


def _node(n: Node, call: str) -> str:
    """One expression in double-word calls ``{call}{op}(...)``: ``_dd.`` in Python, ``dd_`` in C."""
    op, a = n.op, n.args
    if op in ("in", "var"):
        return a[0]
    if op == "const":
        return _literal(a[0])
    if op == "negd":
        return f"(-{_node(a[0], call)})"
    return f"{call}{op}({', '.join(_node(x, call) for x in a)})"


def py_node(n: Node) -> str:
    return _node(n, "_dd.")


def c_node(n: Node) -> str:
    return _node(n, "dd_")


def python_function(name: str, prog: Program, doc: str) -> str:
    """``def name(Omega, dt, ..., small)`` returning the entries (doubles) as a tuple."""
    args = ", ".join(prog.inputs)
    out = [f"def {name}({args}, small):", f'    """{doc}"""']
    if prog.coeffs:
        out.append("    # intermediate terms: the coefficient polynomials (canonical CSE)")
        out += [f"    {s.name} = {py_node(s.node)}" for s in prog.coeffs]
    for br in prog.branches():
        ind = "        " if br.condition == "small" else "    "
        if br.condition == "small":
            out.append("    if small:")
            out.append(f"{ind}# Omega <= 1: Horner in Omega")
        else:
            out.append(f"{ind}# Omega > 1: Horner in w = 1/Omega")
        for s in br.stmts:
            if s.comment:
                out.append(f"{ind}# {s.comment}")
            out.append(f"{ind}{s.name} = {py_node(s.node)}")
        vals = [f"{o}[0]" if o else "0.0 * Omega" for o in br.outputs]
        out.append(f"{ind}return ({', '.join(vals)}{',' if len(vals) == 1 else ''})")
    return "\n".join(out) + "\n"


def c_function(method: str, which: str, prog: Program, doc: str) -> str:
    """A per-point ``static`` function, the exported loop ``postint_<method>_<which>`` and
    ``postint_<method>_<which>1``, one point with its inputs by value."""
    n_out = len(prog.labels)
    pargs = ", ".join(f"double {x}" for x in prog.inputs)
    point = f"{method}_{which}_point"
    out = [f"/* {doc} */", f"static void {point}({pargs}, double *out)", "{"]
    for s in prog.coeffs:
        out.append(f"    const {'dd' if s.node.kind == DD else 'double'} {s.name} = {c_node(s.node)};")
    for br in prog.branches():
        if br.condition == "small":
            out.append("    if (Omega <= 1.0) { /* Horner in Omega */")
        else:
            out.append("    } else { /* Horner in w = 1/Omega */")
        declared = set()
        for s in br.stmts:
            if s.comment:
                out.append(f"        /* {s.comment} */")
            if s.new and s.name not in declared:
                declared.add(s.name)
                out.append(f"        {'dd' if s.node.kind == DD else 'double'} {s.name} = {c_node(s.node)};")
            else:
                out.append(f"        {s.name} = {c_node(s.node)};")
        for j, o in enumerate(br.outputs):
            out.append(f"        out[{j}] = {o + '.hi' if o else '0.0'};")
    out.append("    }")
    out.append("}")
    out.append("")
    cargs = ", ".join(f"const double *{x}" for x in prog.inputs)
    call = ", ".join(f"{x}[i]" for x in prog.inputs)
    args = ", ".join(prog.inputs)
    out += [
        f"void postint_{method}_{which}(long n, {cargs}, double *out)",
        "{",
        "    for (long i = 0; i < n; i++)",
        f"        {point}({call}, out + {n_out} * i);",
        "}",
        "",
        "/* one point, inputs by value (no arrays to pass): 1 when every entry is finite */",
        f"int postint_{method}_{which}1({pargs}, double *out)",
        "{",
        f"    {point}({args}, out);",
        f"    return postint_all_finite(out, {n_out});",
        "}",
    ]
    return "\n".join(out) + "\n"

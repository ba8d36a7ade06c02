"""The C printer: ``postint_kernels/<name>.c`` of one method.

The same double-word programs as the numpy module (``dd_add`` here is
``_dd.add`` there, in the same order), per point and as exported loops, and
the method's wrappers of the runtime's one-call ``integrate`` (``_runtime.c``)
with its number of states and samples as constants, so that the compiler
specialises the recursion for them.
"""

from __future__ import annotations

from postint.codegen.forms import CodegenError
from postint.codegen.method import Kernels, banner
from postint.codegen.program import DD, Program, render
from postint.codegen.python import scale_exponent


def _c_dd(hi: float, lo: float) -> str:
    return f"((dd){{{hi!r}, {lo!r}}})"


def c_node(n) -> str:
    return render(n, "dd_", _c_dd)


def function(method: str, which: str, prog: Program, doc: str) -> str:
    """A per-point ``static`` function, the exported loop ``postint_<method>_<which>`` and
    ``postint_<method>_<which>1``, one point with its inputs by value."""
    n_out = len(prog.labels)
    pargs = ", ".join(f"double {x}" for x in prog.inputs)
    point = f"{method}_{which}_point"
    out = [f"/* {doc} */", f"static void {point}({pargs}, double *out)", "{"]
    if prog.constants:
        out.append("    /* double-word constants {hi, lo}: each exact value rounded once")
        out += [f"     *   {text} = {{{hi!r}, {lo!r}}}" for text, hi, lo in prog.constants]
        out.append("     */")
    for s in prog.coeffs:
        out.append(f"    const {'dd' if s.node.kind == DD else 'double'} {s.name} = {c_node(s.node)};")
    for br in prog.branches():
        if br.condition == "small":
            out.append("    if (Omega <= 1.0) { /* Horner in Omega */")
        else:
            out.append("    } else { /* Horner in w = 1/Omega */")
        declared = set()
        for x in br.exponents():
            out.append(f"        const int _x{x} = dd_expo({x}); /* {x} = _m{x} * 2**_x{x} */")
        for s in br.stmts:
            if s.comment:
                out.append(f"        /* {s.comment} */")
            if s.new and s.name not in declared:
                declared.add(s.name)
                out.append(f"        {'dd' if s.node.kind == DD else 'double'} {s.name} = {c_node(s.node)};")
            else:
                out.append(f"        {s.name} = {c_node(s.node)};")
        for j, (o, sc) in enumerate(zip(br.outputs, br.scales)):
            val = (f"ldexp({o}.hi, {scale_exponent(sc)})" if any(sc) else f"{o}.hi") if o else "0.0"
            out.append(f"        out[{j}] = {val};")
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


def module(k: Kernels, origin: str) -> str:
    """The C source of method ``k`` (it includes ``_runtime.c``)."""
    name = k.module
    row_major = "a00, a01, a10, a11" if k.n == 2 else "a00, a01, a02, a10, ..."
    parts = [
        banner(origin, c=True),
        f"/* {name}: the entries of A (eq. 10) and B (eq. 11) in double-word arithmetic,",
        " * the same operations as the numpy fallback in " + f"{name}.py. */",
        "",
        '#include "_runtime.c"',
        "",
        function(name, "A", k.A, f"A, row-major ({row_major})"),
        function(name, "B", k.B, f"B, row-major ({k.n} x {len(k.samples)})"),
        _integrate(k),
    ]
    return "\n".join(parts)


def _integrate(k: Kernels) -> str:
    """``postint_<name>_times``, ``_integrate1`` and ``_integrate_modes``: A, B and eq. (10) in one call."""
    name = k.module
    S = len(k.samples)
    N = k.n
    params = k.param_names
    inputs = tuple(k.A.inputs)
    if inputs != ("Omega", "dt", "xi", *params):
        raise CodegenError(f"{name}: unexpected inputs {inputs} of the A program")
    nx = len(inputs)
    K = len(k.times)
    pdecl = "".join(f", double {pn}" for pn in params)
    grid = f"{name}_grid"
    point_args = ", ".join(f"x[{i}]" for i in range(nx))
    x1 = ", ".join(["omega * dt", "dt", "xi", *params])
    xm = ", ".join(["0.0", "dt", "0.0", *params])
    y0_decl = ", const double *y2" if N > 2 else ""
    y0_vals = "u0, v0" + "".join(f", y2[{c}]" for c in range(N - 2))
    if k.parametric:
        # a position that depends on the parameters: the block's positions come with each call
        lines = [
            "/* integrate (eq. 10) in one call, see _runtime.c. A step's block of distinct sample",
            f" * times (a callable force) has {K} position(s), t_n + (tnum[k] dt) / tden[k], t_n + tnum[k] dt",
            " * for tden[k] = 0; the sample fractions depend on the parameters, so the caller passes",
            f" * the positions (_step.sample_times). Sample j of a step is number {name}_grid[j] of its",
            f" * block ({K}: the next block's first). */",
            f"static const long {grid}[{S}] = {{{', '.join(str(x) for x in k.offsets)}}};",
            "",
            f"void postint_{name}_times(long n, double dt, const double *tnum, const double *tden, double *t)",
            "{",
            f"    postint_sample_times(n, {K}, tnum, tden, {1 if k.closed else 0}, dt, t);",
            "}",
            "",
        ]
    else:
        lines = [
            "/* integrate (eq. 10) in one call, see _runtime.c. A step's block of distinct sample",
            f" * times (a callable force) has {K} position(s): t_n + (num dt) / den, t_n + num dt for",
            f" * den = 0; sample j of a step is number {name}_grid[j] of its block ({K}: the next block's first). */",
            f"static const double {name}_tnum[{K}] = {{{', '.join(t[0] for t in k.times)}}};",
            f"static const double {name}_tden[{K}] = {{{', '.join(t[1] for t in k.times)}}};",
            f"static const long {grid}[{S}] = {{{', '.join(str(x) for x in k.offsets)}}};",
            "",
            f"void postint_{name}_times(long n, double dt, double *t)",
            "{",
            f"    postint_sample_times(n, {K}, {name}_tnum, {name}_tden, {1 if k.closed else 0}, dt, t);",
            "}",
            "",
        ]
    lines += [
        f"static void {name}_AB_point(const double *x, double *a, double *b)",
        "{",
        f"    {name}_A_point({point_args}, a);",
        f"    {name}_B_point({point_args}, b);",
        "}",
        "",
        f"int postint_{name}_integrate1(long n, double omega, double dt, double xi{pdecl}, const double *f, long sn,",
        f"        int on_grid, double u0, double v0{y0_decl}, double *t, double *U, double *V)",
        "{",
        f"    const double x[{nx}] = {{{x1}}};",
        f"    const double y0[{N}] = {{{y0_vals}}};",
        f"    return postint_integrate1({name}_AB_point, {N}, {S}, {grid}, x, n, f, sn, on_grid, y0, t, U, V);",
        "}",
        "",
        f"int postint_{name}_integrate_modes(long n, long M, const double *omega, double dt, const double *xi{pdecl},",
        "        const double *f, long sn, int on_grid, int modal, double *t, double *U, double *V"
        + (", double *y2)" if N > 2 else ")"),
        "{",
        f"    double x[{nx}] = {{{xm}}};",
        f"    return postint_integrate_modes({name}_AB_point, {N}, {S}, {grid}, x, n, M, omega, xi, f, sn, on_grid, modal,",
        f"                                   t, U, V, {'y2' if N > 2 else 'NULL'});",
        "}",
    ]
    return "\n".join(lines) + "\n"

"""The numpy printer: ``postint_kernels/<name>.py`` of one method.

The module holds the entry kernels (the double-word programs of
:mod:`.program`, one statement per line, ``_dd`` calls in the same order as
the C printer's ``dd_`` calls, so that the numpy fallback and the C
accelerator round identically), the method's ``_SPEC`` for the runtime, and
the public functions of docs/interface.md with their docstrings.
"""

from __future__ import annotations

import json
import math
import pprint

from postint.codegen.method import UNITS, Kernels, banner
from postint.codegen.program import Program, render
from postint.codegen.python_templates import (
    _AMPLIFICATION,
    _DIFFERENCE,
    _DIFFERENCE_NONE,
    _DIFFERENCE_WHY,
    _EPS_CLOSED,
    _EPS_NUMERIC,
    _INTEGRATE,
    _LOAD,
    _MODULE_DOC,
    _RESONANCE,
    _SAMPLES,
    _STARTUP,
    _TRANSFER,
)


def _py_dd(hi: float, lo: float) -> str:
    return f"({hi!r}, {lo!r})"


def py_node(n) -> str:
    return render(n, "_dd.", _py_dd)


def function(name: str, prog: Program, doc: str) -> str:
    """``def name(Omega, dt, ..., small)`` returning the entries (doubles) as a tuple."""
    args = ", ".join(prog.inputs)
    out = [f"def {name}({args}, small):", f'    """{doc}"""']
    if prog.constants:
        out.append("    # double-word constants (hi, lo): each exact value rounded once")
        out += [f"    #   {text} = ({hi!r}, {lo!r})" for text, hi, lo in prog.constants]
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
        for x in br.exponents():
            out.append(f"{ind}_x{x} = _dd.expo({x})  # {x} = _m{x} * 2**_x{x}")
        for s in br.stmts:
            if s.comment:
                out.append(f"{ind}# {s.comment}")
            out.append(f"{ind}{s.name} = {py_node(s.node)}")
        vals = [_py_out(o, sc) for o, sc in zip(br.outputs, br.scales)]
        out.append(f"{ind}return ({', '.join(vals)}{',' if len(vals) == 1 else ''})")
    return "\n".join(out) + "\n"


def scale_exponent(sc: tuple) -> str:
    """The power of two ``p * _xOmega + k * _xdt`` of an output's scale ``(p, k)``."""
    terms = [f"{e} * _x{x}" if e != 1 else f"_x{x}" for x, e in zip(("Omega", "dt"), sc) if e]
    return " + ".join(terms)


def _py_out(o, sc) -> str:
    if not o:
        return "0.0 * Omega"
    return f"_dd.ldexp({o}[0], {scale_exponent(sc)})" if any(sc) else f"{o}[0]"




def _samples_text(k: Kernels) -> str:
    """The samples as written, e.g. ``(0, gamma, 1)``, for docstrings."""
    return _tuple(k.sample_text)


def _rounded_text(k: Kernels) -> str:
    if k.parametric:
        return (
            f" at the parameter defaults; the samples are ``{_samples_text(k)}``:\n"
            "``samples(**params)`` gives them at other parameter values, and ``integrate``,\n"
            "``load_matrix`` and ``transfer_ratio`` use those of the parameters passed"
        )
    return "" if k.samples_exact else ", each the double nearest to the exact fraction"


def _samples_function(k: Kernels) -> str:
    """``_samples(*params)``: the sample fractions in floats (elementwise on arrays)."""
    vals = [code if code is not None else lit for code, lit in zip(k.sample_code, k.samples)]
    return "\n".join([
        f"def _samples({', '.join(k.param_names)}):",
        f'    """The sample fractions ``{_samples_text(k)}`` at these parameters (floats, or arrays elementwise)."""',
        f"    return {_tuple(vals)}",
    ]) + "\n"


def _states_text(states) -> tuple:
    """``(y, y with units)`` as docstring text."""
    y = "[" + ", ".join(states) + "]"
    yunits = "[" + ", ".join(f"{s} ({UNITS[s.partition('_')[0]]})" for s in states) + "]"
    return y, yunits


def _difference_states(states) -> tuple:
    """The difference form's states as text: ``u_2`` -> ``(u - 2 u_1 + u_2)/dt**2``."""
    out = []
    for q in states:
        base, _, lag = q.partition("_")
        if not lag:
            out.append(q)
            continue
        k = int(lag)
        terms = ""
        for j in range(k + 1):
            c = math.comb(k, j)
            name = base if j == 0 else f"{base}_{j}"
            coef = f"{c} " if c != 1 else ""
            terms += (name if j == 0 else (" - " if j % 2 else " + ") + coef + name)
        out.append(f"({terms})/dt" + (f"**{k}" if k > 1 else ""))
    return tuple(out)


def _rows_text(k: Kernels) -> tuple:
    if k.n == 2:
        arows = "``[[A_uu, A_uv], [A_vu, A_vv]]``"
    else:
        arows = "``A[i, j]``, the new state i per unit of state j, over the states"
    units = {"u": "s**2", "v": "s", "a": "dimensionless"}
    what = {"u": "displacement", "v": "velocity", "a": "acceleration"}
    parts = []
    for i, s in enumerate(k.states):
        base, _, lag = s.partition("_")
        w = what[base] + (f", {lag} step{'s' if lag != '1' else ''} back" if lag else "")
        parts.append(f"row {i} ({w}) in {units[base]}" if units[base] != "dimensionless" else f"row {i} ({w}) dimensionless")
    brows = "Per unit force per unit mass: " + ", ".join(parts) + "."
    return arows, brows


def matrix_form_constant(entry: dict) -> str:
    """``MATRIX_FORM``: the record's ``matrix_form`` entry as a Python literal (exact strings;
    ``pprint`` with sorted keys, deterministic)."""
    return "MATRIX_FORM = " + pprint.pformat(entry, width=110, sort_dicts=True) + "\n"


def opensees_constant(entry: dict | None) -> str:
    """``OPENSEES``: the method's OpenSees integrator (:mod:`postint.symbolic.methods.opensees`) as a
    Python literal, keys in a fixed order."""
    if entry is None:
        return "OPENSEES = None"
    q = json.dumps
    args = "(" + ", ".join(q(a) for a in entry["args"]) + ("," if len(entry["args"]) == 1 else "") + ")"
    member = "None" if entry["member"] is None else (
        "{" + ", ".join(f"{q(k)}: {q(v)}" for k, v in entry["member"].items()) + "}")
    return (f'OPENSEES = {{"integrator": {q(entry["integrator"])}, "args": {args}, '
            f'"substeps": {entry["substeps"]}, "member": {member}}}')


def module(k: Kernels, origin: str, matrix_form: dict | None = None) -> str:
    """The numpy module of method ``k`` (with ``MATRIX_FORM`` when ``matrix_form`` is given)."""
    params = k.param_names
    eqs = k.equations
    nS = len(k.samples)
    defaults = {p.name: p.default for p in k.params}
    kw = "".join(f", {pn}={defaults[pn]}" for pn in params)
    kw_pos = (", *" + kw) if params else ""
    pcall = "".join(f"{pn}, " for pn in params)
    pshape = "".join(f", {pn}" for pn in params)
    pnames = "".join(f", {pn}" for pn in params)
    pnames_quoted = "".join(f", ``{pn}``" for pn in params)

    def pdoc_of(kind):
        out = []
        for p in k.params:
            doc = p.doc or f"the parameter {p.name} of {k.name}"
            out.append(f"    {p.name} : {kind}, optional\n        {doc}; in {p.text} (default {p.default}).\n")
        return "".join(out)

    ystate, yunits = _states_text(k.states)
    arows, brows = _rows_text(k)
    if k.n == 2:
        y0, y0doc = "[u0, v0]", ""
    elif tuple(k.states) == ("u", "v", "a"):
        y0 = "[u0, v0, a0]"
        y0doc = (
            "\n    ``a0 = f(0) - 2 xi omega v0 - omega**2 u0``: equilibrium at ``t = 0`` (``f(0)`` is the\n"
            "    force sample at 0 of the first step). The acceleration is carried, not returned.\n"
        )
    else:
        y0 = "[" + ", ".join(["u0", "v0"] + ["a0" if q == "a" else "0" for q in k.states[2:]]) + "]"
        y0doc = (
            ("\n    ``a0 = f(0) - 2 xi omega v0 - omega**2 u0``: equilibrium at ``t = 0`` (``f(0)`` is the\n"
             "    force sample at 0 of the first step)." if "a" in k.states else "")
            + "\n    The history states start at 0 and are carried, not returned"
            + (": the first " + " then ".join(f"{st[2]} step{'s' if st[2] > 1 else ''} ({st[3]})" for st in k.startup)
               + " are the start-up's (``_startup*``), after which the method's own step reads its history.\n"
               if k.startup else ".\n")
        )
    if k.resonance is not None:
        eps_how, eps_range = _EPS_CLOSED
    else:
        eps_how, eps_range = _EPS_NUMERIC
        eps_range = eps_range.format(why=k.resonance_why)
    if k.parametric:
        at_samples = "``t_n + c * dt``, ``c = samples(**params)``"
        tr_note = (
            "\n    The load's samples ``r_j = exp(i Omega eps c_j)`` (eq. 27) are at ``c = samples(**params)``\n"
            "    of the parameters passed (elementwise for array parameters).\n"
        )
    else:
        at_samples, tr_note = "``t_n + SAMPLES * dt``", ""
    fmt = dict(
        at_samples=at_samples, tr_note=tr_note, samples_expr=_samples_text(k),
        kw=kw, kw_pos=kw_pos, pcall=pcall, pshape=pshape, pnames=pnames, pnames_quoted=pnames_quoted,
        pdoc=pdoc_of("array_like"), pdoc_int=pdoc_of("float"), nS=nS, n=k.n, eqA=eqs["A"], eqB=eqs["B"],
        eqS=eqs["samples"], eqE=eqs["eps"], arows=arows, brows=brows, yunits=yunits, y0=y0, y0doc=y0doc,
        acting=" acting on" if k.n == 2 else "",
        eps_how=eps_how, eps_range=eps_range,
        dstates="[" + ", ".join(_difference_states(k.states)) + "]" if k.difference else ystate,
        dwhy=_DIFFERENCE_WHY if k.difference else _DIFFERENCE_NONE,
    )
    out = [banner(origin)]
    out.append(
        _MODULE_DOC.format(
            title=k.description[:1].upper() + k.description[1:],
            eqA=eqs["A"],
            eqB=eqs["B"],
            eqS=eqs["samples"],
            erratum=k.note,
            ystate=ystate,
            rounded=_rounded_text(k),
        )
    )
    subs = "".join(f", {lib}" for _, _, lib, _ in k.reparams)
    out.append(f"from __future__ import annotations\n\nfrom . import _checks, _dd, _frequency, _step{subs}\n")
    out.append(
        '__all__ = ["STATES", "SAMPLES", "PARAMS", "OPENSEES", ' + ('"MATRIX_FORM", ' if matrix_form is not None else "")
        + '"amplification", "load_matrix", "startup_matrices", "difference_form", "integrate", "transfer_ratio", '
        + '"resonance_eps"'
        + (', "samples"' if k.parametric else "") + "]\n"
    )
    out.append("#: the state labels: displacement, velocity (and acceleration)" if not k.startup and all("_" not in q for q in k.states)
               else "#: the state labels: displacement, velocity, then acceleration and history (u_1: u one step back)")
    out.append(f"STATES = ({', '.join(repr(s) for s in k.states)})")
    at_defaults = ", at the parameter defaults (see samples)" if k.parametric else ""
    out.append(f"#: forcing sample times within a step, fractions of dt ({eqs['samples']}){at_defaults}")
    out.append(f"SAMPLES = ({', '.join(k.samples)}{',' if nS == 1 else ''})")
    out.append("#: the method's parameters and their defaults")
    out.append("PARAMS = {" + ", ".join(f'"{pn}": {defaults[pn]}' for pn in params) + "}")
    out.append("#: the OpenSees integrator this method is: its arguments in OpenSees' order as expressions in the")
    out.append("#: parameters, analyze(1, dt / substeps) calls per step, the member where it holds (None: all);")
    out.append("#: None where OpenSees has no counterpart (docs/interface.md)")
    out.append(opensees_constant(k.opensees))
    if matrix_form is not None:
        out.append("#: the step for M u'' + C u' + K u = p(t) (eq. 1): its block coefficients in M, dt C, dt**2 K,")
        out.append("#: exact strings, and how it is solved (postint.symbolic.matrix_form; read by postint.mdof.solve_direct)")
        out.append(matrix_form_constant(matrix_form).rstrip("\n"))
    out.append("")
    out.append("")
    out.append(function("_A", k.A, f"Entries of A (eq. 10), row-major ({k.n} x {k.n}), at 1-D float inputs; ``small``: all Omega <= 1."))
    out.append("")
    out.append(function("_B", k.B, f"Entries of B (eq. 11), row-major ({k.n} x {nS}); as :func:`_A`."))
    for i, (pa, pb, steps, doc) in enumerate(k.startup):
        out.append("")
        out.append(function(f"_startup{i}_A", pa, f"Entries of A of start-up step {i} ({doc}, taken {steps} times); as :func:`_A`."))
        out.append("")
        out.append(function(f"_startup{i}_B", pb, f"Entries of B of start-up step {i}; as :func:`_A`."))
    if k.difference:
        out.append("")
        out.append(function("_difference_A", k.difference[0], "Entries of A of the difference form (``difference_form``); as :func:`_A`."))
        out.append("")
        out.append(function("_difference_B", k.difference[1], "Entries of B of the difference form; as :func:`_A`."))
    if k.parametric:
        out.append("")
        out.append(_samples_function(k))
    if k.resonance is not None:
        out.append("")
        out.append(function("_resonance", k.resonance, f"``(s, R, a)``, ``b = s*sqrt(R)``, of {eqs['eps']}; times w**K for Omega > 1."))
    out.append("")
    out.append(_spec(k))
    if k.reparams:
        out.append(_reparams(k))
    templates = (_AMPLIFICATION, _LOAD, _STARTUP, _DIFFERENCE, _INTEGRATE, _TRANSFER, _RESONANCE) + ((_SAMPLES,) if k.parametric else ())
    for tpl in templates:
        out.append("")
        text = tpl.format(**fmt)
        if k.reparams:
            text = _with_reparams(k, text)
        out.append(text)
    return "\n".join(out).rstrip("\n") + "\n"


def _reparams(k: Kernels) -> str:
    """The reparametrisations (e.g. generalized-alpha's ``rho_inf``): each the module of its own
    kernels, derived exactly in its parameters, registered on ``_SPEC`` with their ranges."""
    lines = []
    for name, specs, lib, _doc in k.reparams:
        qs = ", ".join(
            f'_checks.Param("{q.name}", {q.default}, {q.lo}, {q.lo_strict}, {q.hi}, {q.hi_strict}, "{q.text}")' for q in specs
        )
        lines.append(f"#: {', '.join(q.name for q in specs)}: the kernels of module {lib}, derived in these parameters")
        lines.append(f'_SPEC.reparams["{name}"] = (({qs},), {lib})')
    return "\n".join(lines) + "\n"


def _call_args(signature: str, own: tuple) -> str:
    """The arguments that pass a function's own arguments on (``signature``: between its
    parentheses), without the method's parameters ``own`` and ``**unknown``."""
    out, keyword = [], False
    for part in (x.strip() for x in signature.split(",")):
        if part == "*":
            keyword = True
            continue
        if part.startswith("**"):
            continue
        if part.startswith("*"):
            keyword = True
        name = part.split("=")[0].strip()
        if name in own:
            continue
        out.append(f"{name}={name}" if keyword else name)
    return ", ".join(out + ["**unknown"])


def _with_reparams(k: Kernels, text: str) -> str:
    """A public function whose unknown keywords may be a reparametrisation's parameters: then
    the same function of that reparametrisation's module answers."""
    import re

    pcall = ", ".join(k.param_names)
    sig = re.match(r"def \w+\((.*)\):\n", text).group(1)
    passed = _call_args(sig, k.param_names)

    def repl(m):
        fn = m.group(1)
        return (
            "    if unknown:\n"
            f"        via = _checks.reparametrisation(_SPEC, \"{fn}\", unknown, ({pcall},))\n"
            f"        return via.{fn}({passed})\n"
        )

    text = re.sub(r'    if unknown:\n        _checks\.unknown_keywords\(_SPEC, "(\w+)", unknown\)\n', repl, text)
    names = ", ".join(f"``{q.name}``" for _, specs, _, _ in k.reparams for q in specs)
    return text.replace(
        "        (overflow); an unknown keyword (TypeError).",
        f"        (overflow); an unknown keyword (TypeError). Instead of {', '.join(f'``{n}``' for n in k.param_names)},\n"
        f"        {names} may be given (see ``_SPEC.reparams``); not both.",
    )


def _tuple(items) -> str:
    items = list(items)
    return "(" + ", ".join(items) + ("," if len(items) == 1 else "") + ")"


def _spec(k: Kernels) -> str:
    """``_SPEC``: what the runtime needs, see ``_step.Spec``."""
    params = [
        f'_checks.Param("{p.name}", {p.default}, {p.lo}, {p.lo_strict}, {p.hi}, {p.hi_strict}, "{p.text}")'
        for p in k.params
    ]
    lines = [
        "#: the block of distinct sample times per step, the samples' offsets in it, the",
        "#: parameters' admissible ranges (see _step.Spec)",
        "_SPEC = _step.Spec(",
        f'    "{k.name}",',
        "    STATES,",
        "    SAMPLES,",
        f"    {_tuple(_tuple(t) for t in k.times)},",
        f"    {_tuple(str(o) for o in k.offsets)},",
        *(["    ("] + [f"        {x}," for x in params] + ["    ),"] if params else ["    (),"]),
        "    _A,",
        "    _B,",
        f"    {'_resonance' if k.resonance is not None else 'None'},",
        *(["    _samples,"] if k.parametric else []),
        *([f'    lib="{k.lib}",'] if k.lib else []),
        *([f"    startup={_tuple(f'(_startup{i}_A, _startup{i}_B, {st[2]})' for i, st in enumerate(k.startup))},"]
          if k.startup else []),
        *(["    difference=(_difference_A, _difference_B),"] if k.difference else []),
        ")",
    ]
    return "\n".join(lines) + "\n"

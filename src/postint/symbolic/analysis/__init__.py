"""Accuracy and frequency-domain analysis of a derived scheme: the record keys (section 4).

``analyse(d)`` returns the keys of ``generated/derived/<method>.json`` beyond
``A``, ``B`` and ``samples`` (docs/interface.md), computed exactly by
:mod:`postint.symbolic.analysis.accuracy` (section 4, Tables 1-2: the LTE and the order; stability and
the spectral radius in :mod:`.stability` (two states: the Schur-Cohn windows and one-parameter stable
sets of :mod:`.two_state`), adr and rpe in :mod:`.adr_rpe`, both also reached through ``accuracy``) and
:mod:`postint.symbolic.analysis.frequency` (eqs. 25-33); ``tex(d, results)`` their LaTeX. Every expression is written
with :func:`postint.symbolic.records.expr_text` (``sympy.sstr``), deterministic.

Contract keys: ``unconditionally_stable``, ``lte_homogeneous``,
``lte_particular``, ``adr``, ``rpe``, ``resonance_polynomial``,
``resonance_eps``, ``eps_series``. For a method with free parameters
``unconditionally_stable`` is ``true`` where every admissible member (the
parameters' ranges) is proved stable (HHT on ``[-1/3, 0]``, rho_inf-Bathe on its
box), ``false`` where an admissible member is proved unstable (the symbolic Newmark
family at ``gamma < 1/2``), and ``null`` where neither is proved
(:mod:`.admissible`); ``stability_conditions`` says for which members.
The LTE and adr/rpe of such a method are its generic leading terms (they may
vanish for special parameter values; ``order_conditions`` lists those).
Extra keys:

``order``
    the order of accuracy ``k``, ``tau = O(dt**(k+1))`` (generic parameters).
``order_u``
    the order of ``u`` alone (its characteristic recurrence, generic parameters): ``>= order``;
    higher where ``v`` limits ``order`` (a leapfrog form's backward-difference velocity).
``order_conditions``
    methods with parameters: ``[{"order": k, "solutions": [{param: value}]}]``,
    up to the first order no parameter choice reaches (Newmark: order 2 iff
    ``gamma = 1/2``, order 3 never).
``stability_conditions``, ``stability_conditions_exact``, ``stability_conditions_kind``
    the parameter conditions for unconditional stability (all must hold; an
    entry may be an ``Or``), whether they are necessary as well as
    sufficient, and which they are: ``"necessary and sufficient"``,
    ``"sufficient"`` or ``"necessary"``. Two states: Schur-Cohn on eqs.
    (28)-(29); one parameter and more states: the family's exact stable set
    (:mod:`.family_stability`); several parameters and a cubic factor:
    Routh-Hurwitz after ``x = (1 + z)/(1 - z)`` (necessary, and sufficient
    where certified: generalized-alpha).
``reparametrised_stability``
    methods with a one-parameter reparametrisation (generalized-alpha's
    ``rho_inf``): ``{name: {"unconditionally_stable", "stability_conditions",
    "stability_conditions_kind", "stability_method"}}`` in its parameter.
``stability_limit``
    the largest ``Omega`` with ``rho(A) <= 1`` (``"oo"`` if unconditional;
    ``null`` for a method with parameters).
``stability_method``
    how ``unconditionally_stable`` was decided: exact Schur-Cohn conditions,
    or (where those cannot decide) the dense 30-digit sweep of ``rho(A)``.
``spectral_radius``, ``spectral_radius_infinity``
    ``rho(A)`` (undamped) in ``Omega`` and its limit as ``Omega -> oo``.
``adr_damped``, ``rpe_damped``
    leading terms in ``Omega`` of ``xibar - xi`` and ``Tbar_d/T_d - 1`` for
    ``0 <= xi < 1``, coefficients in ``xi``.
``resonance_eps_args``
    ``{"b": ..., "a": ...}`` with ``eps = atan2(b, a)/Omega``.
``resonance_shift``
    the leading term of ``1 - eps`` (the remark after eq. 33).
``transfer``
    ``{"H_u": ..., "H_v": ..., "ratio": ...}`` of eq. (27) and ``H_u/H_u*``
    (eq. 25), undamped, in ``Omega``, ``eps``, ``dt`` (``eps = nu/omega``,
    which ``postint.symbolic.symbols.parse`` reads).
``order_definition``
    how ``order`` is measured: two states, the one-step LTE of ``u`` and
    ``v``; more states, the characteristic recurrence of ``u`` and ``v``.
``stability_windows``
    stable intervals ``[lo, hi]`` of ``Omega`` beyond ``stability_limit``
    (``[]`` if none, ``null`` where not computed: families).
``spurious_roots``
    the ``n - 2`` roots besides the principal pair: ``count``, the exact
    cofactor ``factor`` (or ``null``), their values ``at_zero``, the largest
    spurious ``modulus`` in ``Omega`` and its limit ``modulus_infinity`` where
    exact, and for three states without an exact factor the root's ``series``.
``resonance_eps_note``
    present when ``resonance_eps`` and ``resonance_eps_args`` are ``null``:
    the principal roots split off only as power series, no closed form.

A three-state method (``u, v, a``) has ``a`` rows in ``lte_homogeneous`` and
``lte_particular`` (exact state ``a = u''``); its adr, rpe and eps are those of
the principal roots.
"""

from __future__ import annotations

import time
from contextlib import contextmanager

import sympy as sp

from postint.symbolic.analysis import accuracy, characteristic, frequency, identity
from postint.symbolic import symbols as S
from postint.symbolic.records import expr_text

#: the keys of the public interface (docs/interface.md), in the order they are documented
CONTRACT_KEYS = (
    "unconditionally_stable",
    "lte_homogeneous",
    "lte_particular",
    "adr",
    "rpe",
    "resonance_polynomial",
    "resonance_eps",
    "eps_series",
)


def _term(coeff, power) -> dict:
    return {"coefficient": expr_text(coeff), "power": None if power is None else int(power)}


def _maybe(expr):
    return None if expr is None else expr_text(expr)


def _lte(entry: dict) -> dict:
    return {q: _term(*entry[q]) for q in entry}


def _spurious(d) -> dict:
    sr = characteristic.spurious_roots(d)
    out = {
        "count": int(sr["count"]),
        "factor": _maybe(sr["factor"]),
        "at_zero": [expr_text(r) for r in sr["at_zero"]],
        "modulus": _maybe(sr["modulus"]),
        "modulus_infinity": _maybe(sr["modulus_infinity"]),
        "series": None if sr["series"] is None else {"expression": expr_text(sr["series"]), "order": int(sr["series_order"])},
    }
    return out


def _yes_no(v) -> str:
    return "not decided" if v is None else ("yes" if v else "no")


def _flag(v):
    """A stability flag for the record: true, false, or null (a family not decided either way)."""
    return None if v is None else bool(v)


def _windows(stab: dict):
    if stab.get("windows") is None:
        return None
    return [[expr_text(lo), expr_text(hi)] for lo, hi in stab["windows"]]


@contextmanager
def _timed(times: dict, part: str):
    """Add the seconds of the block to ``times["analysis.<part>"]`` (a part pays for what it computes first)."""
    t0 = time.perf_counter()
    try:
        yield
    finally:
        key = f"analysis.{part}"
        times[key] = times.get(key, 0.0) + time.perf_counter() - t0


def analyse(d, timings: dict | None = None) -> dict:
    """The accuracy and frequency-domain record of one derived scheme.

    Parameters
    ----------
    d : postint.symbolic.methods.postintegration.DerivedMethod
    timings : dict, optional
        receives the seconds of each part (``analysis.stability``, ...).

    Returns
    -------
    dict
        JSON-ready (strings, ints, bools, None): the contract keys and the
        extra keys listed in the module docstring.
    """
    times = timings if timings is not None else {}
    with _timed(times, "stability"):
        stab = accuracy.stability(d)
    with _timed(times, "lte"):
        hom, part = accuracy.lte_homogeneous(d), accuracy.lte_particular(d)
    with _timed(times, "order"):
        order = accuracy.order_of_accuracy(d)
        order_u = accuracy.displacement_order(d)
    with _timed(times, "eps"):
        try:
            b, a = frequency.resonance_eps_args(d)
            eps_note = None
        except NotImplementedError:
            b = a = None
            eps_note = frequency.NO_CLOSED_FORM
        series, k = frequency.eps_series(d)
        shift = sp.expand(1 - series)
        shift_power = int(sp.Poly(shift, S.Omega).monoms()[-1][0])
        shift_coeff = sp.factor(shift / S.Omega**shift_power)
        resonance_eps = None if b is None else expr_text(frequency.resonance_eps(d))
        resonance_polynomial = expr_text(frequency.resonance_polynomial(d))
    with _timed(times, "transfer"):
        Hu, Hv = frequency.transfer_functions(d)
        transfer = {"H_u": expr_text(Hu), "H_v": expr_text(Hv), "ratio": expr_text(frequency.transfer_ratio(d))}
    with _timed(times, "adr_rpe"):
        adr, rpe = _term(*accuracy.adr(d)), _term(*accuracy.rpe(d))
    with _timed(times, "adr_rpe_damped"):
        adr_damped, rpe_damped = _term(*accuracy.adr_damped(d)), _term(*accuracy.rpe_damped(d))
    out = {
        "unconditionally_stable": _flag(stab["unconditionally_stable"]),
        "lte_homogeneous": _lte(hom),
        "lte_particular": _lte(part),
        "adr": adr,
        "rpe": rpe,
        "resonance_polynomial": resonance_polynomial,
        "resonance_eps": resonance_eps,
        "eps_series": {"expression": expr_text(series), "order": int(k)},
        # extra keys
        "order": int(order),
        "order_u": int(order_u),
        "stability_conditions": [expr_text(c) for c in stab["conditions"]],
        "stability_conditions_exact": bool(stab["exact"]),
        "stability_conditions_kind": stab.get("kind", "necessary and sufficient"),
        "stability_limit": None if stab["stability_limit"] is None else expr_text(stab["stability_limit"]),
        "stability_method": stab["method"],
        "spectral_radius": _maybe(stab["spectral_radius"]),
        "spectral_radius_infinity": _maybe(stab["spectral_radius_infinity"]),
        "adr_damped": adr_damped,
        "rpe_damped": rpe_damped,
        "resonance_eps_args": None if b is None else {"b": expr_text(b), "a": expr_text(a)},
        "resonance_shift": _term(shift_coeff, shift_power),
        "transfer": transfer,
    }
    with _timed(times, "order"):
        out["order_definition"] = accuracy.order_definition(d)
    with _timed(times, "same_as"):
        out["same_as"] = identity.same_as(d)
    out["stability_windows"] = _windows(stab)
    with _timed(times, "spurious"):
        out["spurious_roots"] = _spurious(d)
    if eps_note is not None:
        out["resonance_eps_note"] = eps_note
    if d.reparametrisations:
        with _timed(times, "reparametrised"):
            out["reparametrised_stability"] = {
                name: {
                    "unconditionally_stable": _flag(e["unconditionally_stable"]),
                    "stability_conditions": [expr_text(c) for c in e["conditions"]],
                    "stability_conditions_kind": e["kind"],
                    "stability_method": e["method"],
                }
                for name, e in accuracy.reparametrised_stability(d)
            }
    if d.params:
        with _timed(times, "order_conditions"):
            out["order_conditions"] = [
                {"order": int(kk), "solutions": [{p.name: expr_text(v) for p, v in sol.items()} for sol in sols]}
                for kk, sols in accuracy.order_conditions(d)
            ]
    return out


# --- LaTeX ---------------------------------------------------------------------


def tex(d, results: dict) -> str:
    """LaTeX of the results: Tables 1-2 in the paper's layout, eqs. (28)-(33), stability.

    Parameters
    ----------
    d : the derived scheme; results : the dict :func:`analyse` returned.
    """
    r = results
    L = sp.latex
    DT, OM = r"\Delta t", r"\Omega"

    def cell(entry, var):
        c = L(S.parse(entry["coefficient"]))
        p = "" if entry["power"] is None else f"${var}^{{{entry['power']}}}$"
        return f"${c}$ & {p}"

    names = {"u": "Displacement", "v": "Velocity", "a": "Acceleration"}

    def rows(part):
        return [f"{names[q]} & {cell(r[part][q], DT)} \\\\" for q in r[part]]

    lines = [
        f"% {d.name}: accuracy of the homogeneous solution (Table 1)",
        r"\begin{tabular}{lll}",
        r" & Coefficient & Order \\ \hline",
        *rows("lte_homogeneous"),
        f"adr & {cell(r['adr'], OM)} \\\\",
        f"rpe & {cell(r['rpe'], OM)} \\\\",
        r"\end{tabular}",
        "",
        f"% {d.name}: local truncation error of the particular solution, f = exp(i nu t) (Table 2)",
        r"\begin{tabular}{lll}",
        r" & Coefficient & Order \\ \hline",
        *rows("lte_particular"),
        r"\end{tabular}",
        "",
        f"% {d.name}: damped counterparts (0 <= xi < 1): xibar - xi and Tbar_d/T_d - 1",
        r"\begin{align}",
        r"\bar\xi - \xi &\approx " + L(S.parse(r["adr_damped"]["coefficient"])) + rf"\,\Omega^{{{r['adr_damped']['power']}}} \\",
        r"\bar T_d/T_d - 1 &\approx " + L(S.parse(r["rpe_damped"]["coefficient"])) + rf"\,\Omega^{{{r['rpe_damped']['power']}}}",
        r"\end{align}",
        "",
        f"% {d.name}: spurious resonance (eqs. 28-33), x = exp(i Omega eps)",
        r"\begin{align}",
        L(S.parse(r["resonance_polynomial"])) + r" &= 0 \\",
        *([] if r["resonance_eps_args"] is None else [
            r"\varepsilon &= \frac{1}{\Omega}\arctan\left(" + L(S.parse(r["resonance_eps_args"]["b"])) + ", "
            + L(S.parse(r["resonance_eps_args"]["a"])) + r"\right) \\"]),
        r"\varepsilon &= " + L(S.parse(r["eps_series"]["expression"])) + rf" + o(\Omega^{{{r['eps_series']['order']}}})",
        r"\end{align}",
        "",
        f"% {d.name}: stability (undamped) and order",
        r"\begin{align}",
        *([] if r["spectral_radius"] is None and r["spurious_roots"]["count"] else
          [r"\rho(\mathbf{A}) &= " + L(S.parse(r["spectral_radius"] or "nan")) + r" \\"]),
        r"\lim_{\Omega\to\infty}\rho(\mathbf{A}) &= " + L(S.parse(r["spectral_radius_infinity"] or "nan")),
        r"\end{align}",
        f"% unconditionally stable: {_yes_no(r['unconditionally_stable'])}"
        + (f"; stable for Omega <= {r['stability_limit']}" if r["stability_limit"] not in (None, "oo") else "")
        + f"; order of accuracy {r['order']}",
    ]
    if r.get("stability_windows"):
        lines.append("% stable again for Omega in " + ", ".join(f"[{lo}, {hi}]" for lo, hi in r["stability_windows"]))
    sr = r.get("spurious_roots") or {"count": 0}
    if sr["count"]:
        lines.append(f"% order of accuracy: {r['order_definition']}")
        lines.append(
            f"% {sr['count']} spurious root(s): at Omega = 0 {', '.join(sr['at_zero'])}"
            + (f"; factor {sr['factor']}" if sr["factor"] else "")
            + (f"; modulus as Omega -> oo {sr['modulus_infinity']}" if sr["modulus_infinity"] else "")
            + (f"; series {sr['series']['expression']} + o(Omega**{sr['series']['order']})" if sr["series"] else "")
        )
    if r.get("resonance_eps_note"):
        lines.append(f"% eps(Omega): {r['resonance_eps_note']}")
    if r["stability_conditions"]:
        conds = r", \quad ".join(L(S.parse(c)) for c in r["stability_conditions"])
        lines += [
            "% unconditionally stable iff (Schur-Cohn conditions on eqs. 28-29):",
            r"\begin{equation}",
            conds,
            r"\end{equation}",
        ]
    for oc in r.get("order_conditions", []):
        sols = "; ".join(", ".join(f"{k} = {v}" for k, v in s.items()) or "any" for s in oc["solutions"]) or "none"
        lines.append(f"% order {oc['order']}: {sols}")
    return "\n".join(lines) + "\n"

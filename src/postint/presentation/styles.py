"""One label and one plot style per method, for every figure and table of the run side.

:data:`KNOWN` holds the methods the report and the benchmarks name: the
registry's methods with the paper's line styles (solid for PI3, "higher
order"; dashed for the trapezoidal rule, Figures 1-6), the parameter choices
the work-precision comparison runs (``newmark_dissipative``, ``fox_goodwin``)
and the ``solve_ivp`` solvers it compares with. A method not listed (a new
registry entry) still gets both: its label is its derived record's
description, its colour, line style and marker come from a fixed cycle
indexed by a checksum of its name, so the same name always looks the same and
a new method appears in the figures without an edit here.

No matplotlib here: a style is plain keyword arguments for ``ax.plot``.
"""

from __future__ import annotations

import zlib
from dataclasses import dataclass

from postint.numeric import method_facts


@dataclass(frozen=True)
class Style:
    """How a method is named and drawn.

    Attributes
    ----------
    label : legend and table text.
    short : compact text (inside a panel).
    color, linestyle, marker : matplotlib's.
    """

    label: str
    short: str
    color: str
    linestyle: str
    marker: str

    def plot(self) -> dict:
        """Keyword arguments of ``ax.plot``: label, colour, line style (no marker: most curves are dense)."""
        return {"label": self.label, "color": self.color, "linestyle": self.linestyle}


KNOWN: dict[str, Style] = {
    "pi3": Style("PI3 (higher order)", "PI3", "C0", "-", "o"),
    "trapezoidal": Style("trapezoidal rule", "trap.", "C3", "--", "s"),
    "linear_acceleration": Style("linear acceleration", "lin. acc.", "C2", "-.", "^"),
    "newmark": Style("Newmark", "Newmark", "C4", ":", "v"),
    # Newmark members the work-precision comparison runs by name
    "newmark_dissipative": Style("Newmark (gamma 0.6, beta 0.3025)", "Newmark 0.6", "C4", ":", "v"),
    "fox_goodwin": Style("Fox-Goodwin (beta 1/12)", "Fox-Goodwin", "C1", "-", "D"),
    "generalized_alpha_08": Style("generalized-alpha (rho_inf 0.8)", "gen.-alpha 0.8", "C8", "-", "P"),
    "hht_01": Style("HHT (alpha -0.1)", "HHT -0.1", "C9", "-.", "X"),
    # the registry's other methods, each a colour and line style no other method here has
    "generalized_alpha": Style("generalized-alpha", "gen.-alpha", "C8", "--", "P"),
    "hht": Style("HHT", "HHT", "C9", "--", "X"),
    "wbz": Style("WBZ (Bossak)", "WBZ", "navy", "-.", "h"),
    "bathe": Style("rho_inf-Bathe", "Bathe", "C1", "--", "*"),
    "central_difference": Style("central difference", "c. diff.", "k", ":", "d"),
    "quintic_lobatto4": Style("quintic Hermite x 4-point Gauss-Lobatto", "quintic GL4", "C5", "-", "p"),
    "cubic_gl2": Style("cubic Hermite x 2-point Gauss-Legendre", "cubic GL2", "C6", "-.", "<"),
    "houbolt": Style("Houbolt", "Houbolt", "C7", "-.", ">"),
    "park_lms3": Style("Park (3-step LMS)", "Park", "C6", ":", "d"),
    "backward_euler": Style("backward Euler (OpenSees)", "b. Euler", "C2", ":", "<"),
    # the Pade members (Song, Eisentraeger & Zhang): one colour, a line style per order; pade_22 is PI3's step
    "pade_22": Style("Pade [2/2] (= PI3's step)", "Pade 22", "C0", ":", "o"),
    "pade_33": Style("Pade [3/3]", "Pade 33", "C3", "-", "s"),
    "pade_44": Style("Pade [4/4]", "Pade 44", "C3", "-.", "D"),
    "pade_55": Style("Pade [5/5]", "Pade 55", "darkred", "-", "^"),
    "pade_mixed_22": Style("Pade mixed [1/2]-[2/2]", "Pade mixed 22", "C3", ":", "v"),
    "pade_mixed_33": Style("Pade mixed [2/3]-[3/3]", "Pade mixed 33", "darkred", ":", "v"),
    "pade_mixed_44": Style("Pade mixed [3/4]-[4/4]", "Pade mixed 44", "darkred", "-.", "v"),
    # OpenSees' integrators (each a colour and line style none of the above has)
    "newmark_explicit": Style("explicit Newmark (OpenSees)", "Newmark expl.", "C4", "-.", "v"),
    "hht_explicit": Style("explicit HHT (OpenSees)", "HHT expl.", "C9", ":", "X"),
    "central_difference_no_damping": Style("central difference, no damping (OpenSees)", "c. diff. no damp.",
                                           "k", "-", "d"),
    "hht_generalized": Style("HHT generalized (OpenSees)", "HHT gen.", "C8", ":", "P"),
    "alpha_os": Style("alpha-OS (OpenSees)", "alpha-OS", "C9", "-", "h"),
    "alpha_os_generalized": Style("generalized alpha-OS (OpenSees)", "alpha-OS gen.", "C8", "-.", "h"),
    "trbdf2": Style("TR-BDF2 (OpenSees)", "TR-BDF2", "C1", ":", "*"),
    "trbdf3": Style("TR-BDF3 (OpenSees)", "TR-BDF3", "C1", "-.", "*"),
    "collocation": Style("collocation (OpenSees)", "colloc.", "C5", ":", "s"),
    "wilson_theta": Style("Wilson theta (OpenSees)", "Wilson", "navy", ":", "^"),
    "hht_generalized_explicit": Style("explicit HHT generalized (OpenSees)", "HHT gen. expl.", "C8", "-", "X"),
    # the general-purpose solvers users would pick instead
    "DOP853": Style("solve_ivp DOP853", "DOP853", "k", "--", "o"),
    "RK45": Style("solve_ivp RK45", "RK45", "C7", "--", "s"),
    "Radau": Style("solve_ivp Radau (Jacobian)", "Radau", "C5", "--", "^"),
}

#: the cycle a method not in KNOWN draws from (colours KNOWN leaves free first)
COLORS = ("C6", "C8", "C9", "C1", "C5", "C7", "C0", "C2", "C3", "C4")
LINESTYLES = ("-", "--", "-.", ":")
MARKERS = ("P", "X", "*", "h", "<", ">", "p", "d")


def style(method: str) -> Style:
    """The :class:`Style` of ``method`` (a KNOWN name, or any registry method)."""
    if method in KNOWN:
        return KNOWN[method]
    h = zlib.crc32(method.encode("utf-8"))
    label = method_facts.description(method) if method_facts.known(method) else method
    return Style(label, method, COLORS[h % len(COLORS)], LINESTYLES[(h // len(COLORS)) % len(LINESTYLES)],
                 MARKERS[(h // (len(COLORS) * len(LINESTYLES))) % len(MARKERS)])


def distinct(methods) -> list[Style]:
    """The styles of ``methods`` for one figure: each its :func:`style`, except that a method whose colour
    and line style an earlier one of the list has already (two methods outside KNOWN can share them) takes
    the next free pair of the cycle, so that no two curves of the figure look alike."""
    methods = list(methods)
    taken, out = {(KNOWN[m].color, KNOWN[m].linestyle) for m in methods if m in KNOWN}, []
    pairs = [(c, ls) for ls in LINESTYLES for c in COLORS]
    seen = {}
    for m in methods:
        if m in seen:  # the same method twice: the same look
            out.append(seen[m])
            continue
        st = style(m)
        if m not in KNOWN and (st.color, st.linestyle) in taken:
            c, ls = next((p for p in pairs if p not in taken), (st.color, st.linestyle))
            st = Style(st.label, st.short, c, ls, st.marker)
        taken.add((st.color, st.linestyle))
        seen[m] = st
        out.append(st)
    return out


def label(method: str, params: dict | None = None) -> str:
    """The method's label, with its parameters when it runs at values of its own choosing,
    e.g. ``Newmark (beta = 0.3025, gamma = 0.6)``."""
    text = style(method).label
    if params:
        text += " (" + ", ".join(f"{k} = {v:g}" for k, v in params.items()) + ")"
    return text


def plot(method: str) -> dict:
    """Keyword arguments for ``ax.plot`` that draw ``method`` as every figure of the report does."""
    return style(method).plot()

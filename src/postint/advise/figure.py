"""The error bound against the step for each method, with the tolerance and the advised steps."""

from __future__ import annotations

import numpy as np

from postint.advise import inputs
from postint.advise.search import Evaluator

#: steps per curve, from ADVISED / SPAN to ADVISED * SPAN_UP
POINTS, SPAN, SPAN_UP = 41, 30.0, 4.0


def curves(result: dict) -> dict:
    """``{label: (dt, bound)}`` around each advised step (inf where unstable or a resonance is refused)."""
    p = inputs.problem_of(result["inputs"])
    specs = [(v["method"], v["params"]) for v in result["methods"].values()]
    out = {}
    for m in inputs.methods_from(specs):
        entry = result["methods"][m.label]
        centre = entry["dt"] or (entry.get("closest") or {}).get("dt")
        if centre is None:
            continue
        ev = Evaluator(m, p)
        dts = np.geomspace(centre / SPAN, centre * SPAN_UP, POINTS)
        out[m.label] = (dts, np.array([ev(float(d)).error for d in dts]))
    return out


def plot(result: dict, path=None, *, ax=None):
    """Draw the curves of :func:`curves` (log-log), the tolerance and the advised steps; save to ``path``."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    tol = result["inputs"]["tol"]
    own = ax is None
    if own:
        fig, ax = plt.subplots(figsize=(7.0, 4.4), layout="constrained")
    else:
        fig = ax.figure
    for i, (label, (dts, e)) in enumerate(curves(result).items()):
        color = f"C{i % 10}"
        ok = np.isfinite(e)
        ax.loglog(dts[ok], e[ok], color=color, label=label)
        if np.any(~ok):  # unstable, or a spurious resonance in the band: no finite bound
            ax.plot(dts[~ok], np.full(np.count_nonzero(~ok), 1.0), "x", color=color, markersize=4)
        dt = result["methods"][label]["dt"]
        if dt is not None:
            ax.plot([dt], [result["methods"][label]["error"]], "o", color=color, markersize=5)
    ax.axhline(tol, color="k", linewidth=0.9, linestyle="--", label=f"tolerance {tol:g}")
    ax.set_xlabel("step Δt (s)")
    ax.set_ylabel("response error bound (-)")
    ax.set_title("Error bound against the step: dots at the advised steps; x: unstable or refused")
    ax.legend(fontsize="small", loc="lower right")
    if path is not None:
        fig.savefig(path, dpi=110, metadata={"Software": None})
    return fig

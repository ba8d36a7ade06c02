"""The rows every registered method is run at: each method at its kernel's defaults, then named
parameter choices (shared by :mod:`postint.report.scenes.stiff`)."""

from __future__ import annotations


def registered_methods() -> tuple[str, ...]:
    """The kernel package's methods (the registry's), sorted by name; empty before ``make derive``."""
    try:
        import postint_kernels
    except ImportError:
        return ()
    return tuple(sorted(postint_kernels.METHODS))


#: the parameter choices run as rows of their own beside every method's defaults, named as the
#: work-precision comparison names them (``postint.numeric.workprecision.methods``)
NAMED = [
    ["generalized_alpha_08", "generalized_alpha", {"rho_inf": 0.8}],
    ["generalized_alpha_05", "generalized_alpha", {"rho_inf": 0.5}],
    ["hht_01", "hht", {"alpha": -0.1}],
]


def method_rows(named=None, methods=None) -> list[tuple[str, str, dict]]:
    """``(row id, kernel module, parameters)``: every registered method at its defaults, then the named rows
    whose kernel is registered."""
    methods = registered_methods() if methods is None else methods
    rows = [(m, m, {}) for m in methods]
    rows += [(rid, m, dict(par)) for rid, m, par in (NAMED if named is None else named) if m in methods]
    return rows


def row_label(rid: str, module: str, params: dict) -> str:
    """A row's label: the style's for a named choice it knows, else the method's with its parameters."""
    from postint.presentation import styles

    return styles.label(rid) if rid in styles.KNOWN else styles.label(module, params or None)

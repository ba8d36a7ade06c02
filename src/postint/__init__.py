"""postint: symbolic derivation and verification of time integration methods
for linear structural dynamics (the postintegration family).

The derive side (``symbols``, ``interpolants``, ``quadrature``, ``schemes``,
``checks``, the analyses and ``codegen``) uses SymPy; the generated numeric
kernels live in the separate package ``postint_kernels`` and never import
this one.
"""

__version__ = "0.1.0"

#: modules of the derive flow; their source is part of every method's
#: derivation inputs (see ``derivations/derive.py``)
DERIVE_MODULES = (
    "symbols",
    "interpolants",
    "quadrature",
    "schemes",
    "checks",
    "records",
    "pipeline",
    "accuracy",
    "frequency",
    "errata",
    "paper",
    "codegen",
)

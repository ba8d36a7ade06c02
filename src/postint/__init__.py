"""postint: symbolic derivation and verification of time integration methods
for linear structural dynamics (the postintegration family).

The derive side (``symbols``, ``interpolants``, ``quadrature``, ``schemes``,
``checks``, the analyses and ``codegen``) uses SymPy; the generated numeric
kernels live in the separate package ``postint_kernels`` and never import
this one.
"""

__version__ = "0.1.0"

#: modules and packages of the run flow (scenes, report, benchmarks, solvers on the
#: kernels). Everything else in ``postint`` belongs to the derive flow, and its
#: source is part of every method's derivation inputs (``derivations/derive.py``).
RUN_MODULES = ("report", "bench", "workprecision", "mdof", "robustness", "exact")

"""postint: symbolic derivation and verification of time integration methods
for linear structural dynamics (the postintegration family and the methods
engineers run).

The folders carry the two flows, each one-way:

- derive (``make derive``): ``symbolic/`` (SymPy, exact: the symbols, the
  method producers in ``symbolic/methods``, the analyses in
  ``symbolic/analysis``, the records) -> ``codegen/`` -> the generated package
  ``postint_kernels`` (numpy only). ``derivations/``, ``symbolic/`` and
  ``codegen/`` are the derive hash input, and nothing else is.
- run (``make report``, ``make bench``): ``numeric/`` (exact solutions,
  structures, stiff and extreme cases, work precision), ``report/`` (scenes,
  claims, REPORT.md) and ``bench/``. They import the kernels and read the
  derived records; they never re-derive, and they import SymPy only where a
  scene declares it.

``reference/`` holds the paper as printed and its errata: reference data that
the report compares the derivation with.

``postint.symbols`` and ``postint.mdof`` are the public import paths of
``symbolic.symbols`` and ``numeric.mdof``.
"""

__version__ = "0.1.0"

"""The run flow: scenes -> kernels and exact solutions -> figures, tables, claims.

``python -m postint.report [--scene NAME] [--force] [--list]`` (``make report``)
runs the scenes of :mod:`postint.report.scenes` and writes ``generated/report/``:
``REPORT.md``, ``claims.json``, the figures and the stored results
(``.scenes/<name>.json``). Never imported by the derive flow or by
``postint_kernels``. See :mod:`postint.report.scene` for the scene API.
"""

from postint.report.scene import Context, Result, Scene

__all__ = ["Context", "Result", "Scene"]

"""Where the repository keeps what the two flows write: one home for the paths.

``ROOT`` is the checkout (an editable install of postint runs from it); ``generated/`` holds the
kernels and records ``make derive`` writes, the report ``make report`` writes and the design space
``make design`` writes.
"""

from __future__ import annotations

from pathlib import Path

#: the repository root (this file is src/postint/paths.py)
ROOT = Path(__file__).resolve().parents[2]
GENERATED = ROOT / "generated"
#: the derived records, ``<method>.json`` and ``.tex``
DERIVED = GENERATED / "derived"
#: the report (``make report``); the benchmarks write under ``REPORT / "bench"``
REPORT = GENERATED / "report"

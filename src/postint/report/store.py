"""Stored scene results: ``generated/report/.scenes/<name>.json``, written atomically.

A stored result holds the inputs hash it was computed from and everything
REPORT.md and claims.json need (data, tables, claims, the names of its figures
and files), so that a scene that is not re-run still contributes.
"""

from __future__ import annotations

import json
import math
from pathlib import Path
from typing import Any

from postint.files import write_bytes, write_text  # noqa: F401 - re-exported for the runner

STORE = ".scenes"


def jsonable(obj: Any, where: str = "data") -> Any:
    """numpy scalars/arrays -> Python numbers/lists; tuples -> lists; refuse NaN/inf
    and anything else that JSON cannot hold, naming where it sits."""
    import numpy as np

    if isinstance(obj, dict):
        out = {}
        for k, v in obj.items():
            if not isinstance(k, str):
                raise TypeError(f"{where}: key {k!r} is not a string")
            out[k] = jsonable(v, f"{where}[{k!r}]")
        return out
    if isinstance(obj, (list, tuple)):
        return [jsonable(v, f"{where}[{i}]") for i, v in enumerate(obj)]
    if isinstance(obj, np.ndarray):
        return jsonable(obj.tolist(), where)
    if isinstance(obj, (bool, np.bool_)):
        return bool(obj)
    if isinstance(obj, (int, np.integer)):
        return int(obj)
    if isinstance(obj, (float, np.floating)):
        f = float(obj)
        if not math.isfinite(f):
            raise ValueError(f"{where}: {f} is not finite (store None or a string instead)")
        return f
    if obj is None or isinstance(obj, str):
        return obj
    raise TypeError(f"{where}: {type(obj).__name__} is not JSON-able")


def dumps(obj: Any) -> str:
    """The fixed JSON format of every stored file: sorted keys, 2-space indent, final LF."""
    return json.dumps(obj, indent=2, sort_keys=True, ensure_ascii=True, allow_nan=False) + "\n"


def stored_path(out_dir: Path, name: str) -> Path:
    return Path(out_dir) / STORE / f"{name}.json"


def load(out_dir: Path, name: str) -> dict | None:
    """The stored result of scene ``name``, or None (missing or unreadable)."""
    p = stored_path(out_dir, name)
    try:
        return json.loads(p.read_text())
    except (OSError, ValueError):
        return None


def save(out_dir: Path, name: str, stored: dict) -> None:
    write_text(stored_path(out_dir, name), dumps(stored))

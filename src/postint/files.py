"""Atomic file writes shared by ``make derive`` and ``make report``.

Nothing is lost when a run fails halfway: a file is written to a temporary
name in its own folder and renamed over the old one, so readers see the old
bytes or the new, never a half-written file. Identical bytes are not rewritten
(timestamps stay). The new file gets the usual permissions (0666 minus the
umask), not the 0600 of a temporary file.
"""

from __future__ import annotations

import os
import tempfile
from pathlib import Path


def _umask() -> int:
    mask = os.umask(0)
    os.umask(mask)
    return mask


def write_bytes(path: Path, data: bytes) -> bool:
    """Write ``data`` to ``path`` atomically; return False when it already held them."""
    path = Path(path)
    if path.exists() and path.read_bytes() == data:
        return False
    path.parent.mkdir(parents=True, exist_ok=True)
    fd, tmp = tempfile.mkstemp(dir=path.parent, prefix=f".{path.name}.", suffix=".tmp")
    try:
        with os.fdopen(fd, "wb") as fh:
            fh.write(data)
        os.chmod(tmp, 0o666 & ~_umask())
        os.replace(tmp, path)
    except BaseException:
        if os.path.exists(tmp):
            os.unlink(tmp)
        raise
    return True


def write_text(path: Path, text: str) -> bool:
    """Text as UTF-8 with LF line endings, atomically."""
    return write_bytes(path, text.replace("\r\n", "\n").encode("utf-8"))

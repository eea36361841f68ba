"""Files written whole or not at all (a full disk, a killed process never leave half a file)."""

from __future__ import annotations

import os
import tempfile
from pathlib import Path


def write_atomically(path: str | Path, text: str, encoding: str = "utf-8") -> None:
    """Write ``text`` to ``path``: into a temporary file beside it, flushed to the disk, then
    renamed over it (a rename within one folder is atomic on POSIX). On an error (ENOSPC, say) the
    temporary file is removed, ``path`` is as it was, and the error is raised."""
    path = Path(path)
    handle, temporary = tempfile.mkstemp(prefix=f".{path.name}.", suffix=".tmp", dir=path.parent)
    try:
        with os.fdopen(handle, "w", encoding=encoding) as stream:
            stream.write(text)
            stream.flush()
            os.fsync(stream.fileno())
        os.replace(temporary, path)
    except BaseException:
        Path(temporary).unlink(missing_ok=True)
        raise

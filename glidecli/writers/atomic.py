"""Atomic file output: write to a temporary file in the target's folder, then rename over it,
so a reader (or an interrupted run) sees the old file or the complete new one, never a part."""
from __future__ import annotations

import contextlib
import os
import tempfile


@contextlib.contextmanager
def atomic_open(path, mode="w", **kwargs):
    """Open a temporary sibling of ``path`` for writing; on success it replaces ``path``."""
    path = os.fspath(path)
    folder, name = os.path.split(os.path.abspath(path))
    fd, tmp = tempfile.mkstemp(prefix=f".{name}.", suffix=".tmp", dir=folder)
    try:
        with os.fdopen(fd, mode, **kwargs) as handle:
            yield handle
            handle.flush()
            os.fsync(handle.fileno())
        os.chmod(tmp, 0o644)
        os.replace(tmp, path)
    except BaseException:
        with contextlib.suppress(OSError):
            os.unlink(tmp)
        raise


def atomic_write_bytes(path, data: bytes):
    with atomic_open(path, "wb") as handle:
        handle.write(data)


def atomic_write_text(path, text: str):
    with atomic_open(path, "w", encoding="utf-8", newline="\n") as handle:
        handle.write(text)

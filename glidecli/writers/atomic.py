"""Atomic file output: write to a temporary file in the target's folder, then rename over it,
so a reader (or an interrupted run) sees the old file or the complete new one, never a part.

:func:`write_all` writes several files in two phases: every temporary file written and flushed
first, then all renamed; any failure (a full disk, ``ulimit -f``, Ctrl-C or SIGTERM) removes
the temporaries and leaves every target as it was, and a folder the write itself created is
removed again.  Temporaries are named ``.NAME.<pid>.XXXXXXXX.tmp``: the cleanup removes every
temporary of this process by its name (not only those it had noted, so a signal between
creating one and noting it leaves nothing behind), and a write first sweeps the temporaries
that a killed run left (its process gone, the file older than this one).  Errors name the
target file, never a temporary.

Only a regular file (or a symlink, which is replaced, never followed) is ever renamed over.
A named pipe or a character device given as the one target of :func:`atomic_open` (the API's
``to_csv("/dev/stdout")``) is written through, as a plain ``open()`` would; any other path
that is not a regular file (a block device, a socket), and every such path among the files of
:func:`write_all` (an output folder's), is refused with :class:`NotRegularFile`, before
anything is written.
"""
from __future__ import annotations

import contextlib
import errno
import glob
import os
import re
import stat
import tempfile
import time
from typing import Any

from ..interrupts import checkpoint

_STARTED = time.time()
_TEMPORARY = re.compile(r"^\.(?P<name>.+)\.(?P<pid>\d+)\.[A-Za-z0-9_]{6,}\.tmp$")


class NotRegularFile(OSError):
    """The target of a write is there and is not a regular file: never replaced."""


_KINDS = ((stat.S_ISFIFO, "a named pipe (FIFO)"), (stat.S_ISCHR, "a character device"),
          (stat.S_ISBLK, "a block device"), (stat.S_ISSOCK, "a socket"))


def _kind(mode):
    return next((what for test, what in _KINDS if test(mode)), "not a regular file")


def _refuse(path, mode):
    raise NotRegularFile(errno.EEXIST, f"it is {_kind(mode)}, not a regular file: glidecli "
                         "replaces only regular files (remove it or choose another name)",
                         path)


def refuse_special(path):
    """Raise :class:`NotRegularFile` when ``path`` is there and is neither a regular file, a
    symlink (replaced, not followed) nor a folder (which the caller refuses itself)."""
    try:
        mode = os.lstat(path).st_mode
    except (OSError, ValueError):
        return
    if not (stat.S_ISREG(mode) or stat.S_ISLNK(mode) or stat.S_ISDIR(mode)):
        _refuse(path, mode)


def _written_through(path):
    """Whether ``path`` (symlinks followed) is a named pipe or a character device, which a write
    goes through as ``open()`` would; raises :class:`NotRegularFile` for a block device or a
    socket."""
    try:
        mode = os.stat(path).st_mode
    except (OSError, ValueError):
        return False
    if stat.S_ISFIFO(mode) or stat.S_ISCHR(mode):
        return True
    if stat.S_ISBLK(mode) or stat.S_ISSOCK(mode):
        _refuse(path, mode)
    return False


def _temporary(path):
    """A new temporary sibling of ``path``; an OSError names ``path``, never the temporary
    it could not create."""
    folder, name = os.path.split(os.path.abspath(path))
    try:
        fd, tmp = tempfile.mkstemp(prefix=f".{name}.{os.getpid()}.", suffix=".tmp", dir=folder)
    except OSError as err:
        err.filename = os.fspath(path)
        raise
    return fd, tmp


def _remove_mine(folders):
    """Remove every temporary of this process in ``folders``."""
    for folder in folders:
        for tmp in glob.glob(os.path.join(glob.escape(folder), f".*.{os.getpid()}.*.tmp")):
            with contextlib.suppress(OSError):
                os.unlink(tmp)


def _alive(pid):
    try:
        os.kill(pid, 0)
    except ProcessLookupError:
        return False
    except (PermissionError, OverflowError, ValueError):
        return pid > 0
    return True


def sweep_stale(folder):
    """Remove the temporaries a killed glidecli left in ``folder``: named as ours, of a process
    that no longer runs, and older than this process (a run under way keeps its own)."""
    try:
        names = os.listdir(folder)
    except OSError:
        return
    for name in names:
        match = _TEMPORARY.match(name)
        if not match or int(match["pid"]) == os.getpid():
            continue
        path = os.path.join(folder, name)
        with contextlib.suppress(OSError):
            if os.lstat(path).st_mtime < _STARTED and not _alive(int(match["pid"])):
                os.unlink(path)


def _name_the_target(err, tmp, path):
    """Make an OSError of the temporary ``tmp`` name the target ``path`` instead."""
    if isinstance(err, OSError) and path is not None and err.filename in (tmp, None):
        err.filename = path


@contextlib.contextmanager
def atomic_open(path, mode="w", through=True, **kwargs):
    """Open a temporary sibling of ``path`` for writing; on success it replaces ``path``.
    A named pipe or character device at ``path`` is written through when ``through`` (else
    refused, as every path that is not a regular file or a symlink is)."""
    path = os.fspath(path)
    folder = os.path.dirname(os.path.abspath(path))
    if not through:
        refuse_special(path)
    elif _written_through(path):                 # a pipe, a terminal, /dev/null: no rename
        try:
            with open(path, mode, **kwargs) as handle:
                yield handle
        except OSError as err:
            if err.filename is None:
                err.filename = path
            raise
        return
    tmp = None
    try:
        fd, tmp = _temporary(path)
        with os.fdopen(fd, mode, **kwargs) as handle:
            yield handle
            handle.flush()
            os.fsync(handle.fileno())
        os.chmod(tmp, 0o644)
        os.replace(tmp, path)
    except BaseException as err:
        _remove_mine([folder])
        _name_the_target(err, tmp, path)
        raise


def atomic_write_bytes(path, data: bytes, through=True):
    with atomic_open(path, "wb", through) as handle:
        handle.write(data)


def atomic_write_text(path, text: str, through=True):
    with atomic_open(path, "w", through, encoding="utf-8", newline="\n") as handle:
        handle.write(text)


def _missing_folders(folder):
    """The folders ``os.makedirs(folder)`` would create, outermost first."""
    missing = []
    while folder and not os.path.exists(folder):
        missing.append(folder)
        parent = os.path.dirname(folder)
        if parent == folder:
            break
        folder = parent
    return missing[::-1]


class StagedFile:
    """The temporary of an output file too large to hold in memory (the per-sample table of
    ``glidecli montecarlo``), written piece by piece as the work produces it and renamed in
    by :func:`write_all` with the other files of its folder.  Nothing exists until the first
    :meth:`write` (a failure before it leaves no folder); then its folders are made (those
    it made are noted) and its temporary created, named as :func:`write_all`'s are (swept
    the same way if the process is killed).  :meth:`discard` removes the temporary and the
    folders it made, left empty: what a failed or interrupted run must leave (the folder
    as it was); used as a context manager, any exit it has not been renamed in by
    discards it."""

    def __init__(self, path):
        self.path: str = os.fspath(path)
        self.tmp: Any = None              # the temporary's path, once created
        self.size = 0
        self._handle: Any = None
        self._created: list[str] = []

    def write(self, data: bytes) -> None:
        if self._handle is None:
            self._open()
        try:
            self._handle.write(data)
        except OSError as err:
            _name_the_target(err, self.tmp, self.path)
            raise
        self.size += len(data)

    def _open(self):
        folder = os.path.dirname(os.path.abspath(self.path))
        missing = _missing_folders(folder)
        try:
            for made in missing:
                os.mkdir(made)
                self._created.append(made)
            sweep_stale(folder)
            fd, self.tmp = _temporary(self.path)
        except BaseException:
            self.discard()
            raise
        self._handle = os.fdopen(fd, "wb")

    def seal(self) -> None:
        """Flushed and synced, ready to be renamed in (an empty file if never written)."""
        if self._handle is None:
            self._open()
        if self._handle.closed:
            return
        try:
            self._handle.flush()
            os.fsync(self._handle.fileno())
            self._handle.close()
            os.chmod(self.tmp, 0o644)
        except OSError as err:
            _name_the_target(err, self.tmp, self.path)
            raise

    def same_as_target(self) -> bool:
        """Whether the target is a regular file holding exactly the (sealed) bytes."""
        try:
            if not stat.S_ISREG(os.lstat(self.path).st_mode) or \
                    os.path.getsize(self.path) != self.size:
                return False
            with open(self.path, "rb") as old, open(self.tmp, "rb") as new:
                while True:
                    a, b = old.read(1 << 20), new.read(1 << 20)
                    if a != b:
                        return False
                    if not a:
                        return True
        except OSError:
            return False

    def renamed(self) -> None:
        """Renamed in: nothing left to discard."""
        self.tmp, self._created = None, []

    def discard(self) -> None:
        """The temporary removed, and the folders it made if they are empty again."""
        if self._handle is not None:
            with contextlib.suppress(OSError):
                self._handle.close()
        if self.tmp is not None:
            with contextlib.suppress(OSError):
                os.unlink(self.tmp)
            self.tmp = None
        for folder in reversed(self._created):   # a folder it made, left empty again
            with contextlib.suppress(OSError):
                os.rmdir(folder)
        self._created = []

    def __enter__(self):
        return self

    def __exit__(self, *exc):
        self.discard()
        return False


def write_all(files, staged=()):
    """Write ``{path: bytes}`` in two phases: all temporaries (written, flushed, synced), then
    all renames.  On failure before the renames (a signal included) nothing has changed.
    ``staged``: :class:`StagedFile` already written, sealed here and renamed in with the
    others (on failure, discarded by their owner)."""
    folders = sorted({os.path.dirname(os.path.abspath(p)) for p in files}
                     | {os.path.dirname(os.path.abspath(s.path)) for s in staged})
    for path in [*files, *(s.path for s in staged)]:
        if os.path.isdir(path) and not os.path.islink(path):   # a rename could not replace it
            raise IsADirectoryError(21, "a folder is in the way of an output file", path)
        refuse_special(path)                  # a FIFO or a device is never renamed over
    created = [f for folder in folders for f in _missing_folders(folder)]
    for folder in folders:
        sweep_stale(folder)
    temps = []
    current = (None, None)
    try:
        for item in staged:
            current = (item.tmp, item.path)
            item.seal()
            temps.append((item.tmp, item.path))
        for folder in folders:
            os.makedirs(folder, exist_ok=True)
        for path, data in files.items():
            current = (None, path)
            fd, tmp = _temporary(path)
            current = (tmp, path)
            temps.append((tmp, path))
            with os.fdopen(fd, "wb") as handle:
                handle.write(data)
                handle.flush()
                os.fsync(handle.fileno())
            os.chmod(tmp, 0o644)
        checkpoint()           # a signal Python swallowed while writing: stop before renaming
        for tmp, path in temps:
            current = (tmp, path)
            os.replace(tmp, path)
        for item in staged:
            item.renamed()
    except BaseException as err:
        _remove_mine(folders)
        for folder in reversed(created):      # a folder this write made, left empty again
            with contextlib.suppress(OSError):
                os.rmdir(folder)
        _name_the_target(err, *current)
        raise

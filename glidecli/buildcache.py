"""Incremental builds: what a figure's outputs depend on, and the manifest of what was built.

The key of a figure's outputs is a SHA-256 over everything that can change them: the figure's
spec entry and the constants in canonical form (parsed values, sorted keys, numbers as floats:
comments, layout and ``1e3`` vs ``1000`` do not matter), the formats, dpi and overlay, the
code (glidecli's version and a hash of every source file of the package) and the versions of
Python, numpy, scipy and matplotlib.

The manifest, ``DIR/.glidecli-manifest.json``, records for each figure its key and the size and
SHA-256 of each file written.  A figure is up to date when its key matches, the entry lists
every file its build writes (the caller names them: an entry edited to list fewer files, or
none, never hides a deleted one) and every file listed is there, a regular file of that size
and those bytes.  A manifest larger than glidecli could write (MAX_MANIFEST_BYTES, a few MB),
or with more entries or files than a build has, is no manifest.  The manifest is written
atomically; a missing, unreadable or corrupted one, or one of another format version, means
"rebuild everything", never an error.

The output folder is the user's: glidecli reads back from it only regular files (never
through a symlink), of at most a stated size, compared by size before a streamed hash, so a
FIFO, a device, a link to ``/dev/zero`` or a huge file put there cannot hang or exhaust a run;
anything else means "not ours: rebuild".  Imports neither numpy nor matplotlib, so a run with
nothing to do stays fast.
"""
from __future__ import annotations

import hashlib
import json
import os
import stat

from . import FIGURE_DPI

MANIFEST_NAME = ".glidecli-manifest.json"
FORMAT_VERSION = 2             # 2: files carry their size as well as their SHA-256
MAX_MANIFEST_BYTES = 4 << 20   # 31 figures, their checks and the report: ~0.2 MB
MAX_ENTRIES = 1000             # 31 figures + 31 verify entries + the report
MAX_FILES = 64                 # files of one entry: a CSV, an overlay CSV, three images
MAX_OUTPUT_BYTES = 1 << 30     # larger than anything glidecli writes (a PNG at 1200 dpi)
CHUNK = 1 << 20
LIBRARIES = ("numpy", "scipy", "matplotlib", "click", "PyYAML")
_CODE: dict[str, str] = {}     # "key": the code fingerprint of this process


MAX_NODES = 100_000     # a spec entry is a few hundred values; more is an alias bomb


class TooLarge(Exception):
    """A spec entry too large to key (e.g. nested YAML aliases): never cached."""


def canonical(value, budget=None):
    """Plain JSON-able data, with every number as a float (1000 == 1e3 == 1000.0).  Walks at
    most MAX_NODES values (TooLarge past that), so an alias bomb costs nothing here."""
    budget = [MAX_NODES] if budget is None else budget
    budget[0] -= 1
    if budget[0] < 0:
        raise TooLarge
    if isinstance(value, dict):
        return {str(k): canonical(v, budget) for k, v in value.items()}
    if isinstance(value, (list, tuple)):
        return [canonical(v, budget) for v in value]
    if isinstance(value, bool) or value is None or isinstance(value, str):
        return value
    if isinstance(value, int):
        return float(value) if value.bit_length() < 1000 else str(value)
    if isinstance(value, float):
        return value
    return str(value)


def installed_version(name):
    """The version of the installed distribution ``name`` (None when none is found), as
    ``importlib.metadata.version`` finds it: the first ``*.dist-info`` (or ``*.egg-info``)
    folder of that name along ``sys.path``, its METADATA's ``Version:`` header.  Read here
    with os.listdir and one small file: importing importlib.metadata (and the email parser it
    brings) costs every cached run ~30-45 ms of CPU.  A distribution laid out otherwise (a
    zipped egg, a custom finder) is asked of importlib.metadata itself."""
    import re
    import sys

    wanted = re.sub(r"[-_.]+", "_", name).lower()
    for entry in sys.path:
        try:
            listing = os.listdir(entry or ".")
        except OSError:
            continue
        for folder in listing:
            stem, dot, kind = folder.rpartition(".")
            if kind not in ("dist-info", "egg-info") or not dot:
                continue
            project = re.sub(r"[-_.]+", "_", stem.split("-", 1)[0]).lower()
            if project != wanted:
                continue
            meta = os.path.join(entry or ".", folder,
                                "METADATA" if kind == "dist-info" else "PKG-INFO")
            try:
                with open(meta, encoding="utf-8", errors="replace") as handle:
                    for line in handle:
                        if not line.strip():
                            break              # the end of the headers
                        if line.startswith("Version:"):
                            return line.split(":", 1)[1].strip()
            except OSError:
                pass
    from importlib import metadata

    try:
        return metadata.version(name)
    except metadata.PackageNotFoundError:
        return None


def code_fingerprint():
    """SHA-256 of glidecli's version, its source files and the library versions (cached)."""
    if "key" not in _CODE:
        from . import __version__

        digest = hashlib.sha256(f"glidecli {__version__}\n".encode())
        root = os.path.dirname(os.path.abspath(__file__))
        for folder, dirs, names in os.walk(root):
            dirs[:] = sorted(d for d in dirs if d != "__pycache__")
            for name in sorted(names):
                if name.endswith(".py"):
                    path = os.path.join(folder, name)
                    digest.update(os.path.relpath(path, root).encode() + b"\0")
                    with open(path, "rb") as handle:
                        digest.update(handle.read())
        import sys

        digest.update(f"python {sys.version}\n".encode())
        for library in LIBRARIES:
            version = installed_version(library) or "-"
            digest.update(f"{library} {version}\n".encode())
        _CODE["key"] = digest.hexdigest()
    return _CODE["key"]


def figure_key(spec, number, formats=("png",), dpi=FIGURE_DPI, overlay=False, kind="figure"):
    """The key of figure ``number``'s outputs (``kind`` "figure" or "verify"); None when the
    entry is too large to key (it is then always rebuilt, i.e. validated)."""
    entry = spec.figures[number].raw
    try:
        payload = {"kind": kind, "figure": number, "entry": canonical(entry),
                   "section": spec.figures[number].section,    # as shown: "4.0" is not "4"
                   "constants": canonical(dict(spec.constants)), "code": code_fingerprint()}
    except TooLarge:
        return None
    if kind == "figure":
        payload.update(formats=sorted(set(formats)), dpi=dpi, overlay=bool(overlay))
    text = json.dumps(payload, sort_keys=True, separators=(",", ":"))
    return hashlib.sha256(text.encode()).hexdigest()


def file_digest(data):
    return hashlib.sha256(data).hexdigest()


def open_regular(path, limit):
    """A read-only descriptor of ``path`` if it is a regular file (not a symlink, FIFO or
    device) of at most ``limit`` bytes, and its size; None otherwise.  The open never blocks
    and never follows a symlink."""
    flags = (os.O_RDONLY | getattr(os, "O_NONBLOCK", 0) | getattr(os, "O_NOFOLLOW", 0)
             | getattr(os, "O_NOCTTY", 0))
    try:
        if not stat.S_ISREG(os.lstat(path).st_mode):
            return None
        fd = os.open(path, flags)
    except (OSError, ValueError):
        return None
    try:
        info = os.fstat(fd)
    except OSError:
        os.close(fd)
        return None
    if not stat.S_ISREG(info.st_mode) or info.st_size > limit:
        os.close(fd)
        return None
    return fd, info.st_size


def read_regular(path, limit):
    """The bytes of ``path`` if it is a regular file of at most ``limit`` bytes, else None."""
    opened = open_regular(path, limit)
    if opened is None:
        return None
    fd, size = opened
    with os.fdopen(fd, "rb") as handle:
        data = handle.read(limit + 1)
    return data if len(data) <= limit else None


def same_file(path, size, digest):
    """Whether ``path`` is a regular file of ``size`` bytes whose SHA-256 is ``digest``
    (hashed in chunks: never the whole file in memory)."""
    opened = open_regular(path, MAX_OUTPUT_BYTES)
    if opened is None:
        return False
    fd, actual = opened
    if actual != size:
        os.close(fd)
        return False
    hasher = hashlib.sha256()
    with os.fdopen(fd, "rb") as handle:
        for block in iter(lambda: handle.read(CHUNK), b""):
            hasher.update(block)
    return hasher.hexdigest() == digest


def same_bytes(path, data):
    """Whether the file at ``path`` is a regular file holding exactly ``data``."""
    opened = open_regular(path, max(len(data), 1))
    if opened is None:
        return False
    fd, size = opened
    if size != len(data):
        os.close(fd)
        return False
    with os.fdopen(fd, "rb") as handle:
        return handle.read(len(data) + 1) == data


class Manifest:
    """The record of what was built into a folder (see the module's docstring)."""

    def __init__(self, entries=None):
        self.entries = entries or {}

    @classmethod
    def load(cls, out):
        """The manifest of folder ``out``; an empty one when it is missing, not a regular
        file, too large, or not a manifest of this format (never an error)."""
        data = read_regular(os.path.join(os.fspath(out), MANIFEST_NAME), MAX_MANIFEST_BYTES)
        if data is None:
            return cls()
        try:
            data = json.loads(data.decode("utf-8"))
        except (ValueError, UnicodeDecodeError, RecursionError):
            return cls()
        if not isinstance(data, dict) or data.get("format") != FORMAT_VERSION:
            return cls()
        entries = data.get("entries")
        if not isinstance(entries, dict) or len(entries) > MAX_ENTRIES:
            return cls()
        return cls({k: v for k, v in entries.items() if isinstance(k, str) and _well_formed(v)})

    def is_current(self, name, key, out, required=()):
        """True when entry ``name`` has ``key``, lists every file of ``required`` (the names
        its build writes) and its files are there, byte for byte."""
        entry = self.entries.get(str(name))
        if key is None or entry is None or entry["key"] != key:
            return False
        if not set(required) <= set(entry["files"]):
            return False
        return all(same_file(os.path.join(os.fspath(out), file_name), record["size"],
                             record["sha256"])
                   for file_name, record in entry["files"].items())

    def payload(self, name):
        """The extra data stored with entry ``name`` (e.g. verify's checks), or None."""
        entry = self.entries.get(str(name))
        return None if entry is None else entry.get("payload")

    def record(self, name, key, files, payload=None):
        """Remember that ``files`` ({file name: bytes}) were built with ``key``."""
        if key is None:
            return
        entry = {"key": key, "files": {n: {"sha256": file_digest(d), "size": len(d)}
                                       for n, d in files.items()}}
        if payload is not None:
            entry["payload"] = payload
        self.entries[str(name)] = entry

    def save(self, out):
        """Merge into the manifest on disk (another run may have added entries) and write it
        atomically; a manifest that cannot be written only costs a rebuild next time."""
        from .writers.atomic import atomic_write_text

        merged = Manifest.load(out).entries
        merged.update(self.entries)
        text = json.dumps({"format": FORMAT_VERSION, "entries": merged}, sort_keys=True,
                          indent=0)
        try:
            atomic_write_text(os.path.join(os.fspath(out), MANIFEST_NAME), text + "\n",
                              through=False)       # a FIFO put there is left alone
        except OSError:
            pass


def _well_formed(entry):
    """An entry as :meth:`Manifest.record` writes it: a key, and files by plain names (no
    folder, no ``..``) each with an integer size and a hex digest."""
    return (isinstance(entry, dict) and isinstance(entry.get("key"), str)
            and isinstance(entry.get("files"), dict) and len(entry["files"]) <= MAX_FILES
            and all(_file_record(name, record) for name, record in entry["files"].items()))


def _file_record(name, record):
    return (isinstance(name, str) and name and "/" not in name and "\\" not in name
            and not name.startswith("..") and isinstance(record, dict)
            and isinstance(record.get("sha256"), str) and len(record["sha256"]) == 64
            and type(record.get("size")) is int and 0 <= record["size"] <= MAX_OUTPUT_BYTES)

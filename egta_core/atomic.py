"""Atomic file writes: a reader sees the old file or the new one, never half of one.

The file gets the permissions an ordinary ``open(path, "w")`` would give (``0o666`` less the
umask), not the owner-only ``0o600`` of the temporary file it is written through, so
colleagues on a shared machine can read results.
"""

from __future__ import annotations

import errno
import os
import tempfile
from pathlib import Path


def current_umask() -> int:
    """This process's umask (read by setting and restoring it)."""
    mask = os.umask(0o022)
    os.umask(mask)
    return mask


def temporary_prefix(path: Path) -> str:
    """The prefix of ``path``'s temporary file: short enough that a name the file system
    takes also gets a temporary file (a 250-character name plus a suffix would not)."""
    return f".{path.name[:64]}."


def check_name_length(path: str | Path) -> None:
    """Raise ``OSError`` (``ENAMETOOLONG``) if ``path``'s last part is longer than its file system takes."""
    path = Path(path)
    directory = path.parent if str(path.parent) else Path(".")
    try:
        limit = os.pathconf(directory, "PC_NAME_MAX")
    except (OSError, ValueError):
        limit = 255
    size = len(os.fsencode(path.name))
    if size > limit:
        raise OSError(errno.ENAMETOOLONG, f"the file name is {size} bytes, this file system takes at most {limit}")


def check_writable(path: str | Path) -> None:
    """Raise ``OSError`` unless a file could be written atomically at ``path``.

    Creates and removes the temporary file the writer would use, and checks the name's length
    against the folder's limit: ``/proc/x.json`` or a 300-character name fail here, before work.
    """
    path = Path(path)
    directory = path.parent if str(path.parent) else Path(".")
    check_name_length(path)
    handle, temporary = tempfile.mkstemp(dir=directory, prefix=temporary_prefix(path), suffix=".tmp")
    os.close(handle)
    os.unlink(temporary)


def write_text_atomic(path: str | Path, text: str) -> None:
    """Write ``text`` to ``path`` through a temporary file and an atomic rename."""
    write_bytes_atomic(path, text.encode("utf-8"))


def write_bytes_atomic(path: str | Path, data: bytes) -> None:
    """Write ``data`` to ``path`` through a temporary file and an atomic rename."""
    path = Path(path)
    directory = path.parent if str(path.parent) else Path(".")
    handle, temporary = tempfile.mkstemp(dir=directory, prefix=temporary_prefix(path), suffix=".tmp")
    try:
        os.fchmod(handle, 0o666 & ~current_umask())
        with os.fdopen(handle, "wb") as stream:
            stream.write(data)
            stream.flush()
            os.fsync(stream.fileno())
        os.replace(temporary, path)
    except BaseException:
        try:
            os.unlink(temporary)
        except FileNotFoundError:
            pass
        raise

"""Atomic file writes: a crash mid-write never leaves a half-written or destroyed file."""

from __future__ import annotations

import contextlib
import os
import tempfile


def atomic_write_text(file_path: str | os.PathLike[str], text: str, suffix: str = ".json") -> None:
    """Write ``text`` to a temporary file in the target's directory, fsync it, move it into
    place with ``os.replace`` and fsync the directory (best effort, POSIX)."""
    target = os.fspath(file_path)
    directory = os.path.dirname(os.path.abspath(target))
    fd, tmp = tempfile.mkstemp(dir=directory, prefix=".tmp-", suffix=suffix)
    try:
        with os.fdopen(fd, "w", encoding="utf-8") as fh:
            fh.write(text)
            fh.flush()
            os.fsync(fh.fileno())
        os.replace(tmp, target)
    except BaseException:
        with contextlib.suppress(OSError):
            os.unlink(tmp)
        raise
    try:  # make the rename durable
        dir_fd = os.open(directory, os.O_RDONLY)
    except OSError:
        return
    try:
        with contextlib.suppress(OSError):
            os.fsync(dir_fd)
    finally:
        os.close(dir_fd)

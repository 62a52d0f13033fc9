"""The path library: saved paths in a data directory, one versioned path file each.

Used by the path designer (web UI) and by ``guidesim run --path NAME --data-dir DIR``.

Layout
------
``data_dir`` (default :func:`default_data_dir`: ``$XDG_DATA_HOME/guidesim/paths`` or
``~/.local/share/guidesim/paths``) holds ``<file-stem>.json`` files in the ``guidesim-path``
format (:mod:`paths.pathfile`). The path's display name is the ``name`` field inside the file;
the file stem is derived from it by :func:`file_stem`. Files starting with ``.`` are never
entries (``.lock`` is the lock file, ``.tmp-*`` are in-flight atomic writes). The built-in
paths (``paper-line``, ``paper-helix``) are listed as read-only entries; they are not files
and cannot be overwritten, renamed or deleted, and no file may take their names.

Names
-----
A display name (1..64 characters after stripping blanks) maps to a safe file stem: NFKD
normalised and reduced to ASCII (``"Kreis über"`` → ``"kreis-uber"``), lower-cased, blanks
and any character other than letters, digits, ``-``, ``_``, ``.`` become ``-`` (runs
collapsed). A name that keeps no letter or digit (e.g. all CJK) gets the stem
``path-<10 hex digits of its SHA-256>``. Names containing ``/``, ``\\``, ``..``, NUL or other
control characters, starting with ``.``, empty, or longer than 64 characters are refused with
:class:`LibraryNameError`. Look-ups accept the display name, the file stem or the file name
(a trailing ``.json`` is ignored), case-insensitively.

API (all methods raise a :class:`LibraryError` subclass with a one-line message)
---------------------------------------------------------------------------------
``lib = PathLibrary(data_dir=None)``

- ``lib.list() -> list[LibraryEntry]``: built-ins first, then files sorted by name. Broken
  files are entries with ``valid=False`` and ``error`` set (never an exception).
  ``LibraryEntry.to_dict()`` is the JSON form for the UI.
- ``lib.get(name) -> LibraryEntry``; ``lib.exists(name) -> bool``.
- ``lib.load(name) -> paths.Path``.
- ``lib.save(path, name=None, *, overwrite=False) -> LibraryEntry``: store ``path`` under
  ``name`` (default ``path.name``); the stored file's ``name`` field is set to ``name``.
  Refuses an existing entry unless ``overwrite=True`` (:class:`EntryExistsError` names it).
- ``lib.rename(old, new, *, overwrite=False) -> LibraryEntry``.
- ``lib.duplicate(name, new_name, *, overwrite=False) -> LibraryEntry``.
- ``lib.delete(name, *, confirm=False) -> None``: deleting needs ``confirm=True`` (the UI
  asks the user first); without it :class:`ConfirmationRequiredError` is raised and nothing
  changes.
- ``lib.export_bytes(name) -> bytes``: the file as stored (UTF-8 JSON) for a download;
  ``lib.export_file_name(name) -> str`` a suggested download file name.
- ``lib.import_bytes(data, name=None, *, overwrite=False) -> LibraryEntry``: an upload.
  At most :data:`MAX_UPLOAD_BYTES` (1 MB); the file must be a valid path file
  (:class:`InvalidPathFileError` otherwise, message naming the problem, library unchanged). It is
  stored re-serialised (normalised JSON) under ``name`` or the file's own ``name``.

Safety
------
Every write is atomic (temporary file in the same directory, fsync, ``os.replace``, directory
fsync): a crash mid-write leaves the old file intact. Read-modify-write operations (exists
check + write, rename, delete) hold an exclusive ``fcntl.flock`` on ``data_dir/.lock`` so
concurrent threads and processes never interleave; every file written is validated first.
Files are opened with ``O_NOFOLLOW`` and must be regular files (a symlink planted in the
directory is listed as invalid, never followed).
"""

from __future__ import annotations

import contextlib
import dataclasses
import hashlib
import json
import os
import re
import stat
import threading
import unicodedata
from collections.abc import Iterator
from dataclasses import dataclass
from pathlib import Path as FsPath
from typing import Any

from app.text import UserError
from paths import BUILTIN_PATHS, MAX_FILE_BYTES, Path, PathFileError, parse_path_json, save_path
from paths.pathfile import path_from_spec

try:  # POSIX
    import fcntl
except ImportError:  # pragma: no cover - Windows: a process-local lock only
    fcntl = None  # type: ignore[assignment]

MAX_NAME_CHARS = 64
MAX_UPLOAD_BYTES = MAX_FILE_BYTES  # 1 MB, the path file cap
SUFFIX = ".json"
LOCK_NAME = ".lock"

_ALLOWED = re.compile(r"[^a-z0-9._-]+")
_DASHES = re.compile(r"-{2,}")
_PROCESS_LOCK = threading.Lock()  # used only where fcntl is unavailable


# ----------------------------------------------------------------------------- errors
class LibraryError(UserError):
    """A path-library operation was refused; the message is one line naming the problem."""


class LibraryNameError(LibraryError):
    """The name is empty, too long or tries to leave the data directory."""


class EntryExistsError(LibraryError):
    """The target entry exists and ``overwrite`` was not given."""


class EntryNotFoundError(LibraryError):
    """No entry of that name."""


class ReadOnlyError(LibraryError):
    """Built-in paths cannot be written, renamed or deleted."""


class InvalidPathFileError(LibraryError):
    """An uploaded or stored file is not a valid path file (message names the problem)."""


class ConfirmationRequiredError(LibraryError):
    """``delete`` was called without ``confirm=True``."""


# ----------------------------------------------------------------------------- names
def default_data_dir() -> FsPath:
    """``$XDG_DATA_HOME/guidesim/paths``, else ``~/.local/share/guidesim/paths``."""
    xdg = os.environ.get("XDG_DATA_HOME", "").strip()
    base = FsPath(xdg) if xdg and os.path.isabs(xdg) else FsPath.home() / ".local" / "share"
    return base / "guidesim" / "paths"


def check_name(name: Any) -> str:
    """The stripped display name, or :class:`LibraryNameError`."""
    if not isinstance(name, str):
        raise LibraryNameError(f"name: must be text (got {type(name).__name__})")
    if "\x00" in name:
        raise LibraryNameError("name: must not contain NUL characters")
    shown = repr(name if len(name) <= 40 else name[:37] + "...")
    if any(unicodedata.category(ch) == "Cc" for ch in name):
        raise LibraryNameError(f"name {shown}: must not contain control characters")
    text = name.strip()
    if not text:
        raise LibraryNameError("name: must not be empty")
    if "/" in text or "\\" in text:
        raise LibraryNameError(f"name {shown}: must not contain '/' or '\\'")
    if ".." in text:
        raise LibraryNameError(f"name {shown}: must not contain '..'")
    if text.startswith("."):
        raise LibraryNameError(f"name {shown}: must not start with '.'")
    if len(text) > MAX_NAME_CHARS:
        raise LibraryNameError(f"name: too long ({len(text)} characters > {MAX_NAME_CHARS})")
    return text


def file_stem(name: str) -> str:
    """The safe file stem of a display name (see the module docstring)."""
    text = check_name(name)
    if text.lower().endswith(SUFFIX) and len(text) > len(SUFFIX):
        text = text[: -len(SUFFIX)]
    ascii_text = unicodedata.normalize("NFKD", text).encode("ascii", "ignore").decode("ascii")
    stem = _ALLOWED.sub("-", ascii_text.lower().replace(" ", "-"))
    stem = _DASHES.sub("-", stem).strip("-.")
    if not any(ch.isalnum() for ch in stem):
        stem = "path-" + hashlib.sha256(text.encode("utf-8")).hexdigest()[:10]
    if ".." in stem:  # cannot happen after check_name, kept as a last guard
        raise LibraryNameError(f"name {text!r}: must not contain '..'")
    return stem


_BUILTIN_STEMS = {file_stem(n): n for n in BUILTIN_PATHS}


# ----------------------------------------------------------------------------- entries
@dataclass(frozen=True)
class LibraryEntry:
    """One library entry, as :meth:`PathLibrary.list` shows it."""

    name: str  # display name (the file's "name" field; the file stem if unreadable)
    key: str  # file stem: the unique, case-insensitive identity of the entry
    file_name: str  # "<key>.json" ("" for built-ins)
    type: str | None  # "line", "circle", ... (None when invalid)
    length_m: float | None  # arc length [m] (None when invalid)
    read_only: bool  # built-ins
    valid: bool
    error: str = ""  # why the file is invalid
    size_bytes: int = 0
    modified: float = 0.0  # mtime [s since the epoch] (0 for built-ins)

    def to_dict(self) -> dict[str, Any]:
        return {
            "name": self.name,
            "key": self.key,
            "file_name": self.file_name,
            "type": self.type,
            "length_m": self.length_m,
            "read_only": self.read_only,
            "valid": self.valid,
            "error": self.error,
            "size_bytes": self.size_bytes,
            "modified": self.modified,
        }


def _builtin_entry(name: str) -> LibraryEntry:
    path = BUILTIN_PATHS[name]()
    return LibraryEntry(
        name=name,
        key=file_stem(name),
        file_name="",
        type=path.kind,
        length_m=float(path.length),
        read_only=True,
        valid=True,
    )


def _renamed(path: Path, name: str) -> Path:
    spec = path.to_spec()
    spec["name"] = name
    try:
        return path_from_spec(spec)
    except PathFileError as exc:
        raise InvalidPathFileError(f"path: {exc}") from None


# ----------------------------------------------------------------------------- library
class PathLibrary:
    """Saved paths in ``data_dir`` (created on the first write). See the module docstring."""

    def __init__(self, data_dir: str | os.PathLike[str] | None = None) -> None:
        self.data_dir = FsPath(data_dir) if data_dir is not None else default_data_dir()

    # -- helpers -------------------------------------------------------------------------
    def _file(self, stem: str) -> FsPath:
        return self.data_dir / f"{stem}{SUFFIX}"

    @contextlib.contextmanager
    def _locked(self) -> Iterator[None]:
        """Exclusive lock on ``data_dir/.lock`` (threads and processes)."""
        try:
            self.data_dir.mkdir(parents=True, exist_ok=True)
        except OSError as exc:
            raise LibraryError(f"data dir {str(self.data_dir)!r}: {exc.strerror}") from None
        if fcntl is None:  # pragma: no cover
            with _PROCESS_LOCK:
                yield
            return
        fd = os.open(self.data_dir / LOCK_NAME, os.O_RDWR | os.O_CREAT, 0o644)
        try:
            fcntl.flock(fd, fcntl.LOCK_EX)
            yield
        finally:
            os.close(fd)  # releases the lock

    def _read(self, file: FsPath) -> bytes:
        """Bytes of a regular file (no symlinks), at most MAX_FILE_BYTES + 1."""
        flags = os.O_RDONLY | getattr(os, "O_NOFOLLOW", 0)
        try:
            fd = os.open(file, flags)
        except FileNotFoundError:
            raise
        except OSError as exc:
            raise InvalidPathFileError(f"{file.name}: cannot read ({exc.strerror})") from None
        with os.fdopen(fd, "rb") as fh:
            if not stat.S_ISREG(os.fstat(fh.fileno()).st_mode):
                raise InvalidPathFileError(f"{file.name}: not a regular file")
            return fh.read(MAX_FILE_BYTES + 1)

    def _parse_file(self, file: FsPath) -> Path:
        try:
            return parse_path_json(self._read(file))
        except PathFileError as exc:
            raise InvalidPathFileError(f"{file.name}: {exc}") from None

    def _entry_for_file(self, file: FsPath) -> LibraryEntry:
        stem = file.name[: -len(SUFFIX)]
        try:
            st = os.lstat(file)
        except OSError as exc:
            raise EntryNotFoundError(f"{file.name}: {exc.strerror}") from None
        try:
            path = self._parse_file(file)
        except InvalidPathFileError as exc:
            return LibraryEntry(
                name=stem,
                key=stem,
                file_name=file.name,
                type=None,
                length_m=None,
                read_only=False,
                valid=False,
                error=str(exc),
                size_bytes=st.st_size,
                modified=st.st_mtime,
            )
        return LibraryEntry(
            name=path.name or stem,
            key=stem,
            file_name=file.name,
            type=path.kind,
            length_m=float(path.length),
            read_only=False,
            valid=True,
            size_bytes=st.st_size,
            modified=st.st_mtime,
        )

    def _stem_or_builtin(self, name: str) -> tuple[str, str | None]:
        """(file stem, built-in name or None) of a look-up name."""
        if isinstance(name, str) and name.strip() in BUILTIN_PATHS:
            n = name.strip()
            return file_stem(n), n
        stem = file_stem(name)
        return stem, _BUILTIN_STEMS.get(stem)

    def _existing_file(self, name: str) -> FsPath:
        stem, builtin = self._stem_or_builtin(name)
        if builtin is not None:
            raise ReadOnlyError(f"{builtin!r} is a built-in path (read-only)")
        file = self._file(stem)
        if not os.path.lexists(file):
            raise EntryNotFoundError(f"no saved path named {name.strip()!r}")
        return file

    def _target(self, name: str) -> tuple[str, FsPath]:
        """(display name, file) for writing under ``name``; refuses built-in names."""
        display = check_name(name)
        stem, builtin = self._stem_or_builtin(display)
        if builtin is not None:
            raise ReadOnlyError(f"{builtin!r} is a built-in path (read-only); choose another name")
        return display, self._file(stem)

    def _write(self, path: Path, file: FsPath) -> None:
        try:
            save_path(path, file)
        except PathFileError as exc:
            raise InvalidPathFileError(f"path: {exc}") from None
        except OSError as exc:
            raise LibraryError(f"{file.name}: cannot write ({exc.strerror or exc})") from None

    def _exists_message(self, file: FsPath, display: str) -> str:
        try:
            entry = self._entry_for_file(file)
            shown = entry.name
        except LibraryError:
            shown = display
        return (
            f"a saved path {shown!r} ({file.name}) already exists; "
            "pass overwrite=True to replace it"
        )

    # -- queries -------------------------------------------------------------------------
    def list(self) -> list[LibraryEntry]:
        """Built-ins first, then every ``*.json`` file (invalid ones flagged), by name."""
        entries = [_builtin_entry(n) for n in BUILTIN_PATHS]
        try:
            names = os.listdir(self.data_dir)
        except FileNotFoundError:
            return entries
        except OSError as exc:
            raise LibraryError(f"data dir {str(self.data_dir)!r}: {exc.strerror}") from None
        files = []
        for fname in names:
            if fname.startswith(".") or not fname.endswith(SUFFIX) or len(fname) <= len(SUFFIX):
                continue
            with contextlib.suppress(EntryNotFoundError):  # deleted meanwhile
                entry = self._entry_for_file(self.data_dir / fname)
                if entry.key in _BUILTIN_STEMS:  # hand-copied; load() gives the built-in
                    builtin = _BUILTIN_STEMS[entry.key]
                    entry = dataclasses.replace(
                        entry, valid=False, error=f"{fname}: shadows the built-in {builtin!r}"
                    )
                files.append(entry)
        files.sort(key=lambda e: (e.name.lower(), e.key))
        return entries + files

    def get(self, name: str) -> LibraryEntry:
        _, builtin = self._stem_or_builtin(name)
        if builtin is not None:
            return _builtin_entry(builtin)
        file = self._existing_file(name)
        return self._entry_for_file(file)

    def exists(self, name: str) -> bool:
        try:
            self.get(name)
        except EntryNotFoundError:
            return False
        return True

    def load(self, name: str) -> Path:
        """The path stored under ``name`` (built-ins included)."""
        _, builtin = self._stem_or_builtin(name)
        if builtin is not None:
            return BUILTIN_PATHS[builtin]()
        file = self._existing_file(name)
        try:
            return self._parse_file(file)
        except FileNotFoundError:
            raise EntryNotFoundError(f"no saved path named {name.strip()!r}") from None

    # -- writes --------------------------------------------------------------------------
    def save(self, path: Path, name: str | None = None, *, overwrite: bool = False) -> LibraryEntry:
        """Store ``path`` as ``name`` (default ``path.name``)."""
        if not isinstance(path, Path):
            raise InvalidPathFileError(f"path: expected a paths.Path (got {type(path).__name__})")
        display, file = self._target(path.name if name is None else name)
        stored = _renamed(path, display)
        with self._locked():
            if os.path.lexists(file) and not overwrite:
                raise EntryExistsError(self._exists_message(file, display))
            self._write(stored, file)
            return self._entry_for_file(file)

    def rename(self, old: str, new: str, *, overwrite: bool = False) -> LibraryEntry:
        """Give an entry a new name (and file); refuses to replace ``new`` unless asked."""
        display, target = self._target(new)
        with self._locked():
            source = self._existing_file(old)
            path = self._parse_file(source)
            same = os.path.normcase(source) == os.path.normcase(target)
            if not same and os.path.lexists(target) and not overwrite:
                raise EntryExistsError(self._exists_message(target, display))
            self._write(_renamed(path, display), target)
            if not same:
                with contextlib.suppress(FileNotFoundError):
                    os.unlink(source)
            return self._entry_for_file(target)

    def duplicate(self, name: str, new_name: str, *, overwrite: bool = False) -> LibraryEntry:
        """Copy an entry (built-ins too) under ``new_name``."""
        display, target = self._target(new_name)
        with self._locked():
            path = self.load(name)
            if os.path.lexists(target) and not overwrite:
                raise EntryExistsError(self._exists_message(target, display))
            self._write(_renamed(path, display), target)
            return self._entry_for_file(target)

    def delete(self, name: str, *, confirm: bool = False) -> None:
        """Remove an entry; needs ``confirm=True`` (the UI asks the user first)."""
        with self._locked():
            file = self._existing_file(name)
            if confirm is not True:
                raise ConfirmationRequiredError(
                    f"deleting {name.strip()!r} needs confirmation (pass confirm=True)"
                )
            try:
                os.unlink(file)
            except FileNotFoundError:
                raise EntryNotFoundError(f"no saved path named {name.strip()!r}") from None
            except OSError as exc:
                raise LibraryError(f"{file.name}: cannot delete ({exc.strerror})") from None

    # -- download / upload ---------------------------------------------------------------
    def export_bytes(self, name: str) -> bytes:
        """The entry's file (UTF-8 JSON) for a download; built-ins are generated."""
        _, builtin = self._stem_or_builtin(name)
        if builtin is not None:
            return (json.dumps(BUILTIN_PATHS[builtin]().to_spec(), indent=2) + "\n").encode()
        file = self._existing_file(name)
        data = self._read(file)
        try:
            parse_path_json(data)
        except PathFileError as exc:
            raise InvalidPathFileError(f"{file.name}: {exc}") from None
        return data

    def export_file_name(self, name: str) -> str:
        """A download file name for the entry, e.g. ``"my-helix.json"``."""
        stem, _ = self._stem_or_builtin(name)
        return f"{stem}{SUFFIX}"

    def import_bytes(
        self, data: bytes | bytearray | str, name: str | None = None, *, overwrite: bool = False
    ) -> LibraryEntry:
        """Store an uploaded path file (validated; at most 1 MB)."""
        if isinstance(data, str):
            data = data.encode("utf-8")
        if not isinstance(data, (bytes, bytearray)):
            raise InvalidPathFileError(f"upload: expected bytes (got {type(data).__name__})")
        if len(data) > MAX_UPLOAD_BYTES:
            raise InvalidPathFileError(f"upload: too big ({len(data)} bytes > {MAX_UPLOAD_BYTES})")
        try:
            path = parse_path_json(bytes(data))
        except PathFileError as exc:
            raise InvalidPathFileError(f"upload: {exc}") from None
        if name is None and not path.name.strip():
            raise LibraryNameError("upload: the file has no name; give one")
        return self.save(path, path.name if name is None else name, overwrite=overwrite)

    # -- for `guidesim run --path` -------------------------------------------------------
    def resolve(self, ref: str) -> Path:
        """A built-in name or a library entry (used by the CLI)."""
        return self.load(ref)

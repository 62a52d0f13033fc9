"""The path library: safe names, atomic writes, concurrency, refused files, read-only built-ins."""

from __future__ import annotations

import json
import multiprocessing as mp
import os
import threading
from pathlib import Path as FsPath

import pytest

from app.library import (
    ConfirmationRequiredError,
    EntryExistsError,
    EntryNotFoundError,
    InvalidPathFileError,
    LibraryError,
    LibraryNameError,
    PathLibrary,
    ReadOnlyError,
    default_data_dir,
    file_stem,
)
from paths import Circle, Helix, Line, load_path, paper_helix


def line(name: str = "my line", dx: float = 0.0) -> Line:
    return Line((0.3 + dx, 0.4, 0.2), (0.1, 0.5, 0.2), name=name)


def files(d: FsPath) -> list[str]:
    return sorted(os.listdir(d)) if d.exists() else []


def json_files(d: FsPath) -> list[str]:
    return [f for f in files(d) if not f.startswith(".")]


@pytest.fixture
def lib(tmp_path: FsPath) -> PathLibrary:
    return PathLibrary(tmp_path / "paths")


# ------------------------------------------------------------------------- names
@pytest.mark.parametrize(
    "bad",
    ["../x", "/etc/passwd", "a\\b", "a\x00b", "x" * 300, "", "   ", ".hidden", "..", "a/../b"],
)
def test_unsafe_names_are_refused(lib: PathLibrary, bad: str) -> None:
    with pytest.raises(LibraryNameError) as err:
        lib.save(line(), bad)
    assert "\n" not in str(err.value)
    assert json_files(lib.data_dir) == []
    with pytest.raises(LibraryNameError):
        lib.load(bad)


def test_name_sanitising() -> None:
    assert file_stem("My Helix") == "my-helix"
    assert file_stem("  a  b  ") == "a-b"
    assert file_stem("Kreis über Tisch") == "kreis-uber-tisch"
    assert file_stem("x.json") == "x"
    assert file_stem("a:b*c?") == "a-b-c"
    cjk = file_stem("日本の道")
    assert cjk.startswith("path-") and len(cjk) == 15
    assert file_stem("日本の道") == cjk  # deterministic
    assert len(file_stem("x" * 64)) == 64


def test_unicode_name_round_trip(lib: PathLibrary) -> None:
    entry = lib.save(line("Kreis über Tisch"))
    assert entry.file_name == "kreis-uber-tisch.json"
    assert entry.name == "Kreis über Tisch"
    assert lib.load("Kreis über Tisch").name == "Kreis über Tisch"
    assert lib.load("kreis-uber-tisch.json") == lib.load("KREIS ÜBER TISCH")
    lib.save(line("日本の道"))
    assert {e.name for e in lib.list()} >= {"日本の道", "Kreis über Tisch"}


def test_default_data_dir(monkeypatch: pytest.MonkeyPatch, tmp_path: FsPath) -> None:
    monkeypatch.setenv("XDG_DATA_HOME", str(tmp_path))
    assert default_data_dir() == tmp_path / "guidesim" / "paths"
    monkeypatch.delenv("XDG_DATA_HOME")
    assert default_data_dir() == FsPath.home() / ".local" / "share" / "guidesim" / "paths"


# ------------------------------------------------------------------------- operations
def test_list_save_load_rename_duplicate_delete(lib: PathLibrary) -> None:
    names = [e.name for e in lib.list()]
    assert names == ["paper-line", "paper-helix"]  # empty dir, not even created
    assert all(e.read_only for e in lib.list())
    entry = lib.save(line("Line A"))
    assert (entry.name, entry.type, entry.file_name, entry.read_only, entry.valid) == (
        "Line A",
        "line",
        "line-a.json",
        False,
        True,
    )
    assert entry.length_m == pytest.approx(line().length)
    assert load_path(lib.data_dir / "line-a.json") == lib.load("Line A")
    with pytest.raises(EntryExistsError, match=r"'Line A'.*overwrite"):
        lib.save(line("line a", dx=0.01))
    assert lib.load("Line A") == line("Line A")  # unchanged
    lib.save(line("Line A", dx=0.01), overwrite=True)
    assert lib.load("Line A") == line("Line A", dx=0.01)

    lib.duplicate("Line A", "Line B")
    lib.duplicate("paper-helix", "My helix")
    assert lib.load("my helix").kind == "helix"
    with pytest.raises(EntryExistsError):
        lib.rename("Line A", "Line B")
    renamed = lib.rename("Line A", "Line C")
    assert renamed.name == "Line C" and not lib.exists("Line A")
    assert lib.load("Line C") == line("Line C", dx=0.01)
    assert lib.rename("Line C", "LINE c").name == "LINE c"  # same file, new display name

    with pytest.raises(ConfirmationRequiredError):
        lib.delete("Line B")
    assert lib.exists("Line B")
    lib.delete("Line B", confirm=True)
    assert not lib.exists("Line B")
    with pytest.raises(EntryNotFoundError):
        lib.delete("Line B", confirm=True)
    with pytest.raises(EntryNotFoundError):
        lib.load("nope")
    assert sorted(json_files(lib.data_dir)) == ["line-c.json", "my-helix.json"]
    d = lib.list()[2].to_dict()
    assert json.loads(json.dumps(d))["name"] == "LINE c"


def test_builtins_are_read_only(lib: PathLibrary) -> None:
    assert lib.load("paper-helix") == paper_helix()
    for op in (
        lambda: lib.save(line(), "paper-helix"),
        lambda: lib.save(line(), "Paper Helix"),  # same file stem
        lambda: lib.save(line(), "paper-line", overwrite=True),
        lambda: lib.rename("paper-line", "x"),
        lambda: lib.delete("paper-line", confirm=True),
    ):
        with pytest.raises(ReadOnlyError):
            op()
    lib.save(line("x"))
    with pytest.raises(ReadOnlyError):
        lib.rename("x", "paper-line", overwrite=True)
    assert json_files(lib.data_dir) == ["x.json"]


def test_export_import(lib: PathLibrary, tmp_path: FsPath) -> None:
    helix = Helix((0.2, 0.4, 0.15), 0.05, 1.5, 0.02, name="small helix")
    lib.save(helix)
    data = lib.export_bytes("small helix")
    assert lib.export_file_name("small helix") == "small-helix.json"
    assert json.loads(data)["name"] == "small helix"
    other = PathLibrary(tmp_path / "other")
    entry = other.import_bytes(data)
    assert entry.name == "small helix" and other.load("small helix") == helix
    with pytest.raises(EntryExistsError):
        other.import_bytes(data)
    assert other.import_bytes(data, "copy").name == "copy"
    assert json.loads(lib.export_bytes("paper-line"))["type"] == "line"


@pytest.mark.parametrize(
    ("data", "needle"),
    [
        (b"{not json", "invalid JSON"),
        (
            b'{"format": "guidesim-path", "version": 1, "name": "a", "type": "circle",'
            b' "params": {"center": [0, 0, 0], "radius": -1}}',
            "params.radius",
        ),
        (b'{"format": "guidesim-path", "version": 7}', "version"),
        (b"\xff\xfe", "UTF-8"),
        (b" " * 1_000_001, "too big"),
    ],
)
def test_refused_uploads_leave_library_unchanged(
    lib: PathLibrary, data: bytes, needle: str
) -> None:
    lib.save(line("keep"))
    before = {f: (lib.data_dir / f).read_bytes() for f in json_files(lib.data_dir)}
    with pytest.raises(InvalidPathFileError, match=needle) as err:
        lib.import_bytes(data, "keep", overwrite=True)
    assert "\n" not in str(err.value)
    after = {f: (lib.data_dir / f).read_bytes() for f in json_files(lib.data_dir)}
    assert after == before
    assert [f for f in files(lib.data_dir) if f.startswith(".tmp")] == []


def test_broken_files_are_listed_invalid(lib: PathLibrary, tmp_path: FsPath) -> None:
    lib.save(line("good"))
    (lib.data_dir / "broken.json").write_text('{"format": "guidesim-path"')
    (lib.data_dir / "wrong.json").write_text(json.dumps({"format": "guidesim-path"}))
    (lib.data_dir / "notes.txt").write_text("ignored")
    secret = tmp_path / "secret.json"
    secret.write_text(json.dumps(line("secret").to_spec()))
    os.symlink(secret, lib.data_dir / "link.json")
    entries = {e.key: e for e in lib.list()}
    assert entries["good"].valid
    for key in ("broken", "wrong", "link"):
        assert not entries[key].valid and entries[key].error, key
        assert entries[key].type is None
    assert "invalid JSON" in entries["broken"].error
    assert "not a regular file" in entries["link"].error or "cannot read" in entries["link"].error
    with pytest.raises(InvalidPathFileError):
        lib.load("broken")
    with pytest.raises(InvalidPathFileError):
        lib.load("link")  # symlinks are never followed
    lib.delete("broken", confirm=True)  # a broken file can still be removed
    assert "broken" not in {e.key for e in lib.list()}


# ------------------------------------------------------------------------- atomicity
def test_crash_during_save_keeps_old_file(
    lib: PathLibrary, monkeypatch: pytest.MonkeyPatch
) -> None:
    lib.save(line("a"))
    original = (lib.data_dir / "a.json").read_bytes()

    def crash(src: str, dst: str) -> None:
        raise OSError(5, "simulated crash")

    monkeypatch.setattr(os, "replace", crash)
    with pytest.raises(LibraryError, match="cannot write"):
        lib.save(line("a", dx=0.05), overwrite=True)
    with pytest.raises(LibraryError):
        lib.rename("a", "b")
    with pytest.raises(LibraryError):
        lib.save(line("new"))
    monkeypatch.undo()
    assert (lib.data_dir / "a.json").read_bytes() == original
    assert json_files(lib.data_dir) == ["a.json"]
    assert [f for f in files(lib.data_dir) if f.startswith(".tmp")] == []
    assert lib.load("a") == line("a")


# ------------------------------------------------------------------------- concurrency
def _save_many(lib: PathLibrary, worker: int, rounds: int) -> list[str]:
    """Save to a shared name (no overwrite), a shared name (overwrite) and an own name."""
    outcomes = []
    for r in range(rounds):
        p = Circle((0.3, 0.3, 0.2), 0.05 + 0.001 * worker + 0.0001 * r, name="x")
        for name, overwrite in (("shared", False), ("shared-ow", True), (f"own-{worker}", True)):
            try:
                lib.save(p, name, overwrite=overwrite)
                outcomes.append("ok")
            except EntryExistsError:
                outcomes.append("exists")
        try:
            lib.rename(f"own-{worker}", f"moved-{worker}", overwrite=True)
            lib.rename(f"moved-{worker}", f"own-{worker}")
        except EntryExistsError:
            outcomes.append("exists")
    return outcomes


def _check_all_valid(lib: PathLibrary, workers: int) -> None:
    entries = lib.list()
    assert all(e.valid for e in entries), [e.error for e in entries if not e.valid]
    keys = {e.key for e in entries if not e.read_only}
    assert keys == {"shared", "shared-ow", *(f"own-{i}" for i in range(workers))}
    assert [f for f in files(lib.data_dir) if f.startswith(".tmp")] == []


def test_concurrent_saves_from_threads(lib: PathLibrary) -> None:
    results: list[list[str]] = []
    errors: list[BaseException] = []
    barrier = threading.Barrier(8)

    def work(i: int) -> None:
        barrier.wait()
        try:
            results.append(_save_many(lib, i, 6))
        except BaseException as exc:
            errors.append(exc)

    threads = [threading.Thread(target=work, args=(i,)) for i in range(8)]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    assert errors == []
    flat = [o for r in results for o in r]
    assert flat.count("ok") == 8 * 6 * 2 + 1  # overwrites always succeed, "shared" once
    assert flat.count("exists") == 8 * 6 - 1  # every other "shared" save is refused
    _check_all_valid(lib, 8)


def _process_worker(data_dir: str, worker: int, start: object, queue: object) -> None:
    start.wait()  # type: ignore[attr-defined]
    try:
        queue.put((worker, _save_many(PathLibrary(data_dir), worker, 6), ""))  # type: ignore[attr-defined]
    except BaseException as exc:
        queue.put((worker, [], f"{type(exc).__name__}: {exc}"))  # type: ignore[attr-defined]


def test_concurrent_saves_from_processes(lib: PathLibrary) -> None:
    ctx = mp.get_context("fork")
    start, queue = ctx.Event(), ctx.Queue()
    procs = [
        ctx.Process(target=_process_worker, args=(str(lib.data_dir), i, start, queue))
        for i in range(4)
    ]
    for p in procs:
        p.start()
    start.set()
    out = [queue.get(timeout=60) for _ in procs]
    for p in procs:
        p.join(timeout=60)
        assert p.exitcode == 0
    assert [err for _, _, err in out if err] == []
    flat = [o for _, r, _ in out for o in r]
    assert flat.count("exists") == 4 * 6 - 1
    _check_all_valid(lib, 4)


def test_file_shadowing_a_builtin_is_flagged(lib: PathLibrary) -> None:
    lib.data_dir.mkdir(parents=True)
    (lib.data_dir / "paper-line.json").write_text(json.dumps(line("paper-line").to_spec()))
    shadow = [e for e in lib.list() if not e.read_only]
    assert len(shadow) == 1 and not shadow[0].valid and "built-in" in shadow[0].error
    assert lib.load("paper-line").name == "paper-line"
    assert lib.load("paper-line") != line("paper-line")

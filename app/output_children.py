"""The CSV and the plots of ``guidesim run``, made in two child processes while it simulates.

Importing matplotlib, drawing the three figures and formatting the 30 000-line CSV take
about as long as the simulation loop itself; on a machine with two cores they overlap with
the run instead of following it:

1. :meth:`OutputChildren.start`, first thing in ``guidesim run``: the first child
   (``python -m app.output_children csv path3d error``) imports matplotlib while the parent
   imports MuJoCo;
2. :meth:`OutputChildren.setup` (title, output directory, reference points), once the
   scenario is known: the second child (``... timeseries``, the figure that takes longest
   to draw) starts and imports matplotlib while the parent simulates; both build their
   empty figures. Started one after the other, the children never compete with the parent
   and each other for two cores at once (on a quiet machine);
3. :meth:`OutputChildren.csv_rows` (blocks of rows, during the run): the first child
   formats ``trajectory.csv`` (:func:`app.columns.csv_lines`) into a ``.partial`` file;
4. :meth:`OutputChildren.rows` (the trajectory), when the simulation ends: the children
   draw ``path3d.png`` and ``timeseries.png`` while the parent computes the path error;
5. :meth:`OutputChildren.error` (path error): the first child draws ``error.png``;
   :meth:`OutputChildren.finish` says the CSV is complete (the child renames it into place)
   and waits for both: the outputs are complete when the command returns. A failure in a
   child is raised there as :class:`OutputError`, one line (the CLI prints it, exit 2).

Messages are pickled tuples on each child's stdin (a pipe only this process holds). If the
parent ends early (a failed run), a child sees the end of its input before the CSV is
complete: it deletes the partial file and exits. The figures are
:class:`app.run_figures.RunFigures` and the CSV lines :func:`app.columns.csv_lines`, the
same code as the in-process outputs (:func:`app.runner.write_outputs` without children), so
the files are the same.
"""

from __future__ import annotations

import contextlib
import os
import pickle
import queue
import subprocess
import sys
import tempfile
import threading
from collections.abc import Iterator
from pathlib import Path as FsPath
from typing import Any, BinaryIO

import numpy as np

from app.text import UserError

EXIT_FAILED = 1
NICE = 5  # the children's niceness increment (Unix)
_PYTHONPATH = os.environ.get("PYTHONPATH", "")
CSV_FILE = "trajectory.csv"
#: what each child makes, in the order they start: "csv" and the figures it draws (stems
#: of app.run_figures.FIGURE_FILES)
GROUPS: tuple[tuple[str, ...], ...] = (("csv", "path3d", "error"), ("timeseries",))


def _figures(jobs: tuple[str, ...]) -> tuple[str, ...]:
    """The figure stems among a child's jobs (all but "csv")."""
    return tuple(j for j in jobs if j != "csv")


class OutputError(UserError):
    """An output process failed; the message is its one-line reason."""


class _Proc:
    """One output process: its stdin pipe and its stderr (a temporary file, which the
    child can never block on)."""

    def __init__(self, cmd: list[str], jobs: tuple[str, ...]) -> None:
        self.jobs = jobs
        self.stderr = tempfile.TemporaryFile()  # noqa: SIM115 (closed by reason/abandon)
        root = str(FsPath(__file__).resolve().parents[1])  # the directory holding app/
        env = {**os.environ, "PYTHONPATH": os.pathsep.join(filter(None, (root, _PYTHONPATH)))}
        self.popen = subprocess.Popen(
            cmd, stdin=subprocess.PIPE, stdout=subprocess.DEVNULL, stderr=self.stderr, env=env
        )

    def send(self, msg: tuple[Any, ...]) -> None:
        stdin = self.popen.stdin
        assert stdin is not None
        with contextlib.suppress(BrokenPipeError):  # the child has ended: finish() says why
            pickle.dump(msg, stdin, protocol=pickle.HIGHEST_PROTOCOL)
            stdin.flush()

    def close_input(self) -> None:
        stdin = self.popen.stdin
        if stdin is not None and not stdin.closed:
            with contextlib.suppress(BrokenPipeError):
                stdin.close()

    def reason(self, code: int) -> str:
        """The last line the child wrote to stderr, or its exit code."""
        self.stderr.seek(0)
        lines = self.stderr.read().decode("utf-8", "replace").strip().splitlines()
        self.stderr.close()
        return lines[-1] if lines else f"the output process ended with exit code {code}"


class OutputChildren:
    """The parent's handle on the output processes (see the module docstring)."""

    def __init__(self, commands: list[list[str]]) -> None:
        self._commands = commands  # one per GROUPS entry; the first starts now
        self._procs = [_Proc(commands[0], GROUPS[0])]
        self._files: list[FsPath] = []
        self._out_dir = FsPath()
        self._ref = np.zeros((0, 3))

    @classmethod
    def start(cls, commands: list[list[str]] | None = None) -> OutputChildren:
        """Start the first child. ``commands`` replace the children's command lines (one
        per :data:`GROUPS` entry; tests start failing ones)."""
        # -P (Python 3.11+): the working directory does not go first on the child's path (an
        # unrelated ./app would win); this package's root is on its PYTHONPATH (see _Proc)
        safe = ["-P"] if sys.version_info >= (3, 11) else []
        return cls(
            commands or [[sys.executable, *safe, "-m", "app.output_children", *g] for g in GROUPS]
        )

    def setup(self, title: str, out_dir: FsPath, ref: np.ndarray) -> None:
        """The figures' title, the output directory (made when the first rows arrive) and
        the reference points r_p(s) (M, 3) [m] to draw; the second child starts, and the
        children build their figures."""
        from app.run_figures import FIGURE_FILES

        self._out_dir, self._ref = out_dir, ref
        self._files = [out_dir / CSV_FILE, *(out_dir / name for name in FIGURE_FILES)]
        self._procs += [
            _Proc(cmd, g) for cmd, g in zip(self._commands[1:], GROUPS[1:], strict=True)
        ]
        self._send(("setup", title, str(out_dir)))

    def csv_rows(self, rows: np.ndarray) -> None:
        """The next block of trajectory rows (``run_scenario(stream_rows=...)``)."""
        self._out_dir.mkdir(parents=True, exist_ok=True)
        self._send(("csv", rows), "csv")

    def rows(self, rows: np.ndarray) -> None:
        """All the run's rows (N, len(COLUMNS)), when the simulation has ended
        (``run_scenario(on_rows=...)``): the children draw the path and the time series."""
        from app.run_figures import plot_columns

        self._out_dir.mkdir(parents=True, exist_ok=True)
        for p in self._procs:  # each child gets the columns of its own figures
            figures = _figures(p.jobs)
            if figures:
                p.send(("series", plot_columns(rows, figures), self._ref))

    def error(self, path_error_m: np.ndarray) -> None:
        """Eq. (23) per row [m], to the child that draws ``error.png`` only (another could
        be busy drawing and not read it yet)."""
        self._send(("error", path_error_m), "error")

    def finish(self) -> list[FsPath]:
        """The CSV is complete; wait for the children. The files they wrote (the CSV
        first), or :class:`OutputError`."""
        self._send(("csv-end",), "csv")
        for p in self._procs:
            p.close_input()
        failures = []
        for p in self._procs:
            code = p.popen.wait()
            if code != 0:
                failures.append(p.reason(code))
            else:
                p.stderr.close()
        if failures:
            raise OutputError(f"outputs: {failures[0]}")
        return list(self._files)

    def abandon(self) -> None:
        """The run failed: stop the children (nothing is left to write) and reap them; a
        partial CSV is deleted (by the child at the end of its input, else here)."""
        for p in self._procs:
            p.close_input()
            if p.popen.poll() is None:
                p.popen.kill()
            p.popen.wait()
            p.stderr.close()
        if self._files:
            _partial(self._out_dir).unlink(missing_ok=True)

    def _send(self, msg: tuple[Any, ...], *jobs: str) -> None:
        for p in self._procs:
            if not jobs or set(jobs) & set(p.jobs):
                p.send(msg)


def _partial(out_dir: FsPath) -> FsPath:
    return out_dir / (CSV_FILE + ".partial")


def _messages(stdin: BinaryIO) -> Iterator[tuple[Any, ...]]:
    """The parent's messages in order, until the end of its input. A thread reads them as
    they come, so the parent's writes never wait for this process to finish a job (the
    simulation would stall on a full pipe)."""
    box: queue.SimpleQueue[tuple[Any, ...] | BaseException | None] = queue.SimpleQueue()

    def read() -> None:
        try:
            while True:
                box.put(pickle.load(stdin))
        except EOFError:
            box.put(None)
        except BaseException as exc:  # handed to the main thread
            box.put(exc)

    def in_order() -> Iterator[tuple[Any, ...]]:
        while (msg := box.get()) is not None:
            if isinstance(msg, BaseException):
                raise msg
            yield msg

    threading.Thread(target=read, name="read-parent", daemon=True).start()  # now, not lazily
    return in_order()


def _serve(stdin: BinaryIO, jobs: tuple[str, ...]) -> None:
    """A child's side: act on the messages in order (``jobs``: see :data:`GROUPS`)."""
    messages = _messages(stdin)  # reading starts now, before the imports
    import matplotlib.figure  # noqa: F401  (imported now, while the parent simulates)

    from app.columns import CSV_HEADER, csv_lines
    from app.run_figures import RunFigures

    first = next(messages, None)
    if first is None:
        return  # the parent ended before a run began
    kind, title, out = first
    assert kind == "setup"
    figs = RunFigures(title, _figures(jobs))
    out_dir = FsPath(out)
    csv = None
    cols: dict[str, np.ndarray] = {}
    failed: Exception | None = None  # a figure that failed: the CSV is still completed

    def open_csv() -> Any:
        f = open(_partial(out_dir), "w")  # noqa: SIM115 (closed at csv-end, or below)
        f.write(CSV_HEADER)
        return f

    try:
        for msg in messages:
            if msg[0] == "csv":
                csv = csv or open_csv()
                csv.write(csv_lines(msg[1]))
            elif msg[0] == "csv-end":
                csv = csv or open_csv()  # no rows at all: the header alone, as csv_text
                csv.close()
                os.replace(_partial(out_dir), out_dir / CSV_FILE)
                csv = None
            elif msg[0] in ("series", "error") and failed is None:
                try:
                    if msg[0] == "series":
                        cols = msg[1]
                        figs.draw_path_and_series(cols, msg[2], out_dir)
                    else:
                        figs.draw_error(cols, msg[1], out_dir)
                except Exception as exc:
                    failed = exc
    finally:
        if csv is not None:  # the parent stopped before the CSV was complete
            csv.close()
            _partial(out_dir).unlink(missing_ok=True)
    if failed is not None:
        raise failed


def main(argv: list[str]) -> int:
    """``python -m app.output_children JOB...``: ``csv`` and/or figure stems."""
    if hasattr(os, "nice"):  # the simulating parent first when cores are scarce: it is
        # the critical path (the simulation, then the path error that error.png needs)
        with contextlib.suppress(OSError):
            os.nice(NICE)
    try:
        _serve(sys.stdin.buffer, tuple(argv))
    except Exception as exc:  # one line for the parent's OutputError, never a traceback
        from app.text import one_line

        sys.stderr.write(one_line(f"{type(exc).__name__}: {exc}") + "\n")
        return EXIT_FAILED
    return 0


if __name__ == "__main__":
    _code = main(sys.argv[1:])
    # Every file is closed: leave without the interpreter's teardown (unloading matplotlib
    # takes 0.1-0.5 s, which the parent would wait for).
    sys.stderr.flush()
    os._exit(_code)

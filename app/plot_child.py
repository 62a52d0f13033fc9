"""The plots of ``guidesim run``, drawn in a child process while the parent simulates.

Importing matplotlib and drawing the three figures takes about as long as the simulation
loop itself; on a machine with two cores it overlaps with the run instead of following it:

1. :meth:`PlotChild.start`, first thing in ``guidesim run``: the child (``python -m
   app.plot_child``) imports matplotlib while the parent imports MuJoCo and simulates;
2. :meth:`PlotChild.setup` (title, output directory, reference points), once the scenario
   is known: the child builds the empty figures;
3. :meth:`PlotChild.rows` (the trajectory), when the simulation ends: the child draws
   ``path3d.png`` and ``timeseries.png`` while the parent computes the path error and
   writes the CSV;
4. :meth:`PlotChild.error` (path error), then :meth:`PlotChild.finish`, which waits for
   the child: the outputs are complete when the command returns. A failure in the child is
   raised there as :class:`PlotError`, one line (the CLI prints it, exit code 2).

Messages are pickled tuples on the child's stdin (a pipe only this process holds). If the
parent ends early, the child sees the end of its input and exits without writing a file.
The figures are :class:`app.run_figures.RunFigures`, the same code as the in-process
:func:`app.plots.plot_run`, so the PNGs are the same.
"""

from __future__ import annotations

import contextlib
import pickle
import subprocess
import sys
import tempfile
from pathlib import Path as FsPath
from typing import Any, BinaryIO

import numpy as np

from app.text import UserError

EXIT_PLOT_FAILED = 1


class PlotError(UserError):
    """The plotting process failed; the message is its one-line reason."""


class PlotChild:
    """The parent's handle on one plotting process (see the module docstring)."""

    def __init__(self, proc: subprocess.Popen[bytes], stderr: BinaryIO) -> None:
        self._proc = proc
        self._stderr = stderr  # a temporary file: the child can never block on it
        self._files: list[FsPath] = []
        self._out_dir = FsPath()
        self._ref = np.zeros((0, 3))

    @classmethod
    def start(cls, argv: list[str] | None = None) -> PlotChild:
        """Start the child; ``argv`` replaces its command (tests start a failing one)."""
        err = tempfile.TemporaryFile()  # noqa: SIM115 (closed by finish/abandon)
        cmd = argv or [sys.executable, "-m", "app.plot_child"]
        proc = subprocess.Popen(cmd, stdin=subprocess.PIPE, stdout=subprocess.DEVNULL, stderr=err)
        return cls(proc, err)

    def setup(self, title: str, out_dir: FsPath, ref: np.ndarray) -> None:
        """The figures' title, the directory the PNGs go to and the reference points r_p(s)
        (M, 3) [m] to draw; the child builds the empty figures."""
        from app.run_figures import FIGURE_FILES

        self._out_dir, self._ref = out_dir, ref
        self._files = [out_dir / name for name in FIGURE_FILES]
        self._send(("setup", title, str(out_dir)))

    def rows(self, rows: np.ndarray) -> None:
        """The run's trajectory rows (N, len(COLUMNS)), when the simulation has ended
        (``run_scenario(on_rows=...)``): the output directory is made now, and the child
        draws the path and the time series."""
        from app.run_figures import plot_columns

        self._out_dir.mkdir(parents=True, exist_ok=True)
        self._send(("series", plot_columns(rows), self._ref))

    def error(self, path_error_m: np.ndarray) -> None:
        """Eq. (23) per row [m]; the last message."""
        self._send(("error", path_error_m))

    def finish(self) -> list[FsPath]:
        """Wait for the child; the PNGs it wrote, or :class:`PlotError`."""
        self._close_input()
        code = self._proc.wait()
        if code != 0:
            raise PlotError(f"plots: {self._reason(code)}")
        return list(self._files)

    def abandon(self) -> None:
        """The run failed: stop the child (it has nothing to draw) and reap it."""
        self._close_input()
        if self._proc.poll() is None:
            self._proc.kill()
        self._proc.wait()
        self._stderr.close()

    def _send(self, msg: tuple[Any, ...]) -> None:
        assert self._proc.stdin is not None
        with contextlib.suppress(BrokenPipeError):  # the child has ended: finish() says why
            pickle.dump(msg, self._proc.stdin, protocol=pickle.HIGHEST_PROTOCOL)
            self._proc.stdin.flush()

    def _close_input(self) -> None:
        stdin = self._proc.stdin
        if stdin is not None and not stdin.closed:
            with contextlib.suppress(BrokenPipeError):
                stdin.close()

    def _reason(self, code: int) -> str:
        self._stderr.seek(0)
        lines = self._stderr.read().decode("utf-8", "replace").strip().splitlines()
        self._stderr.close()
        if lines:
            return lines[-1]
        return f"the plotting process ended with exit code {code}"


def _serve(stdin: BinaryIO) -> None:
    """The child's side: read the messages in order and draw."""
    import matplotlib.figure  # noqa: F401  (imported now, while the parent simulates)

    from app.run_figures import RunFigures

    try:
        kind, title, out = pickle.load(stdin)
    except EOFError:
        return  # the parent ended before a run began
    assert kind == "setup"
    figs = RunFigures(title)
    out_dir = FsPath(out)
    try:
        kind, cols, ref = pickle.load(stdin)
        assert kind == "series"
        figs.draw_path_and_series(cols, ref, out_dir)
        kind, d = pickle.load(stdin)
        assert kind == "error"
    except EOFError:
        return  # the parent stopped (its own error is what the user sees)
    figs.draw_error(cols, d, out_dir)


def main() -> int:
    try:
        _serve(sys.stdin.buffer)
    except Exception as exc:  # one line for the parent's PlotError, never a traceback
        from app.text import one_line

        sys.stderr.write(one_line(f"{type(exc).__name__}: {exc}") + "\n")
        return EXIT_PLOT_FAILED
    return 0


if __name__ == "__main__":
    sys.exit(main())

"""The plots of ``guidesim run``, drawn in two child processes while the parent simulates.

Importing matplotlib and drawing the three figures takes about as long as the simulation
loop itself; on a machine with two cores it overlaps with the run instead of following it:

1. :meth:`PlotChild.start`, first thing in ``guidesim run``: the first child (``python -m
   app.plot_child path3d error``) imports matplotlib while the parent imports MuJoCo;
2. :meth:`PlotChild.setup` (title, output directory, reference points), once the scenario
   is known: the second child (``... timeseries``, the figure that takes longest to draw)
   starts and imports matplotlib while the parent simulates; both build their empty
   figures. Started one after the other, the children never compete with the parent and
   each other for two cores at once (a quiet machine);
3. :meth:`PlotChild.rows` (the trajectory), when the simulation ends: the children draw
   ``path3d.png`` and ``timeseries.png`` while the parent computes the path error and
   writes the CSV;
4. :meth:`PlotChild.error` (path error): the first child draws ``error.png``;
   :meth:`PlotChild.finish` waits for both: the outputs are complete when the command
   returns. A failure in a child is raised there as :class:`PlotError`, one line (the CLI
   prints it, exit code 2).

Messages are pickled tuples on each child's stdin (a pipe only this process holds); each
child draws its own figures. If the parent ends early, a child sees
the end of its input and exits without writing a file. The figures are
:class:`app.run_figures.RunFigures`, the same code as the in-process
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
#: the figures each child draws, in the order they start (app.run_figures.FIGURE_FILES stems)
GROUPS: tuple[tuple[str, ...], ...] = (("path3d", "error"), ("timeseries",))


class PlotError(UserError):
    """A plotting process failed; the message is its one-line reason."""


class _Proc:
    """One plotting process: its stdin pipe and its stderr (a temporary file, which the
    child can never block on)."""

    def __init__(self, cmd: list[str], figures: tuple[str, ...]) -> None:
        self.figures = figures
        self.stderr = tempfile.TemporaryFile()  # noqa: SIM115 (closed by reason/abandon)
        self.popen = subprocess.Popen(
            cmd, stdin=subprocess.PIPE, stdout=subprocess.DEVNULL, stderr=self.stderr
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
        return lines[-1] if lines else f"the plotting process ended with exit code {code}"


class PlotChild:
    """The parent's handle on the plotting processes (see the module docstring)."""

    def __init__(self, commands: list[list[str]]) -> None:
        self._commands = commands  # one per GROUPS entry; the first starts now
        self._procs = [_Proc(commands[0], GROUPS[0])]
        self._files: list[FsPath] = []
        self._out_dir = FsPath()
        self._ref = np.zeros((0, 3))

    @classmethod
    def start(cls, commands: list[list[str]] | None = None) -> PlotChild:
        """Start the first child. ``commands`` replace the children's command lines (one
        per :data:`GROUPS` entry; tests start failing ones)."""
        return cls(commands or [[sys.executable, "-m", "app.plot_child", *g] for g in GROUPS])

    def setup(self, title: str, out_dir: FsPath, ref: np.ndarray) -> None:
        """The figures' title, the directory the PNGs go to and the reference points r_p(s)
        (M, 3) [m] to draw; the other child starts, and the children build their figures."""
        from app.run_figures import FIGURE_FILES

        self._out_dir, self._ref = out_dir, ref
        self._files = [out_dir / name for name in FIGURE_FILES]
        self._procs += [
            _Proc(cmd, g) for cmd, g in zip(self._commands[1:], GROUPS[1:], strict=True)
        ]
        self._send(("setup", title, str(out_dir)))

    def rows(self, rows: np.ndarray) -> None:
        """The run's trajectory rows (N, len(COLUMNS)), when the simulation has ended
        (``run_scenario(on_rows=...)``): the output directory is made now, and the
        children draw the path and the time series."""
        from app.run_figures import plot_columns

        self._out_dir.mkdir(parents=True, exist_ok=True)
        self._send(("series", plot_columns(rows), self._ref))

    def error(self, path_error_m: np.ndarray) -> None:
        """Eq. (23) per row [m]; the last message, to the child that draws ``error.png``
        only (another could be busy drawing and not read it yet)."""
        for p in self._procs:
            if "error" in p.figures:
                p.send(("error", path_error_m))

    def finish(self) -> list[FsPath]:
        """Wait for the children; the PNGs they wrote, or :class:`PlotError`."""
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
            raise PlotError(f"plots: {failures[0]}")
        return list(self._files)

    def abandon(self) -> None:
        """The run failed: stop the children (they have nothing to draw) and reap them."""
        for p in self._procs:
            p.close_input()
            if p.popen.poll() is None:
                p.popen.kill()
            p.popen.wait()
            p.stderr.close()

    def _send(self, msg: tuple[Any, ...]) -> None:
        for p in self._procs:
            p.send(msg)


def _serve(stdin: BinaryIO, figures: tuple[str, ...]) -> None:
    """A child's side: read the messages in order and draw ``figures``."""
    import matplotlib.figure  # noqa: F401  (imported now, while the parent simulates)

    from app.run_figures import RunFigures

    try:
        kind, title, out = pickle.load(stdin)
    except EOFError:
        return  # the parent ended before a run began
    assert kind == "setup"
    figs = RunFigures(title, figures)
    out_dir = FsPath(out)
    try:
        kind, cols, ref = pickle.load(stdin)
        assert kind == "series"
        figs.draw_path_and_series(cols, ref, out_dir)
        if "error" not in figures:
            return
        kind, d = pickle.load(stdin)
        assert kind == "error"
    except EOFError:
        return  # the parent stopped (its own error is what the user sees)
    figs.draw_error(cols, d, out_dir)


def main(argv: list[str]) -> int:
    """``python -m app.plot_child FIGURE...``: draw these figures (stems of FIGURE_FILES)."""
    try:
        _serve(sys.stdin.buffer, tuple(argv))
    except Exception as exc:  # one line for the parent's PlotError, never a traceback
        from app.text import one_line

        sys.stderr.write(one_line(f"{type(exc).__name__}: {exc}") + "\n")
        return EXIT_PLOT_FAILED
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))

"""Rolling plots (10 s window, viser's uPlot) and the status line."""

from __future__ import annotations

from typing import Any, cast

import numpy as np
import viser

from app.web.snapshot import History, Snapshot

# ISO/TS 15066 Annex A limits used by the paper: transient hand, quasi-static hand/arm [mm/s]
ISO_HAND_MM_S, ISO_ARM_MM_S = 1300.0, 650.0

_PLOTS = (
    ("s(t)", (("s", "#d62728", "s"),)),
    (
        "force in TNB [N]",
        (("f_t", "#d62728", "t"), ("f_n", "#2ca02c", "n"), ("f_b", "#1f77b4", "b")),
    ),
    ("speed [mm/s] and damping c [N·s/m ÷ 10]", (("v", "#9467bd", "v"), ("c", "#8c564b", "c/10"))),
    ("tracking error |TCP − r_d| [mm]", (("err_mm", "#ff7f0e", "error"),)),
)
_SCALE = {"v": 1e3, "c": 0.1}  # v in mm/s, c/10 so both fit one axis


class Plots:
    """Four uPlot charts and a status markdown line; refresh with :meth:`update`."""

    def __init__(self, server: viser.ViserServer) -> None:
        gui = server.gui
        self.status = gui.add_markdown("starting…")
        self.handles: list[tuple[viser.GuiUplotHandle, tuple[str, ...]]] = []
        cols = History.COLUMNS
        empty = np.zeros(2)
        with gui.add_folder("Plots (last 10 s)"):
            for title, series in _PLOTS:
                h = gui.add_uplot(
                    data=(empty,) * (len(series) + 1),
                    series=cast(
                        Any,
                        (
                            {"label": "t − now [s]"},
                            *(
                                {"label": lab, "stroke": color, "width": 1.5}
                                for _, color, lab in series
                            ),
                        ),
                    ),
                    scales={"x": {"time": False, "auto": True}, "y": {"auto": True}},
                    title=title,
                    aspect=2.0,
                )
                self.handles.append((h, tuple(name for name, _, _ in series)))
        self._idx = {c: i for i, c in enumerate(cols)}
        self._status_text = ""

    def update(self, snap: Snapshot, history: History) -> None:
        rows = history.series()
        if len(rows) >= 2:
            x = (rows[:, 0] - rows[-1, 0]).astype(np.float64)
            for handle, names in self.handles:
                ys = tuple(rows[:, self._idx[n]] * _SCALE.get(n, 1.0) for n in names)
                handle.data = (x, *ys)
        text = status_line(snap)
        if text != self._status_text:
            self.status.content = text
            self._status_text = text


def status_line(snap: Snapshot) -> str:
    """One markdown line: time, s, mode, error, RMSE, real-time factor, µs per tick."""
    state = "▶" if snap.playing else "⏸"
    demo = " · demo" if snap.demo else ""
    return (
        f"{state} **t** {snap.clock_s:7.2f} s · **s** {snap.s:.4f} · **mode** {snap.mode}"
        f" · **err** {snap.err_mm:.3f} mm · **RMSE** {snap.rmse_mm:.3f} mm"
        f" · **RTF** {snap.rtf:.2f} (×{snap.speed:g}) · {snap.us_per_tick:.0f} µs/tick"
        f" · {snap.inner}{demo}"
    )


def top_speed_line(f_bar: float, c_min: float) -> str:
    """Top speed f̄/c_min against the ISO/TS 15066 hand/arm limits."""
    v = f_bar / c_min * 1e3
    ok = "✅" if v <= ISO_ARM_MM_S else "⚠"
    return (
        f"{ok} top speed f̄/c_min = **{v:.0f} mm/s** (ISO/TS 15066: hand {ISO_HAND_MM_S:.0f},"
        f" arm {ISO_ARM_MM_S:.0f} mm/s)"
    )

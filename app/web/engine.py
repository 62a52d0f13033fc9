"""The simulation as the GUI drives it; used only from the sim thread (no locks inside).

:meth:`SimEngine.apply` executes one :mod:`command <app.web.commands>` between ticks;
:meth:`SimEngine.tick` advances 1 ms with the mouse springs, typed forces and a running
parameter ramp; :meth:`SimEngine.snapshot` publishes the state. A refused command leaves
every setting as it was and puts a :class:`~app.web.commands.Refused` in :attr:`outbox`.
"""

from __future__ import annotations

import dataclasses
import math
import queue
from typing import Any

import numpy as np

from app.forces import ForceSchedule, Push
from app.runner import make_config
from app.scenario import BUILTIN_SCENARIOS, Scenario, load_scenario
from app.settings import apply_overrides
from app.simulation import HAND_AT_TCP, SimConfig, Simulation
from app.web import commands as cmd
from app.web.ramp import RAMP_S, ParamRamp
from app.web.snapshot import History, Snapshot
from app.web.spring import Hands, SpringSettings
from controllers import INNER_LOOPS, ControllerParams, PluginError
from controllers.meta import check_live

SPEED_RANGE = (0.05, 2.0)  # allowed sim/wall speed factors [-]
MAX_TIMED_FORCE_N = 200.0
MAX_TIMED_DURATION_S = 60.0
# Live changes from the GUI are checked here on the server, whatever a client sends (a
# websocket client need not respect a widget's range): each setting's declared live range
# (controllers.meta.param(range=...), every element of a gain vector), and
# |x| <= LIVE_MAX_ABS for a number without a declared range.
LIVE_MAX_ABS = 1e6


class CommandError(ValueError):
    """A GUI command has a bad argument; one-line message."""


class SimEngine:
    """Owns the :class:`Simulation`; every method runs in the sim thread."""

    def __init__(
        self,
        scenario: Scenario,
        *,
        inner: str = "smc",
        seed: int = 0,
        admittance: str = "paper",
        hand_at: tuple[float, float, float] = HAND_AT_TCP,
        realism: str | None = None,
        overrides: dict[str, Any] | None = None,
    ) -> None:
        """``realism``: a profile name (app/realism_profiles.py); None = the scenario's.
        ``overrides``: ``--set`` values of the command line; they apply after the profile and
        the scenario's own, and again whenever a scenario is loaded."""
        self.seed = seed
        self.overrides = dict(overrides or {})
        self.admittance = admittance
        self.hand_at = hand_at  # where the mouse's spring acts: tool frame, rel. TCP [m]
        self.realism_profile = realism
        self.outbox: queue.SimpleQueue[cmd.Event] = queue.SimpleQueue()
        self.hands = Hands()
        self.history = History()
        self.playing = True
        self.speed = 1.0
        self.clock = 0.0  # display clock [s]
        self.total_ticks = 0
        self.mark = 0  # the last cmd.Mark applied; snapshots carry it
        self.diverged = 0  # divergences recovered from (see recover)
        self.last_good_s = 0.0  # s at the last healthy check [-]
        self.recording: Any = None  # app.web.recording_panel.LiveRecording while recording
        self.last_session: Any = None  # the last recording stopped (app.session.Session)
        self.playback: Snapshot | None = None  # a replayed frame shown instead of the live sim
        self.playback_history: History | None = None  # the plots' window at that frame
        self._load(scenario, inner)

    # -- setup ---------------------------------------------------------------------------
    def _load(self, scenario: Scenario, inner: str) -> None:
        self.scenario = scenario
        config = dataclasses.replace(
            make_config(
                scenario,
                inner=inner,
                seed=self.seed,
                admittance=self.admittance,
                profile_name=self.realism_profile,
                overrides=self.overrides,
            ),
            hand_at=self.hand_at,
        )
        self.params: ControllerParams = config.params  # last valid settings (ramp target)
        self.realism = config.realism
        self.inner = config.inner
        self.admittance = config.admittance
        self.sim = Simulation(scenario.path, config, None, record=False)
        self._restarted()

    def _config(self) -> SimConfig:
        return SimConfig(
            self.params,
            self.realism,
            self.inner,
            self.seed,
            hand_at=self.hand_at,
            admittance=self.admittance,
        )

    def _restarted(self) -> None:
        self.demo = self.sim.schedule.pushes != []
        self.ramp: ParamRamp | None = None
        self.timed = ForceSchedule([])
        self.hands.clear()
        self._err_sq, self._err_n = 0.0, 0
        self.history.clear()
        self.last = self._make_snapshot()

    @property
    def dt(self) -> float:
        return self.sim.dt

    # -- commands ------------------------------------------------------------------------
    def apply(self, c: cmd.Command) -> None:
        """Execute one command; user errors become a :class:`Refused` event."""
        from app.errors import USER_ERRORS

        refusable: tuple[type[BaseException], ...] = (*USER_ERRORS, CommandError, ValueError)
        try:
            self._apply(c)
        except refusable as exc:
            keys = tuple(c.values) if isinstance(c, cmd.SetSettings) else ()
            self.outbox.put(cmd.Refused(str(exc), keys, getattr(c, "client_id", None)))

    def drain(self, commands: queue.SimpleQueue[cmd.Command]) -> int:
        n = 0
        while True:
            try:
                c = commands.get_nowait()
            except queue.Empty:
                return n
            self.apply(c)
            n += 1

    def _apply(self, c: cmd.Command) -> None:
        if isinstance(c, cmd.HandGrab | cmd.HandMove):
            a = np.asarray(c.anchor, dtype=float)
            if a.shape != (3,) or not np.all(np.isfinite(a)) or np.abs(a).max() > 100.0:
                raise CommandError(f"push: gizmo position must be 3 finite numbers (got {a})")
        if isinstance(c, cmd.HandGrab):
            self.hands.grab(c.client_id, c.anchor)
        elif isinstance(c, cmd.HandMove):
            self.hands.move(c.client_id, c.anchor)
        elif isinstance(c, cmd.HandRelease):
            self.hands.release(c.client_id)
        elif isinstance(c, cmd.SetSettings):
            self._set_settings(c.values)
        elif isinstance(c, cmd.SetInner):
            if c.name not in INNER_LOOPS:  # registered only: a browser never loads a file
                raise CommandError(f"inner: unknown controller {c.name!r}")
            if c.name != self.inner:
                try:
                    self.sim.switch_inner(c.name)  # recorded when recording
                except PluginError as exc:  # its constructor failed: keep the running one
                    raise CommandError(str(exc)) from None
                self.inner = c.name
                self.sim.config = self._config()
                self.outbox.put(cmd.SettingsChanged(c.client_id))  # its gain folder shows
        elif isinstance(c, cmd.Play):
            self.playing = True
        elif isinstance(c, cmd.Pause):
            self.playing = False
        elif isinstance(c, cmd.Step):
            for _ in range(max(0, min(int(c.ticks), 10_000))):
                self.tick()
            self.last = self._make_snapshot()
        elif isinstance(c, cmd.Reset):
            self.sim.schedule = ForceSchedule([])
            self._restart_at(0.0)
        elif isinstance(c, cmd.PlayDemo):
            self.sim.schedule = self.scenario.schedule(self.seed)
            self._restart_at(0.0)
        elif isinstance(c, cmd.SetSpeed):
            lo, hi = SPEED_RANGE
            if not (math.isfinite(c.factor) and lo <= c.factor <= hi):
                raise CommandError(f"speed: must be in [{lo}, {hi}] (got {c.factor})")
            self.speed = float(c.factor)
        elif isinstance(c, cmd.LoadScenario):
            if c.name not in BUILTIN_SCENARIOS:
                raise CommandError(f"scenario: unknown {c.name!r}")
            self._load(load_scenario(c.name), self.inner)
            self.outbox.put(cmd.SettingsChanged(c.client_id))
        elif isinstance(c, cmd.Mark):
            self.mark = int(c.mark)
        elif isinstance(c, cmd.SetSpring):
            self.hands.settings = SpringSettings(c.k_n_per_m, c.f_max_n)
        elif isinstance(c, cmd.TimedForce):
            self._add_timed_force(c)
        elif callable(getattr(c, "apply_to", None)):  # feature commands (designer, recording)
            c.apply_to(self)
        else:
            raise CommandError(f"unknown command {type(c).__name__}")

    def _set_settings(self, values: dict[str, Any]) -> None:
        check_live_values(values)
        params, realism = apply_overrides(self.params, self.realism, values)
        self.sim.controller.check_params(params)  # a part that cannot take it live: refused
        if realism != self.realism:
            # The plant and the nominal model are built from Realism: rebuild, keep s.
            self.params, self.realism = params, realism
            s = self.sim.controller.outer.s
            schedule = self.sim.schedule
            self.sim = Simulation(self.scenario.path, self._config(), schedule, record=False)
            self._restart_at(s)
            self.outbox.put(cmd.SettingsChanged())
            return
        if params != self.params:
            current = self.sim.controller.params
            self.ramp = ParamRamp(current, params, round(RAMP_S / self.dt))
            self.params = params
            self.sim.config = self._config()
        self.outbox.put(cmd.SettingsChanged())

    def _restart_at(self, s0: float) -> None:
        self.sim.config = self._config()
        self.sim.start(self.scenario.path, s0)
        self._restarted()

    def _add_timed_force(self, c: cmd.TimedForce) -> None:
        f = np.asarray(c.force_n, dtype=float)
        mag = float(np.linalg.norm(f)) if np.all(np.isfinite(f)) else math.inf
        if not mag <= MAX_TIMED_FORCE_N:
            raise CommandError(f"force: |f| must be <= {MAX_TIMED_FORCE_N:g} N (got {mag:g})")
        if not (math.isfinite(c.duration_s) and 0 < c.duration_s <= MAX_TIMED_DURATION_S):
            raise CommandError(f"duration: must be in (0, {MAX_TIMED_DURATION_S:g}] s")
        if c.frame not in ("base", "tnb"):
            raise CommandError(f"frame: must be 'base' or 'tnb' (got {c.frame!r})")
        if mag == 0:
            return
        t0 = self.clock
        push = Push(t0, t0 + c.duration_s, tuple(f / mag), mag, c.frame, ramp_s=0.2)
        live = [p for p in self.timed.pushes if p.end_s > t0]
        self.timed = ForceSchedule([*live, push], self.seed)

    # -- ticking -------------------------------------------------------------------------
    def tick(self) -> None:
        """One 1 ms period: ramp step, interactive forces, plant + controller."""
        sim = self.sim
        if self.ramp is not None:
            sim.apply_params(self.ramp.next())  # recorded when recording
            if self.ramp.done:
                self.ramp = None
        if self.recording is not None:  # the hand's inputs, for closed-loop replay
            self.recording.note_human(sim, self.hands, self.timed.pushes, self.clock)
        push = self.hands.total(sim.hand_point()) if self.hands.anchors else None
        if self.timed.pushes:
            extra = self.timed.force(self.clock, sim.controller.outer.R_tnb)
            push = extra if push is None else push + extra
        sim.extra_push = np.zeros(3) if push is None else push
        if self.recording is not None and self.hands.anchors:
            self.recording.note_hands(self.hands.forces, sim.ticks)
        sim.tick()
        self.clock += self.dt
        self.total_ticks += 1
        e = sim.plant.tcp_true - sim.controller.outer.r_d
        self._err_sq += float(e @ e)
        self._err_n += 1
        if self.total_ticks % 100 == 0:
            self._check_health()

    def _check_health(self) -> None:
        from app.plant import PlantDivergedError

        try:
            self.sim.plant.check()
        except PlantDivergedError as exc:
            self.recover(str(exc))
            return
        s = float(self.sim.controller.outer.s)
        if math.isfinite(s):
            self.last_good_s = min(max(s, 0.0), 1.0)

    def recover(self, reason: str, fault: BaseException | None = None) -> None:
        """The simulation diverged (or a tick raised): stop the robot, rebuild the simulation
        at rest at the last healthy s (else s = 0), pause, and tell every client.

        A plug-in that failed in a tick (``fault`` a :class:`PluginError`) is replaced by the
        default controller (``smc`` / ``paper``), so the rebuilt simulation runs."""
        s0 = getattr(self, "last_good_s", 0.0)
        if isinstance(fault, PluginError):
            note = []
            if self.sim.controller.inner_entry.plugin:
                self.inner = "smc"
                note.append("inner loop switched to smc")
            if self.sim.controller.admittance_entry.plugin:
                self.admittance = "paper"
                note.append("admittance law switched to paper")
            if note:
                reason = f"{reason}; {', '.join(note)}"
        self.recording = None  # its Simulation is gone; the partial log cannot be replayed
        self.playback = None
        try:
            self.sim = Simulation(self.scenario.path, self._config(), None, record=False)
            self._restart_at(s0)
        except Exception:
            s0 = 0.0
            self.sim = Simulation(self.scenario.path, self._config(), None, record=False)
            self._restart_at(s0)
        self.last_good_s = s0
        self.playing = False
        self.diverged += 1
        self.outbox.put(
            cmd.Alert(
                f"simulation diverged ({reason}); the robot was stopped and restarted at rest "
                f"at s = {s0:.3f}, paused — press Play to continue"
            )
        )

    def shutdown(self, sessions_dir: Any = None) -> Any:
        """Server shutdown (sim thread stopped): a recording in progress is stopped and
        saved to ``sessions_dir``; returns the file written, or None."""
        live, self.recording = self.recording, None
        if live is None or sessions_dir is None:
            return None
        import re
        import time
        from pathlib import Path as FsPath

        from app.session import save_session

        session = live.stop()
        folder = FsPath(sessions_dir)
        folder.mkdir(parents=True, exist_ok=True)
        stem = re.sub(r"[^a-z0-9._-]+", "-", session.name.lower()).strip("-.")[:60] or "session"
        file = folder / f"{stem}-{time.strftime('%Y%m%d-%H%M%S')}-shutdown.json"
        save_session(session, file)
        return file

    def snapshot(self, rtf: float = 0.0, us_per_tick: float = 0.0, dropped_s: float = 0.0):
        if self.playback is not None:  # scrubbing a recording: show its frame, not the sim
            self.last = self.playback
            return self.last
        self.last = self._make_snapshot(rtf, us_per_tick, dropped_s)
        self.history.maybe_add(self.last)
        return self.last

    def _make_snapshot(self, rtf: float = 0.0, us: float = 0.0, dropped: float = 0.0):
        sim = self.sim
        outer = sim.controller.outer
        data = sim.plant.data
        tcp = sim.plant.tcp_true.copy()
        f = sim.controller.conditioner.f_ext.copy()
        err = float(np.linalg.norm(tcp - outer.r_d)) * 1e3
        rmse = math.sqrt(self._err_sq / self._err_n) * 1e3 if self._err_n else 0.0
        return Snapshot(
            clock_s=self.clock,
            s=float(outer.s),
            mode=sim.controller.mode.name,  # MOVING while approaching, YIELDING
            v=float(outer.v),
            c=float(outer.c),
            tcp=tcp,
            hand=sim.hand_point(),
            r_d=np.array(outer.r_d, dtype=float),
            R_tnb=np.array(outer.R_tnb, dtype=float),
            f_ext=f,
            f_tnb=f @ outer.R_tnb,
            push=np.array(sim.extra_push, dtype=float),
            hand_forces={k: v.copy() for k, v in self.hands.forces.items()},
            body_xpos=data.xpos.copy(),
            body_xmat=data.xmat.reshape(-1, 3, 3).copy(),
            err_mm=err,
            rmse_mm=rmse,
            inner=self.inner,
            playing=self.playing,
            speed=self.speed,
            rtf=rtf,
            us_per_tick=us,
            dropped_s=dropped,
            ticks=self.total_ticks,
            demo=self.demo,
            scenario=self.scenario.name,
            mark=self.mark,
        )

    def setting_value(self, key: str) -> Any:
        """The valid value of a ``group.name`` setting (what a refused widget returns to)."""
        group, _, name = key.partition(".")
        if group == "realism":
            return getattr(self.realism, name)
        from controllers.registry import group_value

        return getattr(group_value(self.params, group), name)


def check_live_values(values: dict[str, Any]) -> None:
    """Refuse (:class:`CommandError`) a live value that is not a finite number in range."""
    from app.settings import setting_default, setting_meta

    for key, raw in values.items():
        if isinstance(setting_default(key), bool):  # a switch (a checkbox): true or false only
            if not isinstance(raw, bool):
                raise CommandError(f"{key}: expected true or false (got {raw!r})"[:200])
            continue
        try:
            check_live(key, setting_meta(key), raw, LIVE_MAX_ABS)
        except ValueError as exc:
            raise CommandError(str(exc)) from None


def live_keys() -> list[str]:
    """Every ``group.field`` with a declared live range (built-in and registered groups)."""
    from app.settings import group_names, setting_keys

    return [
        key
        for group in (*group_names(), "realism")
        for key, meta, _ in setting_keys(group)
        if meta is not None and meta.range is not None
    ]

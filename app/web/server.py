"""``guidesim serve``: the Viser server, the sim thread and the publisher thread wired up.

The publisher runs at :data:`SCENE_HZ`: it reads the latest snapshot, updates the scene and
every client's gizmo in one ``server.atomic()`` batch, and every :data:`PLOT_EVERY`-th frame
the plots, status line and derived texts; it also turns the engine's outbox events into
messages and widget resets. It never touches the simulation.
"""

from __future__ import annotations

import queue
import threading
from pathlib import Path as FsPath
from typing import Any

import viser

from app.scenario import Scenario
from app.simulation import HAND_AT_TCP
from app.web.engine import SimEngine
from app.web.gizmos import Gizmos
from app.web.gui import Panel
from app.web.hud import Hud
from app.web.lessons_panel import LessonsPanel
from app.web.pacer import SimThread
from app.web.plots import Plots
from app.web.scene import SceneView
from app.web.snapshot import Snapshot, hand_point
from app.web.view import FollowTool, FramePath, ViewControl

SCENE_HZ = 40.0  # scene refresh rate target [Hz] (≥ 30 required)
REFRAME_DELAY_FRAMES = 10  # a new path is framed 0.25 s after it appears
PLOT_EVERY = 4  # plots and status at SCENE_HZ / 4 = 10 Hz


class WebApp:
    """Everything behind ``guidesim serve``; :meth:`start` returns once it is listening."""

    def __init__(
        self,
        scenario: Scenario,
        *,
        host: str = "127.0.0.1",
        port: int = 8080,
        inner: str = "smc",
        admittance: str = "paper",
        seed: int = 0,
        env_map: bool = True,
        shadows: bool = True,
        data_dir: str | None = None,
        hand_at: tuple[float, float, float] = HAND_AT_TCP,
        realism: str | None = None,
        overrides: dict[str, Any] | None = None,
    ) -> None:
        self.engine = SimEngine(
            scenario,
            inner=inner,
            seed=seed,
            admittance=admittance,
            hand_at=hand_at,
            realism=realism,
            overrides=overrides,
        )
        self.sim_thread = SimThread(self.engine)
        self.server = viser.ViserServer(host=host, port=port, verbose=False)
        self.server.gui.configure_theme(control_width="large")
        # Requests the publisher executes (camera, lessons): they touch widgets or cameras,
        # never the simulation, so they do not go through the sim thread's queue.
        self.ui_commands: queue.SimpleQueue = queue.SimpleQueue()
        self.hud = Hud(self.server)
        self.view = ViewControl(self.server, self.ui_commands.put, shadows)
        self.lessons = self._lessons_panel(data_dir)
        self.scene = SceneView(
            self.server, self.engine.sim.plant.visual_model, scenario.path, env_map=env_map
        )
        self.panel = Panel(self.server, self.engine, self.put)
        self.plots = Plots(self.server)
        self.gizmos = Gizmos(self.server, self.put, lambda: hand_point(self.engine.last))
        self._feature_panels(scenario, data_dir)
        self._guard()
        self._stop = threading.Event()
        self._publisher = threading.Thread(target=self._publish, name="guidesim-pub", daemon=True)
        self.frames = 0  # scene refreshes sent
        self._path_of = scenario.path
        self._frame_at = -1  # frame number of a pending re-framing

    def _guard(self) -> None:
        """Refuse malformed client messages and oversized uploads (app/web/guard.py)."""
        from app.library import MAX_UPLOAD_BYTES
        from app.web import guard

        guard.install(self.server, MAX_UPLOAD_BYTES)
        self.server.on_client_connect(lambda c: guard.install_client(self.server, c))

    def _feature_panels(self, scenario: Scenario, data_dir: str | None) -> None:
        """Path designer, library and recording folders (app/web/designer.py & co)."""
        from app.library import PathLibrary, default_data_dir
        from app.web.designer import DesignerPanel
        from app.web.library_panel import LibraryPanel
        from app.web.recording_panel import RecordingPanel, sessions_dir_for

        self.library = PathLibrary(data_dir or default_data_dir())
        self.designer = DesignerPanel(self.server, self.engine, self.put, scenario.path)
        self.library_panel = LibraryPanel(self.server, self.library, self.designer)
        sessions = sessions_dir_for(self.library.data_dir)
        self.recording_panel = RecordingPanel(self.server, self.engine, self.put, sessions)

    def _lessons_panel(self, data_dir: str | None) -> LessonsPanel:
        """The "Lessons" folder; teachers' lesson files in ``<data dir>/../lessons``."""
        from app.lessons import lessons_dir_for
        from app.library import default_data_dir

        folder = lessons_dir_for(FsPath(data_dir) if data_dir else default_data_dir())
        return LessonsPanel(self.server, self.ui_commands.put, self.put, folder, self._camera)

    def _camera(self, kind: str) -> None:
        """A lesson step's camera (publisher thread): frame every browser, or follow."""
        snap = self.engine.last
        if kind == "frame":
            self.view.handle(FramePath(), self.engine.scenario.path, snap.tcp)
        elif kind == "follow":
            for cid in self.server.get_clients():
                self.view.handle(FollowTool(cid, True), self.engine.scenario.path, snap.tcp)

    @property
    def url(self) -> str:
        host = self.server.get_host()
        return f"http://{'localhost' if host in ('127.0.0.1', '::1') else host}:{self.port}"

    @property
    def port(self) -> int:
        return self.server.get_port()

    def put(self, command) -> None:  # type: ignore[no-untyped-def]
        """Enqueue a command for the sim thread (the only thing GUI callbacks do)."""
        self.sim_thread.put(command)

    def start(self) -> WebApp:
        self.sim_thread.start()
        self._publisher.start()
        return self

    def stop(self) -> None:
        self._stop.set()
        self.sim_thread.stop()
        self.saved_on_stop = None
        if not self.sim_thread.alive:  # the engine is ours now: flush a recording
            rec = getattr(self, "recording_panel", None)
            self.saved_on_stop = self.engine.shutdown(rec.sessions_dir if rec else None)
        self._publisher.join(2.0)
        self.designer.stop()
        rec = getattr(self, "recording_panel", None)
        if rec is not None:
            rec.close()
        self.server.stop()

    @property
    def snapshot(self) -> Snapshot:
        return self.engine.last

    def _publish(self) -> None:
        from app.web.pacer import run_paced

        run_paced(self._stop, 1.0 / SCENE_HZ, self._publish_once, "publisher")

    def _publish_once(self) -> None:
        eng = self.engine
        while True:
            try:
                self.panel.on_event(eng.outbox.get_nowait())
            except queue.Empty:
                break
        snap = eng.last
        if eng.scenario.path is not self._path_of:
            self._path_of = eng.scenario.path
            self.scene.set_path(self._path_of)
            # A new path or scenario: frame it everywhere, once the snapshot shows the robot
            # on it (the engine swaps the scenario before it has built the new simulation).
            self._frame_at = self.frames + REFRAME_DELAY_FRAMES
        if 0 <= self._frame_at <= self.frames and eng.last.scenario == eng.scenario.name:
            self._frame_at = -1
            self.ui_commands.put(FramePath())
        while True:
            try:
                c = self.ui_commands.get_nowait()
            except queue.Empty:
                break
            self._ui_command(c, eng.last)
        history = eng.playback_history if eng.playback is not None else None
        history = history if history is not None else eng.history
        with self.server.atomic():
            self.scene.update(snap, history)
            self.gizmos.update(snap)
            self.view.update(snap.tcp)
            self.lessons.observe(snap)
            self.hud.update(snap, self.lessons.task_line())
        if self.frames % PLOT_EVERY == 0:
            self.plots.update(snap, history)
            self.panel.refresh_derived()
            self.designer.refresh(snap)
        self.frames += 1

    def _ui_command(self, c: object, snap: Snapshot) -> None:
        if self.view.handle(c, self.engine.scenario.path, snap.tcp):
            return
        if not self.lessons.handle(c, snap.ticks):
            print(f"guidesim: publisher: unknown request {type(c).__name__}")

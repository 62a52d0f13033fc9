"""The path designer ("Paths" folder): build a path from widgets or dragged waypoints,
preview whether the arm can follow it with the tool held down, and apply it.

- :class:`DesignerState` is the pure logic (no viser): the type, its parameters, the
  waypoints (add / insert after the selected one / delete / move with grid snapping) and
  :meth:`DesignerState.build`, which makes the :class:`paths.Path` or raises
  :class:`DesignerError` with the one-line message of the path file validation
  (``"params.radius: must be > 0 (got -1)"``).
- :class:`PathChecker` runs :func:`app.path_check.check_path_segments` (pure IK on the
  nominal model) in its own thread, debounced: at most :data:`CHECK_HZ` checks per second,
  always the newest request, never on the sim thread nor blocking a GUI callback.
- :class:`ApplyPath` is the command the sim thread executes: ``sim.approach(path)`` (a
  collision-checked joint move, mode 5 = MOVING, then compliance on the new path). An
  :class:`~app.simulation.ApproachError` becomes a refusal shown on the page; nothing
  changes.
- :class:`DesignerPanel` is the GUI: widgets, one small translation gizmo per waypoint
  (polyline / spline), the preview point cloud ``/designer/preview`` coloured per sample
  (green ok, orange near a limit / singularity, red failing) and a status line with the
  reason, the joint-limit margin and sigma_min. Apply is refused (with
  ``PathCheck.message``) for a path that cannot be followed.
"""

from __future__ import annotations

import copy
import threading
import time
from collections.abc import Callable
from dataclasses import dataclass
from typing import Any

import numpy as np

from app.path_check import NEAR_LIMIT, NEAR_SINGULARITY, OK, PathCheck, check_path_segments
from app.text import UserError
from paths import PATH_TYPES, Path, PathError, PathFileError, path_from_spec

MAX_WAYPOINTS = 64
CHECK_HZ = 4.0  # at most this many re-checks per second while dragging
CHECK_SAMPLES = 150
GIZMO_SCALE = 0.06  # waypoint gizmo size [m]
DEFAULT_GRID_M = 0.01
APPEND = "end (append)"

RGB_STATUS = {
    OK: (40, 200, 70),
    NEAR_LIMIT: (255, 150, 0),
    NEAR_SINGULARITY: (255, 150, 0),
}
RGB_FAIL = (230, 30, 30)


def default_params() -> dict[str, dict[str, Any]]:
    """Each registered path type's designer parameters: name -> starting value (tuples are
    3-vectors), from the type's declaration (paths.registry); the waypoint list is apart."""
    return {
        kind: {f.name: f.default for f in PATH_TYPES.get(kind).fields() if f.kind != "waypoints"}
        for kind in PATH_TYPES
    }


def waypoint_types() -> tuple[str, ...]:
    """The path types edited with waypoint gizmos."""
    return tuple(k for k in PATH_TYPES if PATH_TYPES.get(k).waypoint_field)


DEFAULT_WAYPOINTS = ((0.34, 0.45, 0.15), (0.22, 0.55, 0.2))

# Hints of the built-in types' parameters, for fields whose declaration (paths.registry,
# the params model's Field description) gives none: what it does and its unit.
PARAM_HINTS = {
    "start": "Where the line starts, s = 0 [m], robot base frame x, y, z.",
    "end": "Where the line ends, s = 1 [m], robot base frame x, y, z.",
    "center": "Centre of the circle or of the helix's first turn [m], base frame x, y, z.",
    "normal": "Direction the circle's plane faces [-] (normalised); the circle turns "
    "anticlockwise about it.",
    "axis": "Direction the helix rises along [-] (normalised).",
    "radius": "Radius [m]; larger: a longer path that reaches further from the centre.",
    "turns": "Number of turns [-]; more turns: a longer path.",
    "rise_per_turn": "How far the helix climbs along its axis per turn [m].",
    "start_angle": "Where on the circle the path starts, measured about the axis [rad].",
    "blend_radius": "Radius of the arcs that round the polyline's corners [m]; larger: "
    "smoother corners, taken faster.",
}


class DesignerError(UserError):
    """A designer action or parameter is invalid; one-line message."""


def _vec3(value: Any, field: str) -> np.ndarray:
    try:
        a = np.asarray(value, dtype=float).reshape(3)
    except (TypeError, ValueError):
        raise DesignerError(f"{field}: must be 3 numbers (got {value!r})") from None
    if not np.all(np.isfinite(a)):
        raise DesignerError(f"{field}: must be finite numbers (got {value!r})")
    return a


def scenario_with_path(scenario: Any, path: Path) -> Any:
    """A shallow copy of a scenario that follows ``path`` (pushes, settings kept)."""
    out = copy.copy(scenario)
    out.path = path
    return out


class DesignerState:
    """What the designer widgets hold; every method validates (DesignerError)."""

    def __init__(self) -> None:
        self.kind = "spline"
        self.name = "my path"
        self.params: dict[str, dict[str, Any]] = default_params()
        self.waypoints: list[np.ndarray] = [np.array(p, dtype=float) for p in DEFAULT_WAYPOINTS]
        self.selected: int | None = None  # index of the selected waypoint
        self.grid_m = 0.0  # snapping grid [m] (0: off)

    # -- type and parameters ---------------------------------------------------------------
    def set_kind(self, kind: str) -> None:
        if kind not in PATH_TYPES:
            raise DesignerError(f"type: must be one of {', '.join(PATH_TYPES)} (got {kind!r})")
        self.params.setdefault(kind, default_params()[kind])  # a type registered later
        self.kind = kind

    def set_param(self, name: str, value: Any) -> None:
        """Set a parameter of the current type (numbers / 3-vectors; the range is checked
        when the path is built)."""
        params = self.params[self.kind]
        if name not in params:
            raise DesignerError(f"params.{name}: not a parameter of a {self.kind}")
        if isinstance(params[name], tuple):
            params[name] = tuple(float(x) for x in _vec3(value, f"params.{name}"))
            return
        try:
            x = float(value)
        except (TypeError, ValueError):
            raise DesignerError(f"params.{name}: must be a number (got {value!r})") from None
        if not np.isfinite(x):
            raise DesignerError(f"params.{name}: must be a finite number (got {value!r})")
        params[name] = x

    def set_grid(self, grid_m: float) -> None:
        g = float(grid_m)
        if not (np.isfinite(g) and 0.0 <= g <= 0.5):
            raise DesignerError(f"grid: must be in [0, 0.5] m (got {grid_m!r})")
        self.grid_m = g

    # -- waypoints -------------------------------------------------------------------------
    def snap(self, p: Any) -> np.ndarray:
        a = _vec3(p, "waypoint")
        if self.grid_m > 0:
            a = np.round(a / self.grid_m) * self.grid_m
            a = np.round(a, 9)  # no 0.30000000000000004
        return a

    def select(self, index: int | None) -> None:
        if index is not None and not 0 <= index < len(self.waypoints):
            raise DesignerError(f"waypoint: no waypoint {index + 1} (there are {self.n})")
        self.selected = index

    @property
    def n(self) -> int:
        return len(self.waypoints)

    def add_waypoint(self, position: Any = None) -> int:
        """Append a waypoint (nothing selected) or insert one after the selected waypoint;
        without ``position`` it goes halfway to the next waypoint (or continues the last
        segment by 5 cm). Returns its index and selects it."""
        if self.n >= MAX_WAYPOINTS:
            raise DesignerError(f"waypoints: at most {MAX_WAYPOINTS}")
        wps = self.waypoints
        after = self.n - 1 if self.selected is None else self.selected
        if position is not None:
            p = self.snap(position)
        elif after + 1 < self.n:
            p = self.snap(0.5 * (wps[after] + wps[after + 1]))
        else:
            d = wps[-1] - wps[-2] if self.n >= 2 else np.array([0.05, 0.0, 0.0])
            norm = float(np.linalg.norm(d))
            d = d / norm * 0.05 if norm > 1e-9 else np.array([0.05, 0.0, 0.0])
            p = self.snap(wps[-1] + d)
        wps.insert(after + 1, p)
        self.selected = after + 1
        return after + 1

    def delete_selected(self) -> None:
        if self.selected is None:
            raise DesignerError("waypoint: select the waypoint to delete first")
        if self.n <= 2:
            raise DesignerError(f"waypoints: a {self.kind} needs at least 2")
        del self.waypoints[self.selected]
        self.selected = min(self.selected, self.n - 1) if self.n else None

    def move_waypoint(self, index: int, position: Any) -> np.ndarray:
        if not 0 <= index < self.n:
            raise DesignerError(f"waypoint: no waypoint {index + 1} (there are {self.n})")
        p = self.snap(position)
        self.waypoints[index] = p
        return p

    # -- the path --------------------------------------------------------------------------
    def spec(self) -> dict[str, Any]:
        params: dict[str, Any] = {
            k: list(v) if isinstance(v, tuple) else v for k, v in self.params[self.kind].items()
        }
        wp = PATH_TYPES.get(self.kind).waypoint_field
        if wp:
            params[wp] = [[float(x) for x in p] for p in self.waypoints]
        name = self.name.strip() or self.kind
        return {"format": "guidesim-path", "version": 1, "name": name, "type": self.kind,
                "params": params}  # fmt: skip

    def build(self) -> Path:
        try:
            return path_from_spec(self.spec())
        except (PathFileError, PathError) as exc:
            raise DesignerError(str(exc)) from None

    def load(self, path: Path) -> None:
        """Put ``path`` into the widgets (library "Load")."""
        spec = path.to_spec()
        kind, params = spec["type"], spec["params"]
        self.set_kind(kind)
        self.name = spec.get("name") or kind
        wp = PATH_TYPES.get(kind).waypoint_field
        if wp:
            self.waypoints = [np.array(p, dtype=float) for p in params[wp]]
            self.selected = None
        for k, v in params.items():
            if k in self.params[kind]:
                self.params[kind][k] = tuple(float(x) for x in v) if isinstance(v, list) else v


def check_summary(check: PathCheck) -> str:
    """One status line: verdict, reason, min joint-limit margin, min sigma_min."""
    margin, sigma = check.min_margin_deg, check.min_sigma
    numbers = (
        f"margin to joint limits **{margin:.1f}°**, distance from singularity σ_min **{sigma:.3f}**"
        if np.isfinite(margin)
        else "no reachable sample"
    )
    if check.ok:
        warn = [seg.describe() for seg in check.segments]
        head = "✓ can be followed" + (f" (near a limit: {'; '.join(warn)})" if warn else "")
    else:
        head = f"✗ cannot be followed: {check.message}"
    return f"{head} · {numbers}"


def check_colors(check: PathCheck) -> np.ndarray:
    """(n, 3) uint8 colour per sample: green ok, orange near a limit, red failing."""
    fail = np.zeros(len(check.s), dtype=bool)
    for seg in check.segments:
        if seg.fails:
            fail |= (check.s >= seg.s0 - 1e-12) & (check.s <= seg.s1 + 1e-12)
    rgb = [RGB_FAIL if (f or st not in RGB_STATUS) else RGB_STATUS[st]
           for st, f in zip(check.status, fail, strict=True)]  # fmt: skip
    return np.array(rgb, dtype=np.uint8)


class PathChecker:
    """Debounced background checks; ``on_result(key, path, check_or_error)`` from its thread."""

    def __init__(self, on_result: Callable[[Any, Path | None, Any], None]) -> None:
        self._on_result = on_result
        self._cond = threading.Condition()
        self._request: tuple[Any, Callable[[], Path]] | None = None
        self._stop = False
        self._last_run = 0.0
        self.latest: tuple[Any, Path, PathCheck] | None = None
        self._thread = threading.Thread(target=self._run, name="guidesim-check", daemon=True)
        self._thread.start()

    def request(self, key: Any, build: Callable[[], Path]) -> None:
        with self._cond:
            self._request = (key, build)
            self._cond.notify()

    def stop(self, timeout: float = 10.0) -> None:
        """Stop and join the checker thread. Joined, not left to die as a daemon: a check in
        progress is inside MuJoCo with the GIL released (compiling the model takes ~1 s at
        start-up), and a thread that wakes there during the interpreter's teardown is
        unwound through MuJoCo's C++ frames, which crashed the process (SIGSEGV at exit)."""
        with self._cond:
            self._stop = True
            self._cond.notify()
        if self._thread is not threading.current_thread():
            self._thread.join(timeout)

    def wait_idle(self, timeout: float = 5.0) -> bool:
        """For tests: True once no request is pending (the last one has been handled)."""
        t_end = time.monotonic() + timeout
        while time.monotonic() < t_end:
            with self._cond:
                if self._request is None and not self._busy:
                    return True
            time.sleep(0.01)
        return False

    _busy = False

    def _run(self) -> None:
        while True:
            with self._cond:
                while self._request is None and not self._stop:
                    self._cond.wait()
                if self._stop:
                    return
            delay = self._last_run + 1.0 / CHECK_HZ - time.monotonic()
            if delay > 0:
                time.sleep(delay)  # debounce: newer requests replace this one meanwhile
            with self._cond:
                if self._request is None:
                    continue
                key, build = self._request
                self._request = None
                self._busy = True
            self._last_run = time.monotonic()
            try:
                path = build()
                result: Any = check_path_segments(path, CHECK_SAMPLES)
                self.latest = (key, path, result)
            except (UserError, ValueError) as exc:
                path, result = None, exc
            try:
                self._on_result(key, path, result)
            except Exception as exc:  # a GUI hiccup must not kill the checker
                print(f"guidesim: path check: {type(exc).__name__}: {exc}")
            finally:
                with self._cond:
                    self._busy = False


# ----------------------------------------------------------------------------- command
@dataclass(frozen=True)
class ApplyPath:
    """Sim thread: approach ``path`` (joint move, mode MOVING), then follow it."""

    path: Path
    client_id: int | None = None
    on_done: Callable[[str | None], None] | None = None  # None = ok, else the refusal

    def apply_to(self, engine: Any) -> None:
        try:
            engine.sim.approach(self.path)  # ApproachError / IKError: refused, no change
        except Exception as exc:  # reported, then refused by SimEngine.apply
            if self.on_done is not None:
                self.on_done(str(exc))
            raise
        engine.playback = None  # leave a replay: the live arm moves
        engine.scenario = scenario_with_path(engine.scenario, self.path)
        engine.playing = True
        if self.on_done is not None:
            self.on_done(None)


def refuse_unfollowable(check: PathCheck) -> None:
    if not check.ok:
        raise DesignerError(f"cannot apply: {check.message}")


# ----------------------------------------------------------------------------- GUI
class DesignerPanel:
    """The "Paths" folder; GUI callbacks only edit :attr:`state`, request checks and enqueue
    :class:`ApplyPath`."""

    def __init__(self, server: Any, engine: Any, put: Callable, initial: Path | None = None):
        self.server = server
        self.engine = engine
        self.put = put
        self.state = DesignerState()
        if initial is not None:
            self.state.load(initial)
        self._lock = threading.RLock()
        self._version = 0
        self.check: PathCheck | None = None
        self.check_key: int = -1
        self.gizmos: list[Any] = []
        self._dragging: int | None = None
        self.applied_name: str | None = None
        self._status_text = ""
        self._track_text = ""
        gui = server.gui
        with gui.add_folder("Paths"):
            self._build_gui(gui)
        self.preview = server.scene.add_point_cloud(
            "/designer/preview", np.zeros((1, 3), np.float32), (40, 200, 70), point_size=0.003
        )
        self.checker = PathChecker(self._on_check)
        self._sync_widgets()
        self.changed()

    # -- widgets ---------------------------------------------------------------------------
    def _build_gui(self, gui: Any) -> None:
        st = self.state
        self.kind = gui.add_dropdown(
            "path type",
            tuple(PATH_TYPES),
            initial_value=st.kind,
            hint="The kind of path to design; its parameters (or waypoints) appear below.",
        )
        self.name = gui.add_text(
            "path name", st.name, hint="The name the path is applied and saved under."
        )
        self.vec: dict[str, Any] = {}
        self.num: dict[str, Any] = {}
        for kind in PATH_TYPES:  # the fields and labels each type declares (paths.registry)
            for f in PATH_TYPES.get(kind).fields():
                wkey = f"{kind}.{f.name}"
                label = f"{kind} {f.label}"
                if f.kind == "waypoints":
                    continue
                hint = f.hint or PARAM_HINTS.get(f.name) or f"The path's {f.label}."
                if f.kind == "vector":
                    h = gui.add_vector3(label, initial_value=f.default, step=f.step, hint=hint)
                    self.vec[wkey] = h
                else:
                    h = gui.add_number(label, initial_value=f.default, step=f.step, hint=hint)
                    self.num[wkey] = h
                h.on_update(self._param_cb(f.name))
        self.wp_select = gui.add_dropdown(
            "selected waypoint",
            (APPEND,),
            initial_value=APPEND,
            hint="The waypoint the x, y, z fields edit; a new waypoint is inserted after it "
            "(or appended at the end).",
        )
        self.wp_xyz = [
            gui.add_number(
                f"waypoint {a} [m]",
                0.0,
                step=0.005,
                hint=f"The selected waypoint's {a} [m], robot base frame (or drag its gizmo).",
            )
            for a in "xyz"
        ]
        self.wp_add = gui.add_button(
            "Add waypoint", hint="Adds a waypoint after the selected one, with its own gizmo."
        )
        self.wp_del = gui.add_button("Delete waypoint", hint="Removes the selected waypoint.")
        self.snap_on = gui.add_checkbox(
            "snap to grid", False, hint="Rounds dragged and typed waypoints to the grid."
        )
        self.grid = gui.add_number(
            "grid [m]",
            DEFAULT_GRID_M,
            step=0.005,
            hint="Spacing of the snapping grid [m]; larger: coarser, tidier waypoints.",
        )
        self.status = gui.add_markdown("")
        self.apply = gui.add_button(
            "Apply path",
            color="green",
            hint="Moves the robot to the new path's start (a collision-checked joint move) "
            "and follows it; refused if the arm cannot follow the path.",
        )
        self.apply_status = gui.add_markdown("")
        self.track_status = gui.add_markdown("")

        self.kind.on_update(self._on_kind)
        self.name.on_update(self._on_name)
        self.wp_select.on_update(self._on_select)
        for h in self.wp_xyz:
            h.on_update(self._on_xyz)
        self.wp_add.on_click(self._on_add)
        self.wp_del.on_click(self._on_delete)
        self.snap_on.on_update(self._on_grid)
        self.grid.on_update(self._on_grid)
        self.apply.on_click(self._on_apply)

    def _param_cb(self, key: str) -> Callable:
        def cb(e: Any) -> None:
            if e.client is None:
                return
            with self._lock:
                self._guard(lambda: self.state.set_param(key, e.target.value), e)
                self.changed()

        return cb

    def _guard(self, fn: Callable[[], Any], e: Any = None) -> bool:
        """Run ``fn``; a DesignerError becomes the status message (and a notification)."""
        try:
            fn()
            return True
        except UserError as exc:
            self.say(f"✗ **Refused:** {exc}", e)
            return False

    def say(self, text: str, e: Any = None) -> None:
        self.apply_status.content = text
        client = getattr(e, "client", None)
        if client is not None and text.startswith("✗"):
            client.add_notification("Refused", text.split("** ", 1)[-1], auto_close_seconds=6.0,
                                    color="red")  # fmt: skip

    def _on_kind(self, e: Any) -> None:
        if e.client is None:
            return
        with self._lock:
            self._guard(lambda: self.state.set_kind(self.kind.value), e)
            self._sync_widgets()
            self.changed()

    def _on_name(self, e: Any) -> None:
        if e.client is None:
            return
        with self._lock:
            self.state.name = str(self.name.value)

    def _on_select(self, e: Any) -> None:
        if e.client is None:
            return
        with self._lock:
            v = self.wp_select.value
            self._guard(lambda: self.state.select(None if v == APPEND else int(v) - 1), e)
            self._sync_waypoint_fields()

    def _on_xyz(self, e: Any) -> None:
        if e.client is None:
            return
        with self._lock:
            st = self.state
            if st.selected is None:
                self.say("✗ **Refused:** waypoint: select a waypoint to move first", e)
                self._sync_waypoint_fields()
                return
            p = [float(h.value) for h in self.wp_xyz]
            sel: int = st.selected
            self._guard(lambda: st.move_waypoint(sel, p), e)
            self._sync_gizmos()
            self._sync_waypoint_fields()
            self.changed()

    def _on_add(self, e: Any) -> None:
        with self._lock:
            if self.state.kind not in waypoint_types():
                self.say("✗ **Refused:** waypoints: choose polyline or spline", e)
                return
            if self._guard(self.state.add_waypoint, e):
                self.say(f"added waypoint {(self.state.selected or 0) + 1}")
            self._sync_gizmos()
            self._sync_waypoint_fields()
            self.changed()

    def _on_delete(self, e: Any) -> None:
        with self._lock:
            if self._guard(self.state.delete_selected, e):
                self.say("deleted the waypoint")
            self._sync_gizmos()
            self._sync_waypoint_fields()
            self.changed()

    def _on_grid(self, e: Any) -> None:
        if e.client is None:
            return
        with self._lock:
            g = float(self.grid.value) if self.snap_on.value else 0.0
            self._guard(lambda: self.state.set_grid(g), e)

    def _sync_widgets(self) -> None:
        """Show the widgets of the current type, with the state's values."""
        st = self.state
        self.kind.value = st.kind
        self.name.value = st.name
        for wkey, h in (*self.vec.items(), *self.num.items()):
            kind, key = wkey.split(".", 1)
            h.visible = kind == st.kind
            v = st.params[kind][key]
            h.value = tuple(v) if isinstance(v, tuple) else float(v)
        wp = st.kind in waypoint_types()
        for h in (self.wp_select, *self.wp_xyz, self.wp_add, self.wp_del, self.snap_on, self.grid):
            h.visible = wp
        self._sync_gizmos()
        self._sync_waypoint_fields()

    def _sync_waypoint_fields(self) -> None:
        st = self.state
        options = (APPEND, *(str(i + 1) for i in range(st.n)))
        if tuple(self.wp_select.options) != options:
            self.wp_select.options = options
        self.wp_select.value = APPEND if st.selected is None else str(st.selected + 1)
        if st.selected is not None:
            for h, x in zip(self.wp_xyz, st.waypoints[st.selected], strict=True):
                h.value = round(float(x), 6)
        for h in self.wp_xyz:
            h.disabled = st.selected is None

    def _sync_gizmos(self) -> None:
        """One translation gizmo per waypoint (none for the parametric types)."""
        st = self.state
        want = st.n if st.kind in waypoint_types() else 0
        scene = self.server.scene
        while len(self.gizmos) > want:
            self.gizmos.pop().remove()
        while len(self.gizmos) < want:
            i = len(self.gizmos)
            h = scene.add_transform_controls(
                f"/designer/wp{i}",
                scale=GIZMO_SCALE,
                disable_rotations=True,
                disable_sliders=True,
                depth_test=False,
                position=tuple(float(x) for x in st.waypoints[i]),
            )
            h.on_update(self._drag_cb(i))
            self.gizmos.append(h)
        for i, h in enumerate(self.gizmos):
            if self._dragging != i:
                h.position = tuple(float(x) for x in st.waypoints[i])

    def _drag_cb(self, i: int) -> Callable:
        def cb(event: Any) -> None:
            with self._lock:
                if i >= self.state.n:
                    return
                phase = getattr(event, "phase", "update")
                self._dragging = None if phase == "end" else i
                self.state.selected = i
                p = self.state.move_waypoint(i, np.asarray(event.target.position, dtype=float))
                if phase == "end":  # show the snapped position
                    self.gizmos[i].position = tuple(float(x) for x in p)
                self._sync_waypoint_fields()
                self.changed()

        return cb

    # -- checking and applying -------------------------------------------------------------
    def changed(self) -> None:
        """The designed path changed: request a (debounced) re-check."""
        self._version += 1
        spec = self.state.spec()
        self.checker.request(self._version, lambda: self._build_spec(spec))

    @staticmethod
    def _build_spec(spec: dict[str, Any]) -> Path:
        try:
            return path_from_spec(spec)
        except (PathFileError, PathError) as exc:
            raise DesignerError(str(exc)) from None

    def _on_check(self, key: int, path: Path | None, result: Any) -> None:
        if key != self._version:
            return  # stale: a newer request is queued
        if isinstance(result, PathCheck):
            self.check, self.check_key = result, key
            text = check_summary(result)
            self.preview.points = result.positions.astype(np.float32)
            self.preview.colors = check_colors(result)
            self.preview.visible = True
        else:
            self.check = None
            text = f"✗ invalid path: {result}"
            self.preview.visible = False
        if text != self._status_text:
            self.status.content = text
            self._status_text = text

    def current_check(self) -> tuple[Path, PathCheck]:
        """The designed path and its check (the background one if current, else now)."""
        with self._lock:
            spec = self.state.spec()
            version = self._version
        latest = self.checker.latest
        path = self._build_spec(spec)
        if latest is not None and latest[0] == version:
            return latest[1], latest[2]
        return path, check_path_segments(path, CHECK_SAMPLES)

    def try_apply(self, client_id: int | None = None) -> Path:
        """Build + check + enqueue; DesignerError (one line) when refused."""
        path, check = self.current_check()
        refuse_unfollowable(check)
        self.applied_name = None
        self.put(ApplyPath(path, client_id, self._applied(path)))
        return path

    def _applied(self, path: Path) -> Callable[[str | None], None]:
        def done(error: str | None) -> None:  # sim thread: only flags
            if error is None:
                self.applied_name = path.name
            else:
                self.apply_status.content = f"✗ **Refused:** {error}"

        return done

    def _on_apply(self, e: Any) -> None:
        if self._guard(lambda: self.try_apply(e.client_id), e):
            self.say("applying: moving to the path start…")

    def load_path(self, path: Path) -> None:
        with self._lock:
            self.state.load(path)
            self._sync_widgets()
            self.changed()

    def refresh(self, snap: Any) -> None:
        """Publisher thread (10 Hz): the approach / tracking status line."""
        if self.applied_name is None:
            return
        if snap.mode == "MOVING":
            text = f"… **approaching** {self.applied_name} (mode 5, joint move)…"
        else:
            text = f"✓ tracking **{self.applied_name}** (err {snap.err_mm:.2f} mm)"
        if text != self._track_text:
            self.track_status.content = text
            self._track_text = text

    def stop(self) -> None:
        self.checker.stop()


def start_path(scenario: Any, ref: str, data_dir: str | None = None) -> Any:
    """``guidesim serve --path FILE|NAME``: the scenario on that path (a path file, or a
    library / built-in name); refused (ScenarioError) if the arm cannot follow it."""
    from app.pathref import resolve_path_ref
    from app.scenario import ScenarioError

    try:
        path = resolve_path_ref(ref, where="--path", library=True, data_dir=data_dir)
    except ScenarioError:
        raise
    except UserError as exc:  # e.g. a library file that does not parse
        raise ScenarioError(f"--path {ref!r}: {exc}") from None
    check = check_path_segments(path, CHECK_SAMPLES)
    if not check.ok:
        raise ScenarioError(f"--path {ref!r}: cannot be followed: {check.message}")
    return scenario_with_path(scenario, path)

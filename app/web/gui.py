"""The control panel: settings folders whose callbacks only enqueue commands.

Each settings widget is keyed by its ``--set`` name; which settings appear, in which folder,
with which label, range and hint comes from the parameter declarations
(:mod:`app.web.gain_folders`, :func:`controllers.meta.param`). The sim thread validates every change
(:func:`app.settings.apply_overrides`); a refused value shows a message and the widget is set
back to the value still in force (:meth:`Panel.on_event`, called by the publisher).
"""

from __future__ import annotations

from collections.abc import Callable
from typing import Any

import viser

from app.realism_profiles import PROFILES
from app.scenario import BUILTIN_SCENARIOS
from app.web import commands as cmd
from app.web import gain_folders
from app.web.engine import SimEngine
from app.web.plots import top_speed_line

# Presets of the paper's three modes (section 3.3). FM: the virtual force alone moves the
# robot and hand forces are ignored (f_th raised out of reach); FAM: only the human moves
# it; CVF: both.
PRESETS: dict[str, dict[str, float]] = {
    "FM": {"admittance.f_v": 40.0, "admittance.f_th": 1e4},
    "FAM": {"admittance.f_v": 0.0, "admittance.f_th": 1.2},
    "CVF": {"admittance.f_v": 40.0, "admittance.f_th": 1.2},
}
PRESET_HINTS = {
    "FM": "Free motion: the virtual force f_v = 40 N carries the tool along the path and "
    "pushes are ignored (f_th raised to 10 kN).",
    "FAM": "Force-applied motion: no virtual force; the tool moves only while you push along "
    "the path harder than f_th = 1.2 N.",
    "CVF": "Combined: the virtual force f_v = 40 N moves the tool, and a push above "
    "f_th = 1.2 N takes over while it lasts.",
}


def fmt(value: Any) -> Any:
    """Widget form of a setting: tuples become comma-separated text."""
    if isinstance(value, tuple):
        return ", ".join(f"{v:g}" for v in value)
    return value


def on_client_value(handle: Any, act: Callable[[Any, viser.GuiEvent], None]) -> None:
    """Call ``act(value, event)`` when a client changes ``handle``, with the value that client
    sent. A plain ``def`` callback runs later in Viser's thread pool and reads
    ``handle.value`` then, by which time the publisher may have set the handle again to the
    value still in force (a sync after the previous change): the client's value was lost.
    An ``async`` one runs in Viser's event loop right after Viser stored the value (its
    documented way to avoid such races), so ``act`` must not block (it enqueues)."""

    async def changed(e: viser.GuiEvent) -> None:
        if e.client is not None:  # None: set by the server itself (a reset or a sync)
            act(handle.value, e)

    handle.on_update(changed)


class Panel:
    """All GUI folders; ``put`` enqueues a command for the sim thread."""

    def __init__(self, server: viser.ViserServer, engine: SimEngine, put: Callable) -> None:
        self.server = server
        self.engine = engine
        self.put = put
        self.widgets: dict[str, Any] = {}  # viser handles; Any: their .value setters are untyped
        self.part_folders: list[tuple[gain_folders.Folder, Any]] = []  # (model, viser folder)
        gui = server.gui
        self.message = gui.add_markdown("")
        named = gain_folders.named_folders()
        with gui.add_folder("Simulation"):
            self._simulation(gui)
        with gui.add_folder("Assistance"):
            for name in PRESETS:
                b = gui.add_button(f"Preset {name}", hint=PRESET_HINTS[name])
                b.on_click(self._preset(name))
            self._widgets(named["Assistance"])
        with gui.add_folder("Admittance"):
            self._widgets(named["Admittance"])
            self.top_speed = gui.add_markdown("")
            self._part_folders("admittance")
        with gui.add_folder("Inner loop", expand_by_default=False):
            self.inner_options = gain_folders.controller_options()
            labels = tuple(self.inner_options)
            inner = gui.add_dropdown(
                "controller",
                labels,
                initial_value=self._inner_label(engine.inner),
                hint="Switches the inner loop that makes the joints follow the reference "
                "(smc: the paper's low-chattering sliding mode); gains in the folder below.",
            )
            self.inner: Any = inner

            @inner.on_update
            def _(e: viser.GuiEvent) -> None:
                if e.client is not None:
                    name = self.inner_options.get(inner.value, inner.value)
                    put(cmd.SetInner(name, e.client_id))

            self._part_folders("inner")
        with gui.add_folder("Realism", expand_by_default=False):
            profile = gui.add_dropdown(
                "profile",
                tuple(PROFILES),
                initial_value=engine.realism.profile,
                hint="ideal: no noise or mismatch; default: what guidesim always ran; hardware: "
                "latency, elastic joints, friction, calibration errors of a real RA605. "
                "Changing it restarts the simulation with every realism value of that profile. "
                "Under hardware the tool shakes and the sensor reads it as a light push, so the "
                "robot runs slower on its own (serve --set conditioning.cutoff_hz=10 stops it).",
            )
            self._bind("realism.profile", profile)
            self._widgets(named["Realism"])
        with gui.add_folder("Push"):
            self._push(gui)
        self._top_speed_text = ""
        self.refresh_derived()

    # -- widget factories ----------------------------------------------------------------
    def _bind(self, key: str, handle: viser.GuiInputHandle) -> None:
        self.widgets[key] = handle
        on_client_value(
            handle, lambda value, e: self.put(cmd.SetSettings({key: value}, e.client_id))
        )

    def _widgets(self, folder: gain_folders.Folder) -> None:
        """One widget per declared setting of ``folder`` (label, range, step, hint)."""
        gui = self.server.gui
        for w in folder.widgets:
            value = self.engine.setting_value(w.key)
            h: Any
            if w.kind == "slider":
                h = gui.add_slider(w.label, w.lo, w.hi, w.step, initial_value=value, hint=w.hint)
            elif w.kind == "number":
                h = gui.add_number(w.label, initial_value=value, step=w.step, hint=w.hint)
            elif w.kind == "checkbox":
                h = gui.add_checkbox(w.label, bool(value), hint=w.hint)
            else:
                h = gui.add_text(w.label, fmt(value), hint=w.hint)
            self._bind(w.key, h)

    def _part_folders(self, kind: str) -> None:
        """A gain folder per parameter group of the registered parts of ``kind``; only the
        running part's folder is visible (:meth:`_show_part_folders`)."""
        for model in gain_folders.part_folders(kind):
            with self.server.gui.add_folder(model.title) as handle:
                self._widgets(model)
            self.part_folders.append((model, handle))
        self._show_part_folders()

    def _show_part_folders(self) -> None:
        ctrl = self.engine.sim.controller
        running = {"inner": ctrl.inner_entry.group, "admittance": ctrl.admittance_entry.group}
        for model, handle in self.part_folders:
            visible = model.group == running[model.registry]
            if handle.visible != visible:
                handle.visible = visible

    def _inner_label(self, name: str) -> str:
        for label, n in self.inner_options.items():
            if n == name:
                return label
        return name

    def _preset(self, name: str) -> Callable[[viser.GuiEvent], None]:
        def click(e: viser.GuiEvent) -> None:
            self.put(cmd.SetSettings(dict(PRESETS[name]), e.client_id))

        return click

    def _simulation(self, gui: viser.GuiApi) -> None:
        put = self.put
        buttons: dict[str, tuple[Callable[[int | None], cmd.Command], str]] = {
            "Play": (lambda c: cmd.Play(c), "Runs the simulation (1 kHz, paced to wall time)."),
            "Pause": (lambda c: cmd.Pause(c), "Freezes the simulation; pushes wait too."),
            "Step 20 ms": (
                lambda c: cmd.Step(20, c),
                "While paused, advances 20 ticks of 1 ms each.",
            ),
            "Reset to path start": (
                lambda c: cmd.Reset(c),
                "Puts the robot at rest at s = 0 with the current settings and clears the "
                "RMSE and the plots.",
            ),
            "Play scripted demo": (
                lambda c: cmd.PlayDemo(c),
                "Restarts at s = 0 with the scenario's scripted human pushes switched on.",
            ),
        }

        def clicked(make: Callable[[int | None], cmd.Command]) -> Callable[[Any], None]:
            def on_click(e: Any) -> None:
                put(make(e.client_id))

            return on_click

        for label, (make, hint) in buttons.items():
            gui.add_button(label, hint=hint).on_click(clicked(make))
        speed = gui.add_slider(
            "speed [× real time]",
            0.1,
            1.0,
            0.05,
            initial_value=1.0,
            hint="Simulated time per wall time [-]; lower runs the robot in slow motion, "
            "for teaching (1 = real time).",
        )
        self.speed: Any = speed

        def on_speed(e: Any) -> None:
            if e.client is not None:
                put(cmd.SetSpeed(float(speed.value), e.client_id))

        speed.on_update(on_speed)
        names = BUILTIN_SCENARIOS
        initial = self.engine.scenario.name if self.engine.scenario.name in names else names[0]
        scen = gui.add_dropdown(
            "scenario",
            names,
            initial_value=initial,
            hint="Loads one of the paper's experiments: its path and parameters, with the "
            "robot at s = 0 (its scripted pushes stay off until Play scripted demo).",
        )
        self.scenario: Any = scen

        def on_scenario(e: Any) -> None:
            if e.client is not None:
                put(cmd.LoadScenario(scen.value, e.client_id))

        scen.on_update(on_scenario)

    def _push(self, gui: viser.GuiApi) -> None:
        spring = self.engine.hands.settings
        k = gui.add_number(
            "spring k [N/m]",
            initial_value=spring.k_n_per_m,
            step=10.0,
            hint="Stiffness of the spring between the dragged gizmo and the tool [N/m]; "
            "higher: a short drag already pushes hard.",
        )
        fmax = gui.add_number(
            "spring clamp [N]",
            initial_value=spring.f_max_n,
            step=1.0,
            hint="The largest force a mouse drag can apply [N]; higher lets you overpower "
            "the drives (the robot then yields).",
        )
        self.spring_k: Any = k
        self.spring_max: Any = fmax

        def spring_changed(e: viser.GuiEvent) -> None:
            if e.client is not None:
                self.put(cmd.SetSpring(float(k.value), float(fmax.value), e.client_id))

        k.on_update(spring_changed)
        fmax.on_update(spring_changed)
        vec = gui.add_vector3(
            "force [N]",
            initial_value=(20.0, 0.0, 0.0),
            step=1.0,
            hint="The typed push for Apply force [N], three components in the chosen frame "
            "(tnb: along the path, normal, binormal).",
        )
        frame = gui.add_dropdown(
            "frame",
            ("tnb", "base"),
            initial_value="tnb",
            hint="Frame of the typed force: tnb follows the path at the current s, base is "
            "the robot's fixed x, y, z.",
        )
        dur = gui.add_number(
            "duration [s]",
            initial_value=2.0,
            step=0.5,
            hint="How long Apply force pushes [s], with 0.2 s ramps at both ends.",
        )
        apply = gui.add_button(
            "Apply force",
            hint="Pushes the tool with the typed force for the set time: a repeatable "
            "demonstration instead of a mouse drag.",
        )
        apply.on_click(
            lambda e: self.put(
                cmd.TimedForce(
                    (float(vec.value[0]), float(vec.value[1]), float(vec.value[2])),
                    float(dur.value),
                    frame.value,
                    e.client_id,
                )
            )
        )

    # -- events from the sim thread (publisher thread) ------------------------------------
    def on_event(self, ev: cmd.Event) -> None:
        if isinstance(ev, cmd.Refused):
            self.message.content = f"⛔ **Refused:** {ev.message}"
            for key in ev.keys:
                if key in self.widgets:
                    self.widgets[key].value = fmt(self.engine.setting_value(key))
            if "spring" in ev.message:
                s = self.engine.hands.settings
                self.spring_k.value, self.spring_max.value = s.k_n_per_m, s.f_max_n
            # Dropdowns and the speed slider hold whatever a client sent: put them back.
            self.inner.value = self._inner_label(self.engine.inner)
            self.speed.value = min(max(self.engine.speed, 0.1), 1.0)
            if self.engine.scenario.name in BUILTIN_SCENARIOS:
                self.scenario.value = self.engine.scenario.name
            client = (
                self.server.get_clients().get(ev.client_id) if ev.client_id is not None else None
            )
            if client is not None:
                client.add_notification("Refused", ev.message, auto_close_seconds=6.0, color="red")
        elif isinstance(ev, cmd.Alert):  # the simulation diverged: tell everyone
            self.message.content = f"⚠️ **{ev.message}**"
            for client in self.server.get_clients().values():
                client.add_notification("Simulation reset", ev.message, color="yellow")
            self.sync()
        else:
            self.message.content = ""
            self.sync()

    def sync(self) -> None:
        """Bring every widget in line with the settings in force."""
        for key, h in self.widgets.items():
            h.value = fmt(self.engine.setting_value(key))
        self.inner.value = self._inner_label(self.engine.inner)
        self._show_part_folders()
        if self.engine.scenario.name in BUILTIN_SCENARIOS:
            self.scenario.value = self.engine.scenario.name

    def refresh_derived(self) -> None:
        a = self.engine.params.admittance
        text = top_speed_line(a.f_bar, a.c_min)
        if text != self._top_speed_text:
            self.top_speed.content = text
            self._top_speed_text = text

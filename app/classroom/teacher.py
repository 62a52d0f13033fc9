"""The teacher's panel: the class list and the buttons that act on every student.

Every callback first checks that the click came from a teacher connection
(:meth:`ClassroomApp.teacher_only`): Viser gives each page its own GUI, so a student page
cannot even address these widgets, and a hand-made message that tries is refused and logged.
"""

from __future__ import annotations

from typing import TYPE_CHECKING, Any

import viser

from app.web.gui import PRESETS
from app.web.view import ShadowSwitch

if TYPE_CHECKING:
    from app.classroom.app import ClassroomApp

OWN = "(each student's own robot)"


def class_table(rows: list[tuple[str, Any, bool, str]]) -> str:
    """Markdown table of (name, snapshot, pushing, note) rows."""
    if not rows:
        return "*No student has joined yet.*"
    lines = ["| student | s | mode | RMSE [mm] | pushing |", "|---|---|---|---|---|"]
    for name, snap, pushing, note in rows:
        if snap is None:
            lines.append(f"| {name} | – | {note or 'starting'} | – | – |")
            continue
        mode = snap.mode if snap.playing else f"{snap.mode} (paused)"
        mode = f"{mode} {note}".strip()
        lines.append(
            f"| {name} | {snap.s:.3f} | {mode} | {snap.rmse_mm:.2f} | {'yes' if pushing else ''} |"
        )
    return "\n".join(lines)


class TeacherPanel:
    def __init__(self, client: viser.ClientHandle, app: ClassroomApp, shadows: bool = True) -> None:
        gui = client.gui
        self.client = client
        self.app = app
        self.handles: list[Any] = []
        gui.add_markdown("**Teacher** · the class")
        self.table = gui.add_markdown(class_table([]))
        with gui.add_folder("All students"):
            for name in PRESETS:
                self._button(f"{name} for all", lambda e, name=name: app.preset_all(name))
            self._button("Pause all", lambda e: app.pause_all(True))
            self._button("Play all", lambda e: app.pause_all(False))
            self.lock: Any = gui.add_checkbox("Lock student settings", initial_value=app.locked)
            self.handles.append(self.lock)

            @self.lock.on_update
            def _(e: viser.GuiEvent) -> None:
                if e.client is not None and app.teacher_only(e, "lock"):
                    app.set_locked(bool(self.lock.value))

        with gui.add_folder("Path for all"):
            names = tuple(app.path_names()) or ("paper-helix",)
            self.path: Any = gui.add_dropdown("library path", names, initial_value=names[0])
            self.handles.append(self.path)
            self._button("Send path to all", lambda e: app.path_all(self.path.value))
        with gui.add_folder("Show one robot"):
            self.student: Any = gui.add_dropdown("student", (OWN,), initial_value=OWN)
            self.handles.append(self.student)
            self._button("Show on every page", lambda e: app.show(self.selected()))
            self._button("Back to own robots", lambda e: app.show(None))
        with gui.add_folder("A student's recording", expand_by_default=False):
            gui.add_markdown("The last recording of the student chosen above.")
            for label, what in (("Download their session", "session"),
                                ("Download their CSV", "csv")):  # fmt: skip
                self._button(label, lambda e, what=what: self._fetch(e, what))
            self.rec_message = gui.add_markdown("")
        with gui.add_folder("View"):  # this page's own: no teacher-only check
            self.shadows = ShadowSwitch(gui, client.scene, shadows)
        self.message = gui.add_markdown("")
        self._names: tuple[str, ...] = (OWN,)

    def _button(self, label: str, act: Any) -> None:
        b = self.client.gui.add_button(label)
        self.handles.append(b)

        def click(e: viser.GuiEvent) -> None:
            if self.app.teacher_only(e, label):
                act(e)

        b.on_click(click)

    def _fetch(self, e: viser.GuiEvent, what: str) -> None:
        if self.app.fetch_recording(self.selected(), self.client.client_id, what):
            self.say_recording(f"… asking {self.student.value}'s recording…")
        else:
            self.say_recording("✗ choose a student first (the *student* list above)")

    def say_recording(self, text: str) -> None:
        self.rec_message.content = text

    def selected(self) -> str | None:
        """The session id chosen in the student dropdown, or None."""
        return self.app.sid_of_name(self.student.value)

    def refresh(self, rows: list[tuple[str, Any, bool, str]], names: list[str]) -> None:
        text = class_table(rows)
        if self.table.content != text:
            self.table.content = text
        options = (OWN, *names)
        if options != self._names:
            self._names = options
            keep = self.student.value if self.student.value in options else OWN
            self.student.options = options
            self.student.value = keep

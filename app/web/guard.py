"""Server-side guards on what a websocket client may send, below the widgets.

A browser's widgets only send well-formed values; a hand-written client can send anything.
Viser casts a GUI update to the widget's type before any callback runs, so a string sent to a
number raises inside Viser's handler (no callback, nothing changes, but nobody is told). The
guard wraps Viser's handlers for the client → server messages a browser sends: an exception
becomes a "Refused" notification to that client and the value in force stays. Uploads that
announce more than ``max_upload_bytes`` are refused before any byte is buffered.
"""

from __future__ import annotations

import functools
import inspect
from typing import Any

import viser
from viser import _messages

GUARDED = (
    _messages.GuiUpdateMessage,
    _messages.TransformControlsUpdateMessage,
    _messages.TransformControlsDragStartMessage,
    _messages.TransformControlsDragEndMessage,
    _messages.FileTransferPart,
)


def _notify(server: viser.ViserServer, client_id: Any, text: str) -> None:
    client = server.get_clients().get(client_id)
    if client is not None:
        client.add_notification("Refused", text, auto_close_seconds=6.0, color="red")


def _wrap(server: viser.ViserServer, cb: Any) -> Any:
    if getattr(cb, "_guidesim_guarded", False):
        return cb

    if inspect.iscoroutinefunction(cb):

        @functools.wraps(cb)
        async def guarded(client_id: Any, message: Any) -> None:
            try:
                await cb(client_id, message)
            except Exception as exc:
                _notify(server, client_id, f"bad {type(message).__name__}: {exc}")

    else:

        @functools.wraps(cb)
        def guarded(client_id: Any, message: Any) -> None:  # type: ignore[misc]
            try:
                cb(client_id, message)
            except Exception as exc:
                _notify(server, client_id, f"bad {type(message).__name__}: {exc}")

    guarded._guidesim_guarded = True  # type: ignore[attr-defined]
    return guarded


def _value_only(server: viser.ViserServer, cb: Any) -> Any:
    """Browsers only ever send ``{"value": ...}``: refuse updates of other properties
    (``disabled``, ``options``, ``label``, ...), which Viser would otherwise apply."""
    if getattr(cb, "_guidesim_value_only", False):
        return cb

    @functools.wraps(cb)
    async def only_value(client_id: Any, message: Any) -> None:
        updates = getattr(message, "updates", None)
        if not isinstance(updates, dict) or set(updates) != {"value"}:
            keys = sorted(map(str, updates)) if isinstance(updates, dict) else updates
            _notify(server, client_id, f"GUI update refused: only a value may change ({keys})")
            return
        await cb(client_id, message)

    only_value._guidesim_guarded = True  # type: ignore[attr-defined]
    only_value._guidesim_value_only = True  # type: ignore[attr-defined]
    return only_value


def install(server: viser.ViserServer, max_upload_bytes: int) -> None:
    """Guard ``server``'s incoming handlers (call after every widget is created)."""
    handlers: dict[type, list[Any]] = server._websock_server._incoming_handlers
    for cls in GUARDED:
        if cls in handlers:
            handlers[cls][:] = [_wrap(server, cb) for cb in handlers[cls]]
    gui_updates = handlers.get(_messages.GuiUpdateMessage, [])
    gui_updates[:] = [_value_only(server, cb) for cb in gui_updates]
    starts = handlers.get(_messages.FileTransferStartUpload, [])

    def limited(cb: Any) -> Any:
        @functools.wraps(cb)
        def start(client_id: Any, message: Any) -> None:
            size = getattr(message, "size_bytes", 0)
            if not isinstance(size, int) or size < 0 or size > max_upload_bytes:
                _notify(server, client_id, f"upload {message.filename!r}: too big "
                        f"({size} bytes > {max_upload_bytes})")  # fmt: skip
                return  # no transfer state: its parts are ignored
            try:
                cb(client_id, message)
            except Exception as exc:
                _notify(server, client_id, f"bad upload: {exc}")

        start._guidesim_guarded = True  # type: ignore[attr-defined]
        return start

    starts[:] = [cb if getattr(cb, "_guidesim_guarded", False) else limited(cb) for cb in starts]


def install_client(server: viser.ViserServer, client: viser.ClientHandle) -> None:
    """Guard one connection's own handlers (its scene: the force gizmo's drag messages)."""
    handlers = client._websock_connection._incoming_handlers
    for cls in GUARDED:
        if cls in handlers:
            handlers[cls][:] = [_wrap(server, cb) for cb in handlers[cls]]

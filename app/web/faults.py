"""Light websocket clients that *talk back*: fault injection and load for the web server.

:class:`LightClient` speaks Viser's protocol like a browser would, without a browser: it
decodes every frame the server sends (zstd + msgpack), learns the GUI widgets by label and
its own force gizmo, counts scene refreshes (updates of :data:`REFRESH_NODE`), collects
notifications and the files sent for download, and sends the client → server messages a
browser sends (GUI updates, gizmo drag start / move / end). It can send values no widget
would ever send (NaN, 1e308, a string into a number, an unknown dropdown option) and can
drop its TCP connection without a websocket close handshake (:meth:`LightClient.abort`),
like a browser whose network is gone.

Used by ``guidesim soak`` (:mod:`app.web.soak`) and by ``tests/test_web_faults.py``.
"""

from __future__ import annotations

import asyncio
import contextlib
import time
from typing import Any

import msgspec
import websockets
import zstandard

REFRESH_NODE = "/forces"  # rewritten on every scene refresh (see bench_serve)
HAND = "/hand"  # each client's force gizmo
CAMERA = {
    "type": "ViewerCameraMessage",
    "wxyz": (1.0, 0.0, 0.0, 0.0),
    "position": (1.05, -0.55, 0.75),
    "fov": 1.0,
    "near": 0.01,
    "far": 100.0,
    "image_height": 720,
    "image_width": 1280,
    "look_at": (0.2, 0.4, 0.2),
    "up_direction": (0.0, 0.0, 1.0),
}


class LightClient:
    """One websocket connection to a running ``guidesim serve``."""

    def __init__(self, url: str, headers: dict[str, str] | None = None) -> None:
        self.url = url
        self.headers = headers  # extra handshake headers (the classroom's cookies)
        self.ws: Any = None
        self.uuid_of: dict[str, str] = {}  # widget label -> uuid
        self.values: dict[str, Any] = {}  # uuid -> last value seen
        self.value_times: dict[str, float] = {}  # uuid -> perf_counter of last value change
        self.owner: str | None = None  # this client's id, as its gizmo's owner stamp
        self.refreshes = 0
        self.refresh_times: list[float] = []
        self.notifications: list[dict[str, Any]] = []
        self.markdown: dict[str, str] = {}  # uuid -> content
        self.downloads: list[tuple[str, bytes]] = []  # files sent to this page (name, bytes)
        self.shadows: list[bool] = []  # cast_shadow of each default-lights message, in order
        self._parts: dict[str, tuple[str, int, dict[int, bytes]]] = {}
        self.frames = 0
        self.closed = False
        self._dec = zstandard.ZstdDecompressor()
        self._task: asyncio.Task[None] | None = None
        self._keep_times = False

    # -- connection ----------------------------------------------------------------------
    async def connect(self, keep_refresh_times: bool = False, timeout: float = 10.0) -> None:
        import viser

        self._keep_times = keep_refresh_times
        proto = f"viser-v{viser.__version__}"
        self.ws = await websockets.connect(
            self.url,
            subprotocols=[proto],  # type: ignore[list-item]
            max_size=None,
            additional_headers=self.headers,
        )
        self._task = asyncio.get_running_loop().create_task(self._recv_loop())
        await self.send(CAMERA)  # Viser counts a client as connected from its first camera
        t_end = time.perf_counter() + timeout
        while self.owner is None or self.refreshes == 0:
            if time.perf_counter() > t_end:
                raise TimeoutError(f"{self.url}: no gizmo / scene refresh within {timeout} s")
            await asyncio.sleep(0.02)

    async def close(self) -> None:
        if self.ws is not None and not self.closed:
            with contextlib.suppress(Exception):
                await self.ws.close()
        self.closed = True
        await self._stop_task()

    async def abort(self) -> None:
        """Drop the TCP connection without a close handshake (network gone)."""
        if self.ws is not None:
            self.ws.transport.abort()
        self.closed = True
        await self._stop_task()

    async def _stop_task(self) -> None:
        if self._task is not None:
            self._task.cancel()
            with contextlib.suppress(BaseException):
                await self._task
            self._task = None

    async def _recv_loop(self) -> None:
        with contextlib.suppress(websockets.ConnectionClosed, asyncio.CancelledError, OSError):
            async for raw in self.ws:
                self._handle_frame(raw)
        self.closed = True

    def _handle_frame(self, raw: bytes) -> None:
        dlen = int.from_bytes(raw[:8], "little")
        clen = int.from_bytes(raw[8:16], "little")
        inner = msgspec.msgpack.decode(
            self._dec.decompress(raw[16 : 16 + clen], max_output_size=dlen)
        )
        self.frames += 1
        now = time.perf_counter()
        for m in inner["messages"]:
            self._handle_message(m, now)

    def _handle_message(self, m: dict[str, Any], now: float) -> None:
        typ = m.get("type")
        if typ == "SceneNodeUpdateMessage" and m.get("name") == REFRESH_NODE:
            self.refreshes += 1
            if self._keep_times:
                self.refresh_times.append(now)
        elif typ == "GuiUpdateMessage":
            uuid = str(m.get("uuid"))
            upd = m.get("updates") or {}
            if "value" in upd:
                self._set_value(uuid, upd["value"], now)
            if "_markdown" in upd:  # a markdown's content
                self.markdown[uuid] = upd["_markdown"]
        elif typ in ("NotificationShowMessage", "NotificationUpdateMessage"):
            self.notifications.append(m)
        elif typ == "TransformControlsMessage" and m.get("name") == HAND:
            self.owner = str(m.get("owner", ""))
        elif typ in ("FileTransferStartDownload", "FileTransferPart"):
            self._file_message(m)
        elif typ == "EnableLightsMessage":
            self.shadows.append(bool(m.get("cast_shadow")))
        props = m.get("props")
        if "uuid" in m and isinstance(props, dict):
            if typ != "GuiUpdateMessage" and "label" in props:
                self.uuid_of.setdefault(str(props["label"]), m["uuid"])
                if "value" in m:
                    self._set_value(m["uuid"], m["value"], now)
            if "_markdown" in props:  # a markdown's content (it has no label)
                self.markdown[m["uuid"]] = props["_markdown"]

    def _file_message(self, m: dict[str, Any]) -> None:
        """A file download (``send_file_download``): a start, then its parts."""
        key = str(m["transfer_uuid"])
        if m["type"] == "FileTransferStartDownload":
            self._parts[key] = (str(m["filename"]), int(m["part_count"]), {})
            return
        if key not in self._parts:
            return
        name, count, parts = self._parts[key]
        parts[int(m["part_index"])] = bytes(m["content"])
        if len(parts) == count:
            del self._parts[key]
            self.downloads.append((name, b"".join(parts[i] for i in range(count))))

    def _set_value(self, uuid: str, value: Any, now: float) -> None:
        if self.values.get(uuid, object()) != value:
            self.values[uuid] = value
            self.value_times[uuid] = now

    # -- what a browser sends ------------------------------------------------------------
    async def send(self, message: dict[str, Any]) -> None:
        await self.ws.send(msgspec.msgpack.encode(message))

    def uuid(self, label: str) -> str:
        try:
            return self.uuid_of[label]
        except KeyError:
            raise KeyError(f"no widget labelled {label!r} (have {sorted(self.uuid_of)})") from None

    def value(self, label: str) -> Any:
        return self.values.get(self.uuid(label))

    async def set_value(self, label: str, value: Any) -> None:
        """The raw GUI-update message a widget sends; ``value`` is not checked here."""
        await self.send(
            {"type": "GuiUpdateMessage", "uuid": self.uuid(label), "updates": {"value": value}}
        )

    async def click(self, label: str) -> None:
        await self.set_value(label, True)

    async def drag_start(self) -> None:
        await self.send(
            {"type": "TransformControlsDragStartMessage", "name": HAND, "owner": self.owner}
        )

    async def drag_to(self, position: tuple[float, float, float]) -> None:
        await self.send(
            {
                "type": "TransformControlsUpdateMessage",
                "name": HAND,
                "wxyz": (1.0, 0.0, 0.0, 0.0),
                "position": tuple(float(x) for x in position),
                "owner": self.owner,
            }
        )

    async def drag_end(self) -> None:
        await self.send(
            {"type": "TransformControlsDragEndMessage", "name": HAND, "owner": self.owner}
        )


async def wait_for(cond, timeout: float, poll: float = 0.005) -> float | None:  # type: ignore[no-untyped-def]
    """Seconds until ``cond()`` holds, or None after ``timeout``."""
    t0 = time.perf_counter()
    while True:
        if cond():
            return time.perf_counter() - t0
        if time.perf_counter() - t0 > timeout:
            return None
        await asyncio.sleep(poll)

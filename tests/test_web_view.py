"""Camera framing and the HUD text, without a browser (the browser tests check the page)."""

from __future__ import annotations

import numpy as np
import pytest

from app.web.framing import FILL, FOV_RAD, frame_points, free_rect
from app.web.hud import hud_html, mode_words
from app.web.snapshot import Snapshot
from app.web.view import path_points
from paths import BUILTIN_PATHS


def pixels(points: np.ndarray, pos: np.ndarray, look_at: np.ndarray, w: int, h: int):  # type: ignore[no-untyped-def]
    """A look-at pinhole built from scratch (gluLookAt style, y up in the image)."""
    back = pos - look_at
    back /= np.linalg.norm(back)
    side = np.cross([0.0, 0.0, 1.0], back)
    side /= np.linalg.norm(side)
    up = np.cross(back, side)
    d = points - pos
    x, y, z = d @ side, d @ up, -(d @ back)
    f = (h / 2) / np.tan(FOV_RAD / 2)
    return np.stack([w / 2 + f * x / z, h / 2 - f * y / z], axis=1), z


@pytest.mark.parametrize("path_name", list(BUILTIN_PATHS))
@pytest.mark.parametrize(("w", "h"), [(1280, 800), (1920, 1080), (700, 900)])
def test_framing_fills_the_free_part_of_the_view(path_name: str, w: int, h: int) -> None:
    pts = path_points(BUILTIN_PATHS[path_name]())
    pose = frame_points(pts, w, h)
    uv, z = pixels(pts, pose.position, pose.look_at, w, h)
    assert np.all(z > 0), "a path point is behind the camera"
    left, top, right, bottom = free_rect(w, h)
    assert uv[:, 0].min() >= left and uv[:, 0].max() <= right
    assert uv[:, 1].min() >= top and uv[:, 1].max() <= bottom
    span = np.ptp(uv, axis=0) / np.array([right - left, bottom - top])
    assert span.max() == pytest.approx(FILL, abs=0.01)  # the tighter dimension is filled
    mid = 0.5 * (uv.min(axis=0) + uv.max(axis=0))
    assert mid == pytest.approx([(left + right) / 2, (top + bottom) / 2], abs=2.0)


@pytest.mark.parametrize(
    ("mode", "v", "words"),
    [
        ("VIRTUAL", 0.05, "free motion"),
        ("VIRTUAL", 0.0, "holding still"),
        ("HUMAN", 0.02, "following your push"),
        ("GOAL", 0.0, "at the goal"),
        ("START", 0.0, "at the start"),
        ("YIELDING", 0.0, "yielding"),
        ("MOVING", 0.0, "approaching"),
    ],
)
def test_mode_in_words(mode: str, v: float, words: str) -> None:
    assert words in mode_words(Snapshot(mode=mode, v=v))


def test_hud_shows_the_numbers() -> None:
    snap = Snapshot(
        s=0.25,
        mode="HUMAN",
        v=0.042,
        f_ext=np.array([3.0, 4.0, 0.0]),
        f_tnb=np.array([-4.0, 3.0, 0.0]),
        err_mm=0.0123,
        rmse_mm=0.0456,
    )
    text = hud_html(snap, task="push <it> back")
    assert "width:25.0%" in text and "data-s='0.2500'" in text
    assert "following your push" in text
    assert "5.0 N" in text and "-4.0 N" in text
    assert "42 mm/s</span> of 650" in text
    assert "0.012 mm" in text and "RMSE 0.046 mm" in text
    assert "push &lt;it&gt; back" in text


def test_no_shadows_flag_and_the_shared_box(tmp_path) -> None:  # type: ignore[no-untyped-def]
    """``guidesim serve --no-shadows`` starts pages without shadows; on the shared robot the
    View folder's box is everyone's: one page ticks it and every page is sent shadows."""
    import asyncio
    import contextlib

    from app.cli import build_parser
    from app.scenario import load_scenario
    from app.web.bench_serve import _free_port
    from app.web.faults import LightClient, wait_for
    from app.web.server import WebApp

    assert build_parser().parse_args(["serve", "--no-shadows"]).no_shadows is True
    assert build_parser().parse_args(["serve"]).no_shadows is False
    with contextlib.redirect_stdout(None):
        app = WebApp(
            load_scenario("helix-cvf"),
            port=_free_port(),
            env_map=False,
            shadows=False,
            data_dir=str(tmp_path / "paths"),
        ).start()

    async def main() -> None:
        url = f"ws://127.0.0.1:{app.port}"
        a, b = LightClient(url), LightClient(url)
        await a.connect()
        await b.connect()
        assert a.shadows[-1] is False and b.shadows[-1] is False
        await a.set_value("Shadows", True)
        both = lambda: a.shadows[-1] is True and b.shadows[-1] is True  # noqa: E731
        assert await wait_for(both, 5.0) is not None
        for c in (a, b):
            await c.close()

    try:
        asyncio.run(main())
    finally:
        app.stop()

"""Path designer and library panel logic (no browser, no viser server)."""

from __future__ import annotations

import json

import numpy as np
import pytest

from app.library import MAX_UPLOAD_BYTES, LibraryError, PathLibrary
from app.path_check import check_path_segments
from app.scenario import load_scenario
from app.web.designer import (
    ApplyPath,
    DesignerError,
    DesignerState,
    check_colors,
    check_summary,
    refuse_unfollowable,
    start_path,
)
from app.web.engine import SimEngine
from app.web.library_panel import ConfirmationNeededError, LibraryOps
from paths import Spline, paper_line


# ----------------------------------------------------------------------------- designer
def test_add_appends_or_inserts_after_selected_and_delete() -> None:
    st = DesignerState()
    assert st.kind == "spline" and st.n == 2
    i = st.add_waypoint()  # nothing selected: appended, 5 cm on along the last segment
    assert i == 2 and st.selected == 2
    d = st.waypoints[2] - st.waypoints[1]
    assert np.linalg.norm(d) == pytest.approx(0.05)
    st.select(0)
    j = st.add_waypoint()  # inserted after waypoint 1, halfway to the old waypoint 2
    assert j == 1 and st.n == 4
    np.testing.assert_allclose(st.waypoints[1], 0.5 * (st.waypoints[0] + st.waypoints[2]))
    st.select(1)
    st.delete_selected()
    assert st.n == 3 and st.selected == 1
    st.select(None)
    with pytest.raises(DesignerError, match="select the waypoint"):
        st.delete_selected()
    st.select(0)
    st.delete_selected()
    st.select(0)
    with pytest.raises(DesignerError, match="at least 2"):
        st.delete_selected()
    with pytest.raises(DesignerError, match="no waypoint 9"):
        st.select(8)


def test_snap_to_grid() -> None:
    st = DesignerState()
    st.set_grid(0.01)
    p = st.move_waypoint(0, (0.3412, 0.4449, 0.15499))
    np.testing.assert_allclose(p, (0.34, 0.44, 0.15))
    st.add_waypoint((0.1234, 0.5, 0.2071))
    np.testing.assert_allclose(st.waypoints[st.selected], (0.12, 0.5, 0.21))
    st.set_grid(0.0)
    assert st.move_waypoint(0, (0.3412, 0.4449, 0.155)).tolist() == [0.3412, 0.4449, 0.155]
    with pytest.raises(DesignerError, match="grid"):
        st.set_grid(-1)


def test_build_from_widgets_each_type() -> None:
    st = DesignerState()
    for kind in ("line", "circle", "helix", "polyline", "spline"):
        st.set_kind(kind)
        path = st.build()
        assert path.kind == kind and path.length > 0
    st.set_kind("helix")
    st.set_param("radius", 0.07)
    st.set_param("center", (0.2, 0.45, 0.2))
    h = st.build()
    assert h.to_spec()["params"]["radius"] == 0.07
    st2 = DesignerState()
    st2.load(h)
    assert st2.kind == "helix" and st2.params["helix"]["center"] == (0.2, 0.45, 0.2)
    assert st2.build().to_spec() == h.to_spec()
    sp = Spline([(0.3, 0.4, 0.2), (0.2, 0.5, 0.25), (0.1, 0.55, 0.2)], name="s")
    st2.load(sp)
    assert st2.kind == "spline" and st2.n == 3
    assert st2.build().to_spec()["params"] == sp.to_spec()["params"]


@pytest.mark.parametrize(
    ("kind", "name", "value", "match"),
    [
        ("helix", "radius", -0.1, r"^params\.radius: must be > 0 \(got -0\.1\)$"),
        ("circle", "turns", 0.0, r"^params\.turns: must be > 0"),
        ("polyline", "blend_radius", 0.0, r"^params\.blend_radius: must be > 0"),
    ],
)
def test_invalid_params_refused_one_line(kind: str, name: str, value: float, match: str) -> None:
    st = DesignerState()
    st.set_kind(kind)
    st.set_param(name, value)
    with pytest.raises(DesignerError, match=match) as exc:
        st.build()
    assert "\n" not in str(exc.value)


def test_bad_widget_values_refused() -> None:
    st = DesignerState()
    st.set_kind("helix")
    with pytest.raises(DesignerError, match=r"params\.radius: must be a number"):
        st.set_param("radius", "abc")
    with pytest.raises(DesignerError, match=r"params\.turns: must be a finite number"):
        st.set_param("turns", float("nan"))
    with pytest.raises(DesignerError, match=r"params\.axis: must be 3 numbers"):
        st.set_param("axis", (1, 2))
    with pytest.raises(DesignerError, match=r"params\.waypoints: not a parameter"):
        st.set_param("waypoints", 1)
    with pytest.raises(DesignerError, match="type: must be one of"):
        st.set_kind("zigzag")
    st.set_kind("spline")
    st.move_waypoint(1, st.waypoints[0])  # two equal waypoints: no curve
    with pytest.raises(DesignerError) as exc:
        st.build()
    assert "\n" not in str(exc.value) and "waypoints" in str(exc.value)


def test_preview_colours_and_summary() -> None:
    st = DesignerState()
    st.move_waypoint(1, (1.1, 0.55, 0.2))  # far out of reach
    check = check_path_segments(st.build(), 60)
    assert not check.ok
    rgb = check_colors(check)
    assert rgb.shape == (60, 3)
    assert tuple(rgb[0]) == (40, 200, 70) and tuple(rgb[-1]) == (230, 30, 30)
    text = check_summary(check)
    assert "cannot be followed" in text and "s=" in text and "σ_min" in text
    with pytest.raises(DesignerError, match=r"^cannot apply: s=0\.\d\d"):
        refuse_unfollowable(check)
    ok = check_path_segments(paper_line(), 60)
    refuse_unfollowable(ok)
    assert "can be followed" in check_summary(ok) and "margin to joint limits" in check_summary(ok)


def test_apply_path_approaches_then_tracks() -> None:
    from paths.closest import closest

    eng = SimEngine(load_scenario("helix-cvf"))
    for _ in range(200):
        eng.tick()
    path = Spline([(0.3, 0.4, 0.2), (0.2, 0.5, 0.25), (0.1, 0.55, 0.2)], name="s")
    outcome: list = []
    eng.apply(ApplyPath(path, None, outcome.append))
    assert outcome == [None] and eng.scenario.path is path
    eng.tick()
    assert eng.snapshot().mode == "MOVING"
    for _ in range(6000):
        eng.tick()
        if eng.sim.controller.mode.name != "MOVING":
            break
    assert eng.snapshot().mode != "MOVING"
    for _ in range(300):
        eng.tick()
    _, dist = closest(path, eng.sim.plant.tcp_true[None])
    assert dist[0] < 5e-4


def test_apply_refused_when_the_approach_fails() -> None:
    eng = SimEngine(load_scenario("helix-cvf"))
    bad = Spline([(1.5, 0.4, 0.2), (1.6, 0.5, 0.25)], name="far")
    outcome: list = []
    before = eng.scenario.path
    eng.apply(ApplyPath(bad, 7, outcome.append))
    ev = eng.outbox.get_nowait()
    assert type(ev).__name__ == "Refused" and ev.client_id == 7 and "\n" not in ev.message
    assert outcome and outcome[0] == ev.message
    assert eng.scenario.path is before and eng.sim.controller.mode.name != "MOVING"


def test_start_path_by_library_name_and_file(tmp_path) -> None:
    lib = PathLibrary(tmp_path / "paths")
    sp = Spline([(0.3, 0.4, 0.2), (0.2, 0.5, 0.25)], name="mine")
    lib.save(sp, "mine")
    scen = load_scenario("helix-cvf")
    assert start_path(scen, "mine", str(tmp_path / "paths")).path.kind == "spline"
    assert start_path(scen, "paper-line", str(tmp_path / "paths")).path.kind == "line"
    f = tmp_path / "x.json"
    f.write_bytes(lib.export_bytes("mine"))
    assert start_path(scen, str(f)).path.kind == "spline"
    assert scen.path.kind == "helix"  # the original is untouched
    with pytest.raises(ValueError, match="--path 'nope'"):
        start_path(scen, "nope", str(tmp_path / "paths"))


# ----------------------------------------------------------------------------- library
@pytest.fixture
def ops(tmp_path) -> LibraryOps:
    return LibraryOps(PathLibrary(tmp_path / "paths"))


def test_save_overwrite_needs_second_click(ops: LibraryOps) -> None:
    a = Spline([(0.3, 0.4, 0.2), (0.2, 0.5, 0.25)])
    b = Spline([(0.3, 0.4, 0.2), (0.1, 0.5, 0.25)])
    assert "saved 'Demo'" in ops.save(a, "Demo")
    with pytest.raises(ConfirmationNeededError, match="Overwrite"):
        ops.save(b, "Demo")
    assert ops.library.load("Demo").to_spec()["params"] == a.to_spec()["params"]
    assert "overwrote" in ops.save(b, "demo")  # the second click (same entry)
    assert ops.library.load("Demo").to_spec()["params"] == b.to_spec()["params"]
    with pytest.raises(ConfirmationNeededError):  # a new round asks again
        ops.save(a, "Demo")
    ops.cancel()
    with pytest.raises(ConfirmationNeededError):
        ops.save(a, "Demo")
    with pytest.raises(LibraryError, match="built-in"):
        ops.save(a, "paper-line")


def test_delete_needs_confirmation_and_builtins_read_only(ops: LibraryOps) -> None:
    ops.save(paper_line(), "gone")
    with pytest.raises(ConfirmationNeededError, match="Confirm delete"):
        ops.delete("gone")
    assert ops.library.exists("gone")
    ops.delete("gone")
    assert not ops.library.exists("gone")
    with pytest.raises(LibraryError, match="read-only"):
        ops.delete("paper-helix")
    with pytest.raises(LibraryError, match="no saved path"):
        ops.delete("gone")


def test_rename_duplicate_download_and_table(ops: LibraryOps) -> None:
    ops.save(paper_line(), "one")
    ops.duplicate("one", "two")
    ops.rename("two", "three")
    assert ops.names() == ["paper-line", "paper-helix", "one", "three"]
    fname, data = ops.download("three")
    assert fname == "three.json" and json.loads(data)["name"] == "three"
    table = ops.table()
    assert "| paper-line (read-only) | line |" in table and "| three | line | 0." in table
    assert ops.download("paper-helix")[0] == "paper-helix.json"


def test_upload_bad_file_leaves_library_unchanged(ops: LibraryOps) -> None:
    ops.save(paper_line(), "kept")
    before = ops.rows()
    bad = b'{"format": "guidesim-path", "version": 1, "name": "x", "type": "helix", "params": {}}'
    with pytest.raises(LibraryError) as exc:
        ops.upload("bad.json", bad)
    assert "\n" not in str(exc.value) and "params.center" in str(exc.value)
    with pytest.raises(LibraryError, match=r"upload 'junk\.json'"):
        ops.upload("junk.json", b"\xff not json")
    with pytest.raises(LibraryError, match="too big"):
        ops.upload("big.json", b" " * (MAX_UPLOAD_BYTES + 1))
    assert ops.rows() == before
    good = ops.library.export_bytes("kept").replace(b'"kept"', b'"up"')
    assert "uploaded 'up'" in ops.upload("up.json", good)
    assert ops.library.exists("up")

"""Path-file tests: round trips, error messages, fuzzing, atomic save."""

from __future__ import annotations

import json
import math
import os
from pathlib import Path as FsPath
from typing import Any

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from paths import (
    BUILTIN_PATHS,
    Circle,
    Helix,
    Line,
    Path,
    PathFileError,
    Polyline,
    Spline,
    load_path,
    parse_path_json,
    path_from_spec,
    save_path,
)
from paths.pathfile import MAX_FILE_BYTES
from tests.json_strategies import assert_one_line

EXAMPLES: list[Path] = [
    Line((0.1, 0.2, 0.3), (0.4, -0.5, 0.6), name="l"),
    Circle((0, 0, 0.1), 0.2, normal=(0, 1, 1), start_angle=0.1, turns=0.5, name="c"),
    Helix((0.24, 0.45, 0.15), 0.1, 2, 0.05, name="my helix"),
    Helix((0, 0, 0), 0.3, 0.7, -0.01, start_angle=-1.0, axis=(1, 0, 0), name="h2"),
    Polyline([[0, 0, 0], [0.1, 0, 0], [0.1, 0.1, 0.1 / 3]], 0.02, name="p"),
    Spline([[0, 0, 0], [0.1, 0.02, 0], [0.2, 0, 0.01], [0.3, 0.1, 0.2]], name="ünï"),
    *(factory() for factory in BUILTIN_PATHS.values()),
]


def header(kind: str, params: Any) -> dict[str, Any]:
    return {"format": "guidesim-path", "version": 1, "name": "x", "type": kind, "params": params}


@pytest.mark.parametrize("path", EXAMPLES, ids=lambda p: p.name)
def test_round_trip(path: Path, tmp_path: FsPath) -> None:
    f = tmp_path / "p.json"
    save_path(path, f)
    loaded = load_path(f)
    assert type(loaded) is type(path)
    assert loaded == path
    assert loaded.to_spec() == path.to_spec()
    assert loaded.name == path.name
    s = np.linspace(0, 1, 57)
    assert np.array_equal(loaded.positions(s), path.positions(s))
    assert np.array_equal(loaded.frames(s), path.frames(s))
    assert parse_path_json(f.read_bytes()) == path
    assert path_from_spec(json.loads(f.read_text("utf-8"))) == path
    assert [p.name for p in tmp_path.iterdir()] == ["p.json"]  # no temp files left


def test_example_document_from_spec() -> None:
    doc = header(
        "helix", {"center": [0.24, 0.45, 0.15], "radius": 0.1, "turns": 2, "rise_per_turn": 0.05}
    )
    p = parse_path_json(json.dumps(doc))
    assert isinstance(p, Helix) and p == BUILTIN_PATHS["paper-helix"]().__class__(
        (0.24, 0.45, 0.15), 0.1, 2, 0.05, name="x"
    )


def err(data: Any) -> str:
    with pytest.raises(PathFileError) as info:
        if isinstance(data, (str, bytes)):
            parse_path_json(data)
        else:
            path_from_spec(data)
    msg = str(info.value)
    assert "\n" not in msg and msg
    return msg


LINE = {"start": [0, 0, 0], "end": [1, 0, 0]}


def test_error_messages() -> None:
    helix = {"center": [0, 0, 0], "radius": -1, "turns": 2, "rise_per_turn": 0.05}
    assert err(header("helix", helix)) == "params.radius: must be > 0 (got -1)"
    assert err(header("line", {**LINE, "extra": 1})).startswith("params.extra: unknown field")
    assert err(header("line", {"start": [0, 0, 0]})).startswith("params.end: field required")
    assert err(header("line", {"start": [0, 0, "a"], "end": [1, 0, 0]})).startswith(
        "params.start[2]: must be a number"
    )
    assert err(header("line", {"start": [0, 0], "end": [1, 0, 0]})).startswith("params.start:")
    assert err(header("line", {"start": [0, 0, 0], "end": [0, 0, 0]})).startswith("params.end:")
    assert err(header("line", {"start": [0, 0, float("nan")], "end": [1, 0, 0]})).startswith(
        "params.start[2]: must be a finite number"
    )
    assert err(header("circle", {"center": [0, 0, 0], "radius": 0})).startswith("params.radius:")
    assert err(header("spline", {"waypoints": []})).startswith("params.waypoints:")
    assert err(header("spline", {"waypoints": [[0, 0, 0], [1, 1, 1], [1, 1, 1]]})).startswith(
        "params.waypoints[2]: coincides"
    )
    many = [[i, 0, 0] for i in range(10001)]
    assert err(header("spline", {"waypoints": many})).startswith("params.waypoints:")
    assert err(header("polyline", {"points": [[0, 0, 0], [1, 0, 0]], "blend_radius": True}))
    assert err({**header("line", LINE), "version": 2}) == (
        "version: unsupported version 2 (supported: 1)"
    )
    assert err({**header("line", LINE), "format": "other"}).startswith("format:")
    assert err({**header("line", LINE), "type": "bezier"}).startswith("type:")
    assert err({**header("line", LINE), "colour": "red"}).startswith("colour: unknown field")
    assert err([1, 2]).startswith("document:")
    doc = json.dumps(header("line", LINE))
    assert err(doc.replace("[1, 0, 0]", "[NaN, 0, 0]")).startswith("json:")
    assert err(doc.replace("[1, 0, 0]", "[Infinity, 0, 0]")).startswith("json:")
    assert err(doc.replace("[1, 0, 0]", "[1e999, 0, 0]")).startswith(
        "params.end[0]: must be a finite"
    )
    assert "line 1 column" in err(doc[:-5])
    assert "line 2 column" in err('{"format": "guidesim-path",\n "version": }')
    assert err(b"\xff\xfe\x00garbage").startswith("file: not valid UTF-8")
    assert err(b" " * (MAX_FILE_BYTES + 1)).startswith("file: too big")
    assert err("[" * 100000).startswith("json:")
    assert err('{"a": 1, "a": 2}').startswith("json:")
    assert err("1" * 5000).startswith("json:")


def test_load_errors(tmp_path: FsPath) -> None:
    with pytest.raises(PathFileError, match=r"^file: cannot read"):
        load_path(tmp_path / "missing.json")
    big = tmp_path / "big.json"
    big.write_bytes(b" " * (MAX_FILE_BYTES + 10))
    with pytest.raises(PathFileError, match=r"^file: too big"):
        load_path(big)


# ------------------------------------------------------------------ fuzzing
def check_any(data: Any) -> None:
    try:
        p = parse_path_json(data) if isinstance(data, (str, bytes)) else path_from_spec(data)
    except PathFileError as e:
        assert_one_line(e)
        return
    assert isinstance(p, Path)
    assert math.isfinite(p.length) and p.length > 0
    r, R = p.frame_at(0.5)
    assert np.all(np.isfinite(r)) and np.allclose(R.T @ R, np.eye(3), atol=1e-9)


json_scalars = st.none() | st.booleans() | st.integers() | st.floats() | st.text(max_size=8)
json_values = st.recursive(
    json_scalars,
    lambda kids: (
        st.lists(kids, max_size=5) | st.dictionaries(st.text(max_size=6), kids, max_size=5)
    ),
    max_leaves=20,
)
numbers = st.integers(-3, 3) | st.floats(allow_nan=True, allow_infinity=True, width=64)
vec = st.lists(numbers, min_size=0, max_size=4)
maybe_vec = vec | json_values
param_values = {
    "start": maybe_vec,
    "end": maybe_vec,
    "center": maybe_vec,
    "normal": maybe_vec,
    "axis": maybe_vec,
    "radius": numbers | json_values,
    "turns": numbers | json_values,
    "rise_per_turn": numbers | json_values,
    "start_angle": numbers | json_values,
    "blend_radius": numbers | json_values,
    "points": st.lists(vec, max_size=5) | json_values,
    "waypoints": st.lists(vec, max_size=5) | json_values,
}
params_strategy = st.fixed_dictionaries(
    {}, optional={k: v for k, v in param_values.items()}
) | st.dictionaries(st.text(max_size=6), json_values, max_size=4)
doc_strategy = st.fixed_dictionaries(
    {},
    optional={
        "format": st.just("guidesim-path") | json_values,
        "version": st.just(1) | json_values,
        "name": st.text(max_size=10) | json_values,
        "type": st.sampled_from(["line", "circle", "helix", "polyline", "spline"]) | json_values,
        "params": params_strategy,
        "extra": json_values,
    },
)
FUZZ = settings(max_examples=150, deadline=None, suppress_health_check=[HealthCheck.too_slow])


@FUZZ
@given(json_values)
def test_fuzz_random_values(data: Any) -> None:
    check_any(data)


@FUZZ
@given(doc_strategy)
def test_fuzz_documents(doc: dict[str, Any]) -> None:
    check_any(doc)
    try:
        text = json.dumps(doc)
    except ValueError:
        return
    check_any(text)


@FUZZ
@given(st.sampled_from(EXAMPLES), st.data())
def test_fuzz_truncated_and_mutated(path: Path, data: st.DataObject) -> None:
    text = json.dumps(path.to_spec())
    cut = data.draw(st.integers(0, len(text)))
    check_any(text[:cut])
    raw = bytearray(text.encode())
    pos = data.draw(st.integers(0, len(raw) - 1))
    raw[pos] = data.draw(st.integers(0, 255))
    check_any(bytes(raw))
    check_any(text.replace(data.draw(st.sampled_from([",", ":", "[", "]", "0", "."])), ""))


@FUZZ
@given(st.binary(max_size=200))
def test_fuzz_binary(data: bytes) -> None:
    check_any(data)


@FUZZ
@given(st.text(max_size=200))
def test_fuzz_text(data: str) -> None:
    check_any(data)


# ------------------------------------------------------------------ atomic save
class _Unserialisable(Line):
    def to_spec(self) -> dict[str, Any]:
        spec = super().to_spec()
        spec["params"]["start"] = [float("nan"), 0.0, 0.0]
        return spec


def test_atomic_save_keeps_existing_file(tmp_path: FsPath, monkeypatch: pytest.MonkeyPatch) -> None:
    f = tmp_path / "keep.json"
    save_path(EXAMPLES[2], f)
    before = f.read_bytes()
    with pytest.raises(PathFileError):
        save_path(_Unserialisable((0, 0, 0), (1, 0, 0)), f)
    assert f.read_bytes() == before

    def boom(*_: Any) -> None:
        raise OSError("disk full")

    monkeypatch.setattr(os, "replace", boom)
    with pytest.raises(OSError, match="disk full"):
        save_path(EXAMPLES[0], f)
    assert f.read_bytes() == before
    assert [p.name for p in tmp_path.iterdir()] == ["keep.json"]
    assert load_path(f) == EXAMPLES[2]

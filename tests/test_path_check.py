"""Per-sample reachability for the path designer: paths built to fail, and one that passes."""

from __future__ import annotations

import json

import numpy as np
import pytest

from app.path_check import NEAR_LIMIT, NEAR_SINGULARITY, OK, UNREACHABLE, check_path_segments
from paths import Circle, Line, paper_helix


def test_paper_helix_passes() -> None:
    check = check_path_segments(paper_helix())
    assert check.ok
    assert check.reachable.all()
    assert set(check.status) == {OK}
    assert check.segments == ()
    assert check.min_margin_deg > 15 and check.min_sigma > 0.05
    assert check.message.startswith("reachable")
    assert json.loads(json.dumps(check.to_dict()))["ok"] is True


def test_singularity_over_the_base_axis() -> None:
    # a line ending over the base axis (x = y = 0): the wrist centre nears joint 1's axis
    check = check_path_segments(Line((0.35, 0.0, 0.2), (0.0, 0.0, 0.2)))
    assert not check.ok
    sing = [seg for seg in check.segments if seg.status == NEAR_SINGULARITY]
    assert sing and sing[0].fails
    assert sing[0].s0 > 0.5  # fine at the start, singular towards the axis
    assert "singularity" in check.message and check.message.startswith("s=0.")
    assert np.nanmin(check.sigma_min) < 0.02
    assert check.status[0] == OK


def test_joint_limit_on_a_full_circle_around_the_base() -> None:
    # joint 1 has ±165°: a full turn around the base cannot be followed
    check = check_path_segments(Circle((0.0, 0.0, 0.2), 0.5))
    assert not check.ok
    kinds = [seg.status for seg in check.segments]
    assert NEAR_LIMIT in kinds and UNREACHABLE in kinds
    near = next(seg for seg in check.segments if seg.status == NEAR_LIMIT)
    assert near.reason.startswith("joint 1 within") and near.fails
    assert "joint 1" in check.message
    assert check.reachable[0] and check.reachable[-1]  # checking continues past the failure
    a, b = check.message.split(":")[0].removeprefix("s=").split("–")
    assert 0 < float(a) < float(b) < 1


def test_out_of_reach() -> None:
    # a small circle 1.5 m from the base
    check = check_path_segments(Circle((1.2, 0.9, 0.2), 0.05))
    assert not check.ok
    assert not check.reachable.any()
    assert check.segments[0][:2] == (0.0, 1.0)
    assert "out of reach" in check.message
    assert np.isnan(check.margin_deg).all()


def test_reaching_out_to_full_extension_then_back() -> None:
    line = Line((0.3, 0.3, 0.15), (0.8, 0.8, 0.15))
    check = check_path_segments(line, n=100)
    assert not check.ok
    assert check.status[0] == OK
    assert check.status[-1] == UNREACHABLE
    first_bad = int(np.argmax(~check.reachable))
    assert check.reachable[:first_bad].all()
    assert check.message.count("s=") >= 1
    with pytest.raises(ValueError):
        check_path_segments(line, n=1)

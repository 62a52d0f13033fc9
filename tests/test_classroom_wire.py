"""A snapshot packed for the worker-to-server pipe comes back field for field."""

from __future__ import annotations

import pickle
from dataclasses import fields

import numpy as np

from app.classroom.wire import pack, unpack
from app.scenario import load_scenario
from app.web import commands as cmd
from app.web.engine import SimEngine


def test_packed_snapshot_round_trips_every_field() -> None:
    eng = SimEngine(load_scenario("helix-cvf"))
    eng.apply(cmd.HandGrab(7, eng.sim.plant.tcp_true + np.array([0.0, 0.01, 0.0])))
    for _ in range(50):
        eng.tick()
    eng.snapshot(rtf=0.98, us_per_tick=41.0, dropped_s=0.002)
    snap = eng.last
    back = unpack(pickle.loads(pickle.dumps(pack(snap))))
    for f in fields(snap):
        a, b = getattr(snap, f.name), getattr(back, f.name)
        if isinstance(a, np.ndarray):
            assert a.shape == b.shape, f.name
            np.testing.assert_array_equal(a, b, err_msg=f.name)
        elif isinstance(a, dict):
            assert a.keys() == b.keys(), f.name
            for k in a:
                np.testing.assert_array_equal(a[k], b[k], err_msg=f.name)
        else:
            assert a == b, f.name
    assert len(snap.body_xpos) > 6  # the arm's bodies travelled, not an empty array

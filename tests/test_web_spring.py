"""Mouse pushes: the clamped spring, the sum over clients, release on drag end/disconnect."""

from __future__ import annotations

import numpy as np
import pytest

from app.scenario import load_scenario
from app.web import commands as cmd
from app.web.engine import SimEngine
from app.web.gizmos import Gizmos
from app.web.spring import Hands, SpringError, SpringSettings, spring_force


def test_spring_linear_below_clamp() -> None:
    f = spring_force(np.array([0.1, 0, 0]), np.zeros(3), SpringSettings(400.0, 80.0))
    np.testing.assert_allclose(f, [40.0, 0.0, 0.0])


def test_spring_clamped_keeps_direction() -> None:
    f = spring_force(np.array([1.0, 1.0, 0]), np.zeros(3), SpringSettings(400.0, 80.0))
    assert np.linalg.norm(f) == pytest.approx(80.0)
    np.testing.assert_allclose(f / np.linalg.norm(f), [2**-0.5, 2**-0.5, 0.0])


@pytest.mark.parametrize("k,fmax", [(0.0, 80.0), (-1.0, 80.0), (400.0, 0.0), (np.nan, 1.0)])
def test_spring_settings_validated(k: float, fmax: float) -> None:
    with pytest.raises(SpringError):
        SpringSettings(k, fmax)


def test_hands_add_up_and_release() -> None:
    hands = Hands(SpringSettings(100.0, 50.0))
    hands.grab(1, np.array([0.1, 0, 0]))
    hands.grab(2, np.array([0, 0.2, 0]))
    np.testing.assert_allclose(hands.total(np.zeros(3)), [10.0, 20.0, 0.0])
    hands.release(1)
    hands.move(1, np.array([5.0, 0, 0]))  # a late update after release is ignored
    np.testing.assert_allclose(hands.total(np.zeros(3)), [0.0, 20.0, 0.0])


class _FakeServer:
    def __init__(self) -> None:
        self.connect = self.disconnect = None

    def on_client_connect(self, f):  # type: ignore[no-untyped-def]
        self.connect = f

    def on_client_disconnect(self, f):  # type: ignore[no-untyped-def]
        self.disconnect = f


class _FakeClient:
    client_id = 3


def test_push_released_on_disconnect() -> None:
    eng = SimEngine(load_scenario("helix-cvf"))
    for _ in range(300):
        eng.tick()
    tcp = eng.sim.plant.tcp_true.copy()
    eng.apply(cmd.HandGrab(3, tcp))
    eng.apply(cmd.HandMove(3, tcp + np.array([0.05, 0, 0])))
    eng.tick()
    assert eng.sim.extra_push[0] == pytest.approx(20.0, rel=0.05)
    server = _FakeServer()
    sent: list[cmd.Command] = []
    Gizmos(server, sent.append, lambda: tcp)  # type: ignore[arg-type]
    server.disconnect(_FakeClient())  # type: ignore[misc]
    assert sent == [cmd.HandRelease(3)]
    eng.apply(sent[0])
    eng.tick()
    assert not eng.sim.extra_push.any() and not eng.hands.anchors

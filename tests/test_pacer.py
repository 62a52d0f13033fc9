"""The publisher's loop survives an error in a step and says, in one line, where it was; the
sim thread wakes at once for a hand let go."""

from __future__ import annotations

import threading

from app.web.pacer import run_paced


def test_a_failing_step_is_reported_with_its_place_and_the_loop_goes_on(capsys) -> None:
    stop = threading.Event()
    calls = []

    def step() -> None:
        calls.append(1)
        if len(calls) == 1:
            raise RuntimeError("deque mutated during iteration")
        if len(calls) >= 3:
            stop.set()

    run_paced(stop, 0.001, step, "test publisher")
    out = capsys.readouterr().out.strip().splitlines()
    assert len(calls) == 3  # it went on after the error
    assert len(out) == 1, out
    assert out[0].startswith("guidesim: test publisher: RuntimeError: deque mutated")
    assert "test_pacer.py:" in out[0]  # the line that raised


def test_a_let_go_wakes_the_sleeping_sim_thread_and_a_move_does_not() -> None:
    """A HandRelease ends the sim thread's sleep between 20 ms batches (the push must stop
    within a page refresh); other commands wait for the next batch, as before."""
    import numpy as np

    from app.scenario import load_scenario
    from app.web import commands as cmd
    from app.web.engine import SimEngine
    from app.web.pacer import SimThread

    st = SimThread(SimEngine(load_scenario("helix-cvf")))  # not started: only the queue
    st.put(cmd.HandMove(1, np.zeros(3)))
    assert not st._wake.is_set()
    st.put(cmd.HandRelease(1))
    assert st._wake.is_set()
    assert [type(st.commands.get_nowait()) for _ in range(2)] == [cmd.HandMove, cmd.HandRelease]

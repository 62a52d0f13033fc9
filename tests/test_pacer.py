"""The publisher's loop survives an error in a step and says, in one line, where it was."""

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

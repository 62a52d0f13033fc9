"""Property-based fuzzing of session files: accepted (then replayable) or a one-line
SessionError; never another exception."""

from __future__ import annotations

import json

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from app.session import Session, SessionError, SessionRecording, parse_session
from app.simulation import Simulation
from paths import paper_line
from tests.json_strategies import assert_one_line, json_values

FAST = settings(max_examples=200, deadline=None, suppress_health_check=list(HealthCheck))


@pytest.fixture(scope="module")
def valid_doc() -> dict:
    sim = Simulation(paper_line(), record=True)
    rec = SessionRecording()
    rec.start(sim, scenario_name="fuzz")
    for k in range(300):
        if k == 100:
            sim.extra_push = np.array([0.0, 10.0, 0.0])
        if k == 200:
            sim.extra_push = np.zeros(3)
        sim.tick()
    return json.loads(rec.stop().to_json())


def _check(data: str | bytes) -> None:
    try:
        session = parse_session(data, "fuzz")
    except SessionError as exc:
        assert_one_line(exc)
        return
    assert isinstance(session, Session)


@FAST
@given(st.binary(max_size=300))
def test_random_bytes(data):
    _check(data)


@FAST
@given(json_values)
def test_random_documents(doc):
    _check(json.dumps(doc))


@FAST
@given(st.data())
def test_one_field_replaced(valid_doc, data):
    doc = json.loads(json.dumps(valid_doc))
    key = data.draw(st.sampled_from(sorted(doc)))
    doc[key] = data.draw(json_values)
    _check(json.dumps(doc))


@FAST
@given(st.data())
def test_one_event_replaced(valid_doc, data):
    doc = json.loads(json.dumps(valid_doc))
    if not doc.get("events"):
        return
    i = data.draw(st.integers(0, len(doc["events"]) - 1))
    doc["events"][i] = data.draw(json_values)
    _check(json.dumps(doc))


@FAST
@given(st.data())
def test_truncated(valid_doc, data):
    text = json.dumps(valid_doc)
    _check(text[: data.draw(st.integers(0, len(text)))])

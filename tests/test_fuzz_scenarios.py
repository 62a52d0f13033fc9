"""Property-based fuzzing of scenario files: every input is accepted (and then valid) or
refused with a one-line ScenarioError; never another exception, never a traceback."""

from __future__ import annotations

import json
import math

from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from app.scenario import Scenario, ScenarioError, builtin_scenario_text, parse_scenario
from tests.json_strategies import assert_one_line, json_values

VALID = json.loads(builtin_scenario_text("helix-cvf"))


def _check(text: str | bytes) -> None:
    try:
        sc = parse_scenario(text, "fuzz")
    except ScenarioError as exc:
        assert_one_line(exc)
        return
    assert isinstance(sc, Scenario)
    assert sc.duration_s > 0 and math.isfinite(sc.duration_s)
    assert sc.path.length > 0
    for p in sc.pushes:
        assert p.end_s > p.start_s and math.isfinite(p.magnitude_n)


FAST = settings(max_examples=300, deadline=None, suppress_health_check=[HealthCheck.too_slow])


@FAST
@given(st.binary(max_size=300))
def test_random_bytes(data):
    _check(data)


@FAST
@given(json_values)
def test_random_json_documents(doc):
    _check(json.dumps(doc))


@FAST
@given(st.sampled_from(sorted(VALID)), json_values)
def test_one_field_replaced(key, value):
    doc = dict(VALID)
    doc[key] = value
    _check(json.dumps(doc))


@FAST
@given(st.integers(0, len(json.dumps(VALID))))
def test_truncated(n):
    _check(json.dumps(VALID)[:n])


@FAST
@given(
    st.sampled_from(
        ["start_s", "end_s", "direction", "magnitude_n", "frame", "ramp_s", "tremor_n"]
    ),
    json_values,
)
def test_push_field_replaced(key, value):
    doc = json.loads(json.dumps(VALID))
    doc["pushes"][0][key] = value
    _check(json.dumps(doc))


def test_non_finite_tokens_and_deep_nesting_and_huge():
    for text in (
        json.dumps(VALID).replace('"duration_s": 35', '"duration_s": NaN'),
        json.dumps(VALID).replace('"duration_s": 35', '"duration_s": Infinity'),
        "[" * 100_000 + "]" * 100_000,
        '{"format": "guidesim-scenario", "pad": "' + "x" * 2_000_000 + '"}',
    ):
        _check(text)
        _check(text.encode())

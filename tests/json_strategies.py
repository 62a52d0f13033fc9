"""Shared by the file fuzzers: arbitrary JSON values (hypothesis strategies), and the check
that a refusal is one line."""

from __future__ import annotations

from hypothesis import strategies as st

json_scalars = st.one_of(
    st.none(),
    st.booleans(),
    st.integers(-(10**12), 10**12),
    st.floats(allow_nan=True, allow_infinity=True),
    st.text(max_size=20),
)
json_values = st.recursive(
    json_scalars,
    lambda children: st.one_of(
        st.lists(children, max_size=5), st.dictionaries(st.text(max_size=10), children, max_size=5)
    ),
    max_leaves=25,
)


def assert_one_line(exc: Exception) -> None:
    """A refused file's error is one non-empty line, without a traceback."""
    msg = str(exc)
    assert msg and "\n" not in msg and "Traceback" not in msg

"""Shared pieces of guidesim's versioned JSON files (scenarios and sessions)."""

from __future__ import annotations

from typing import Annotated

from pydantic import Field, ValidationError

Finite = Annotated[float, Field(allow_inf_nan=False)]  # a JSON number that must be finite


def reject_non_finite(name: str) -> float:
    """``json.loads(parse_constant=...)`` hook: refuse the NaN / Infinity tokens."""
    raise ValueError(f"non-finite number {name} is not allowed")


def validation_message(exc: ValidationError) -> str:
    """The first pydantic error as ``field.path: message`` (+ how many more)."""
    errors = exc.errors(include_url=False)
    err = errors[0]
    loc = ".".join(str(x) for x in err["loc"]) or "(root)"
    more = f" (+{len(errors) - 1} more)" if len(errors) > 1 else ""
    return f"{loc}: {err['msg']}{more}"

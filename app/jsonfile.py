"""Shared pieces of guidesim's versioned JSON files (scenarios and sessions)."""

from __future__ import annotations

import json
from typing import Annotated, Any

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


def parse_json_document(
    data: str | bytes | bytearray,
    source: str,
    max_bytes: int,
    error: type[Exception],
    *,
    encoding: str = "utf-8",
) -> Any:
    """The JSON value in ``data`` (text, or bytes in ``encoding``), or ``error`` with one line
    that starts with ``source``: too large (over ``max_bytes``), not UTF-8, invalid JSON
    (NaN and Infinity tokens included) or nested too deeply."""
    if len(data) > max_bytes:
        raise error(f"{source}: file too large (> {max_bytes} bytes)")
    if isinstance(data, (bytes, bytearray)):
        try:
            data = bytes(data).decode(encoding)
        except UnicodeDecodeError as exc:
            raise error(f"{source}: not UTF-8 text ({exc.reason} at byte {exc.start})") from None
    try:
        return json.loads(data, parse_constant=reject_non_finite)
    except json.JSONDecodeError as exc:
        raise error(
            f"{source}: invalid JSON: {exc.msg} (line {exc.lineno}, column {exc.colno})"
        ) from None
    except RecursionError:
        raise error(f"{source}: invalid JSON: nested too deeply") from None
    except ValueError as exc:  # the non-finite tokens, huge integers
        raise error(f"{source}: invalid JSON: {exc}") from None


def check_version(version: int, supported: tuple[int, ...] | list[int]) -> int:
    """A document's ``version`` field, or ``ValueError`` naming the supported ones."""
    if version not in supported:
        raise ValueError(f"unsupported version {version} (supported: {list(supported)})")
    return version


def validate_document(
    data: str | bytes | bytearray,
    source: str,
    *,
    max_bytes: int,
    error: type[Exception],
    fmt: str,
    model: Any,
    prefix: str = "",
) -> Any:
    """``model`` (a pydantic model class) validated from the JSON object in ``data`` whose
    ``format`` field is ``fmt``; anything else is ``error`` with one line (``prefix`` leads
    the field-level messages, e.g. the source's name)."""
    doc = parse_json_document(data, source, max_bytes, error)
    if not isinstance(doc, dict):
        raise error(f"{source}: top level must be a JSON object")
    if doc.get("format") != fmt:
        raise error(f"{prefix}format: must be {fmt!r} (got {doc.get('format')!r})")
    try:
        return model.model_validate(doc)
    except ValidationError as exc:
        raise error(f"{prefix}{validation_message(exc)}") from None

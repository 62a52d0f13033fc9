"""Messages shown to users: one line, printable, bounded."""

from __future__ import annotations

MAX_MESSAGE = 300


def one_line(text: str, limit: int = MAX_MESSAGE) -> str:
    """Escape control characters (so a message is one printable line) and cut it at ``limit``."""
    clean = "".join(ch if ch.isprintable() else ch.encode("unicode_escape").decode() for ch in text)
    return clean if len(clean) <= limit else clean[: limit - 1] + "…"


class UserError(ValueError):
    """Base of errors caused by bad input: the message is made one printable line."""

    def __init__(self, message: str) -> None:
        super().__init__(one_line(str(message)))

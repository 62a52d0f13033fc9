"""Exception types of the :mod:`paths` package."""

from __future__ import annotations


class PathError(ValueError):
    """Invalid geometry parameters of a path constructor.

    ``field`` names the offending constructor argument (e.g. ``"radius"`` or
    ``"points[3]"``); ``detail`` is the message without the field prefix.
    ``str(err)`` is ``"<field>: <detail>"``.
    """

    def __init__(self, field: str, detail: str) -> None:
        self.field = field
        self.detail = detail
        super().__init__(f"{field}: {detail}")


class PathFileError(ValueError):
    """Invalid path file / specification.

    The message is always a single line naming the offending field, e.g.
    ``"params.radius: must be > 0 (got -1)"``.
    """

    def __init__(self, message: str) -> None:
        one_line = " ".join(str(message).split())
        super().__init__(one_line)

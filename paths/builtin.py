"""Built-in paths of the paper (metres, robot base frame)."""

from __future__ import annotations

from collections.abc import Callable, Mapping
from types import MappingProxyType

from .base import Path
from .helix import Helix
from .line import Line


def paper_line() -> Line:
    """Straight line from A = (0.34, 0.45, 0.15) to B = (0.0, 0.6, 0.15) [m]."""
    return Line((0.34, 0.45, 0.15), (0.0, 0.6, 0.15), name="paper-line")


def paper_helix() -> Helix:
    """Helix, centre (0.24, 0.45, 0.15) [m], R = 0.1 m, 2 turns, 0.05 m/turn."""
    return Helix(
        center=(0.24, 0.45, 0.15),
        radius=0.1,
        turns=2,
        rise_per_turn=0.05,
        name="paper-helix",
    )


#: Read-only registry name -> factory.
BUILTIN_PATHS: Mapping[str, Callable[[], Path]] = MappingProxyType(
    {"paper-line": paper_line, "paper-helix": paper_helix}
)

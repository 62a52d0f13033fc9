"""Finding and launching headless Chromium (browser tests, ``bench-serve --browsers``)."""

from __future__ import annotations

import os
import shutil
from pathlib import Path

CHROMIUM_ARGS = [
    "--no-sandbox",
    "--disable-gpu",
    "--disable-quic",
    "--no-first-run",
    "--disable-background-networking",
    "--disable-component-update",
    "--disable-sync",
]
VIEWPORT = {"width": 1280, "height": 800}


def find_chromium() -> str | None:
    """``$GUIDESIM_CHROMIUM``, ``/usr/bin/chromium``, or a chromium/chrome on PATH."""
    for cand in (os.environ.get("GUIDESIM_CHROMIUM"), "/usr/bin/chromium"):
        if cand and Path(cand).is_file() and os.access(cand, os.X_OK):
            return cand
    for name in ("chromium", "chromium-browser", "google-chrome"):
        found = shutil.which(name)
        if found:
            return found
    return None

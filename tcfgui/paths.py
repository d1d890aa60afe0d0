"""Where the shipped resources (robots, tools, pose sets, exercises) live.

In a wheel they are installed as ``tcfgui/resources``; in a source checkout
(editable install, tests) they are the top-level ``resources/`` folder.
"""

from __future__ import annotations

from functools import cache
from pathlib import Path


@cache
def resource_dir() -> Path:
    """Return the folder holding ``robots/``, ``posesets/``, ``tools/`` ..."""
    here = Path(__file__).resolve().parent
    for candidate in (here / "resources", here.parent / "resources"):
        if (candidate / "robots").is_dir():
            return candidate
    raise FileNotFoundError(f"tcfgui resources not found next to {here}")


def resource_path(*parts: str) -> Path:
    """Return ``resource_dir() / parts...`` (not checked for existence)."""
    return resource_dir().joinpath(*parts)

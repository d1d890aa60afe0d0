"""Crash-safe journal of a pendant session: autosave after every change.

The pendant records its session (captured poses, joints, active tool, jog frame, method,
the pose-set file it belongs to) to ``session-<pid>.json`` in the state folder after every
change, atomically, so killing the app loses nothing. A clean exit discards the journal.
On the next start, journals left by processes that are no longer running are offered for
recovery (:func:`orphaned_journals`).

State folder: ``$TCFGUI_STATE_DIR`` when set, else ``$XDG_STATE_HOME/tcfgui`` or
``~/.local/state/tcfgui`` (Linux), ``%LOCALAPPDATA%/tcfgui`` (Windows),
``~/Library/Application Support/tcfgui`` (macOS).

Units: joints in radians, lengths in mm (the embedded pose set declares its own units).
"""

from __future__ import annotations

import contextlib
import datetime as dt
import os
import sys
from dataclasses import dataclass
from pathlib import Path

import numpy as np
from numpy.typing import NDArray

from tcfgui.core.errors import InputError
from tcfgui.core.fileio import atomic_write_json, read_json_file
from tcfgui.core.poseset import PoseSet, poseset_from_dict, poseset_to_dict
from tcfgui.core.transforms import orthonormality_error

JOURNAL_FORMAT = "tcfgui-journal"
JOURNAL_VERSION = 1


def default_state_dir() -> Path:
    """The folder journals are kept in (see the module docstring); not created here."""
    if os.environ.get("TCFGUI_STATE_DIR"):
        return Path(os.environ["TCFGUI_STATE_DIR"])
    if sys.platform == "win32":
        return Path(os.environ.get("LOCALAPPDATA", Path.home() / "AppData" / "Local")) / "tcfgui"
    if sys.platform == "darwin":
        return Path.home() / "Library" / "Application Support" / "tcfgui"
    return Path(os.environ.get("XDG_STATE_HOME", Path.home() / ".local" / "state")) / "tcfgui"


@dataclass(frozen=True)
class JournalEntry:
    """A recorded session, as read back from a journal file."""

    journal_path: Path
    pid: int
    saved_at: str  # ISO 8601, local time
    poseset: PoseSet
    joints: NDArray[np.float64]  # (6,) rad
    T_flange_tool: NDArray[np.float64]  # (4, 4) mm, the active tool
    tool_name: str
    jog_frame: str
    method: str
    file: Path | None  # the pose-set file the session belonged to
    dirty: bool

    def describe(self) -> str:
        """One line for the recovery prompt."""
        where = self.file.name if self.file else "an unsaved session"
        n = len(self.poseset.poses)
        return f"{where}: {n} captured pose{'s' * (n != 1)}, last change {self.saved_at}"


class Journal:
    """The journal of this process's session.

    Parameters
    ----------
    directory : path, optional
        The state folder (default :func:`default_state_dir`).
    """

    def __init__(self, directory: str | os.PathLike | None = None) -> None:
        self.directory = Path(directory) if directory is not None else default_state_dir()
        self.path = self.directory / f"session-{os.getpid()}.json"

    def record(self, session) -> None:
        """Write ``session`` (a :class:`tcfgui.sim.session.Session`) atomically."""
        self.directory.mkdir(parents=True, exist_ok=True)
        atomic_write_json(self.path, _document(session))

    def discard(self) -> None:
        """Remove this process's journal (a clean exit, or the session was saved)."""
        with contextlib.suppress(FileNotFoundError):
            self.path.unlink()


def _document(session) -> dict:
    return {
        "format": JOURNAL_FORMAT,
        "version": JOURNAL_VERSION,
        "pid": os.getpid(),
        "saved_at": dt.datetime.now().isoformat(timespec="seconds"),
        "file": str(session.path) if session.path else None,
        "dirty": bool(session.dirty),
        "joints_rad": [float(v) for v in session.q],
        "T_flange_tool": np.asarray(session.T_flange_tool, dtype=float).tolist(),
        "tool_name": session.tool_name,
        "jog_frame": session.jog_frame,
        "method": session.method,
        "poseset": poseset_to_dict(session.to_poseset()),
    }


def orphaned_journals(directory: str | os.PathLike | None = None) -> list[JournalEntry]:
    """Journals left by processes that are no longer running, newest first.

    Unreadable or invalid journals are skipped (they are never executed or trusted).
    """
    directory = Path(directory) if directory is not None else default_state_dir()
    entries = []
    for path in sorted(directory.glob("session-*.json")):
        entry = read_journal(path)
        if entry is not None and entry.pid != os.getpid() and not _process_alive(entry.pid):
            entries.append(entry)
    return sorted(entries, key=lambda e: e.saved_at, reverse=True)


def read_journal(path: str | os.PathLike) -> JournalEntry | None:
    """The entry recorded in ``path``, or None when it is not a valid journal."""
    path = Path(path)
    try:
        doc = read_json_file(path)
        if doc.get("format") != JOURNAL_FORMAT or doc.get("version") != JOURNAL_VERSION:
            return None
        joints = np.array(doc["joints_rad"], dtype=float)
        T = np.array(doc["T_flange_tool"], dtype=float)
        valid = joints.shape == (6,) and T.shape == (4, 4) and np.isfinite([*joints, *T.flat]).all()
        if not valid or orthonormality_error(T[:3, :3]) > 1e-6:
            return None
        return JournalEntry(
            journal_path=path,
            pid=int(doc["pid"]),
            saved_at=str(doc["saved_at"]),
            poseset=poseset_from_dict(doc["poseset"], f"{path}: poseset"),
            joints=joints,
            T_flange_tool=T,
            tool_name=str(doc["tool_name"]),
            jog_frame=str(doc["jog_frame"]),
            method=str(doc["method"]),
            file=Path(doc["file"]) if doc.get("file") else None,
            dirty=bool(doc["dirty"]),
        )
    except (InputError, KeyError, TypeError, ValueError, AttributeError):
        return None


def discard_journal(entry: JournalEntry) -> None:
    """Remove a recovered or declined journal."""
    with contextlib.suppress(FileNotFoundError):
        entry.journal_path.unlink()


def _process_alive(pid: int) -> bool:
    if pid <= 0:
        return False
    if sys.platform == "win32":  # no cheap check without extra dependencies: assume ended
        return False
    try:
        os.kill(pid, 0)
    except ProcessLookupError:
        return False
    except PermissionError:  # exists, owned by someone else
        return True
    return True

"""The Qt face of a :class:`~tcfgui.sim.session.Session`: calls it and emits signals.

Panels never touch the session's state directly to change it; they call the controller, which
calls the session and then tells everybody what changed. Signals are past-tense events:

- ``joints_changed``: the robot moved (jog, go to pose, capture snap, new session);
- ``poses_changed``: the captured pose list was edited;
- ``solution_changed``: a solve finished (``session.solution`` or ``session.solve_error``);
- ``tool_changed``: the active tool or the jog frame changed;
- ``session_replaced``: New/Open put a new session (and maybe robot) in place;
- ``file_state_changed``: the file path or the unsaved-changes flag changed;
- ``status_reported(str)``: a message for the status line (failed jog, limit hit ...).
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
from PySide6.QtCore import QObject, Signal

from tcfgui.core.poseset import Pose
from tcfgui.sim.cell import Cell
from tcfgui.sim.session import Session


class SessionController(QObject):
    """Owns the session; every change goes through here (see the module docstring)."""

    joints_changed = Signal()
    poses_changed = Signal()
    solution_changed = Signal()
    tool_changed = Signal()
    session_replaced = Signal()
    file_state_changed = Signal()
    status_reported = Signal(str)

    def __init__(self, session: Session | None = None, parent: QObject | None = None) -> None:
        super().__init__(parent)
        self._session = session if session is not None else Session()
        self.auto_solve = True

    @property
    def session(self) -> Session:
        """The current session (read it; change it through the controller's methods)."""
        return self._session

    # -- jogging -------------------------------------------------------------------------

    def set_joint(self, index: int, value_rad: float) -> None:
        """Set one joint (0-based) to ``value_rad``, clamped at its limits."""
        self._moved(self._session.set_joint(index, value_rad))

    def jog_joint(self, index: int, delta_rad: float) -> None:
        """Jog one joint (0-based) by ``delta_rad``, stopping at its limit."""
        self._moved(self._session.jog_joint(index, delta_rad))

    def set_joints(self, q) -> None:
        """Move to joints ``q`` (6,) rad, clamped at the limits."""
        self._moved(self._session.set_joints(q))

    def jog_cartesian(self, delta) -> bool:
        """Jog the active TCP by ``delta`` = [mm, mm, mm, rad, rad, rad].

        Returns True when the whole step was taken; a shortened or refused step reports
        IK's reason on the status line.
        """
        result = self._session.jog_cartesian(delta)
        if result.success:
            self._moved("")
        elif result.scale > 0.0:
            self._moved(f"Jog shortened: {result.reason}")
        else:
            self.status_reported.emit(f"Jog refused: {result.reason}")
        return result.success

    def set_jog_frame(self, frame: str) -> None:
        """Jog in ``"base"`` or ``"tool"`` axes."""
        self._session.set_jog_frame(frame)
        self.tool_changed.emit()

    def _moved(self, message: str) -> None:
        self.joints_changed.emit()
        if message:
            self.status_reported.emit(message)

    # -- poses ---------------------------------------------------------------------------

    def capture(self, role: str, label: str | None = None) -> tuple[int, Pose]:
        """Capture the current joints; return ``(index, pose)``."""
        before = self._session.q.copy()
        pose = self._session.capture(role, label)
        if not np.array_equal(before, self._session.q):
            self.joints_changed.emit()
        self._poses_edited()
        return len(self._session.poses) - 1, pose

    def insert_pose(self, index: int, pose: Pose) -> None:
        """Insert ``pose`` at ``index``."""
        self._session.insert_pose(index, pose)
        self._poses_edited()

    def delete_pose(self, index: int) -> Pose:
        """Delete and return the pose at ``index``."""
        pose = self._session.delete_pose(index)
        self._poses_edited()
        return pose

    def move_pose(self, index: int, new_index: int) -> None:
        """Move the pose at ``index`` to ``new_index``."""
        self._session.move_pose(index, new_index)
        self._poses_edited()

    def relabel(self, index: int, label: str) -> None:
        """Rename the pose at ``index``."""
        self._session.relabel(index, label)
        self._poses_edited()

    def set_role(self, index: int, role: str) -> None:
        """Change the role of the pose at ``index``."""
        self._session.set_role(index, role)
        self._poses_edited()

    def go_to_pose(self, index: int) -> None:
        """Move the robot back to the pose at ``index``."""
        self._moved(self._session.go_to_pose(index))

    def _poses_edited(self) -> None:
        self.poses_changed.emit()
        self.file_state_changed.emit()
        if self.auto_solve:
            self.solve()

    # -- solving -------------------------------------------------------------------------

    def set_method(self, method: str) -> None:
        """Choose the solver method and re-solve."""
        self._session.set_method(method)
        self.solve()

    def solve(self) -> None:
        """Solve the current poses and announce the result."""
        self._session.solve()
        self.solution_changed.emit()

    def apply_identified_tool(self) -> None:
        """Make the identified tool the active TCP."""
        self._session.apply_identified_tool()
        self.tool_changed.emit()
        self.status_reported.emit("Identified tool applied as the active TCP")

    def use_flange_as_tool(self) -> None:
        """Make the flange the active TCP again."""
        self._session.use_flange_as_tool()
        self.tool_changed.emit()

    # -- session files -------------------------------------------------------------------

    def new_session(self, cell: Cell | None = None) -> None:
        """Start an empty session (on ``cell``, else on the current cell)."""
        self._replace(Session(cell if cell is not None else self._session.cell))

    def open(self, path: str | Path) -> None:
        """Open a pose-set file; raises :class:`InputError` and keeps the session when invalid."""
        session = Session.open(path, self._session.cell)
        session.set_method(self._session.method)
        self._replace(session)

    def save(self, path: str | Path) -> None:
        """Save the poses to ``path``."""
        self._session.save(path)
        self.file_state_changed.emit()

    def _replace(self, session: Session) -> None:
        self._session = session
        session.solve()
        self.session_replaced.emit()
        self.joints_changed.emit()
        self.tool_changed.emit()
        self.poses_changed.emit()
        self.solution_changed.emit()
        self.file_state_changed.emit()

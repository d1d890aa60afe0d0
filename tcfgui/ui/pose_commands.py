"""Undoable edits of the captured poses (QUndoCommand subclasses).

Each command calls the :class:`~tcfgui.ui.session_controller.SessionController`; ``redo`` runs
when the command is pushed onto the window's ``QUndoStack``.
"""

from __future__ import annotations

from PySide6.QtCore import QCoreApplication
from PySide6.QtGui import QUndoCommand

from tcfgui.core.poseset import Pose
from tcfgui.ui.session_controller import SessionController


class CapturePoseCommand(QUndoCommand):
    """Capture the current joints as a new pose (undo removes it)."""

    def __init__(self, controller: SessionController, role: str, label: str | None = None):
        super().__init__(
            QCoreApplication.translate("PoseCommands", "Capture {0} pose").format(role)
        )
        self._controller, self._role, self._label = controller, role, label
        self._index: int | None = None
        self._pose: Pose | None = None

    def redo(self) -> None:
        if self._pose is None:
            self._index, self._pose = self._controller.capture(self._role, self._label)
            self.setText(
                QCoreApplication.translate("PoseCommands", "Capture {0}").format(self._pose.label)
            )
        else:
            self._controller.insert_pose(self._index, self._pose)

    def undo(self) -> None:
        self._controller.delete_pose(self._index)


class DeletePoseCommand(QUndoCommand):
    """Delete the pose at an index (undo puts it back in place)."""

    def __init__(self, controller: SessionController, index: int):
        self._pose = controller.session.poses[index]
        super().__init__(
            QCoreApplication.translate("PoseCommands", "Delete {0}").format(self._pose.label)
        )
        self._controller, self._index = controller, index

    def redo(self) -> None:
        self._controller.delete_pose(self._index)

    def undo(self) -> None:
        self._controller.insert_pose(self._index, self._pose)


class MovePoseCommand(QUndoCommand):
    """Move a pose from one row to another."""

    def __init__(self, controller: SessionController, index: int, new_index: int):
        label = controller.session.poses[index].label
        text = (
            QCoreApplication.translate("PoseCommands", "Move {0} up")
            if new_index < index
            else QCoreApplication.translate("PoseCommands", "Move {0} down")
        )
        super().__init__(text.format(label))

        self._controller, self._index, self._new_index = controller, index, new_index

    def redo(self) -> None:
        self._controller.move_pose(self._index, self._new_index)

    def undo(self) -> None:
        self._controller.move_pose(self._new_index, self._index)


class RelabelPoseCommand(QUndoCommand):
    """Rename a pose."""

    def __init__(self, controller: SessionController, index: int, label: str):
        self._old = controller.session.poses[index].label
        super().__init__(
            QCoreApplication.translate("PoseCommands", "Rename {0} to {1}").format(self._old, label)
        )
        self._controller, self._index, self._new = controller, index, label

    def redo(self) -> None:
        self._controller.relabel(self._index, self._new)

    def undo(self) -> None:
        self._controller.relabel(self._index, self._old)


class SetRoleCommand(QUndoCommand):
    """Change a pose's role."""

    def __init__(self, controller: SessionController, index: int, role: str):
        pose = controller.session.poses[index]
        self._old = pose.role
        super().__init__(
            QCoreApplication.translate("PoseCommands", "Set {0} role to {1}").format(
                pose.label, role
            )
        )

        self._controller, self._index, self._new = controller, index, role

    def redo(self) -> None:
        self._controller.set_role(self._index, self._new)

    def undo(self) -> None:
        self._controller.set_role(self._index, self._old)

"""Autosave and crash recovery: the pendant's session journaled after every change.

:class:`Autosave` writes the controller's session to this process's journal
(:mod:`tcfgui.sim.journal`) whenever the poses, the tool, the exercise or the file state
change, and shortly after the joints stop moving; :func:`offer_recovery` asks, at start-up,
whether to restore a session whose process ended without a clean exit.
"""

from __future__ import annotations

from PySide6.QtCore import QCoreApplication, QObject, QTimer
from PySide6.QtWidgets import QMessageBox, QWidget

from tcfgui.sim.journal import Journal, discard_journal, orphaned_journals
from tcfgui.ui.session_controller import SessionController

# Delay (ms) after the last joint change before the joints are journaled.
JOINTS_DELAY_MS = 300


class Autosave(QObject):
    """Journal ``controller``'s session after every change (see the module docstring)."""

    def __init__(
        self, controller: SessionController, journal: Journal | None = None, parent=None
    ) -> None:
        super().__init__(parent)
        self._controller = controller
        self.journal = journal if journal is not None else Journal()
        self._failed = False
        self._joints_timer = QTimer(self)
        self._joints_timer.setSingleShot(True)
        self._joints_timer.setInterval(JOINTS_DELAY_MS)
        self._joints_timer.timeout.connect(self.record)
        for signal in (
            controller.poses_changed,
            controller.tool_changed,
            controller.session_replaced,
            controller.exercise_changed,
            controller.file_state_changed,
        ):
            signal.connect(self.record)
        controller.joints_changed.connect(self._joints_timer.start)
        self.record()

    def record(self) -> None:
        """Write the journal now; a failure is reported once in the status line."""
        self._joints_timer.stop()
        try:
            self.journal.record(self._controller.session)
        except OSError as err:
            if not self._failed:
                message = self.tr("Autosave failed: {0}").format(err)
                self._controller.status_reported.emit(message)
            self._failed = True
        else:
            self._failed = False

    def discard(self) -> None:
        """A clean exit: stop journaling and remove the journal."""
        self._joints_timer.stop()
        self.journal.discard()


def offer_recovery(parent: QWidget, controller: SessionController, directory=None) -> bool:
    """Offer to restore sessions that ended without a clean exit; True when one was restored.

    Newest first: the first one accepted is restored (the others stay for the next start);
    declined ones are discarded.
    """
    for entry in orphaned_journals(directory):
        answer = QMessageBox.question(
            parent,
            QCoreApplication.translate("Autosave", "Recover session"),
            QCoreApplication.translate(
                "Autosave", "tcfgui did not close properly last time.\n\nRecover {0}?"
            ).format(entry.describe()),
            QMessageBox.StandardButton.Yes | QMessageBox.StandardButton.No,
            QMessageBox.StandardButton.Yes,
        )
        if answer == QMessageBox.StandardButton.Yes:
            controller.recover(entry)
            discard_journal(entry)
            return True
        discard_journal(entry)
    return False

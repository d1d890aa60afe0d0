"""The guided-procedure panel: one step at a time, like a pendant's TCP wizard.

A non-modal dialog driven by the :class:`SessionController`: it shows the steps of
:func:`tcfgui.sim.procedure.procedure_steps` with their state, the current step's instruction,
a button that captures the pose for this step (with the step's role and label), the check of
:func:`tcfgui.sim.procedure.check_procedure`, Redo step (removes the step's pose), Back and Next.
With the window's undo stack, captures and redos are undoable like any pose edit. It follows
``poses_changed``, so edits in the pose table show here at once. No maths of its own.
"""

from __future__ import annotations

import html

from PySide6.QtCore import QT_TRANSLATE_NOOP, Qt
from PySide6.QtGui import QUndoStack
from PySide6.QtWidgets import (
    QComboBox,
    QDialog,
    QHBoxLayout,
    QLabel,
    QListWidget,
    QPushButton,
    QSpinBox,
    QVBoxLayout,
    QWidget,
)

from tcfgui.sim.procedure import (
    MAX_TOUCHES,
    MIN_TOUCHES,
    PROCEDURES,
    StepCheck,
    check_procedure,
    procedure_steps,
)
from tcfgui.ui.pose_commands import CapturePoseCommand, DeletePoseCommand
from tcfgui.ui.session_controller import SessionController

LEVEL_MARKS = {"pending": "○", "ok": "✓", "warning": "!", "problem": "✗"}
LEVEL_COLOURS = {"pending": "#555555", "ok": "#1a7f37", "warning": "#9a6700", "problem": "#cf222e"}
PROCEDURE_TITLES = {
    "seven-point": QT_TRANSLATE_NOOP("ProcedureWizard", "Seven-point (4 touches + origin, +X, +Z)"),
    "n-point": QT_TRANSLATE_NOOP("ProcedureWizard", "N-point (touches only, TCP)"),
}


class ProcedureWizard(QDialog):
    """The guided procedure (see the module docstring).

    Parameters
    ----------
    controller : SessionController
    procedure : {"seven-point", "n-point"}
    touches : int
        Touches of the n-point procedure (4 to 9).
    undo_stack : QUndoStack, optional
        Where captures and redos are pushed (the main window's); direct edits without it.
    """

    def __init__(
        self,
        controller: SessionController,
        procedure: str = "seven-point",
        touches: int = 4,
        undo_stack: QUndoStack | None = None,
        parent: QWidget | None = None,
    ) -> None:
        super().__init__(parent)
        self.setWindowTitle(self.tr("Guided TCP procedure"))
        self.setModal(False)
        self._controller, self._undo_stack = controller, undo_stack
        self.steps = procedure_steps(procedure, touches)
        self.checks: list[StepCheck] = []
        self.current = 0
        self._build(procedure, touches)
        controller.poses_changed.connect(self._on_controller_poses_changed)
        controller.session_replaced.connect(self._on_controller_poses_changed)
        self._on_controller_poses_changed()
        self.resize(520, 560)

    # -- building ------------------------------------------------------------------------

    def _build(self, procedure: str, touches: int) -> None:
        layout = QVBoxLayout(self)
        row = QHBoxLayout()
        self.procedure_combo = QComboBox()
        for name in PROCEDURES:
            self.procedure_combo.addItem(self.tr(PROCEDURE_TITLES[name]), name)
        self.procedure_combo.setCurrentIndex(PROCEDURES.index(procedure))
        self.touches_spin = QSpinBox()
        self.touches_spin.setRange(MIN_TOUCHES, MAX_TOUCHES)
        self.touches_spin.setValue(max(MIN_TOUCHES, min(MAX_TOUCHES, touches)))
        self.touches_spin.setPrefix(self.tr("touches "))
        self.touches_spin.setToolTip(self.tr("Number of touches of the spike"))
        row.addWidget(self.procedure_combo, 1)
        row.addWidget(self.touches_spin)
        layout.addLayout(row)
        self.procedure_combo.currentIndexChanged.connect(self._on_procedure_changed)
        self.touches_spin.valueChanged.connect(self._on_procedure_changed)
        self.step_list = QListWidget()
        self.step_list.setMaximumHeight(170)
        self.step_list.currentRowChanged.connect(self._on_step_list_row_changed)
        layout.addWidget(self.step_list)
        self.title_label = QLabel()
        self.instruction_label = _wrapped()
        self.check_label = _wrapped()
        self.summary_label = _wrapped()
        for label in (self.title_label, self.instruction_label, self.check_label):
            layout.addWidget(label)
        layout.addStretch(1)
        layout.addWidget(self.summary_label)
        layout.addLayout(self._build_buttons())

    def _build_buttons(self) -> QHBoxLayout:
        row = QHBoxLayout()
        self.capture_button = QPushButton(self.tr("Capture for this step"))
        self.capture_button.setToolTip(
            self.tr("Capture the current joints with this step's role and label")
        )
        self.redo_button = QPushButton(self.tr("Redo step"))
        self.redo_button.setToolTip(self.tr("Remove this step's pose so it can be captured again"))
        self.back_button = QPushButton(self.tr("Back"))
        self.next_button = QPushButton(self.tr("Next"))
        self.capture_button.clicked.connect(self.capture_step)
        self.redo_button.clicked.connect(self.redo_step)
        self.back_button.clicked.connect(lambda: self.go_to_step(self.current - 1))
        self.next_button.clicked.connect(lambda: self.go_to_step(self.current + 1))
        for button in (self.capture_button, self.redo_button, self.back_button, self.next_button):
            row.addWidget(button)
        return row

    # -- actions -------------------------------------------------------------------------

    def capture_step(self) -> None:
        """Capture the current joints as this step's pose (replaces nothing: Redo first)."""
        step = self.steps[self.current]
        if self._undo_stack is not None:
            self._undo_stack.push(CapturePoseCommand(self._controller, step.role, step.label))
        else:
            self._controller.capture(step.role, step.label)

    def redo_step(self) -> None:
        """Remove the current step's pose (undoable with the window's undo stack)."""
        index = self.checks[self.current].pose_index
        if index is None:
            return
        if self._undo_stack is not None:
            self._undo_stack.push(DeletePoseCommand(self._controller, index))
        else:
            self._controller.delete_pose(index)

    def go_to_step(self, k: int) -> None:
        """Show step ``k`` (clamped to the procedure)."""
        self.current = max(0, min(len(self.steps) - 1, k))
        self._refresh()

    # -- following the controller --------------------------------------------------------

    def _on_procedure_changed(self) -> None:
        procedure = self.procedure_combo.currentData()
        self.steps = procedure_steps(procedure, self.touches_spin.value())
        self.current = 0
        self._on_controller_poses_changed()

    def _on_controller_poses_changed(self) -> None:
        session = self._controller.session
        cell = session.cell
        distances = None
        if getattr(cell, "distance_shown", True):
            distances = {
                i: float(cell.tip_distance(pose.joints))
                for i, pose in enumerate(session.poses)
                if pose.joints is not None
            }
        self.checks = check_procedure(
            self.steps, session.poses, session.robot, distances, cell.contact_threshold_mm
        )
        self._refresh()

    def _on_step_list_row_changed(self, row: int) -> None:
        if row >= 0 and row != self.current:
            self.go_to_step(row)

    # -- showing -------------------------------------------------------------------------

    def _refresh(self) -> None:
        self.step_list.blockSignals(True)
        self.step_list.clear()
        for check in self.checks:
            step = check.step
            self.step_list.addItem(f"{LEVEL_MARKS[check.level]}  {step.label}  {step.title}")
        self.step_list.setCurrentRow(self.current)
        self.step_list.blockSignals(False)
        check = self.checks[self.current]
        step = check.step
        self.title_label.setText(
            self.tr("<b>Step {k} of {n}: {title}</b> (pose {label}, role {role})").format(
                k=self.current + 1,
                n=len(self.steps),
                title=html.escape(step.title),
                label=html.escape(step.label),
                role=step.role,
            )
        )
        self.instruction_label.setText(html.escape(step.instruction))
        colour = LEVEL_COLOURS[check.level]
        text = "<br>".join(html.escape(m) for m in check.messages)
        self.check_label.setText(f"<span style='color:{colour}'>{text}</span>")
        self.capture_button.setEnabled(check.pose_index is None)
        self.redo_button.setEnabled(check.pose_index is not None)
        self.back_button.setEnabled(self.current > 0)
        self.next_button.setEnabled(self.current < len(self.steps) - 1 and check.done)
        self.summary_label.setText(self._summary())

    def _summary(self) -> str:
        done = sum(check.done for check in self.checks)
        if done < len(self.checks):
            return self.tr("{done} of {n} steps done.").format(done=done, n=len(self.checks))
        session = self._controller.session
        if session.solution is not None:
            tcp = ", ".join(f"{v:.3f}" for v in session.solution.position.tcp_mm)
            return self.tr(
                "<b>All steps done.</b> Identified TCP ({tcp}) mm, residual RMS {rms:.3f} mm. "
                "Apply the tool and verify it (Training ▸ Verify tool…)."
            ).format(tcp=tcp, rms=session.solution.position.rms_mm)
        reason = session.solve_error or self.tr("press Solve in the results panel")
        return self.tr("<b>All steps done.</b> No solution yet: {0}").format(
            html.escape(str(reason))
        )


def _wrapped() -> QLabel:
    label = QLabel()
    label.setWordWrap(True)
    label.setTextFormat(Qt.TextFormat.RichText)
    return label

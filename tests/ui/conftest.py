"""Fixtures for the pendant's GUI tests: a main-window factory and recorded dialogs.

Every window gets its own temporary QSettings file (recent files never touch the user's
settings) and the 3D view with OpenGL switched off unless a test asks for it.
"""

from __future__ import annotations

import numpy as np
import pytest
from PySide6.QtCore import QSettings
from PySide6.QtWidgets import QMessageBox


@pytest.fixture
def make_main_window(qtbot, tmp_path):
    """Factory: ``make_main_window(session=None, use_opengl=False) -> MainWindow``."""
    from tcfgui.ui.main_window import MainWindow
    from tcfgui.ui.session_controller import SessionController

    windows = []

    def factory(session=None, use_opengl=False):
        settings = QSettings(str(tmp_path / f"settings{len(windows)}.ini"), QSettings.IniFormat)
        window = MainWindow(SessionController(session), settings=settings, use_opengl=use_opengl)
        windows.append(window)
        return window

    yield factory
    for window in windows:  # closed here, not by qtbot: no unsaved-changes prompt
        window.controller.session.dirty = False
        window.close()
        window.deleteLater()
    qtbot.wait(1)


class DialogRecorder:
    """Stands in for QMessageBox's static methods: records calls, answers ``answer``."""

    def __init__(self):
        self.calls: list[tuple[str, str, str]] = []
        self.answer = QMessageBox.StandardButton.Discard

    def hook(self, kind):
        def show(_parent, title, text, *args, **kwargs):
            self.calls.append((kind, title, text))
            return self.answer if kind == "question" else QMessageBox.StandardButton.Ok

        return show


@pytest.fixture
def dialogs(monkeypatch):
    """Record every QMessageBox shown (critical, warning, information, question)."""
    recorder = DialogRecorder()
    for kind in ("critical", "warning", "information", "question"):
        monkeypatch.setattr(QMessageBox, kind, staticmethod(recorder.hook(kind)))
    return recorder


@pytest.fixture
def solvable_poseset(tmp_path):
    """A noise-free pose set of the default cell: four touches and the orientation poses."""
    from scipy.spatial.transform import Rotation

    from tcfgui.core.transforms import transform_from_rotation_translation
    from tcfgui.sim.session import Session

    session = Session()
    R_down = np.diag([1.0, -1.0, -1.0])
    spike = session.cell.spike_tip_base
    targets = [
        (R_down @ Rotation.from_euler("xy", tilt, degrees=True).as_matrix(), spike, "tcp")
        for tilt in ((0, 0), (30, 0), (0, 30), (-30, 0))
    ]
    corner = spike + [-40.0, 0.0, 60.0]
    targets += [
        (R_down, corner, "orient-origin"),
        (R_down, corner + [50.0, 0.0, 0.0], "orient-x"),
        (R_down, corner + [50.0, 0.0, -40.0], "orient-z"),
    ]
    for R, p, role in targets:
        result = session.cell.solve_tool_pose(transform_from_rotation_translation(R, p), session.q)
        assert result.success, result.reason
        session.set_joints(result.q)
        session.capture(role)
    path = tmp_path / "example.tcfposes.json"
    session.save(path)
    return path

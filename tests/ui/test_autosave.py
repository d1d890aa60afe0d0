"""Autosave and crash recovery: journaled after every change, offered after a kill -9."""

from __future__ import annotations

import os
import signal
import subprocess
import sys
import textwrap

import numpy as np
from numpy.testing import assert_allclose
from PySide6.QtWidgets import QMessageBox

from tcfgui.sim.journal import Journal, orphaned_journals, read_journal
from tcfgui.ui.autosave import Autosave, offer_recovery


def _capture(window, n):
    for _ in range(n):
        window.controller.jog_joint(0, np.radians(3.0))
        window.pose_panel.capture_button.click()
    assert len(window.controller.session.poses) >= n


def test_every_pose_change_is_journaled(make_main_window, tmp_path, qtbot):
    window = make_main_window()
    autosave = Autosave(window.controller, Journal(tmp_path))
    _capture(window, 2)
    entry = read_journal(autosave.journal.path)
    assert [p.label for p in entry.poseset.poses] == ["P1", "P2"]
    window.undo_stack.undo()
    assert len(read_journal(autosave.journal.path).poseset.poses) == 1
    window.controller.jog_joint(1, np.radians(2.0))  # joints: journaled once they settle
    q = window.controller.session.q.copy()
    qtbot.waitUntil(lambda: np.allclose(read_journal(autosave.journal.path).joints, q))
    autosave.discard()
    assert not autosave.journal.path.exists()


def test_recovery_restores_the_session(make_main_window, tmp_path, monkeypatch):
    crashed = make_main_window()
    _capture(crashed, 3)
    crashed.controller.session.jog_frame = "tool"
    Journal(tmp_path).record(crashed.controller.session)
    journal = tmp_path / f"session-{os.getpid()}.json"
    orphan = journal.with_name("session-999999999.json")
    orphan.write_text(journal.read_text().replace(f'"pid": {os.getpid()}', '"pid": 999999999'))
    journal.unlink()

    asked = []
    monkeypatch.setattr(
        QMessageBox,
        "question",
        staticmethod(lambda *args, **kw: asked.append(args[2]) or QMessageBox.StandardButton.Yes),
    )
    window = make_main_window()
    assert offer_recovery(window, window.controller, tmp_path)
    session = window.controller.session
    assert "3 captured poses" in asked[0]
    assert [p.label for p in session.poses] == ["P1", "P2", "P3"]
    assert_allclose(session.q, crashed.controller.session.q, atol=1e-12)
    assert session.jog_frame == "tool" and session.dirty
    assert not orphan.exists() and orphaned_journals(tmp_path) == []


def test_declined_recovery_discards_the_journal(make_main_window, tmp_path, dialogs):
    dialogs.answer = QMessageBox.StandardButton.No
    Journal(tmp_path).record(make_main_window().controller.session)
    own = tmp_path / f"session-{os.getpid()}.json"
    own.rename(tmp_path / "session-999999998.json")
    (tmp_path / "session-999999998.json").write_text(
        (tmp_path / "session-999999998.json")
        .read_text()
        .replace(f'"pid": {os.getpid()}', '"pid": 999999998')
    )
    window = make_main_window()
    assert not offer_recovery(window, window.controller, tmp_path)
    assert dialogs.calls and not list(tmp_path.glob("session-*.json"))


APP_SCRIPT = textwrap.dedent(
    """
    import sys
    from PySide6.QtCore import QTimer
    from PySide6.QtWidgets import QApplication, QMessageBox
    from tcfgui.ui import app as pendant

    def answer_yes(*args, **kwargs):
        print("ASKED", args[2].splitlines()[-1], flush=True)
        return QMessageBox.StandardButton.Yes

    QMessageBox.question = staticmethod(answer_yes)
    application = pendant.application()

    def act():
        window = next(w for w in QApplication.topLevelWidgets() if hasattr(w, "pose_panel"))
        if sys.argv[1] == "capture":
            for _ in range(3):
                window.controller.jog_joint(0, 0.05)
                window.pose_panel.capture_button.click()
        print("POSES", len(window.controller.session.poses), flush=True)

    QTimer.singleShot(300, act)
    pendant.run_gui(None)
    """
)


def _start(mode, state_dir):
    env = {**os.environ, "TCFGUI_STATE_DIR": str(state_dir), "QT_QPA_PLATFORM": "offscreen"}
    return subprocess.Popen(
        [sys.executable, "-c", APP_SCRIPT, mode],
        env=env,
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
        text=True,
    )


def _read_until(proc, prefix):
    for line in proc.stdout:
        if line.startswith(prefix):
            return line.split(maxsplit=1)[1].strip()
    raise AssertionError(f"no {prefix!r} line; stderr: {proc.stderr.read()}")


def _run_until_killed(mode, state_dir, *prefixes):
    """Start the app, read the lines starting with ``prefixes``, then kill -9 it."""
    with _start(mode, state_dir) as proc:
        try:
            return [_read_until(proc, prefix) for prefix in prefixes]
        finally:
            proc.send_signal(signal.SIGKILL)
            proc.wait(timeout=30)


def test_kill_9_loses_nothing(tmp_path):
    assert _run_until_killed("capture", tmp_path, "POSES") == ["3"]
    assert [len(e.poseset.poses) for e in orphaned_journals(tmp_path)] == [3]

    asked, poses = _run_until_killed("look", tmp_path, "ASKED", "POSES")
    assert "3 captured poses" in asked
    assert poses == "3"

"""The crash-safe session journal (Qt-free part)."""

import json
import os
import subprocess
import sys

import numpy as np
from numpy.testing import assert_allclose

from tcfgui.sim.journal import Journal, orphaned_journals, read_journal
from tcfgui.sim.session import Session


def _session_with_poses(n: int = 3) -> Session:
    session = Session()
    for i in range(n):
        session.jog_joint(0, np.radians(2.0 * (i + 1)))
        session.capture("tcp")
    session.T_flange_tool = np.eye(4)
    session.T_flange_tool[:3, 3] = (1.0, 2.0, 150.0)
    session.tool_name, session.jog_frame, session.method = "identified", "tool", "robust"
    return session


def _dead_pid() -> int:
    proc = subprocess.Popen([sys.executable, "-c", "pass"])
    proc.wait()
    return proc.pid


def test_record_and_read_back(tmp_path):
    session = _session_with_poses()
    journal = Journal(tmp_path)
    journal.record(session)
    entry = read_journal(journal.path)
    assert entry is not None and entry.pid == os.getpid()
    assert [p.label for p in entry.poseset.poses] == [p.label for p in session.poses]
    assert_allclose(entry.poseset.flange_poses(), session.to_poseset().flange_poses(), atol=1e-9)
    assert_allclose(entry.joints, session.q, atol=1e-12)
    assert_allclose(entry.T_flange_tool, session.T_flange_tool)
    assert (entry.tool_name, entry.jog_frame, entry.method) == ("identified", "tool", "robust")
    assert "3 captured poses" in entry.describe()
    journal.discard()
    assert not journal.path.exists()


def test_own_and_live_journals_are_not_orphans(tmp_path):
    Journal(tmp_path).record(_session_with_poses(1))
    assert orphaned_journals(tmp_path) == []


def test_journal_of_a_dead_process_is_offered(tmp_path):
    journal = Journal(tmp_path)
    journal.record(_session_with_poses(2))
    doc = json.loads(journal.path.read_text())
    doc["pid"] = _dead_pid()
    orphan = tmp_path / f"session-{doc['pid']}.json"
    orphan.write_text(json.dumps(doc))
    journal.discard()
    entries = orphaned_journals(tmp_path)
    assert [e.journal_path for e in entries] == [orphan]
    assert len(entries[0].poseset.poses) == 2


def test_invalid_journals_are_skipped(tmp_path):
    (tmp_path / "session-1.json").write_text("{not json")
    (tmp_path / "session-2.json").write_text('{"format": "tcfgui-journal", "version": 1}')
    (tmp_path / "session-3.json").write_bytes(b"\x00\x01binary")
    assert orphaned_journals(tmp_path) == []
    assert orphaned_journals(tmp_path / "missing") == []

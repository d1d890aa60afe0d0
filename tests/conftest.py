"""Test configuration shared by all test folders.

GUI tests run on Qt's offscreen platform unless the caller chose another one
(``.ci/run`` runs the ``opengl``-marked tests under ``xvfb-run`` with ``xcb``).
With ``TCFGUI_REQUIRE_OPENGL=1`` a missing OpenGL context fails those tests
instead of skipping them, so CI cannot pass by skipping.
"""

from __future__ import annotations

import os
import tempfile

import pytest

os.environ.setdefault("QT_QPA_PLATFORM", "offscreen")
# Crash-recovery journals of the app started by tests never land in the user's state folder.
if "TCFGUI_STATE_DIR" not in os.environ:
    _STATE_DIR = tempfile.TemporaryDirectory(prefix="tcfgui-test-state-")
    os.environ["TCFGUI_STATE_DIR"] = _STATE_DIR.name


def pytest_configure(config):
    """Share OpenGL resources between contexts; must precede the QApplication."""
    from tcfgui.ui.gl_probe import enable_shared_contexts

    enable_shared_contexts()


@pytest.fixture(scope="session")
def require_opengl():
    """Skip (or, when TCFGUI_REQUIRE_OPENGL=1, fail) without a usable OpenGL context."""
    from tcfgui.ui.gl_probe import opengl_available

    ok, why = opengl_available()
    if not ok:
        if os.environ.get("TCFGUI_REQUIRE_OPENGL") == "1":
            pytest.fail(f"OpenGL required here but not available: {why}")
        pytest.skip(f"no OpenGL context on platform {os.environ['QT_QPA_PLATFORM']!r}: {why}")

"""Decide whether this display can run the OpenGL 3D view, without creating a GL widget.

Qt's ``offscreen`` and ``minimal`` platforms have no OpenGL widgets: creating a
``QOpenGLWidget`` there prints "QOpenGLWidget is not supported on this platform"
and its framebuffer stays empty. Remote desktops may offer a context that
cannot render. So the probe first looks at the platform name, then creates a
``QOffscreenSurface`` with a ``QOpenGLContext``, makes it current and reads
``GL_VERSION`` and ``GL_RENDERER``. It never creates a widget, so it prints no
Qt warning where GL is missing.

Call :func:`enable_shared_contexts` before creating the application: pyqtgraph compiles
its shader programs once per process, so a second 3D view (a new window, the next GUI test)
can only reuse them when all OpenGL contexts share resources.

The probe needs a running ``QGuiApplication`` (a ``QApplication`` is one); it
does not create one, because the application owns that choice. The answer is
cached for the process. ``TCFGUI_NO_OPENGL=1`` forces "no OpenGL" (for remote
desktops whose GL renders garbage).
"""

from __future__ import annotations

import os
from functools import cache

from PySide6.QtCore import QCoreApplication, Qt
from PySide6.QtGui import QGuiApplication, QOffscreenSurface, QOpenGLContext

#: Qt platforms that never provide OpenGL widgets.
NO_GL_PLATFORMS = frozenset({"offscreen", "minimal", "vnc"})

#: OpenGL version the pyqtgraph items need (``GLViewWidget.initializeGL`` raises below it).
MIN_GL_VERSION = (2, 1)


def enable_shared_contexts() -> None:
    """Make every OpenGL context share resources (``Qt.AA_ShareOpenGLContexts``).

    Must run before the ``QApplication`` is created; with an application already running it
    only checks that sharing is on.

    Raises
    ------
    RuntimeError
        When an application exists that was created without context sharing.
    """
    attribute = Qt.ApplicationAttribute.AA_ShareOpenGLContexts
    if QCoreApplication.instance() is None:
        QCoreApplication.setAttribute(attribute)
    elif not QCoreApplication.testAttribute(attribute):
        raise RuntimeError(
            "enable_shared_contexts() must be called before the QApplication is created"
        )


@cache
def opengl_available() -> tuple[bool, str]:
    """Tell whether an OpenGL 3D view can be shown here.

    Returns
    -------
    (bool, str)
        ``(True, "OpenGL 4.5 (Compatibility Profile) Mesa ...; llvmpipe ...")`` when a
        context could be created and made current, else ``(False, reason)`` with the
        reason in plain words (platform, missing context, too old a version).

    Raises
    ------
    RuntimeError
        When no ``QGuiApplication`` exists yet: create the application first.
    """
    if os.environ.get("TCFGUI_NO_OPENGL", "") not in ("", "0"):
        return False, "OpenGL switched off by TCFGUI_NO_OPENGL"
    app = QGuiApplication.instance()
    if app is None:
        raise RuntimeError(
            "opengl_available() needs a QGuiApplication: create the QApplication first"
        )
    platform = QGuiApplication.platformName()
    if platform in NO_GL_PLATFORMS:
        return False, f"no OpenGL on this display (platform {platform})"
    return _probe_context(platform)


def _probe_context(platform: str) -> tuple[bool, str]:
    """Create a context on an offscreen surface and read its version and renderer."""
    context = QOpenGLContext()
    if not context.create():
        return False, f"no OpenGL context could be created (platform {platform})"
    surface = QOffscreenSurface()
    surface.setFormat(context.format())
    surface.create()
    try:
        if not surface.isValid():
            return False, f"no OpenGL surface could be created (platform {platform})"
        if not context.makeCurrent(surface):
            return False, f"the OpenGL context could not be made current (platform {platform})"
        try:
            return _describe_context(context)
        finally:
            context.doneCurrent()
    finally:
        surface.destroy()


def _describe_context(context: QOpenGLContext) -> tuple[bool, str]:
    """Check the current context's version; return its version and renderer strings."""
    version = context.format().version()
    functions = context.functions()
    gl_version = functions.glGetString(0x1F02) or "?"  # GL_VERSION
    gl_renderer = functions.glGetString(0x1F01) or "?"  # GL_RENDERER
    if context.isOpenGLES():
        return False, f"only OpenGL ES is available ({gl_version}); the 3D view needs desktop GL"
    if tuple(version) < MIN_GL_VERSION:
        return False, f"OpenGL {gl_version} is too old; the 3D view needs 2.1 or newer"
    return True, f"OpenGL {gl_version}; {gl_renderer}"

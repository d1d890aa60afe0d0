"""Model-to-scene update time of the 3D view: one jog step with a 16-pose set shown.

One update is ``Scene3D.set_joint_frames`` (the robot at new link frames) plus
``Scene3D.set_captured_tips`` with 16 tips and residual vectors; the frames are computed
beforehand (forward kinematics is the core's cost, not the scene's). A second figure is the
time to render one frame (``grab_image``, which paints the GL scene and reads it back).

Needs OpenGL: run under Xvfb,
``QT_QPA_PLATFORM=xcb xvfb-run -a -s "-screen 0 1600x1000x24" python -m benchmarks.scene_update``.
"""

from __future__ import annotations

import statistics
import sys
import time

import numpy as np

from benchmarks.report import print_rows

TARGET_UPDATE_MS = 2.0
TARGET_RENDER_MS = 33.0
POSES = 16
STEPS = 400
RENDERS = 20


def _scene():
    """A shown Scene3D with the Staubli RX90, a tool, a spike and the identified frame."""
    from PySide6.QtWidgets import QApplication

    from tcfgui.core.robot_io import load_robot
    from tcfgui.sim.scene import ToolGeometry
    from tcfgui.ui.gl_probe import enable_shared_contexts, opengl_available
    from tcfgui.ui.scene3d import Scene3D

    if QApplication.instance() is None:
        enable_shared_contexts()
    app = QApplication.instance() or QApplication([sys.argv[0]])
    ok, reason = opengl_available()
    if not ok:
        raise RuntimeError(f"needs OpenGL ({reason}); run under xvfb-run with QT_QPA_PLATFORM=xcb")
    robot = load_robot("staubli-rx90")
    widget = Scene3D()
    widget.resize(900, 650)
    widget.set_robot(robot)
    widget.set_tool(ToolGeometry.pointer([15.0, -10.0, 160.0]))
    widget.set_spike([600.0, 100.0, 200.0])
    widget.set_identified_tool(np.eye(4))
    widget.show()
    app.processEvents()
    return app, robot, widget


def _median_ms(samples: list[float]) -> float:
    return 1e3 * statistics.median(samples)


def run() -> list[dict]:
    """Median update and render times; rows ``figure, value, unit, target, met``."""
    app, robot, widget = _scene()
    rng = np.random.default_rng(0)
    q0 = np.radians([10.32, 51.37, -97.53, 0.0, -43.84, 63.92])
    steps = q0 + np.cumsum(rng.normal(scale=0.002, size=(STEPS, 6)), axis=0)
    frames = robot.link_frames(steps)
    tips = np.array([600.0, 100.0, 200.0]) + rng.normal(scale=0.3, size=(STEPS, POSES, 3))
    residuals = tips - [600.0, 100.0, 200.0]
    updates = []
    for k in range(STEPS):
        start = time.perf_counter()
        widget.set_joint_frames(frames[k])
        widget.set_captured_tips(tips[k], residuals[k], highlight=k % POSES)
        updates.append(time.perf_counter() - start)
    renders = []
    for k in range(RENDERS):
        widget.set_joint_frames(frames[k])
        start = time.perf_counter()
        widget.grab_image()
        renders.append(time.perf_counter() - start)
    app.processEvents()
    widget.close()
    update_ms, render_ms = _median_ms(updates), _median_ms(renders)
    return [
        {
            "figure": f"model-to-scene update, {POSES} poses shown (median)",
            "value": update_ms,
            "unit": "ms",
            "target": f"<= {TARGET_UPDATE_MS:g} ms",
            "met": update_ms <= TARGET_UPDATE_MS,
        },
        {
            "figure": "render one frame, software GL here (median)",
            "value": render_ms,
            "unit": "ms",
            "target": f"<= {TARGET_RENDER_MS:g} ms",
            "met": render_ms <= TARGET_RENDER_MS,
        },
    ]


def main() -> int:
    print_rows(run())
    return 0


if __name__ == "__main__":
    sys.exit(main())

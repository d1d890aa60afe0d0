"""Scene3D without OpenGL (offscreen platform): the notice, every setter and scene_state()."""

from __future__ import annotations

import numpy as np
import pytest
from numpy.testing import assert_allclose
from PySide6.QtGui import QGuiApplication
from PySide6.QtWidgets import QLabel

from tcfgui.core.robot_io import load_robot
from tcfgui.sim.scene import ToolGeometry
from tcfgui.ui import scene3d
from tcfgui.ui.gl_probe import opengl_available
from tcfgui.ui.scene3d import Scene3D

Q = np.radians([10.0, 50.0, -95.0, 5.0, -45.0, 60.0])
TOOL = ToolGeometry(np.array([[0.0, 0.0, 0.0], [0.0, 0.0, 100.0], [15.0, -10.0, 160.0]]), 6.0)


@pytest.fixture
def offscreen(qapp):
    """These tests are about Qt's offscreen platform (the suite's default)."""
    if QGuiApplication.platformName() != "offscreen":
        pytest.skip(f"needs the offscreen platform, running on {QGuiApplication.platformName()}")


@pytest.fixture(scope="module")
def robot():
    return load_robot("staubli-rx90")


@pytest.fixture
def make_scene(qtbot):
    def make(**kwargs) -> Scene3D:
        widget = Scene3D(**kwargs)
        qtbot.addWidget(widget)
        return widget

    return make


@pytest.fixture
def scene(make_scene, robot):
    widget = make_scene(use_opengl=False)
    widget.set_robot(robot)
    widget.set_joint_frames(robot.link_frames(Q))
    return widget


def test_probe_says_no_opengl_on_offscreen(offscreen):
    ok, reason = opengl_available()
    assert not ok
    assert "platform offscreen" in reason


def test_probe_can_be_switched_off(qapp, monkeypatch):
    monkeypatch.setenv("TCFGUI_NO_OPENGL", "1")
    assert opengl_available.__wrapped__() == (False, "OpenGL switched off by TCFGUI_NO_OPENGL")


def test_notice_replaces_the_view_without_opengl(offscreen, make_scene, qtlog):
    widget = make_scene()
    widget.show()
    assert not widget.gl_enabled
    notice = widget.findChild(QLabel, "scene3d_notice")
    assert notice is not None and notice.isVisible()
    assert notice.text() == (
        "3D view unavailable: no OpenGL on this display (platform offscreen). "
        "Everything else works."
    )
    assert widget.grab_image() is None
    assert widget.scene_state()["notice"] == notice.text()
    # the offscreen plugin's own "propagateSizeHints" note is not ours; no GL complaint is allowed
    assert not [r.message for r in qtlog.records if "OpenGL" in r.message]


def test_robot_and_joint_frames(scene, robot):
    state = scene.scene_state()
    assert state["robot"] == "staubli-rx90"
    assert state["gl_enabled"] is False
    frames = robot.link_frames(Q)
    segments = state["link_segments"]
    assert segments.shape == (13, 2, 3)
    assert_allclose(segments[0, 0], frames[0, :3, 3], atol=1e-9)
    assert_allclose(segments[-1, 1], frames[7, :3, 3], atol=1e-9)
    assert_allclose(state["joint_origins"], frames[:6, :3, 3], atol=1e-9)
    assert_allclose(state["flange_triad"][:, 0], np.tile(frames[7, :3, 3], (3, 1)), atol=1e-9)
    assert 12.0 <= state["link_radius_mm"] <= 50.0


def test_set_robot_draws_the_zero_pose(make_scene, robot):
    widget = make_scene(use_opengl=False)
    widget.set_robot(robot)
    zero = robot.link_frames(np.zeros(6))
    assert_allclose(widget.scene_state()["link_segments"][-1, 1], zero[7, :3, 3], atol=1e-9)


def test_joint_frames_shape_is_checked(scene):
    with pytest.raises(ValueError, match=r"\(8, 4, 4\)"):
        scene.set_joint_frames(np.eye(4))


def test_tool_is_drawn_on_the_flange(scene, robot):
    scene.set_tool(TOOL)
    state = scene.scene_state()
    T_base_flange = robot.link_frames(Q)[7]
    expected = T_base_flange[:3, :3] @ TOOL.tcp_flange + T_base_flange[:3, 3]
    assert_allclose(state["tool_tcp"], expected, atol=1e-9)
    assert np.min(np.linalg.norm(state["tool_vertices"] - expected, axis=1)) < 1e-9
    scene.set_tool(None)
    assert scene.scene_state()["tool_tcp"] is None


def test_spike(scene):
    scene.set_spike([600.0, 100.0, 200.0], height_mm=120.0)
    state = scene.scene_state()
    assert_allclose(state["spike_tip"], [600.0, 100.0, 200.0], atol=0)
    assert state["spike_height_mm"] == 120.0
    with pytest.raises(ValueError, match="height > 0"):
        scene.set_spike([0.0, 0.0, 0.0], height_mm=0.0)
    scene.set_spike(None)
    assert scene.scene_state()["spike_tip"] is None


def test_identified_tool_triad_follows_the_flange(scene, robot):
    T_flange_tool = np.eye(4)
    T_flange_tool[:3, 3] = [15.0, -10.0, 160.0]
    scene.set_identified_tool(T_flange_tool)
    frames = robot.link_frames(Q)
    origin = (frames[7] @ T_flange_tool)[:3, 3]
    assert_allclose(
        scene.scene_state()["identified_triad"][:, 0], np.tile(origin, (3, 1)), atol=1e-9
    )
    moved = robot.link_frames(Q + 0.1)
    scene.set_joint_frames(moved)
    origin = (moved[7] @ T_flange_tool)[:3, 3]
    assert_allclose(scene.scene_state()["identified_triad"][0, 0], origin, atol=1e-9)
    scene.set_identified_tool(None)
    assert scene.scene_state()["identified_triad"] is None


def test_reference_point(scene):
    scene.set_reference_point([1.0, 2.0, 3.0])
    assert_allclose(scene.scene_state()["reference_point"], [1.0, 2.0, 3.0], atol=0)
    scene.set_reference_point(None)
    assert scene.scene_state()["reference_point"] is None


def test_captured_tips_and_magnified_residuals(scene):
    rng = np.random.default_rng(0)
    tips = rng.normal(size=(16, 3)) + [600.0, 100.0, 200.0]
    residuals = rng.normal(scale=0.2, size=(16, 3))
    scene.set_captured_tips(tips, residuals, highlight=3)
    state = scene.scene_state()
    assert_allclose(state["captured_tips"], tips, atol=0)
    assert state["highlight"] == 3
    assert_allclose(state["residual_segments"][:, 1], tips + 100.0 * residuals, atol=1e-9)
    assert "residuals × 100" in state["legend"]
    scene.set_residual_magnification(10.0)
    state = scene.scene_state()
    assert_allclose(state["residual_segments"][:, 1], tips + 10.0 * residuals, atol=1e-9)
    assert "residuals × 10<" in state["legend"]
    scene.set_captured_tips(tips)
    assert scene.scene_state()["residual_segments"].shape == (0, 2, 3)
    scene.set_captured_tips(np.zeros((0, 3)))
    assert scene.scene_state()["captured_tips"].shape == (0, 3)


@pytest.mark.parametrize(
    ("call", "match"),
    [
        (lambda s: s.set_captured_tips(np.zeros((3, 3)), np.zeros((2, 3))), "2 residual vectors"),
        (lambda s: s.set_captured_tips(np.zeros((3, 3)), highlight=3), "highlight 3"),
        (lambda s: s.set_residual_magnification(0.0), "must be > 0"),
        (lambda s: s.set_view_preset("back"), "unknown view preset"),
        (lambda s: s.set_identified_tool(np.eye(3)), "4x4 transform"),
    ],
)
def test_bad_arguments_are_refused(scene, call, match):
    with pytest.raises(ValueError, match=match):
        call(scene)


@pytest.mark.parametrize("name", sorted(scene3d.VIEW_PRESETS))
def test_view_presets_frame_the_robot(scene, robot, name):
    scene.set_view_preset(name)
    camera = scene.scene_state()["camera"]
    azimuth, elevation = scene3d.VIEW_PRESETS[name]
    assert (camera["azimuth_deg"], camera["elevation_deg"]) == (azimuth, elevation)
    origins = robot.link_frames(Q)[:, :3, 3]
    reach = np.max(np.linalg.norm(origins - camera["center"], axis=1))
    assert camera["distance"] > 2.0 * reach  # the whole arm fits in the 60° field of view
    assert scene.scene_state()["view_preset"] == name


def test_focus_on_spike(scene):
    scene.focus_on_spike()  # no spike: nothing happens
    assert scene.scene_state()["view_preset"] == "iso"
    scene.set_spike([600.0, 100.0, 200.0])
    scene.focus_on_spike()
    camera = scene.camera()
    assert_allclose(camera["center"], [600.0, 100.0, 200.0], atol=0)
    assert camera["distance"] == scene3d.FOCUS_DISTANCE_MM
    scene.set_robot(load_robot("ur5e"))  # a new robot after a close-up: back to a preset
    assert scene.scene_state()["view_preset"] == "iso"

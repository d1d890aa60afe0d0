"""The simulated cell: true tip, spike distance, contact and the snap-to-contact refinement."""

from dataclasses import replace

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from numpy.testing import assert_allclose

from tcfgui.core.transforms import orthonormality_error, rotation_angle_between
from tcfgui.sim.cell import CONTACT_THRESHOLD_MM, default_cell
from tcfgui.sim.error_models import ErrorModel


@pytest.fixture(scope="module")
def cell():
    return default_cell()


def test_default_cell_tool_is_a_rigid_transform_with_the_documented_tcp(cell):
    assert orthonormality_error(cell.T_flange_tool[:3, :3]) < 1e-12
    assert np.linalg.det(cell.T_flange_tool[:3, :3]) == pytest.approx(1.0, abs=1e-12)
    assert_allclose(cell.T_flange_tool[:3, 3], [15.0, -10.0, 160.0], atol=1e-12)
    assert_allclose(cell.tool_geometry.tcp_flange, cell.T_flange_tool[:3, 3], atol=1e-12)
    assert cell.contact_threshold_mm == CONTACT_THRESHOLD_MM == 0.05
    assert cell.snap_touches


def test_home_pose_is_within_limits_and_near_the_spike(cell):
    assert cell.robot.within_limits(cell.home_q)
    assert 20.0 < cell.tip_distance(cell.home_q) < 200.0


def test_tip_base_is_the_flange_pose_applied_to_the_tcp(cell):
    q = cell.home_q
    expected = (cell.robot.fk(q) @ cell.T_flange_tool)[:3, 3]
    assert_allclose(cell.tip_base(q), expected, atol=1e-9)


@settings(max_examples=25, deadline=None)
@given(st.lists(st.floats(-1.0, 1.0), min_size=12, max_size=12))
def test_tip_base_and_distance_are_batched(values):
    cell = default_cell()
    q = np.reshape(values, (2, 6))
    tips = cell.tip_base(q)
    assert tips.shape == (2, 3)
    assert_allclose(tips[1], cell.tip_base(q[1]), atol=1e-9)
    distances = cell.tip_distance(q)
    assert_allclose(distances, np.linalg.norm(tips - cell.spike_tip_base, axis=1), atol=1e-9)


def _cell_touching_at(cell, q, offset_mm):
    """The cell with its spike moved to ``offset_mm`` from the tip at ``q``."""
    return replace(cell, spike_tip_base=cell.tip_base(q) + np.asarray(offset_mm))


def test_contact_threshold(cell):
    q = cell.home_q
    assert _cell_touching_at(cell, q, [0.0, 0.03, 0.0]).in_contact(q)
    assert not _cell_touching_at(cell, q, [0.0, 0.0, 0.06]).in_contact(q)


def test_touch_in_contact_snaps_exactly_onto_the_spike_holding_orientation(cell):
    q = cell.home_q
    touching = _cell_touching_at(cell, q, [0.02, -0.02, 0.03])
    snapped = touching.touch_joints(q)
    assert touching.tip_distance(snapped) < 1e-9
    R_before = (cell.robot.fk(q) @ cell.T_flange_tool)[:3, :3]
    R_after = (cell.robot.fk(snapped) @ cell.T_flange_tool)[:3, :3]
    assert rotation_angle_between(R_before, R_after) < 1e-9


def test_touch_out_of_contact_or_without_snap_keeps_the_joints(cell):
    q = cell.home_q
    far = _cell_touching_at(cell, q, [0.0, 0.0, 1.0])
    assert_allclose(far.touch_joints(q), q, atol=0)
    no_snap = replace(
        _cell_touching_at(cell, q, [0.0, 0.0, 0.01]), error_model=ErrorModel(jog_error=True)
    )
    assert_allclose(no_snap.touch_joints(q), q, atol=0)


def test_solve_tool_pose_reaches_the_spike_from_a_tilted_orientation(cell):
    from scipy.spatial.transform import Rotation

    from tcfgui.core.transforms import transform_from_rotation_translation

    R = np.diag([1.0, -1.0, -1.0]) @ Rotation.from_euler("xy", [25, -20], degrees=True).as_matrix()
    target = transform_from_rotation_translation(R, cell.spike_tip_base)
    result = cell.solve_tool_pose(target, cell.home_q)
    assert result.success, result.reason
    assert cell.tip_distance(result.q) < 1e-9
    assert cell.robot.within_limits(result.q)


def test_with_robot_keeps_tool_and_spike():
    from tcfgui.core.robot_io import load_robot

    cell = default_cell()
    other = cell.with_robot(load_robot("puma560"))
    assert other.robot.name == "puma560"
    assert_allclose(other.T_flange_tool, cell.T_flange_tool, atol=0)
    assert other.robot.within_limits(other.home_q)


# -- cells from tools and error models, spike collision -----------------------------------


def _touching_cell(name, error_model=None):
    """A cell with ``name``'s tool whose spike sits exactly under the tip at the robot's home."""
    from tcfgui.core.robot_io import load_robot
    from tcfgui.sim.cell import make_cell
    from tcfgui.sim.tools import load_tool

    robot = load_robot("staubli-rx90")
    tool = load_tool(name)
    error_model = error_model or ErrorModel()
    probe = make_cell(robot, tool, [0.0, 0.0, 0.0], error_model=error_model)
    return make_cell(robot, tool, probe.tip_base(robot.home_q), error_model=error_model)


def test_make_cell_starts_at_the_robot_home_and_exposes_the_tool():
    cell = _touching_cell("long-spindle")
    assert_allclose(cell.home_q, cell.robot.home_q, atol=0)
    assert cell.real_robot is cell.robot
    assert_allclose(cell.T_flange_tool, cell.tool.T_flange_tool, atol=0)
    assert cell.tool_geometry is cell.tool.geometry
    assert cell.distance_shown and cell.contact_threshold_mm == 0.05
    assert cell.tip_distance(cell.home_q) < 1e-9 and cell.collision(cell.home_q) is None


def test_make_cell_rejects_a_home_outside_the_limits():
    from tcfgui.core.errors import InputError
    from tcfgui.sim.cell import make_cell

    cell = default_cell()
    with pytest.raises(InputError, match="home_q must be 6 joint values within the limits"):
        make_cell(cell.robot, cell.tool, cell.spike_tip_base, home_q=np.full(6, 4.0))


def test_spike_depth_is_vertical_depth_below_the_cone():
    cell = default_cell()
    tip = cell.spike_tip_base
    slope = cell.spike_height_mm / cell.spike_radius_mm
    points = tip + np.array([[0, 0, 0.5], [0, 0, -0.3], [2.0, 0, -30.0], [0, 20.0, -30.0]])
    assert_allclose(cell.spike_depth_mm(points), [0.0, 0.3, 30.0 - 2.0 * slope, 0.0], atol=1e-12)
    below_base = tip + [0.0, 0.0, -cell.spike_height_mm - 1.0]
    assert cell.spike_depth_mm(below_base) == 0.0


@pytest.mark.parametrize("name", ["straight-pointer", "bent-torch", "offset-probe"])
def test_collision_when_the_tip_goes_into_the_spike(name):
    cell = _touching_cell(name)
    q = cell.home_q
    for depth, collides in ((0.04, False), (0.2, True), (5.0, True)):
        deeper = replace(cell, spike_tip_base=cell.spike_tip_base + [0.0, 0.0, depth])
        assert deeper.in_contact(q) == (depth <= 0.05)
        message = deeper.collision(q)
        assert (message is not None) == collides
        if collides:
            assert f"{depth:.2f} mm into the spike" in message and "tip" in message


def test_collision_of_the_tool_body_is_named():
    cell = _touching_cell("gripper-finger")
    q = cell.home_q
    # the spike under the housing's corner (not the finger's tip), 10 mm into it
    T = cell.real_robot.fk(q)
    corner = (T @ np.array([-38.0, -28.0, 58.0, 1.0]))[:3]
    beside = replace(cell, spike_tip_base=corner + [0.0, 0.0, 10.0])
    message = beside.collision(q)
    assert message is not None and "body" in message


def test_dh_error_cell_uses_the_real_robot_for_the_tip_and_snap():
    model = ErrorModel(dh_error_mm=0.5, dh_error_deg=0.1, seed=4)
    cell = _touching_cell("straight-pointer", model)
    q = cell.home_q
    assert cell.real_robot is not cell.robot
    nominal_tip = (cell.robot.fk(q) @ cell.T_flange_tool)[:3, 3]
    assert np.linalg.norm(nominal_tip - cell.tip_base(q)) > 0.1
    near = replace(cell, spike_tip_base=cell.tip_base(q) + [0.02, 0.0, 0.02])
    assert near.tip_distance(near.touch_joints(q)) < 1e-9


def test_jog_error_keeps_the_touch_where_the_jog_left_it():
    cell = _touching_cell("straight-pointer", ErrorModel(jog_error=True))
    q = cell.home_q
    near = replace(cell, spike_tip_base=cell.tip_base(q) + [0.02, 0.0, 0.02])
    assert not near.snap_touches
    assert_allclose(near.touch_joints(q), q, atol=0)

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

"""Jog steps, full-pose IK, limits and singularities."""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from numpy.testing import assert_allclose
from scipy.spatial.transform import Rotation

from tcfgui.core.ik import (
    MAX_JOINT_STEP_RAD,
    jog_cartesian,
    singularity_measure,
    solve_ik,
)
from tcfgui.core.robot_io import load_robot, robot_from_dict, robot_to_dict
from tcfgui.core.transforms import rotation_angle_between

ROBOTS = ["staubli-rx90", "kuka-kr6-r900-sixx", "ur5e", "abb-irb120", "puma560"]
RX90 = load_robot("staubli-rx90")


def _tool(rng: np.random.Generator) -> np.ndarray:
    T = np.eye(4)
    T[:3, :3] = Rotation.from_rotvec(rng.uniform(-0.5, 0.5, 3)).as_matrix()
    T[:3, 3] = rng.uniform(-50, 50, 3) + [0, 0, 150]
    return T


def _regular_configuration(robot, rng) -> np.ndarray:
    """Joint values inside the limits (10° margin) and away from singularities."""
    margin = math.radians(10)
    while True:
        q = rng.uniform(robot.q_min + margin, robot.q_max - margin)
        if singularity_measure(robot, q) > 0.1:
            return q


def _expected_target(T0, delta, frame):
    dR = Rotation.from_rotvec(delta[3:]).as_matrix()
    target = np.eye(4)
    if frame == "base":
        target[:3, :3] = dR @ T0[:3, :3]
        target[:3, 3] = T0[:3, 3] + delta[:3]
    else:
        target[:3, :3] = T0[:3, :3] @ dR
        target[:3, 3] = T0[:3, 3] + T0[:3, :3] @ delta[:3]
    return target


def _assert_pose(T, target, atol_mm, atol_rad):
    assert np.linalg.norm(T[:3, 3] - target[:3, 3]) <= atol_mm
    assert rotation_angle_between(T[:3, :3], target[:3, :3]) <= atol_rad


@pytest.mark.parametrize("name", ROBOTS)
@pytest.mark.parametrize("frame", ["base", "tool"])
def test_jog_steps_reach_the_requested_pose_exactly(name, frame):
    robot = load_robot(name)
    rng = np.random.default_rng(10)
    for _ in range(15):
        q = _regular_configuration(robot, rng)
        T_ft = _tool(rng) if rng.uniform() < 0.7 else None
        delta = np.concatenate([rng.uniform(-2, 2, 3), rng.uniform(-0.01, 0.01, 3)])
        delta *= rng.integers(0, 2, 6)  # pure translations, pure rotations and mixtures
        result = jog_cartesian(robot, q, delta, frame=frame, T_flange_tool=T_ft)
        assert result.success, result.reason
        assert (result.reason, result.scale, result.limited_joints) == ("", 1.0, ())
        tool = np.eye(4) if T_ft is None else T_ft
        target = _expected_target(robot.fk(q) @ tool, delta, frame)
        _assert_pose(robot.fk(result.q) @ tool, target, 1e-9, 1e-9)
        assert result.position_error_mm <= 1e-9 and result.rotation_error_rad <= 1e-9


def test_rotation_jog_keeps_the_tcp_in_place():
    rng = np.random.default_rng(11)
    q = _regular_configuration(RX90, rng)
    T_ft = _tool(rng)
    result = jog_cartesian(RX90, q, [0, 0, 0, 0, 0.03, 0], frame="tool", T_flange_tool=T_ft)
    assert result.success
    assert_allclose((RX90.fk(result.q) @ T_ft)[:3, 3], (RX90.fk(q) @ T_ft)[:3, 3], atol=1e-9)


def test_zero_jog_is_a_no_op():
    q = np.radians([10, 20, 30, 40, 50, 60])
    result = jog_cartesian(RX90, q, np.zeros(6))
    assert result.success
    assert_allclose(result.q, q, atol=0)


def test_a_large_jog_step_is_shortened_to_the_joint_bound():
    q = np.radians([10, 30, 40, 20, 50, -30])
    result = jog_cartesian(RX90, q, [200, 0, 0, 0, 0, 0])
    assert not result.success
    assert 0 < result.scale < 0.5
    assert "step too large for one move (at most 5° per joint)" in result.reason
    assert np.max(np.abs(result.q - q)) <= MAX_JOINT_STEP_RAD + 1e-9
    # What was taken is exactly that fraction of the straight-line step.
    moved = RX90.fk(result.q)[:3, 3] - RX90.fk(q)[:3, 3]
    assert_allclose(moved, [200 * result.scale, 0, 0], atol=1e-9)
    assert result.position_error_mm == pytest.approx(200 * (1 - result.scale), abs=1e-9)


def test_jog_into_a_joint_limit_stops_there_and_names_the_joint():
    q = np.radians([159.5, 20, 30, 0, 40, 0])  # joint 1 allows -160..+160 deg
    # Translate the flange along the direction joint 1 moves it, so joint 1 must cross +160°.
    direction = RX90.jacobian(q)[:3, 0]
    delta = np.concatenate([20 * direction / np.linalg.norm(direction), np.zeros(3)])
    result = jog_cartesian(RX90, q, delta)
    assert not result.success
    assert result.limited_joints == (0,)
    assert "joint 1 at its limit (+160.0°)" in result.reason
    assert 0 < result.scale < 1
    assert result.q[0] == pytest.approx(math.radians(160), abs=1e-12)
    assert RX90.within_limits(result.q)
    assert result.position_error_mm > 1  # only part of the 20 mm was taken
    # Pushing on from the limit does not move at all; jogging back does.
    again = jog_cartesian(RX90, result.q, delta)
    assert not again.success and again.scale == 0.0 and again.limited_joints == (0,)
    assert_allclose(again.q, result.q, atol=0)
    back = jog_cartesian(RX90, result.q, -0.1 * delta)
    assert back.success


@pytest.mark.parametrize("name", ROBOTS)
def test_jogs_never_leave_the_joint_limits(name):
    robot = load_robot(name)
    rng = np.random.default_rng(12)
    q = _regular_configuration(robot, rng)
    delta = np.array([40.0, 0, 0, 0, 0, 0.1])
    for _ in range(60):
        result = jog_cartesian(robot, q, delta, frame="tool")
        assert robot.within_limits(result.q)
        assert np.max(np.abs(result.q - q)) <= MAX_JOINT_STEP_RAD + 1e-9
        q = result.q


def _wrist_axes(q):
    """Joint 5 axis and the flange z axis (base frame) of the paper Staubli."""
    frames = RX90.link_frames(q)
    return frames[4, :3, 2], frames[-1, :3, 2]


@pytest.mark.parametrize("q5_start_deg", [5.5, 6.0])
def test_jogging_through_the_wrist_singularity_on_joint_5s_path_needs_no_flip(q5_start_deg):
    q = np.radians([10, 20, 40, 30, q5_start_deg, -20])
    start = q.copy()
    crossed = False
    for _ in range(12):
        # The Cartesian step that joint 5 alone makes when it turns by -1°.
        T0, T1 = RX90.fk(q), RX90.fk(q - np.radians([0, 0, 0, 0, 1, 0]))
        rotation = Rotation.from_matrix(T1[:3, :3] @ T0[:3, :3].T).as_rotvec()
        result = jog_cartesian(RX90, q, np.concatenate([T1[:3, 3] - T0[:3, 3], rotation]))
        assert result.success, result.reason
        assert np.max(np.abs(result.q - q)) <= MAX_JOINT_STEP_RAD + 1e-9
        crossed |= result.q[4] * q[4] <= 0
        q = result.q
    assert crossed
    assert math.degrees(q[4]) == pytest.approx(q5_start_deg - 12, abs=1e-6)
    # The arm joints did not move, and joints 4 and 6 did not flip (at q5 = 0 exactly they
    # may drift along the self-motion that leaves the pose unchanged, by far less than 1°).
    assert_allclose(q[:3], start[:3], atol=1e-6)
    assert_allclose(q[[3, 5]], start[[3, 5]], atol=math.radians(1))


def test_jogging_into_the_wrist_singularity_slows_down_instead_of_flipping():
    q = np.radians([10, 20, 40, 30, 3, -20])
    slowed = []
    for _ in range(20):
        axis5, tool_z = _wrist_axes(q)
        lost = np.cross(axis5, tool_z)  # the rotation a straight wrist cannot make
        lost /= np.linalg.norm(lost)
        result = jog_cartesian(RX90, q, np.concatenate([np.zeros(3), math.radians(1) * lost]))
        assert np.max(np.abs(result.q - q)) <= MAX_JOINT_STEP_RAD + 1e-9
        assert RX90.within_limits(result.q)
        if result.scale < 1:
            assert not result.success
            assert "near a singularity (wrist" in result.reason
            slowed.append(result.scale)
        q = result.q
    assert slowed and min(slowed) < 0.5


def test_translation_in_the_arm_plane_at_a_straight_wrist_still_works():
    q = np.radians([0, 20, 40, 0, 0, 0])  # q5 = 0: wrist singular, elbow bent
    assert singularity_measure(RX90, q) < 1e-9
    # In the arm's plane (base x-z) joints 2, 3 and 5 keep the orientation: no lost direction.
    result = jog_cartesian(RX90, q, [1, 0, 1.5, 0, 0, 0])
    assert result.success, result.reason
    assert result.position_error_mm <= 1e-9 and result.rotation_error_rad <= 1e-9
    # Sideways, the straight wrist would have to turn about its lost axis: no step at all.
    sideways = jog_cartesian(RX90, q, [0, 1, 0, 0, 0, 0])
    assert not sideways.success and sideways.scale < 0.01
    assert "near a singularity (wrist" in sideways.reason


def test_stretched_arm_cannot_jog_outwards():
    q = np.zeros(6)  # paper Staubli at zero: arm straight out along x
    result = jog_cartesian(RX90, q, [1, 0, 0, 0, 0, 0])
    assert not result.success
    assert result.scale == 0.0
    assert "singularity" in result.reason
    assert_allclose(result.q, q, atol=0)
    assert result.position_error_mm == pytest.approx(1.0)


def test_singularity_measure():
    assert singularity_measure(RX90, np.radians([0, 20, 40, 0, 0, 0])) < 1e-9  # wrist
    assert singularity_measure(RX90, np.radians([0, 0, 0, 0, 30, 0])) < 1e-9  # elbow
    regular = singularity_measure(RX90, np.radians([0, 30, -60, 0, 30, 0]))
    assert 0.05 < regular < 2
    # It falls smoothly towards the wrist singularity.
    values = [singularity_measure(RX90, np.radians([0, 30, -60, 0, a, 0])) for a in (30, 10, 3)]
    assert values[0] > values[1] > values[2] > 0


@settings(max_examples=60, deadline=None)
@given(
    name=st.sampled_from(ROBOTS),
    fractions=st.lists(st.floats(0.05, 0.95), min_size=6, max_size=6),
    seed_offset_deg=st.lists(st.floats(-10, 10), min_size=6, max_size=6),
    with_tool=st.booleans(),
)
def test_solve_ik_round_trip(name, fractions, seed_offset_deg, with_tool):
    robot = load_robot(name)
    q_true = robot.q_min + np.array(fractions) * (robot.q_max - robot.q_min)
    T_ft = _tool(np.random.default_rng(len(name))) if with_tool else None
    tool = np.eye(4) if T_ft is None else T_ft
    target = robot.fk(q_true) @ tool
    seed = q_true + np.radians(seed_offset_deg)
    result = solve_ik(robot, target, seed, T_flange_tool=T_ft)
    assert robot.within_limits(result.q)
    assert result.success, result.reason
    _assert_pose(robot.fk(result.q) @ tool, target, 1e-6, 1e-6)


@pytest.mark.parametrize("name", ROBOTS)
def test_solve_ik_success_rate_from_nearby_seeds(name):
    robot = load_robot(name)
    rng = np.random.default_rng(13)
    trials, successes = 150, 0
    for _ in range(trials):
        q_true = rng.uniform(robot.q_min, robot.q_max)
        T_ft = _tool(rng)
        target = robot.fk(q_true) @ T_ft
        seed = q_true + np.radians(rng.uniform(-10, 10, 6))
        result = solve_ik(robot, target, seed, T_flange_tool=T_ft)
        assert robot.within_limits(result.q)
        if result.success:
            _assert_pose(robot.fk(result.q) @ T_ft, target, 1e-6, 1e-6)
            assert result.position_error_mm <= 1e-6 and result.rotation_error_rad <= 1e-6
            successes += 1
    assert successes / trials >= 0.99


def test_solve_ik_unreachable_target_is_a_result():
    target = np.eye(4)
    target[:3, 3] = [5000, 0, 0]
    result = solve_ik(RX90, target, np.zeros(6))
    assert not result.success
    assert "out of reach" in result.reason
    assert result.position_error_mm > 3000
    assert RX90.within_limits(result.q)


def test_solve_ik_reports_a_limit_that_blocks_the_solution():
    doc = robot_to_dict(RX90)
    doc["joints"][0].update(min=-30, max=30)
    narrow = robot_from_dict(doc, "narrow")
    # Every solution for this target has q1 = 60° (or 60° ± 180°): outside -30..+30.
    target = RX90.fk(np.radians([60, 20, 30, 0, 40, 0]))
    result = solve_ik(narrow, target, np.radians([25, 20, 30, 0, 40, 0]))
    assert not result.success
    assert result.limited_joints == (0,)
    assert "joint 1 at its limit (+30.0°)" in result.reason
    assert result.q[0] == pytest.approx(math.radians(30), abs=1e-12)
    assert narrow.within_limits(result.q)


@pytest.mark.parametrize(
    ("call", "message"),
    [
        (lambda: jog_cartesian(RX90, np.zeros(5), np.zeros(6)), "6 finite numbers"),
        (lambda: jog_cartesian(RX90, np.zeros(6), np.zeros(3)), "jog delta must be 6"),
        (lambda: jog_cartesian(RX90, np.zeros(6), np.zeros(6), frame="world"), "'base' or 'tool'"),
        (lambda: solve_ik(RX90, np.eye(3), np.zeros(6)), "4x4"),
        (lambda: jog_cartesian(RX90, np.zeros(6), np.zeros(6), T_flange_tool=np.eye(3)), "4x4"),
    ],
)
def test_bad_arguments_raise_value_error(call, message):
    with pytest.raises(ValueError, match=message):
        call()

"""Geometry of the 3D cell view (tcfgui.sim.scene), checked without Qt or OpenGL."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from numpy.testing import assert_allclose
from scipy.spatial.transform import Rotation

from tcfgui.core.errors import InputError
from tcfgui.sim.scene import (
    LINK_SEGMENT_COUNT,
    ToolGeometry,
    concatenate_meshes,
    cone_mesh,
    cylinder_mesh,
    joint_axes,
    residual_segments,
    robot_link_segments,
    segment_transforms,
    tool_mesh,
    transform_points,
    triad,
)

# A Staubli-like DH table (alpha rad, a mm, d mm, offset rad) with non-zero a and d everywhere,
# so every corner point is tested.
DH = np.array(
    [
        [np.pi / 2, 50.0, 420.0, 0.0],
        [0.0, 450.0, 30.0, np.pi / 2],
        [np.pi / 2, 20.0, 0.0, 0.0],
        [-np.pi / 2, 0.0, 450.0, 0.0],
        [np.pi / 2, 10.0, 0.0, 0.0],
        [0.0, 0.0, 87.0, 0.0],
    ]
)
FLANGE = np.array([[1.0, 0, 0, 5.0], [0, 1, 0, -3.0], [0, 0, 1, 12.0], [0, 0, 0, 1]])
BASE = np.array([[0.0, -1, 0, 100.0], [1, 0, 0, 0.0], [0, 0, 1, 200.0], [0, 0, 0, 1]])

joint_vectors = st.lists(st.floats(-3.0, 3.0), min_size=6, max_size=6).map(np.array)


def _rot(axis: str, angle: float) -> np.ndarray:
    T = np.eye(4)
    T[:3, :3] = Rotation.from_euler(axis, angle).as_matrix()
    return T


def _trans(x: float = 0.0, z: float = 0.0) -> np.ndarray:
    T = np.eye(4)
    T[:3, 3] = [x, 0.0, z]
    return T


def link_frames(q: np.ndarray, convention: str) -> np.ndarray:
    """Independent DH chain for the tests: (8, 4, 4) base, after joints 1..6, flange."""
    frames = [BASE]
    for (alpha, a, d, offset), qi in zip(DH, q, strict=True):
        theta = qi + offset
        if convention == "standard":
            A = _rot("z", theta) @ _trans(z=d) @ _trans(x=a) @ _rot("x", alpha)
        else:
            A = _rot("x", alpha) @ _trans(x=a) @ _rot("z", theta) @ _trans(z=d)
        frames.append(frames[-1] @ A)
    frames.append(frames[-1] @ FLANGE)
    return np.stack(frames)


def welded_edges(vertices: np.ndarray, faces: np.ndarray) -> dict:
    """Directed edge counts after merging coincident vertices."""
    _, index = np.unique(np.round(vertices, 6), axis=0, return_inverse=True)
    f = index.reshape(-1)[faces]
    edges = np.concatenate([f[:, [0, 1]], f[:, [1, 2]], f[:, [2, 0]]])
    keys, counts = np.unique(edges, axis=0, return_counts=True)
    return {tuple(k): c for k, c in zip(keys, counts, strict=True)}


def assert_closed_outward(vertices: np.ndarray, faces: np.ndarray) -> float:
    """Every edge as often forwards as backwards (closed, consistently wound); returns volume.

    Touching closed parts (a cone on a cylinder's cap) share edges, so counts may exceed one.
    """
    edges = welded_edges(vertices, faces)
    for (a, b), count in edges.items():
        if a != b:
            assert edges.get((b, a)) == count, f"edge {(a, b)} unbalanced: mesh not closed"
    assert np.all(np.isfinite(vertices))
    v0, v1, v2 = (vertices[faces[:, k]] for k in range(3))
    volume = np.sum(np.einsum("ij,ij->i", v0, np.cross(v1, v2))) / 6.0
    assert volume > 0.0, "faces wound inwards"
    return volume


def polygon_area(radius: float, sides: int) -> float:
    return 0.5 * sides * radius**2 * np.sin(2.0 * np.pi / sides)


@pytest.mark.parametrize("convention", ["standard", "modified"])
@settings(max_examples=25, deadline=None)
@given(q=joint_vectors)
def test_link_segments_join_frame_origins(convention, q):
    frames = link_frames(q, convention)
    segments = robot_link_segments(frames, convention)
    origins = frames[:, :3, 3]
    assert segments.shape == (LINK_SEGMENT_COUNT, 2, 3)
    assert_allclose(segments[0:12:2, 0], origins[:6], atol=1e-9)
    assert_allclose(segments[1:12:2, 1], origins[1:7], atol=1e-9)
    assert_allclose(segments[12], origins[6:8], atol=1e-9)
    assert_allclose(segments[1:, 0], segments[:-1, 1], atol=1e-9)  # one connected polyline


@pytest.mark.parametrize("convention", ["standard", "modified"])
def test_link_segments_follow_the_dh_offsets(convention):
    q = np.array([0.3, -0.7, 1.1, 0.4, -0.9, 2.0])
    segments = robot_link_segments(link_frames(q, convention), convention)
    lengths = np.linalg.norm(segments[:, 1] - segments[:, 0], axis=1)
    a, d = np.abs(DH[:, 1]), np.abs(DH[:, 2])
    first, second = (d, a) if convention == "standard" else (a, d)
    assert_allclose(lengths[0:12:2], first, atol=1e-9)
    assert_allclose(lengths[1:12:2], second, atol=1e-9)
    assert_allclose(lengths[12], np.linalg.norm(FLANGE[:3, 3]), atol=1e-9)


def test_link_segments_are_batched():
    qs = np.random.default_rng(0).uniform(-2, 2, size=(4, 6))
    frames = np.stack([link_frames(q, "standard") for q in qs])
    batched = robot_link_segments(frames.reshape(2, 2, 8, 4, 4))
    assert batched.shape == (2, 2, LINK_SEGMENT_COUNT, 2, 3)
    assert_allclose(batched.reshape(4, -1, 2, 3)[3], robot_link_segments(frames[3]), atol=1e-12)


def test_link_segments_reject_bad_input():
    with pytest.raises(ValueError, match=r"\(\.\.\., 8, 4, 4\)"):
        robot_link_segments(np.zeros((7, 4, 4)))
    with pytest.raises(ValueError, match="convention"):
        robot_link_segments(np.tile(np.eye(4), (8, 1, 1)), "craig")


@pytest.mark.parametrize("convention", ["standard", "modified"])
@pytest.mark.parametrize("joint", range(6))
def test_joint_axes_are_the_axes_joints_turn_about(convention, joint):
    q = np.array([0.2, -0.4, 0.9, -1.2, 0.7, 0.3])
    step = 0.25
    frames = link_frames(q, convention)
    moved = link_frames(q + step * np.eye(6)[joint], convention)
    origins, directions = joint_axes(frames, convention)
    assert_allclose(np.linalg.norm(directions, axis=1), 1.0, atol=1e-12)
    R = Rotation.from_rotvec(step * directions[joint]).as_matrix()
    expected = (frames[joint + 1 :, :3, 3] - origins[joint]) @ R.T + origins[joint]
    assert_allclose(moved[joint + 1 :, :3, 3], expected, atol=1e-8)


def test_triad_axes_are_the_frame_columns():
    T = np.eye(4)
    T[:3, :3] = Rotation.from_euler("xyz", [0.3, -0.5, 1.2]).as_matrix()
    T[:3, 3] = [10.0, -20.0, 30.0]
    segments = triad(T, 50.0)
    assert segments.shape == (3, 2, 3)
    assert_allclose(segments[:, 0], np.tile(T[:3, 3], (3, 1)), atol=1e-12)
    assert_allclose((segments[:, 1] - segments[:, 0]) / 50.0, T[:3, :3].T, atol=1e-12)
    assert triad(np.stack([T, np.eye(4)]), 5.0).shape == (2, 3, 2, 3)


@pytest.mark.parametrize("sides", [3, 8, 16])
def test_cylinder_mesh_is_closed_with_the_right_volume(sides):
    p0 = np.array([[0.0, 0.0, 0.0], [100.0, 50.0, -20.0]])
    p1 = np.array([[0.0, 0.0, 200.0], [100.0, 50.0, -120.0]])
    vertices, faces = cylinder_mesh(p0, p1, 10.0, sides)
    assert vertices.shape == (2 * (4 * sides + 2), 3)
    assert faces.shape == (2 * 4 * sides, 3)
    volume = assert_closed_outward(vertices, faces)
    assert_allclose(volume, polygon_area(10.0, sides) * 300.0, rtol=1e-9)


def test_cone_mesh_points_at_its_tip():
    tip = np.array([600.0, 100.0, -300.0])
    vertices, faces = cone_mesh(tip, 150.0, 20.0, sides=24)
    volume = assert_closed_outward(vertices, faces)
    assert_allclose(volume, polygon_area(20.0, 24) * 150.0 / 3.0, rtol=1e-9)
    top = vertices[np.argmax(vertices[:, 2])]
    assert_allclose(top, tip, atol=1e-12)
    assert_allclose(vertices[:, 2].min(), tip[2] - 150.0, atol=1e-12)
    tilted, _ = cone_mesh(tip, 150.0, 20.0, axis=(1.0, 0.0, 0.0))
    assert_allclose(tilted[np.argmax(tilted[:, 0])], tip, atol=1e-12)


def test_concatenated_meshes_stay_closed():
    mesh = concatenate_meshes(
        [cylinder_mesh([0, 0, 0], [0, 0, 50], 5.0), cone_mesh([100, 0, 0], 30.0, 5.0)]
    )
    assert_closed_outward(*mesh)


def test_tool_mesh_ends_at_the_tcp_after_the_transform():
    geometry = ToolGeometry(np.array([[0, 0, 0], [0, 0, 100.0], [15, -10, 160.0]]), 6.0)
    T = np.eye(4)
    T[:3, :3] = Rotation.from_euler("zyx", [0.4, 1.0, -0.3]).as_matrix()
    T[:3, 3] = [500.0, -80.0, 250.0]
    local, faces = tool_mesh(geometry)
    placed, placed_faces = tool_mesh(geometry, T)
    assert_closed_outward(local, faces)
    assert_allclose(placed, transform_points(T, local), atol=1e-9)
    tcp_base = transform_points(T, geometry.tcp_flange)
    distance = np.linalg.norm(placed - tcp_base, axis=1)
    assert distance.min() < 1e-9  # the cone's point is the TCP
    # no vertex lies beyond the tip along the last segment
    direction = geometry.points_flange[-1] - geometry.points_flange[-2]
    along = (local - geometry.tcp_flange) @ direction
    assert along.max() < 1e-9
    assert np.array_equal(faces, placed_faces)


def test_segment_transforms_place_the_unit_cylinder():
    segments = np.array([[[0, 0, 0], [0, 0, 300.0]], [[10, 20, 30], [-100, 40, 80.0]]])
    unit_vertices, _ = cylinder_mesh([0, 0, 0], [0, 0, 1], 1.0, 12)
    T = segment_transforms(segments, 25.0)
    for k in range(2):
        expected, _ = cylinder_mesh(segments[k, 0], segments[k, 1], 25.0, 12)
        assert_allclose(transform_points(T[k], unit_vertices), expected, atol=1e-9)
    zero = segment_transforms(np.zeros((1, 2, 3)), 25.0)
    assert np.all(np.isfinite(zero))


def test_residual_segments_scale_from_each_tip():
    tips = np.array([[1.0, 2.0, 3.0], [4.0, 5.0, 6.0]])
    residuals = np.array([[0.1, 0.0, -0.2], [0.0, 0.3, 0.0]])
    segments = residual_segments(tips, residuals, 100.0)
    assert_allclose(segments[:, 0], tips, atol=0)
    assert_allclose(segments[:, 1] - segments[:, 0], 100.0 * residuals, atol=1e-12)


def test_pointer_geometry():
    straight = ToolGeometry.pointer([0.0, 0.0, 120.0])
    assert straight.points_flange.shape == (2, 3)
    bent = ToolGeometry.pointer([40.0, 0.0, 120.0], radius_mm=5.0)
    assert bent.points_flange.shape == (3, 3)
    assert_allclose(bent.tcp_flange, [40.0, 0.0, 120.0], atol=0)
    assert_allclose(bent.points_flange[0], 0.0, atol=0)


@pytest.mark.parametrize(
    ("points", "radius", "match"),
    [
        (np.zeros((1, 3)), 5.0, "K >= 2"),
        (np.array([[0, 0, 0], [0, 0, np.nan]]), 5.0, "NaN"),
        (np.array([[0, 0, 0], [0, 0, 0.0]]), 5.0, "segment 1 has zero length"),
        (np.array([[0, 0, 0], [0, 0, 10.0]]), 0.0, "radius_mm must be > 0"),
    ],
)
def test_tool_geometry_rejects_bad_input(points, radius, match):
    with pytest.raises(InputError, match=match):
        ToolGeometry(points, radius)

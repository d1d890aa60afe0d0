"""Homogeneous transform helpers against scipy."""

import numpy as np
from hypothesis import given, settings
from hypothesis import strategies as st
from numpy.testing import assert_allclose
from scipy.spatial.transform import Rotation

from tcfgui.core import transforms as tf

seeds = st.integers(0, 2**32 - 1)


@given(seeds)
@settings(max_examples=50, deadline=None)
def test_compose_then_invert_is_identity(seed):
    rng = np.random.default_rng(seed)
    R = Rotation.random(5, random_state=rng).as_matrix()
    T = tf.transform_from_rotation_translation(R, rng.normal(scale=500, size=(5, 3)))
    assert_allclose(T @ tf.invert_transform(T), np.broadcast_to(np.eye(4), (5, 4, 4)), atol=1e-9)


@given(seeds)
@settings(max_examples=50, deadline=None)
def test_nearest_rotation_repairs_rounded_matrix(seed):
    rng = np.random.default_rng(seed)
    R = Rotation.random(random_state=rng).as_matrix()
    noisy = np.round(R, 6)
    repaired = tf.nearest_rotation(noisy)
    assert tf.orthonormality_error(repaired) < 1e-12
    assert np.linalg.det(repaired) > 0
    assert_allclose(repaired, R, atol=2e-6)


def test_nearest_rotation_of_reflection_has_positive_determinant():
    assert np.linalg.det(tf.nearest_rotation(np.diag([1.0, 1.0, -1.0]))) > 0


@given(seeds, st.floats(0.0, np.pi))
@settings(max_examples=50, deadline=None)
def test_rotation_angle_between(seed, angle):
    rng = np.random.default_rng(seed)
    Ra = Rotation.random(random_state=rng)
    axis = rng.normal(size=3)
    axis /= np.linalg.norm(axis)
    Rb = Ra * Rotation.from_rotvec(axis * angle)
    assert_allclose(tf.rotation_angle_between(Ra.as_matrix(), Rb.as_matrix()), angle, atol=1e-9)


@given(seeds)
@settings(max_examples=30, deadline=None)
def test_entrywise_checks_match_numpy(seed):
    rng = np.random.default_rng(seed)
    M = rng.normal(size=(2, 5, 3, 3))
    E = np.swapaxes(M, -1, -2) @ M - np.eye(3)
    assert_allclose(tf.orthonormality_error(M), np.abs(E).max(axis=(-2, -1)), rtol=1e-12)
    assert_allclose(tf.rigidity(M)[1], np.linalg.det(M), rtol=1e-9, atol=1e-12)
    assert tf.orthonormality_error(np.eye(3)).shape == ()


def test_huge_or_nan_entries_never_pass_the_rigidity_check():
    M = np.eye(3)[None].repeat(3, axis=0)
    M[0, 1, 0] = 1e308
    M[1, 2, 2] = np.nan
    error, _det = tf.rigidity(M)
    assert error[0] == np.inf and error[1] == np.inf and error[2] == 0.0

"""Error models: reproducible by seed, off when zero, noise of the requested size, DH error."""

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from numpy.testing import assert_allclose

from tcfgui.core.errors import InputError
from tcfgui.core.robot_io import load_robot
from tcfgui.sim.cell import default_cell, make_cell
from tcfgui.sim.error_models import ErrorModel

NOMINAL = load_robot("staubli-rx90")


def test_zero_magnitudes_change_nothing():
    model = ErrorModel(seed=7)
    assert model.real_robot(NOMINAL) is NOMINAL
    q = np.radians([10.0, 20.0, -30.0, 5.0, 40.0, -60.0])
    rng = np.random.default_rng(0)
    state = rng.bit_generator.state
    assert_allclose(model.record_joints(q, rng), q, atol=0)
    assert rng.bit_generator.state == state


@settings(max_examples=20, deadline=None)
@given(seed=st.integers(0, 2**31), mm=st.floats(0.01, 2.0), deg=st.floats(0.01, 0.5))
def test_real_robot_is_reproducible_by_seed_and_differs_across_seeds(seed, mm, deg):
    a = ErrorModel(dh_error_mm=mm, dh_error_deg=deg, seed=seed).real_robot(NOMINAL)
    b = ErrorModel(dh_error_mm=mm, dh_error_deg=deg, seed=seed).real_robot(NOMINAL)
    c = ErrorModel(dh_error_mm=mm, dh_error_deg=deg, seed=seed + 1).real_robot(NOMINAL)
    q = np.radians([10.0, 50.0, -80.0, 5.0, -60.0, 10.0])
    assert_allclose(a.fk(q), b.fk(q), atol=0)
    assert not np.allclose(a.fk(q), c.fk(q), atol=1e-9)
    assert_allclose(a.q_min, NOMINAL.q_min, atol=0)


def test_dh_deviations_have_the_requested_spread():
    model = ErrorModel(dh_error_mm=0.5, dh_error_deg=0.2, seed=3)
    deviations = []
    for seed in range(40):
        real = ErrorModel(dh_error_mm=0.5, dh_error_deg=0.2, seed=seed).real_robot(NOMINAL)
        for nominal, joint in zip(NOMINAL.joints, real.joints, strict=True):
            deviations.append(
                [
                    joint.a - nominal.a,
                    joint.d - nominal.d,
                    math.degrees(joint.alpha - nominal.alpha),
                    math.degrees(joint.offset - nominal.offset),
                ]
            )
    std = np.std(deviations, axis=0)
    assert_allclose(std, [0.5, 0.5, 0.2, 0.2], rtol=0.15)
    assert model.real_robot(NOMINAL).title.endswith("(real, uncalibrated)")


def test_encoder_noise_std_is_the_requested_one_and_reproducible():
    model = ErrorModel(encoder_noise_deg=0.05)
    q = np.zeros((20000, 6))
    noisy = model.record_joints(q, np.random.default_rng(11))
    std_deg = np.degrees(np.std(noisy, axis=0))
    assert_allclose(std_deg, 0.05, rtol=0.03)
    assert_allclose(np.degrees(noisy.mean(axis=0)), 0.0, atol=0.002)
    again = model.record_joints(q, np.random.default_rng(11))
    assert_allclose(again, noisy, atol=0)


def test_dh_error_moves_the_real_tip_but_not_the_nominal_fk():
    exact = default_cell()
    model = ErrorModel(dh_error_mm=0.5, dh_error_deg=0.1, seed=2)
    cell = make_cell(exact.robot, exact.tool, exact.spike_tip_base, exact.home_q, model)
    q = exact.home_q
    assert_allclose(cell.robot.fk(q), exact.robot.fk(q), atol=0)  # the controller's belief
    shift = np.linalg.norm(cell.tip_base(q) - exact.tip_base(q))
    assert 0.1 < shift < 10.0


def test_describe_names_each_error_and_its_effect_on_the_residuals():
    assert "No errors" in ErrorModel().describe()[0]
    lines = ErrorModel(encoder_noise_deg=0.02, dh_error_mm=0.3, jog_error=True).describe()
    assert len(lines) == 3
    text = " ".join(lines)
    assert "Encoder noise 0.02°" in text
    assert "only part" in text and "look consistent" in text
    assert "where your jogging left the tip" in text


def test_dict_round_trip_and_validation():
    model = ErrorModel(
        encoder_noise_deg=0.01, dh_error_mm=0.2, dh_error_deg=0.05, jog_error=True, seed=9
    )
    assert ErrorModel.from_dict(model.to_dict(), "ex.json: errors") == model
    assert ErrorModel.from_dict({}, "ex.json: errors") == ErrorModel()
    with pytest.raises(
        InputError, match=r"ex.json: errors: encoder_noise_deg: expected a number >= 0"
    ):
        ErrorModel.from_dict({"encoder_noise_deg": -1}, "ex.json: errors")
    with pytest.raises(InputError, match="jog_error: expected true or false"):
        ErrorModel.from_dict({"jog_error": 1}, "ex.json: errors")
    with pytest.raises(InputError, match="seed: expected a whole number"):
        ErrorModel.from_dict({"seed": 1.5}, "ex.json: errors")
    with pytest.raises(InputError, match="unknown field 'noise'"):
        ErrorModel.from_dict({"noise": 1}, "ex.json: errors")
    with pytest.raises(InputError, match="dh_error_mm: expected a number"):
        ErrorModel.from_dict({"dh_error_mm": "big"}, "ex.json: errors")

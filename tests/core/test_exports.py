"""Vendor exports: the numbers written for each controller rebuild the tool frame.

Each test reads the numbers back with a regular expression and rebuilds the
transform with scipy, in the vendor's convention, independently of the module.
"""

from __future__ import annotations

import re

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from numpy.testing import assert_allclose
from scipy.spatial.transform import Rotation

from tcfgui.core.errors import InputError
from tcfgui.core.exports import EXPORT_FORMATS, export_tool, pose_in_vendor_convention

NUMBER = r"(-?\d+(?:\.\d+)?)"


def _transform(R: np.ndarray, p) -> np.ndarray:
    T = np.eye(4)
    T[:3, :3] = R
    T[:3, 3] = p
    return T


def _numbers(pattern: str, text: str) -> list[float]:
    match = re.search(pattern, text)
    assert match, f"{pattern!r} not found in\n{text}"
    return [float(v) for v in match.groups()]


def _list(n: int, sep: str = r",\s*") -> str:
    return sep.join([NUMBER] * n)


def parse_abb(text: str) -> np.ndarray:
    v = _numbers(r"PERS tooldata tool1 := \[TRUE,\[\[" + _list(3) + r"\],\[" + _list(4), text)
    return _transform(Rotation.from_quat(v[3:], scalar_first=True).as_matrix(), v[:3])


def parse_kuka(text: str) -> np.ndarray:
    pattern = r"TOOL_DATA\[1\]=\{" + ",".join(f"{n} {NUMBER}" for n in "XYZABC") + r"\}"
    v = _numbers(pattern, text)
    return _transform(Rotation.from_euler("ZYX", v[3:], degrees=True).as_matrix(), v[:3])


def parse_fanuc(text: str) -> np.ndarray:
    v = [_numbers(rf"PR\[1,{i}\]={NUMBER} ;", text)[0] for i in range(1, 7)]
    assert "UTOOL[1]=PR[1]" in text
    return _transform(Rotation.from_euler("xyz", v[3:], degrees=True).as_matrix(), v[:3])


def parse_ur(text: str) -> np.ndarray:
    v = _numbers(r"set_tcp\(p\[" + _list(6) + r"\]\)", text)
    return _transform(Rotation.from_rotvec(v[3:]).as_matrix(), np.array(v[:3]) * 1000.0)


def parse_staubli(text: str) -> np.ndarray:
    v = _numbers(r"tool1\.trsf = \{" + _list(6) + r"\}", text)
    return _transform(Rotation.from_euler("XYZ", v[3:], degrees=True).as_matrix(), v[:3])


PARSERS = {
    "abb": parse_abb,
    "kuka": parse_kuka,
    "fanuc": parse_fanuc,
    "ur": parse_ur,
    "staubli": parse_staubli,
}

quaternions = st.lists(st.floats(-1, 1), min_size=4, max_size=4).filter(
    lambda q: np.linalg.norm(q) > 0.1
)
offsets = st.lists(st.floats(-500, 500), min_size=3, max_size=3)


@pytest.mark.parametrize("fmt", EXPORT_FORMATS)
@settings(max_examples=40, deadline=None)
@given(q=quaternions, p=offsets)
def test_export_round_trip(fmt, q, p):
    T = _transform(Rotation.from_quat(q).as_matrix(), p)
    assert_allclose(PARSERS[fmt](export_tool(T, fmt)), T, atol=1e-6)


GIMBAL = [  # rotations where some Euler sequence is at gimbal lock
    Rotation.from_euler("ZYX", [30, 90, 0], degrees=True),
    Rotation.from_euler("ZYX", [-50, -90, 0], degrees=True),
    Rotation.from_euler("XYZ", [10, 90, 0], degrees=True),
    Rotation.from_euler("z", 180, degrees=True),
    Rotation.identity(),
]


@pytest.mark.parametrize("fmt", EXPORT_FORMATS)
@pytest.mark.parametrize("rotation", GIMBAL, ids=range(len(GIMBAL)))
def test_export_round_trip_at_gimbal_lock(fmt, rotation):
    T = _transform(rotation.as_matrix(), [12.0, -8.0, 180.0])
    assert_allclose(PARSERS[fmt](export_tool(T, fmt)), T, atol=1e-6)


def test_abb_quaternion_scalar_first_and_placeholder_load_comment():
    T = _transform(Rotation.from_euler("z", 90, degrees=True).as_matrix(), [1, 2, 3])
    text = export_tool(T, "abb")
    assert "[[1.0,2.0,3.0],[0.707106781,0.0,0.0,0.707106781]]" in text
    assert "placeholders" in text


def test_ur_is_in_metres():
    text = export_tool(_transform(np.eye(3), [12, -8, 180]), "ur")
    assert "set_tcp(p[0.012, -0.008, 0.18, 0.0, 0.0, 0.0])" in text


def test_kuka_abc_and_fanuc_wpr_match_the_textbook_order():
    R = Rotation.from_euler("ZYX", [10, 20, 30], degrees=True)  # Rz(10) Ry(20) Rx(30)
    T = _transform(R.as_matrix(), [0, 0, 0])
    kuka = {n: v for n, v, _ in pose_in_vendor_convention(T, "kuka")}
    fanuc = {n: v for n, v, _ in pose_in_vendor_convention(T, "fanuc")}
    assert_allclose([kuka["A"], kuka["B"], kuka["C"]], [10, 20, 30], atol=1e-9)
    assert_allclose([fanuc["W"], fanuc["P"], fanuc["R"]], [30, 20, 10], atol=1e-9)


@pytest.mark.parametrize(
    ("vendor", "names", "units"),
    [
        ("abb", "X Y Z q1 q2 q3 q4", "mm mm mm - - - -"),
        ("KUKA", "X Y Z A B C", "mm mm mm deg deg deg"),
        ("fanuc", "X Y Z W P R", "mm mm mm deg deg deg"),
        ("Universal Robots", "X Y Z Rx Ry Rz", "mm mm mm rad rad rad"),
        ("staubli", "X Y Z Rx Ry Rz", "mm mm mm deg deg deg"),
        ("", "X Y Z yaw pitch roll", "mm mm mm deg deg deg"),
        (None, "X Y Z yaw pitch roll", "mm mm mm deg deg deg"),
        ("acme", "X Y Z yaw pitch roll", "mm mm mm deg deg deg"),
    ],
)
def test_pose_in_vendor_convention_names_and_units(vendor, names, units):
    T = _transform(Rotation.from_euler("x", 45, degrees=True).as_matrix(), [1, 2, 3])
    components = pose_in_vendor_convention(T, vendor)
    assert [n for n, _, _ in components] == names.split()
    assert [u or "-" for _, _, u in components] == units.split()
    assert all(type(v) is float for _, v, _ in components)
    assert_allclose([v for _, v, _ in components[:3]], [1, 2, 3], atol=0)


def test_unknown_format_and_bad_input_raise_input_error():
    with pytest.raises(InputError, match="expected one of abb, kuka, fanuc, ur, staubli"):
        export_tool(np.eye(4), "yaskawa")
    with pytest.raises(InputError, match="4x4"):
        export_tool(np.eye(3), "abb")
    with pytest.raises(InputError, match="finite"):
        export_tool(np.full((4, 4), np.nan), "kuka")
    with pytest.raises(InputError, match="tool name"):
        export_tool(np.eye(4), "abb", name="my tool; DROP")

"""Safe JSON reading and atomic writing."""

import json
import os

import pytest

from tcfgui.core import fileio
from tcfgui.core.errors import InputError, PoseSetFormatError


def test_reads_json(tmp_path):
    path = tmp_path / "a.json"
    path.write_text('{"x": [1, 2.5]}', encoding="utf-8")
    assert fileio.read_json_file(path) == {"x": [1, 2.5]}


@pytest.mark.parametrize(
    ("content", "fragment"),
    [
        (b'{"x": 1,}', "invalid JSON at line 1 column 9"),
        (b'{"x": NaN}', "NaN is not a valid number"),
        (b'{"x": Infinity}', "Infinity is not a valid number"),
        (b"\x89PNG\r\n\x1a\n\x00\x00", "binary file"),
        (b'{"x": "\xff\xfe"}', "not UTF-8"),
        (b"[" * 100_000 + b"]" * 100_000, "nested too deeply"),
    ],
)
def test_refuses_bad_content_naming_the_file(tmp_path, content, fragment):
    path = tmp_path / "bad.json"
    path.write_bytes(content)
    with pytest.raises(PoseSetFormatError, match=fragment) as info:
        fileio.read_json_file(path, PoseSetFormatError)
    assert str(path) in str(info.value)


def test_missing_file_and_folder(tmp_path):
    with pytest.raises(InputError, match="file not found"):
        fileio.read_json_file(tmp_path / "nope.json")
    with pytest.raises(InputError, match="is a folder"):
        fileio.read_json_file(tmp_path)


def test_huge_file_refused_before_reading(tmp_path, monkeypatch):
    path = tmp_path / "big.json"
    with path.open("wb") as fh:
        fh.truncate(100 * 1024 * 1024)  # sparse: 100 MB without writing them
    with pytest.raises(InputError, match=r"file is 104\.9 MB"):
        fileio.read_json_file(path)


def test_atomic_write_replaces_and_keeps_old_file_on_failure(tmp_path, monkeypatch):
    path = tmp_path / "out.json"
    fileio.atomic_write_json(path, {"v": 1})
    assert json.loads(path.read_text()) == {"v": 1}

    def crash(*_args):
        raise OSError("disk full")

    monkeypatch.setattr(os, "replace", crash)
    with pytest.raises(OSError, match="disk full"):
        fileio.atomic_write_json(path, {"v": 2})
    assert json.loads(path.read_text()) == {"v": 1}
    assert [p.name for p in tmp_path.iterdir()] == ["out.json"]


def test_atomic_write_refuses_nan(tmp_path):
    path = tmp_path / "out.json"
    with pytest.raises(ValueError):
        fileio.atomic_write_json(path, {"v": float("nan")})
    assert not path.exists()


@pytest.mark.parametrize(
    ("value", "fragment"),
    [
        ("12", "the text '12'"),
        (None, "null"),
        (True, "a boolean"),
        ([1], "a list"),
        (float("inf"), "finite"),
    ],
)
def test_check_finite_number(value, fragment):
    with pytest.raises(InputError, match=f"pose 2: joints\\[1\\]: expected a .*{fragment}"):
        fileio.check_finite_number(value, "pose 2: joints[1]")
    assert fileio.check_finite_number(3, "x") == 3.0

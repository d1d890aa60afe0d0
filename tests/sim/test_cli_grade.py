"""``tcfgui grade`` end to end: table, CSV, exit codes."""

from __future__ import annotations

import subprocess
import sys

from test_grading import write_sets

from tcfgui.cli import main


def test_grade_exit_codes_and_csv(tmp_path, capsys):
    ex, paths = write_sets(tmp_path)
    out = tmp_path / "grades.csv"
    assert main(["grade", ex.name, *map(str, paths[:3]), "--csv", str(out)]) == 0
    stdout = capsys.readouterr().out
    assert "Ada" in stdout and "1 of 3 passed; 0 could not be graded" in stdout
    assert out.read_text(encoding="utf-8").startswith("file,trainee,position_error_mm")
    assert main(["grade", ex.name, *map(str, paths)]) == 1
    assert "2 could not be graded" in capsys.readouterr().out


def test_invalid_exercise_is_exit_2(tmp_path, capsys):
    _, paths = write_sets(tmp_path)
    assert main(["grade", "no-such-exercise", str(paths[0])]) == 2
    err = capsys.readouterr().err
    assert err.startswith("error: unknown exercise 'no-such-exercise'") and err.count("\n") == 1


def test_help_documents_exit_codes():
    result = subprocess.run(
        [sys.executable, "-m", "tcfgui", "grade", "--help"], capture_output=True, text=True
    )
    assert result.returncode == 0
    assert "exit codes:" in result.stdout and "1  some files could not be graded" in result.stdout

"""Batch grading: rows, bad files, CSV content."""

from __future__ import annotations

import csv
import io

from test_scoring import GOOD, SIMILAR, flange_poseset

from tcfgui.core.poseset import save_poseset
from tcfgui.sim.exercise import load_exercise
from tcfgui.sim.grading import CSV_COLUMNS, format_table, grade_files, rows_to_csv, write_csv


def write_sets(tmp_path):
    ex = load_exercise("04-spindle-encoder-noise")
    good = flange_poseset(ex, GOOD, noise_mm=0.02, orientation=False)
    good.meta["trainee"] = "Ada"
    bad = flange_poseset(ex, [(0, 0, 0), (2, 0, 0), (0, 2, 0), (2, 2, 0)], orientation=False)
    bad.meta["trainee"] = "Bob"
    similar = flange_poseset(ex, SIMILAR, noise_mm=0.2, orientation=False)
    similar.meta.update(trainee="Cy", exercise="01-pointer-first-touches")
    paths = [tmp_path / f"{n}.tcfposes.json" for n in ("ada", "bob", "cy")]
    for poseset, path in zip((good, bad, similar), paths, strict=True):
        save_poseset(poseset, path)
    broken = tmp_path / "broken.tcfposes.json"
    broken.write_text('{"format": "tcfgui-poseset"', encoding="utf-8")
    return ex, [*paths, broken, tmp_path / "missing.tcfposes.json"]


def test_rows_for_good_bad_and_unreadable_files(tmp_path):
    ex, paths = write_sets(tmp_path)
    rows = grade_files(ex, paths)
    assert [r.trainee for r in rows] == ["Ada", "Bob", "Cy", "", ""]
    assert rows[0].score.passed and rows[0].score.position_error_mm < ex.tolerances.position_mm
    assert not rows[1].score.passed and rows[1].score.position_error_mm is None
    assert "pose set is from exercise '01-pointer-first-touches'" in rows[2].error
    assert [r.graded for r in rows] == [True, True, True, False, False]
    assert "broken.tcfposes.json" in rows[3].error and "missing.tcfposes.json" in rows[4].error
    assert rows[0].why() == "" and rows[1].why().startswith("TCP not identified: ")
    table = format_table(rows)
    assert table.splitlines()[0].split()[:2] == ["file", "trainee"]
    assert "TCP not identified: " in table.splitlines()[2]
    assert table.splitlines()[-1] == "1 of 5 passed; 2 could not be graded"


def test_csv_content(tmp_path):
    ex, paths = write_sets(tmp_path)
    rows = grade_files(ex, paths)
    out = tmp_path / "grades.csv"
    write_csv(rows, out)
    assert out.read_text(encoding="utf-8") == rows_to_csv(rows)
    table = list(csv.DictReader(io.StringIO(out.read_text(encoding="utf-8"))))
    assert tuple(table[0]) == CSV_COLUMNS
    assert table[0]["passed"] == "yes" and table[1]["passed"] == "no"
    assert float(table[0]["position_error_mm"]) == round(rows[0].score.position_error_mm, 4)
    assert table[0]["touches"] == "6" and table[1]["position_error_mm"] == ""
    assert table[3]["passed"] == "" and "broken" in table[3]["error"]
    assert table[0]["reasons"] == "" and "not identified" in table[1]["reasons"]

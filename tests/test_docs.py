"""The user guides stay true: links, command lines, exercise names, the worked example, images."""

from __future__ import annotations

import importlib.util
import json
import re
import shlex
import sys
from pathlib import Path

import pytest

from tcfgui.cli import SUBCOMMANDS, _command_parser, _gui_parser
from tcfgui.sim.exercise import builtin_exercise_names, exercise_from_dict
from tcfgui.sim.grading import CSV_COLUMNS

ROOT = Path(__file__).resolve().parents[1]
DOCS = ROOT / "docs"
GUIDES = (DOCS / "guide-trainee.md", DOCS / "guide-instructor.md")
SCRIPT = ROOT / "scripts" / "make_screenshots.py"
#: Limits of the brief: a few small images.
MAX_IMAGES, MAX_TOTAL_BYTES = 6, 2_000_000
LINK = re.compile(r"\]\(([^)\s]+)\)")
IMAGE = re.compile(r"!\[[^\]]*\]\(([^)\s]+)\)")
INLINE_COMMAND = re.compile(r"`(tcfgui(?: [^`\n]*)?)`")
EXERCISE_NAME = re.compile(r"\b0\d-[a-z][a-z0-9-]*[a-z0-9]")
FENCE = re.compile(r"^```(\w*)\n(.*?)^```", re.MULTILINE | re.DOTALL)


def _text(path: Path) -> str:
    return path.read_text(encoding="utf-8")


def command_lines(text: str) -> list[str]:
    """Every ``tcfgui ...`` command of a guide: inline code and lines of code blocks.

    A ``$ `` prompt is dropped. Synopsis lines (with ``[options]`` or ``...`` placeholders) are
    left out: they describe a command, they are not one.
    """
    found = INLINE_COMMAND.findall(text)
    for _lang, body in FENCE.findall(text):
        for line in body.splitlines():
            line = line.removeprefix("$ ").strip()
            if line == "tcfgui" or line.startswith("tcfgui "):
                found.append(line)
    return [line for line in found if "[" not in line and "..." not in line]


def parse_command(line: str):
    """Parse a command line with the CLI's own parsers (nothing is run)."""
    argv = shlex.split(line)[1:]
    parser = _command_parser() if argv and argv[0] in SUBCOMMANDS else _gui_parser()
    return parser.parse_args(argv)


@pytest.mark.parametrize("guide", GUIDES, ids=lambda p: p.name)
def test_every_linked_file_exists(guide):
    links = [link for link in LINK.findall(_text(guide)) if "://" not in link]
    assert links, f"{guide.name} links nothing"
    missing = [link for link in links if not (guide.parent / link.split("#")[0]).is_file()]
    assert not missing, f"{guide.name}: missing {missing}"


def test_images_are_few_small_pngs_and_all_used():
    linked = {(DOCS / link).resolve() for guide in GUIDES for link in IMAGE.findall(_text(guide))}
    on_disk = {path.resolve() for path in (DOCS / "images").glob("*")}
    assert linked == on_disk, "every image is linked and every linked image is in docs/images"
    assert 4 <= len(on_disk) <= MAX_IMAGES
    assert all(path.suffix == ".png" for path in on_disk)
    assert all(path.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n" for path in on_disk)
    assert sum(path.stat().st_size for path in on_disk) < MAX_TOTAL_BYTES


@pytest.mark.parametrize("guide", GUIDES, ids=lambda p: p.name)
def test_every_command_line_parses(guide):
    lines = command_lines(_text(guide))
    assert lines, f"{guide.name} shows no tcfgui command"
    for line in lines:
        args = parse_command(line)
        for value in vars(args).values():
            values = value if isinstance(value, list) else [value]
            for item in values:
                if isinstance(item, str) and item.startswith("resources/"):
                    assert (ROOT / item).is_file(), f"{line}: {item} is not shipped"


def test_command_parsing_can_fail():
    from tcfgui.cli import UsageError

    with pytest.raises(UsageError):
        parse_command("tcfgui grade 03-torch-jog-touches --csv")
    assert command_lines("`tcfgui grade EXERCISE POSESET... [--csv FILE]`") == []
    assert command_lines("```\n$ tcfgui solve a.json\ncat b\n```\n") == ["tcfgui solve a.json"]


@pytest.mark.parametrize("guide", GUIDES, ids=lambda p: p.name)
def test_every_exercise_name_exists(guide):
    names = set(EXERCISE_NAME.findall(_text(guide)))
    assert names, f"{guide.name} names no shipped exercise"
    assert names <= set(builtin_exercise_names()), names - set(builtin_exercise_names())


def test_worked_example_is_a_valid_exercise():
    blocks = [body for lang, body in FENCE.findall(_text(GUIDES[1])) if lang == "json"]
    assert len(blocks) == 1
    exercise = exercise_from_dict(json.loads(blocks[0]), "guide-instructor.md")
    assert exercise.name == "lab-torch-noise"
    assert exercise.has_orientation and exercise.tolerances.min_touches == 6


def test_pasted_csv_header_matches_the_grader():
    assert ",".join(CSV_COLUMNS) in _text(GUIDES[1])


def test_screenshot_script_makes_every_image(tmp_path):
    """The driver still works against the window's API (offscreen: no GL, same images)."""
    spec = importlib.util.spec_from_file_location("make_screenshots", SCRIPT)
    module = importlib.util.module_from_spec(spec)
    sys.modules[spec.name] = module
    try:
        spec.loader.exec_module(module)
        assert module.main(["--out", str(tmp_path)]) == 0
    finally:
        del sys.modules[spec.name]
    made = sorted(path.name for path in tmp_path.glob("*.png"))
    assert made == sorted(path.name for path in (DOCS / "images").glob("*.png"))

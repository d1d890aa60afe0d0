"""Refresh the UI translations: lupdate the .ts from ``tcfgui/ui/*.py``, lrelease the .qm.

Run from anywhere: ``python scripts/update_translations.py``. New or changed UI strings show up
in ``resources/i18n/tcfgui_<lang>.ts`` as unfinished messages: translate them (Qt Linguist, or
any editor: fill the ``<translation>`` element and drop ``type="unfinished"``), then run the
script again to compile the ``.qm`` that ships in the wheel. Strings no longer in the sources are
dropped (``-no-obsolete``); no source line numbers are stored, so unrelated edits leave the .ts
unchanged. Exits 1 and lists the unfinished messages when any remain.
"""

from __future__ import annotations

import shutil
import subprocess
import sys
import xml.etree.ElementTree as ET
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
UI_DIR = ROOT / "tcfgui" / "ui"
I18N_DIR = ROOT / "resources" / "i18n"
LANGUAGES = ("zh_CN",)


def qt_tool(name: str) -> str:
    """Path of a PySide6 tool (``pyside6-lupdate``...): beside this Python first, then PATH."""
    beside = Path(sys.executable).with_name(name)
    found = str(beside) if beside.exists() else shutil.which(name)
    if found is None:
        raise SystemExit(f"{name} not found: install PySide6-Essentials in this environment")
    return found


def ui_sources() -> list[str]:
    """The UI modules lupdate reads, sorted (relative to the repository root)."""
    return sorted(str(p.relative_to(ROOT)) for p in UI_DIR.glob("*.py"))


def lupdate(ts: Path) -> None:
    """Merge the UI's current strings into ``ts`` (keeping existing translations)."""
    cmd = [qt_tool("pyside6-lupdate"), *ui_sources(), "-no-obsolete", "-locations", "none"]
    subprocess.run([*cmd, "-ts", str(ts)], cwd=ROOT, check=True)


def lrelease(ts: Path, qm: Path) -> None:
    """Compile ``ts`` into ``qm``."""
    subprocess.run([qt_tool("pyside6-lrelease"), str(ts), "-qm", str(qm)], cwd=ROOT, check=True)


def unfinished(ts: Path) -> list[str]:
    """Source texts in ``ts`` whose translation is missing or marked unfinished."""
    missing = []
    for message in ET.parse(ts).getroot().iter("message"):
        translation = message.find("translation")
        forms = [] if translation is None else [translation, *translation.iter("numerusform")]
        empty = not any((form.text or "").strip() for form in forms)
        if translation is None or translation.get("type") == "unfinished" or empty:
            missing.append(message.findtext("source", ""))
    return missing


def main() -> int:
    I18N_DIR.mkdir(parents=True, exist_ok=True)
    status = 0
    for language in LANGUAGES:
        ts = I18N_DIR / f"tcfgui_{language}.ts"
        lupdate(ts)
        lrelease(ts, ts.with_suffix(".qm"))
        missing = unfinished(ts)
        for source in missing:
            print(f"{ts.name}: untranslated: {source!r}", file=sys.stderr)
        status = status or int(bool(missing))
    return status


if __name__ == "__main__":
    sys.exit(main())

"""The core and the cell never import Qt (DESIGN.md §2)."""

import subprocess
import sys

import pytest


@pytest.mark.parametrize("package", ["tcfgui.core", "tcfgui.sim", "tcfgui.cli"])
def test_package_imports_without_qt(package):
    code = (
        "import importlib, pkgutil, sys\n"
        f"pkg = importlib.import_module({package!r})\n"
        "for m in pkgutil.walk_packages(getattr(pkg, '__path__', []), pkg.__name__ + '.'):\n"
        "    importlib.import_module(m.name)\n"
        "bad = sorted(n for n in sys.modules if n.split('.')[0] in ('PySide6', 'pyqtgraph'))\n"
        "assert not bad, bad\n"
    )
    subprocess.run([sys.executable, "-c", code], check=True)

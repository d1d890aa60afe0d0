"""The PySide6 + pyqtgraph user interface. Shows what the core computes; no maths here."""

"""A pyqtgraph bar chart of the per-pose residuals (mm) of the last position solve."""

from __future__ import annotations

import numpy as np
import pyqtgraph as pg
from PySide6.QtCore import QCoreApplication
from PySide6.QtWidgets import QWidget

BAR_COLOUR = (70, 130, 200)
REJECTED_COLOUR = (200, 80, 60)


class ResidualPlot(pg.PlotWidget):
    """Bars of ``|R_i p + e_i - X|`` per touch pose, labelled with the pose labels."""

    def __init__(self, parent: QWidget | None = None) -> None:
        super().__init__(parent, background="w")
        self.setMinimumHeight(150)
        self.setMenuEnabled(False)
        self.setMouseEnabled(x=False, y=False)
        self.hideButtons()
        plot = self.getPlotItem()
        plot.setLabel("left", QCoreApplication.translate("ResidualPlot", "residual (mm)"))
        plot.setTitle(QCoreApplication.translate("ResidualPlot", "Residual per touch"), size="9pt")

        plot.showGrid(y=True, alpha=0.3)
        self._bars = pg.BarGraphItem(x=[], height=[], width=0.6, brush=BAR_COLOUR)
        plot.addItem(self._bars)
        self.labels: list[str] = []
        self.heights = np.zeros(0)

    def set_residuals(self, labels, residuals_mm, rejected=()) -> None:
        """Show one bar per pose; ``rejected`` (indices) are drawn red. Empty clears it."""
        self.labels = list(labels)
        self.heights = np.asarray(residuals_mm, dtype=float).reshape(-1)
        x = np.arange(len(self.heights))
        brushes = [pg.mkBrush(REJECTED_COLOUR if i in set(rejected) else BAR_COLOUR) for i in x]
        self._bars.setOpts(x=x, height=self.heights, width=0.6, brushes=brushes)
        axis = self.getPlotItem().getAxis("bottom")
        axis.setTicks([list(zip(x.tolist(), self.labels, strict=True))])
        if len(x):
            top = float(self.heights.max())
            self.setXRange(-0.6, len(x) - 0.4, padding=0)
            self.setYRange(0.0, top * 1.15 if top > 0 else 1e-9, padding=0)

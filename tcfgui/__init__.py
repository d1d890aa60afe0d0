"""tcfgui: a teach-pendant simulator for robot tool-frame (TCP) calibration."""

__version__ = "0.1.0"

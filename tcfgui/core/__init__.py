"""The Qt-free core of tcfgui: kinematics, calibration solvers, files and exports.

Units: millimetres for lengths and radians for angles everywhere inside;
degrees and metres exist only at the file and display boundary. Frames are
named ``T_a_b``, the pose of frame b in frame a (4x4 homogeneous), mapping
points from b to a: ``T_base_flange = robot.fk(q)``, ``T_base_tcp =
T_base_flange @ T_flange_tool``. Arrays are batched along leading axes.

Public API (DESIGN.md §4.4), imported on first use::

    from tcfgui.core import load_robot, load_poseset, solve_poseset
    robot = load_robot("staubli-rx90")
    solution = solve_poseset(load_poseset("set.tcfposes.json"))
    solution.T_flange_tool, solution.position.rms_mm
"""

from __future__ import annotations

import importlib
from typing import TYPE_CHECKING, Any

_EXPORTS = {
    "load_robot": "tcfgui.core.robot_io",
    "load_poseset": "tcfgui.core.poseset",
    "save_poseset": "tcfgui.core.poseset",
    "solve_position": "tcfgui.core.position",
    "solve_orientation": "tcfgui.core.orientation",
    "solve_poseset": "tcfgui.core.solve",
    "export_tool": "tcfgui.core.exports",
}

__all__ = [
    "export_tool",
    "load_poseset",
    "load_robot",
    "save_poseset",
    "solve_orientation",
    "solve_poseset",
    "solve_position",
]

if TYPE_CHECKING:
    from tcfgui.core.exports import export_tool
    from tcfgui.core.orientation import solve_orientation
    from tcfgui.core.poseset import load_poseset, save_poseset
    from tcfgui.core.position import solve_position
    from tcfgui.core.robot_io import load_robot
    from tcfgui.core.solve import solve_poseset


def __getattr__(name: str) -> Any:
    """Import the public functions lazily, so ``import tcfgui.core.errors`` stays light."""
    if name not in _EXPORTS:
        raise AttributeError(f"module 'tcfgui.core' has no attribute {name!r}")
    return getattr(importlib.import_module(_EXPORTS[name]), name)


def __dir__() -> list[str]:
    return sorted(list(globals()) + __all__)

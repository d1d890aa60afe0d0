"""The simulated work cell: a robot, a tool whose true frame is hidden, a reference spike.

The trainee never sees ``Cell.T_flange_tool``: the pendant shows the tool's geometry and the
tip-to-spike distance, and the calibration has to find the frame from captured joints.

Touch error. A real touch stops wherever the trainee's last jog step left the tip. With
``snap_touches=True`` (the default, the "no jog error" setting) a capture taken while the tip
is within ``contact_threshold_mm`` of the spike first refines the joints by IK so that the tip
sits exactly on the spike with the flange orientation held: the captured pose set is then exact
and the solvers can be checked against the truth to ~1e-9 mm. Issue 5 adds the jog-error model
(``snap_touches=False`` keeps the tip where the jog left it).

Units: mm and radians; points in the robot's base frame unless named otherwise.
"""

from __future__ import annotations

from dataclasses import dataclass, replace

import numpy as np
from numpy.typing import ArrayLike, NDArray
from scipy.spatial.transform import Rotation

from tcfgui.core.dh import Robot
from tcfgui.core.ik import IKResult, solve_ik
from tcfgui.core.robot_io import load_robot
from tcfgui.core.transforms import transform_from_rotation_translation
from tcfgui.sim.scene import ToolGeometry

#: Distance (mm) below which the tip counts as touching the spike.
CONTACT_THRESHOLD_MM = 0.05


@dataclass(frozen=True)
class Cell:
    """A robot, a hidden true tool and a reference spike.

    Attributes
    ----------
    robot : Robot
        The simulated robot (its kinematics are also the controller's model here).
    T_flange_tool : ndarray, shape (4, 4)
        The true tool frame in the flange frame (mm), hidden from the trainee.
    tool_geometry : ToolGeometry
        What the 3D view draws of the tool (flange frame).
    spike_tip_base : ndarray, shape (3,)
        The reference spike's tip in the base frame (mm).
    home_q : ndarray, shape (6,)
        The joints (rad) the robot starts at.
    contact_threshold_mm : float
        Tip-to-spike distance that counts as contact.
    snap_touches : bool
        Snap captures taken in contact exactly onto the spike (see the module docstring).
    """

    robot: Robot
    T_flange_tool: NDArray[np.float64]
    tool_geometry: ToolGeometry
    spike_tip_base: NDArray[np.float64]
    home_q: NDArray[np.float64]
    contact_threshold_mm: float = CONTACT_THRESHOLD_MM
    snap_touches: bool = True

    def tip_base(self, q: ArrayLike) -> NDArray[np.float64]:
        """True tool tip (mm, base frame) for joints ``q`` (..., 6) rad; shape (..., 3)."""
        T_base_flange = self.robot.fk(np.asarray(q, dtype=float))
        return T_base_flange[..., :3, :3] @ self.T_flange_tool[:3, 3] + T_base_flange[..., :3, 3]

    def tip_distance(self, q: ArrayLike) -> NDArray[np.float64] | float:
        """Distance (mm) from the true tip to the spike tip for joints ``q`` (..., 6) rad."""
        distance = np.linalg.norm(self.tip_base(q) - self.spike_tip_base, axis=-1)
        return float(distance) if np.ndim(distance) == 0 else distance

    def in_contact(self, q: ArrayLike) -> bool:
        """True when the tip is within ``contact_threshold_mm`` of the spike."""
        return bool(self.tip_distance(q) <= self.contact_threshold_mm)

    def touch_joints(self, q: ArrayLike) -> NDArray[np.float64]:
        """Joints to record for a capture at ``q`` (6,) rad.

        With ``snap_touches`` and the tip in contact, the joints that put the tip exactly on
        the spike with the tool orientation of ``q`` held (IK refinement); otherwise ``q``.
        """
        q = np.array(q, dtype=float)
        if not (self.snap_touches and self.in_contact(q)):
            return q
        T_base_tool = self.robot.fk(q) @ self.T_flange_tool
        T_target = transform_from_rotation_translation(T_base_tool[:3, :3], self.spike_tip_base)
        result = self.solve_tool_pose(T_target, q)
        return np.array(result.q, dtype=float) if result.success else q

    def solve_tool_pose(self, T_base_tool: ArrayLike, q_seed: ArrayLike) -> IKResult:
        """Joints that put the true tool frame at ``T_base_tool`` (4, 4) mm, by IK from ``q_seed``.

        What the simulator (never the trainee) uses to demonstrate a procedure: touches of
        the spike from chosen orientations, orientation poses with the tool lined up.
        """
        return solve_ik(
            self.robot,
            np.asarray(T_base_tool, dtype=float),
            np.asarray(q_seed, dtype=float),
            T_flange_tool=self.T_flange_tool,
        )

    def with_truth(self, T_flange_tool: ArrayLike | None, spike_tip_base: ArrayLike | None) -> Cell:
        """The cell with another hidden tool (drawn as a pointer to its TCP) and/or spike.

        ``None`` keeps the current one. Used when a pose set carries its ``truth``.
        """
        cell = self
        if T_flange_tool is not None:
            T = np.array(T_flange_tool, dtype=float)
            cell = replace(cell, T_flange_tool=T, tool_geometry=ToolGeometry.pointer(T[:3, 3]))
        if spike_tip_base is not None:
            cell = replace(cell, spike_tip_base=np.array(spike_tip_base, dtype=float))
        return cell

    def with_robot(self, robot: Robot) -> Cell:
        """The same tool and spike on another robot, starting at its clipped zero pose."""
        home = np.clip(np.zeros(6), robot.q_min, robot.q_max)
        return replace(self, robot=robot, home_q=home)


def bent_pointer_tool() -> tuple[NDArray[np.float64], ToolGeometry]:
    """The default hidden tool: a bent pointer with its TCP at (15, -10, 160) mm.

    The tool's z axis points along the tilted nozzle (from the bend to the tip), its x axis is
    the flange x axis made perpendicular to it. Returns ``(T_flange_tool, geometry)``.
    """
    bend = np.array([0.0, 0.0, 100.0])
    tip = np.array([15.0, -10.0, 160.0])
    z_tool = (tip - bend) / np.linalg.norm(tip - bend)
    x_tool = np.array([1.0, 0.0, 0.0]) - z_tool[0] * z_tool
    x_tool /= np.linalg.norm(x_tool)
    R_flange_tool = np.column_stack([x_tool, np.cross(z_tool, x_tool), z_tool])
    R_flange_tool = Rotation.from_matrix(R_flange_tool).as_matrix()
    geometry = ToolGeometry(points_flange=np.array([[0.0, 0.0, 0.0], bend, tip]), radius_mm=6.0)
    return transform_from_rotation_translation(R_flange_tool, tip), geometry


#: Where the default cell's spike tip stands (mm, base frame of the Staubli RX90).
DEFAULT_SPIKE_TIP_BASE = (600.0, 100.0, 300.0)

#: The default cell's start joints (deg): tool tip about 60 mm above the spike.
DEFAULT_HOME_Q_DEG = (10.0, 55.0, -80.0, -5.0, -80.0, 10.0)


def default_cell() -> Cell:
    """The pendant's cell until exercises exist: Staubli RX90, bent pointer, spike in front."""
    T_flange_tool, geometry = bent_pointer_tool()
    return Cell(
        robot=load_robot("staubli-rx90"),
        T_flange_tool=T_flange_tool,
        tool_geometry=geometry,
        spike_tip_base=np.array(DEFAULT_SPIKE_TIP_BASE),
        home_q=np.radians(DEFAULT_HOME_Q_DEG),
    )

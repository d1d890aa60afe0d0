"""Error models of the simulated cell: what makes captured poses differ from the truth.

Three sources, each switched on by a non-zero magnitude (saved in exercises):

- **encoder noise**: each captured joint angle gets Gaussian noise of ``encoder_noise_deg``;
  the robot itself stays where it is, only what the controller records is off;
- **DH error**: the physical robot's DH table differs from the controller's nominal one by
  seeded Gaussian deviations of ``a`` and ``d`` (``dh_error_mm``) and of ``alpha`` and the joint
  ``offset`` (``dh_error_deg``). The tip physics use the real robot; the capture records joints,
  whose flange poses the solver computes with the nominal model;
- **jog error**: a touch stays wherever the trainee's jogging left the tip (within the 0.05 mm
  contact threshold, or farther for a careless touch), instead of being snapped onto the spike.

``seed`` makes the real robot reproducible; the session draws the encoder noise from its own
generator seeded from it.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, replace
from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

from tcfgui.core.dh import Robot
from tcfgui.core.errors import InputError
from tcfgui.core.fileio import check_finite_number, check_known_fields, describe_value

FIELDS = ("encoder_noise_deg", "dh_error_mm", "dh_error_deg", "jog_error", "seed")


@dataclass(frozen=True)
class ErrorModel:
    """Which errors the simulated cell adds, and how large (module docstring).

    Attributes
    ----------
    encoder_noise_deg : float
        Standard deviation (deg) of the noise added to each captured joint; 0 = off.
    dh_error_mm : float
        Standard deviation (mm) of the real robot's ``a`` and ``d`` deviations; 0 = off.
    dh_error_deg : float
        Standard deviation (deg) of its ``alpha`` and joint ``offset`` deviations; 0 = off.
    jog_error : bool
        True: a touch is recorded where the jog left the tip (no snap onto the spike).
    seed : int
        Seed of the real robot's deviations and of the session's encoder noise.
    """

    encoder_noise_deg: float = 0.0
    dh_error_mm: float = 0.0
    dh_error_deg: float = 0.0
    jog_error: bool = False
    seed: int = 0

    def __post_init__(self) -> None:
        for key in ("encoder_noise_deg", "dh_error_mm", "dh_error_deg"):
            value = getattr(self, key)
            if not (math.isfinite(value) and value >= 0.0):
                raise InputError(
                    f"error model: {key}: expected a number >= 0, got {describe_value(value)}"
                )

    @property
    def has_dh_error(self) -> bool:
        """True when the real robot differs from the nominal one."""
        return self.dh_error_mm > 0.0 or self.dh_error_deg > 0.0

    def real_robot(self, nominal: Robot) -> Robot:
        """The physical robot: ``nominal`` with seeded DH deviations (``nominal`` itself if none).

        The same seed and magnitudes give the same robot. Joint limits and signs are kept.
        """
        if not self.has_dh_error:
            return nominal
        rng = np.random.default_rng([self.seed, 0])
        deviation = rng.standard_normal((len(nominal.joints), 4))
        mm, rad = self.dh_error_mm, math.radians(self.dh_error_deg)
        joints = tuple(
            replace(
                joint,
                a=joint.a + mm * da,
                d=joint.d + mm * dd,
                alpha=joint.alpha + rad * dalpha,
                offset=joint.offset + rad * doffset,
            )
            for joint, (da, dd, dalpha, doffset) in zip(nominal.joints, deviation, strict=True)
        )
        return replace(nominal, joints=joints, title=f"{nominal.title} (real, uncalibrated)")

    def record_joints(self, q: ArrayLike, rng: np.random.Generator) -> NDArray[np.float64]:
        """What the controller stores for a capture at joints ``q`` (..., 6) rad.

        ``q`` plus Gaussian noise of ``encoder_noise_deg`` per joint, drawn from ``rng``;
        a copy of ``q`` when the noise is off (``rng`` is then not used).
        """
        q = np.array(q, dtype=float)
        if self.encoder_noise_deg == 0.0:
            return q
        return q + rng.normal(0.0, math.radians(self.encoder_noise_deg), q.shape)

    def describe(self) -> list[str]:
        """Plain-words lines: which errors are on and what each does to the residuals."""
        lines = []
        if self.encoder_noise_deg > 0.0:
            lines.append(
                f"Encoder noise {self.encoder_noise_deg:g}° per joint: every captured joint angle "
                "is slightly off, so the touches scatter; the residuals show it (more poses "
                "average it out)."
            )
        if self.has_dh_error:
            lines.append(
                f"Uncalibrated robot (DH errors of about {self.dh_error_mm:g} mm and "
                f"{self.dh_error_deg:g}°): the controller computes the flange poses with its "
                "nominal model, so the identified tool absorbs part of the robot's error. The "
                "residuals show only part of it: a tool can look consistent and still be wrong."
            )
        if self.jog_error:
            lines.append(
                "Jog error: each touch is recorded where your jogging left the tip, not exactly "
                "on the spike; the residuals show how closely you touched."
            )
        if not lines:
            lines.append(
                "No errors: the robot model is exact and touches are snapped onto the spike, so "
                "the residuals are zero and the solution is the true tool."
            )
        return lines

    def to_dict(self) -> dict:
        """The model as a JSON-ready document (read back by :meth:`from_dict`)."""
        return {
            "encoder_noise_deg": self.encoder_noise_deg,
            "dh_error_mm": self.dh_error_mm,
            "dh_error_deg": self.dh_error_deg,
            "jog_error": self.jog_error,
            "seed": self.seed,
        }

    @classmethod
    def from_dict(cls, doc: Any, where: str, error: type[InputError] = InputError) -> ErrorModel:
        """Read an error-model document; missing keys are off (0, false) and ``seed`` 0.

        Raises ``error`` (an :class:`InputError` subclass) naming ``where`` and the field.
        """
        if not isinstance(doc, dict):
            raise error(f"{where}: expected an object with {', '.join(FIELDS)}")
        check_known_fields(doc, FIELDS, where, error)
        values: dict[str, Any] = {}
        for key in ("encoder_noise_deg", "dh_error_mm", "dh_error_deg"):
            if key in doc:
                values[key] = check_finite_number(doc[key], f"{where}: {key}", error)
                if values[key] < 0.0:
                    raise error(
                        f"{where}: {key}: expected a number >= 0, got {describe_value(doc[key])}"
                    )
        if "jog_error" in doc:
            if not isinstance(doc["jog_error"], bool):
                raise error(
                    f"{where}: jog_error: expected true or false, got "
                    f"{describe_value(doc['jog_error'])}"
                )
            values["jog_error"] = doc["jog_error"]
        if "seed" in doc:
            seed = doc["seed"]
            if isinstance(seed, bool) or not isinstance(seed, int) or seed < 0:
                raise error(
                    f"{where}: seed: expected a whole number >= 0, got {describe_value(seed)}"
                )
            values["seed"] = seed
        return cls(**values)

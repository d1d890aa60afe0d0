"""Accuracy of the position methods against the Cramér-Rao bound (Monte Carlo).

Each trial draws N touch orientations around a random one, each turned by
Euler angles uniform in ±40°, redrawn until the diagnostics accept them; the
tool tip touches a fixed point and every flange position gets isotropic
Gaussian noise of σ = 0.3 mm per axis (the touch error). The bound for each
trial is the trace of the TCP block of ``σ² (AᵀA)⁻¹`` of the pivot system for the
true poses; the figure is ``sqrt(mean(|p̂ - p|² / bound))`` over the trials
(1 = efficient; normalising each trial keeps the few weakly conditioned draws
from dominating the Monte Carlo noise, about ±1 % here). A second run puts
one 10 mm blunder (random direction) among 8 touches and compares each
method's error with the clean bound.

``python -m benchmarks.accuracy`` prints the table (about 20 s).
"""

from __future__ import annotations

import sys
import time

import numpy as np
from scipy.spatial.transform import Rotation

from benchmarks.report import print_rows
from tcfgui.core.diagnostics import check_position_poses, tcp_information
from tcfgui.core.errors import DegeneratePoseSetError
from tcfgui.core.position import METHODS, solve_position
from tcfgui.core.transforms import transform_from_rotation_translation

SEED = 0
TRIALS = 3000
ROBUST_TRIALS = 500  # robust tries many three-pose subsets per solve; fewer trials suffice
SIGMA_MM = 0.3
SPREAD_DEG = 40.0
POSE_COUNTS = (4, 6, 8, 16)
BLUNDER_MM = 10.0
BLUNDER_POSES = 8
P_TRUE = np.array([15.0, -10.0, 160.0])
X_TRUE = np.array([600.0, 100.0, 200.0])
TARGETS = {
    "pivot": ("<= 1.02", lambda v: v <= 1.02),
    "paper": ("about 1.1-1.8 (expected worse)", lambda v: 1.02 < v <= 1.9),
    "robust": ("<= 1.1 (near pivot on clean touches)", lambda v: v <= 1.1),
}


def _touch_orientations(rng: np.random.Generator, n: int) -> np.ndarray:
    """n flange orientations the diagnostics accept (redrawn until they do)."""
    while True:
        R0 = Rotation.random(random_state=rng)
        angles_deg = rng.uniform(-SPREAD_DEG, SPREAD_DEG, (n, 3))
        turns = Rotation.from_euler("xyz", angles_deg, degrees=True)
        R = (R0 * turns).as_matrix()
        try:
            check_position_poses(transform_from_rotation_translation(R, X_TRUE - R @ P_TRUE))
        except DegeneratePoseSetError:
            continue
        return R


def _trial(rng: np.random.Generator, n: int, blunder: bool):
    """Noisy touch poses and their TCP bound (mm²)."""
    R = _touch_orientations(rng, n)
    e = X_TRUE - R @ P_TRUE + SIGMA_MM * rng.normal(size=(n, 3))
    if blunder:
        direction = rng.normal(size=3)
        e[rng.integers(n)] += BLUNDER_MM * direction / np.linalg.norm(direction)
    lam, _ = tcp_information(R)
    return transform_from_rotation_translation(R, e), SIGMA_MM**2 * np.sum(1.0 / lam)


def efficiency(n: int, methods, trials: int, blunder: bool = False, seed: int = SEED) -> dict:
    """RMSE / sqrt(mean bound) of each method over ``trials`` Monte Carlo trials."""
    rng = np.random.default_rng(seed)
    normalised = dict.fromkeys(methods, 0.0)
    for _ in range(trials):
        T, crlb = _trial(rng, n, blunder)
        for method in methods:
            error2 = np.sum((solve_position(T, method).tcp_mm - P_TRUE) ** 2)
            normalised[method] += error2 / crlb
    return {method: float(np.sqrt(normalised[method] / trials)) for method in methods}


def run() -> list[dict]:
    """Rows ``figure, value, unit, target, met`` for every method and pose count."""
    rows = []
    for n in POSE_COUNTS:
        ratios = efficiency(n, ("pivot", "paper"), TRIALS)
        ratios.update(efficiency(n, ("robust",), ROBUST_TRIALS))
        for method in METHODS:
            target, check = TARGETS[method]
            trials = ROBUST_TRIALS if method == "robust" else TRIALS
            rows.append(
                {
                    "figure": f"RMSE/CRLB {method}, N = {n} ({trials} trials)",
                    "value": ratios[method],
                    "unit": "",
                    "target": target,
                    "met": bool(check(ratios[method])),
                }
            )
    ratios = efficiency(BLUNDER_POSES, METHODS, ROBUST_TRIALS, blunder=True)
    for method in METHODS:
        robust = method == "robust"
        rows.append(
            {
                "figure": f"error/clean CRLB, one {BLUNDER_MM:g} mm blunder in "
                f"{BLUNDER_POSES} touches, {method}",
                "value": ratios[method],
                "unit": "",
                "target": "<= 1.5" if robust else "> 1.5 (fails)",
                "met": bool(ratios[method] <= 1.5 if robust else ratios[method] > 1.5),
            }
        )
    return rows


def main() -> int:
    start = time.perf_counter()
    print_rows(run())
    print(f"σ = {SIGMA_MM} mm, ±{SPREAD_DEG:g}° spread, seed {SEED}, "
          f"{time.perf_counter() - start:.1f} s")  # fmt: skip
    return 0


if __name__ == "__main__":
    sys.exit(main())

"""Speed of the position solve for 10^5 touch poses.

Times :func:`tcfgui.core.position.solve_position` with the default ``pivot``
method, everything included (input checks, diagnostics, solve, covariance,
residuals, leave-one-out shifts), median of a few repeats; then its fit alone
(solve, covariance, residuals, leave-one-out shifts, no checks), and a naive
``np.linalg.lstsq`` of the dense 3N x 6 system ``[R_i -I][p; X] = -e_i`` in
the same process (solution only; the dense matrix is built outside the timing).

``python -m benchmarks.solver_speed`` prints the table.
"""

from __future__ import annotations

import statistics
import sys
import time

import numpy as np
from scipy.spatial.transform import Rotation

from benchmarks.report import print_rows
from tcfgui.core.position import _fit_pivot, solve_position
from tcfgui.core.transforms import transform_from_rotation_translation

POSES = 100_000
REPEATS = 7
NAIVE_REPEATS = 3
TARGET_MS = 50.0
SIGMA_MM = 0.3


def _poses(rng: np.random.Generator) -> np.ndarray:
    R = Rotation.random(POSES, random_state=rng).as_matrix()
    e = np.array([600.0, 100.0, 200.0]) - R @ np.array([15.0, -10.0, 160.0])
    return transform_from_rotation_translation(R, e + SIGMA_MM * rng.normal(size=e.shape))


def _median_ms(function, repeats: int) -> tuple[float, object]:
    result = function()  # warm-up
    samples = []
    for _ in range(repeats):
        start = time.perf_counter()
        result = function()
        samples.append(time.perf_counter() - start)
    return 1e3 * statistics.median(samples), result


def run() -> list[dict]:
    """Rows ``figure, value, unit, target, met``."""
    T = _poses(np.random.default_rng(0))
    pivot_ms, result = _median_ms(lambda: solve_position(T), REPEATS)
    R, e = np.ascontiguousarray(T[:, :3, :3]), np.ascontiguousarray(T[:, :3, 3])
    fit_ms, _ = _median_ms(lambda: _fit_pivot(R, e), REPEATS)
    A = np.concatenate([R, np.broadcast_to(-np.eye(3), R.shape)], axis=2).reshape(3 * POSES, 6)
    b = -e.reshape(-1)
    naive_ms, naive = _median_ms(lambda: np.linalg.lstsq(A, b, rcond=None)[0], NAIVE_REPEATS)
    agreement = float(np.max(np.abs(naive[:3] - result.tcp_mm)))
    return [
        {
            "figure": f"pivot solve_position, N = {POSES:,} poses (median of {REPEATS})",
            "value": pivot_ms,
            "unit": "ms",
            "target": f"<= {TARGET_MS:g} ms",
            "met": pivot_ms <= TARGET_MS,
        },
        {
            "figure": "of which the pivot fit (solve, covariance, residuals, leave-one-out)",
            "value": fit_ms,
            "unit": "ms",
            "target": "",
            "met": None,
        },
        {
            "figure": "naive dense 3N x 6 np.linalg.lstsq (solution only) / pivot fit",
            "value": naive_ms / fit_ms,
            "unit": f"x (lstsq {naive_ms:.1f} ms)",
            "target": "> 1",
            "met": naive_ms > fit_ms,
        },
        {
            "figure": "naive dense lstsq / whole solve_position (which also checks and diagnoses)",
            "value": naive_ms / pivot_ms,
            "unit": "x",
            "target": "",
            "met": None,
        },
        {
            "figure": "TCP difference, pivot vs dense lstsq",
            "value": agreement,
            "unit": "mm",
            "target": "<= 1e-9 mm",
            "met": agreement <= 1e-9,
        },
    ]


def main() -> int:
    print_rows(run())
    return 0


if __name__ == "__main__":
    sys.exit(main())

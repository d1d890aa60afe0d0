"""Kinematics speed: batched FK, Jacobian, one Cartesian jog step, full-pose IK.

Run ``python -m benchmarks.kinematics``. Figures are measured on the paper's Staubli in this
process, on one core (numpy's elementwise operations do not use threads). The naive
reference composes six 4x4 ``np.matmul`` products per configuration in a Python loop.
"""

from __future__ import annotations

import math
import statistics
import time

import numpy as np

from benchmarks.report import print_rows, row
from tcfgui.core.ik import jog_cartesian, solve_ik
from tcfgui.core.robot_io import load_robot

N_BATCH = 100_000
FK_TARGET_PER_S = 2e6
JOG_TARGET_MS = 0.2


def _best_time(function, repeat: int = 5) -> float:
    """Shortest wall time (s) of ``repeat`` calls."""
    best = math.inf
    for _ in range(repeat):
        start = time.perf_counter()
        function()
        best = min(best, time.perf_counter() - start)
    return best


def _naive_fk(robot, q_all: np.ndarray) -> np.ndarray:
    """Per-configuration chain of 4x4 matmuls (standard DH), the reference for the speed-up."""
    out = np.empty((len(q_all), 4, 4))
    base = np.eye(4) if robot.base is None else robot.base
    for k, q in enumerate(q_all):
        T = base
        for joint, value in zip(robot.joints, q, strict=True):
            theta = joint.sign * value + joint.offset
            ct, st = math.cos(theta), math.sin(theta)
            ca, sa = math.cos(joint.alpha), math.sin(joint.alpha)
            A = np.array(
                [
                    [ct, -st * ca, st * sa, joint.a * ct],
                    [st, ct * ca, -ct * sa, joint.a * st],
                    [0.0, sa, ca, joint.d],
                    [0.0, 0.0, 0.0, 1.0],
                ]
            )
            T = T @ A
        out[k] = T
    return out


def _median_ms(function, calls: int) -> float:
    times = []
    for _ in range(calls):
        start = time.perf_counter()
        function()
        times.append(time.perf_counter() - start)
    return 1e3 * statistics.median(times)


def run() -> list[dict]:
    """Measure and return the figures (see module docstring)."""
    robot = load_robot("staubli-rx90")
    rng = np.random.default_rng(0)
    q_all = rng.uniform(robot.q_min, robot.q_max, (N_BATCH, 6))

    fk_rate = N_BATCH / _best_time(lambda: robot.fk(q_all))
    n_naive = 3000
    naive_rate = n_naive / _best_time(lambda: _naive_fk(robot, q_all[:n_naive]), repeat=3)
    if not np.allclose(_naive_fk(robot, q_all[:5]), robot.fk(q_all[:5]), atol=1e-9):
        raise RuntimeError("the naive reference chain disagrees with Robot.fk")
    jac_batch_ms = 1e3 * _best_time(lambda: robot.jacobian(q_all, [0, 0, 100]))
    q = np.radians([10, 30, 40, 20, 50, -30])
    jac_single_us = 1e3 * _median_ms(lambda: robot.jacobian(q, [0, 0, 100]), 2000)

    tool = np.eye(4)
    tool[:3, 3] = [0, 20, 150]
    deltas = [
        np.array([1.0, 0, 0, 0, 0, 0]),
        np.array([0, 0, 0, 0, 0, math.radians(0.5)]),
        np.array([0.5, -0.5, 0.2, math.radians(0.2), 0, math.radians(-0.2)]),
    ]
    state = {"q": q.copy(), "k": 0}

    def jog_once():
        delta = deltas[state["k"] % len(deltas)] * (1 if state["k"] % 6 < 3 else -1)
        state["q"] = jog_cartesian(robot, state["q"], delta, "tool", tool).q
        state["k"] += 1

    jog_ms = _median_ms(jog_once, 3000)

    targets = [robot.fk(qk) for qk in q_all[:200]]
    seeds = q_all[:200] + np.radians(rng.uniform(-10, 10, (200, 6)))
    ik_times, ik_ok = [], 0
    for target, seed in zip(targets, seeds, strict=True):
        start = time.perf_counter()
        ik_ok += solve_ik(robot, target, seed).success
        ik_times.append(time.perf_counter() - start)

    return [
        row(
            f"batched FK, {N_BATCH} configurations",
            fk_rate,
            "configurations/s",
            f">= {FK_TARGET_PER_S:.0e}",
            fk_rate >= FK_TARGET_PER_S,
        ),
        row("naive per-configuration np.matmul FK", naive_rate, "configurations/s"),
        row("batched FK speed-up over the naive chain", fk_rate / naive_rate, "x"),
        row(f"batched Jacobian, {N_BATCH} configurations", jac_batch_ms, "ms"),
        row("Jacobian, one configuration (median)", jac_single_us, "µs"),
        row(
            "Cartesian jog step, one (median)",
            jog_ms,
            "ms",
            f"<= {JOG_TARGET_MS} ms",
            jog_ms <= JOG_TARGET_MS,
        ),
        row("full-pose IK from a ±10° seed (median)", 1e3 * statistics.median(ik_times), "ms"),
        row("full-pose IK success from ±10° seeds", 100.0 * ik_ok / len(targets), "%"),
    ]


def main() -> int:
    print_rows(run())
    return 0


if __name__ == "__main__":
    raise SystemExit(main())

"""Benchmark: building the 25-DOF beam model and its modes, against the bare eigensolvers.

Run: ``python benchmarks/bench_modes.py``. Prints the median of repeated calls of

- ``undamped_modes(build_model(params))`` against a bare ``scipy.linalg.eigh(K, M)`` on the same
  matrices;
- ``damped_modes(build_model(params))`` against a bare ``numpy.linalg.eig(A)`` on the same state
  matrix;
- the mode names (``.labels``), which are computed on first access, reported separately.

The target (issue 2): each whole call within 3x of the bare eigensolver.
"""

from __future__ import annotations

import os

# The dense problems here (25 DOF, 50 states) are too small to gain from BLAS threads; on a small
# shared machine the threads only contend (seen here: 2 cores, 2x slower threaded). Every
# contender in this script runs under the same setting, so the ratios compare algorithms. Set the
# variable yourself to override.
for _var in ("OPENBLAS_NUM_THREADS", "OMP_NUM_THREADS", "MKL_NUM_THREADS"):
    os.environ.setdefault(_var, "1")

import timeit

import numpy as np
import scipy.linalg

from coach_model import build_model, damped_modes, presets, undamped_modes
from coach_model.modal import state_matrix

REPEATS = 21


def interleaved_medians(calls: dict, number: int) -> dict:
    """Median over ``REPEATS`` rounds of the mean time of ``number`` calls of each [s].

    Every round times every call once, so that a drifting machine load falls on all alike.
    """
    times = {name: [] for name in calls}
    for _ in range(REPEATS):
        for name, func in calls.items():
            times[name].append(timeit.timeit(func, number=number) / number)
    return {name: float(np.median(values)) for name, values in times.items()}


def main() -> None:
    params = presets.modern_coach()
    model = build_model(params)
    assert model.n_dof == 25
    A = state_matrix(model)

    t = interleaved_medians({
        "build": lambda: build_model(params),
        "eigh": lambda: scipy.linalg.eigh(model.K, model.M),
        "undamped": lambda: undamped_modes(build_model(params)),
        "labels": lambda: undamped_modes(build_model(params)).labels,
    }, 300)
    t.update(interleaved_medians({
        "eig": lambda: np.linalg.eig(A),
        "damped": lambda: damped_modes(build_model(params)),
    }, 100))
    rows = [
        ("build_model (25 DOF)", t["build"], None, None),
        ("bare scipy.linalg.eigh(K, M)", t["eigh"], None, None),
        ("build_model + undamped_modes", t["undamped"], t["eigh"], 3.0),
        ("  ... + mode labels", t["labels"], t["eigh"], None),
        ("bare numpy.linalg.eig(A), 50 states", t["eig"], None, None),
        ("build_model + damped_modes", t["damped"], t["eig"], 3.0),
    ]

    print(f"{'call':<40} {'median':>12} {'ratio to bare':>14} {'target':>8}")
    for name, seconds, peer, target in rows:
        ratio = f"{seconds / peer:.2f}x" if peer else ""
        goal = f"<= {target:g}x" if target else ""
        print(f"{name:<40} {seconds * 1e6:>9.1f} us {ratio:>14} {goal:>8}")


if __name__ == "__main__":
    main()

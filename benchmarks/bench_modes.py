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

REPEATS = 15


def median_seconds(func, number: int) -> float:
    """Median over ``REPEATS`` runs of the mean time of ``number`` calls [s]."""
    runs = timeit.repeat(func, number=number, repeat=REPEATS)
    return float(np.median(runs)) / number


def main() -> None:
    params = presets.modern_coach()
    model = build_model(params)
    assert model.n_dof == 25
    A = state_matrix(model)

    rows = []
    t_build = median_seconds(lambda: build_model(params), 2000)
    t_eigh = median_seconds(lambda: scipy.linalg.eigh(model.K, model.M), 1000)
    t_undamped = median_seconds(lambda: undamped_modes(build_model(params)), 1000)
    t_labels = median_seconds(lambda: undamped_modes(build_model(params)).labels, 200)
    t_eig = median_seconds(lambda: np.linalg.eig(A), 300)
    t_damped = median_seconds(lambda: damped_modes(build_model(params)), 300)
    rows.append(("build_model (25 DOF)", t_build, None, None))
    rows.append(("bare scipy.linalg.eigh(K, M)", t_eigh, None, None))
    rows.append(("build_model + undamped_modes", t_undamped, t_eigh, 3.0))
    rows.append(("  ... + mode labels", t_labels, t_eigh, None))
    rows.append(("bare numpy.linalg.eig(A), 50 states", t_eig, None, None))
    rows.append(("build_model + damped_modes", t_damped, t_eig, 3.0))

    print(f"{'call':<40} {'median':>12} {'ratio to bare':>14} {'target':>8}")
    for name, seconds, peer, target in rows:
        ratio = f"{seconds / peer:.2f}x" if peer else ""
        goal = f"<= {target:g}x" if target else ""
        print(f"{name:<40} {seconds * 1e6:>9.1f} us {ratio:>14} {goal:>8}")


if __name__ == "__main__":
    main()

"""Benchmark: modes of a 500-element beam body (1003 DOF, 2006 states) against the bare solvers.

Run: ``python benchmarks/bench_large_mesh.py [REPEATS]``. Prints the median over REPEATS rounds
(default 5) of one call each of

- ``build_model(params, body="beam", n_elements=500)``;
- ``undamped_modes(model)`` and its mode names (``.labels``, with the resolution flags), against
  a bare ``scipy.linalg.eigh(K, M)`` on the same matrices;
- ``damped_modes(model)`` and its names (paired with the undamped modes by MAC), against a bare
  ``numpy.linalg.eig(A)`` on the same state matrix;
- a bare ``numpy.linalg.inv`` of the eigenvector matrix (what ``DampedModes.left_shapes``, used
  by the response functions, costs on top).

Every round times every contender once, so that a drifting machine load (this is a small shared
machine) falls on all alike; the ratios are taken within the same run. Unlike the small-model
benchmarks, the BLAS threads are left as the environment sets them: at 1003 DOF the eigensolvers
do gain from them, and this is what a user of ``coach-model modes --elements 500`` gets.
"""

from __future__ import annotations

import sys
import time

import numpy as np
import scipy.linalg

from coach_model import build_model, presets
from coach_model.modal import damped_modes, state_matrix, undamped_modes

N_ELEMENTS = 500


def _timed(func) -> float:
    start = time.perf_counter()
    func()
    return time.perf_counter() - start


def interleaved_medians(calls: dict, repeats: int) -> dict:
    """Median over ``repeats`` rounds of the time of one call of each contender [s]."""
    times = {name: [] for name in calls}
    for _ in range(repeats):
        for name, func in calls.items():
            times[name].append(_timed(func))
    return {name: float(np.median(values)) for name, values in times.items()}


def main(repeats: int = 5) -> None:
    params = presets.modern_coach()
    model = build_model(params, body="beam", n_elements=N_ELEMENTS)
    A = state_matrix(model)
    vectors = np.linalg.eig(A)[1]

    def names_undamped():
        return undamped_modes(model).labels

    def names_damped():
        return damped_modes(model).labels

    t = interleaved_medians({
        "build": lambda: build_model(params, body="beam", n_elements=N_ELEMENTS),
        "eigh": lambda: scipy.linalg.eigh(model.K, model.M),
        "undamped": lambda: undamped_modes(model),
        "undamped+labels": names_undamped,
        "eig": lambda: np.linalg.eig(A),
        "damped": lambda: damped_modes(model),
        "damped+labels": names_damped,
        "inv": lambda: np.linalg.inv(vectors),
    }, repeats)
    rows = [
        (f"build_model ({model.n_dof} DOF)", t["build"], None),
        ("bare scipy.linalg.eigh(K, M)", t["eigh"], None),
        ("undamped_modes", t["undamped"], t["eigh"]),
        ("undamped_modes + labels", t["undamped+labels"], t["eigh"]),
        (f"bare numpy.linalg.eig(A), {2 * model.n_dof} states", t["eig"], None),
        ("damped_modes", t["damped"], t["eig"]),
        ("damped_modes + labels (+ undamped)", t["damped+labels"], t["eig"]),
        ("bare numpy.linalg.inv(vectors)", t["inv"], None),
    ]
    print(f"{'call':<40} {'median':>10} {'ratio to bare':>14}   ({repeats} rounds)")
    for name, seconds, peer in rows:
        ratio = f"{seconds / peer:.2f}x" if peer else ""
        print(f"{name:<40} {seconds:>8.3f} s {ratio:>14}")


if __name__ == "__main__":
    main(int(sys.argv[1]) if len(sys.argv) > 1 else 5)

"""Benchmark: building the 25-DOF beam model and its modes, against the bare eigensolvers.

Run: ``python benchmarks/bench_modes.py``. Prints the median of repeated calls of

- ``undamped_modes(build_model(params))`` against a bare ``scipy.linalg.eigh(K, M)`` on the same
  matrices;
- ``damped_modes(build_model(params))`` against a bare ``numpy.linalg.eig(A)`` on the same state
  matrix;
- the mode names (``.labels``), which are computed on first access, reported separately.

The target (issue 2): each whole call within 3x of the bare eigensolver.

The headline columns are measured as a user runs it: the environment as it is, BLAS threads as
numpy leaves them (nothing pinned by this script). The "pinned" columns, beside them and labelled,
repeat the same measurement in a separate process started with ``OPENBLAS_NUM_THREADS=1``
(``OMP_NUM_THREADS``, ``MKL_NUM_THREADS`` too), after the headline run; ``--no-pinned`` skips it.

Run: ``python benchmarks/bench_modes.py [--no-pinned]``
"""

from __future__ import annotations

import argparse
import json
import os
import subprocess
import sys
import timeit

import numpy as np
import scipy.linalg
from threadpoolctl import threadpool_info

from coach_model import build_model, damped_modes, presets, undamped_modes
from coach_model.modal import state_matrix

REPEATS = 21
PINNED_ENV = {"OPENBLAS_NUM_THREADS": "1", "OMP_NUM_THREADS": "1", "MKL_NUM_THREADS": "1"}


def interleaved_medians(calls: dict, number: int) -> dict:
    """Median over ``REPEATS`` rounds of the mean time of ``number`` calls of each [s].

    Every round times every call once, so that a drifting machine load falls on all alike.
    """
    times = {name: [] for name in calls}
    for _ in range(REPEATS):
        for name, func in calls.items():
            times[name].append(timeit.timeit(func, number=number) / number)
    return {name: float(np.median(values)) for name, values in times.items()}


def blas_threads() -> str:
    """The BLAS libraries' thread counts now, e.g. ``'openblas 2, openblas 2'``."""
    return ", ".join(f"{i['internal_api']} {i['num_threads']}" for i in threadpool_info()
                     if i["user_api"] == "blas") or "none found"


def measure() -> dict[str, float]:
    """Median [s] of each call, in this process's environment."""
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
    return t


def pinned_medians() -> dict:
    """The same medians [s] from a new process started with BLAS pinned to one thread."""
    done = subprocess.run([sys.executable, __file__, "--json"], env={**os.environ, **PINNED_ENV},
                          check=True, capture_output=True, text=True)
    return json.loads(done.stdout.splitlines()[-1])


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--no-pinned", action="store_true", help="skip the pinned columns")
    parser.add_argument("--json", action="store_true", help=argparse.SUPPRESS)  # the child
    args = parser.parse_args()
    if args.json:
        print(json.dumps({**measure(), "threads": blas_threads()}))
        return
    threads = blas_threads()
    t = measure()
    pinned = None if args.no_pinned else pinned_medians()
    rows = [
        ("build_model (25 DOF)", "build", None, None),
        ("bare scipy.linalg.eigh(K, M)", "eigh", None, None),
        ("build_model + undamped_modes", "undamped", "eigh", 3.0),
        ("  ... + mode labels", "labels", "eigh", None),
        ("bare numpy.linalg.eig(A), 50 states", "eig", None, None),
        ("build_model + damped_modes", "damped", "eig", 3.0),
    ]
    print(f"medians of {REPEATS} interleaved rounds; default: environment as is, BLAS threads "
          f"{threads}")
    if pinned:
        print(f"pinned: OPENBLAS_NUM_THREADS=1, separate process run after (BLAS threads "
              f"{pinned['threads']})")
    print(f"{'call':<40} {'default':>12} {'ratio to bare':>14}"
          + (f" {'pinned':>12} {'ratio':>8}" if pinned else "") + f" {'target':>8}")
    for name, key, peer, target in rows:
        ratio = f"{t[key] / t[peer]:.2f}x" if peer else ""
        line = f"{name:<40} {t[key] * 1e6:>9.1f} us {ratio:>14}"
        if pinned:
            pinned_ratio = f"{pinned[key] / pinned[peer]:.2f}x" if peer else ""
            line += f" {pinned[key] * 1e6:>9.1f} us {pinned_ratio:>8}"
        goal = f"<= {target:g}x" if target else ""
        print(f"{line} {goal:>8}")

if __name__ == "__main__":
    main()

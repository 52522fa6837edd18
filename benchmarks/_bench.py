"""Shared timing helpers of the benchmark scripts (interleaved medians, BLAS threads, pinned run).

Every script measures what a user gets: the environment as it is, BLAS threads as numpy leaves
them. A "pinned" figure, when shown, comes from a separate process started with
``OPENBLAS_NUM_THREADS=1`` and is labelled as such.
"""

from __future__ import annotations

import json
import os
import statistics
import subprocess
import sys
import time
from collections.abc import Callable

from threadpoolctl import threadpool_info

PINNED_ENV = {"OPENBLAS_NUM_THREADS": "1", "OMP_NUM_THREADS": "1", "MKL_NUM_THREADS": "1"}


def interleaved_medians(contenders: dict[str, Callable[[], object]], rounds: int
                        ) -> dict[str, float]:
    """Median wall time [ms] of each contender, timed in turn round after round (after one
    warm-up call each), so that a changing machine load falls on all alike."""
    times: dict[str, list[float]] = {name: [] for name in contenders}
    for func in contenders.values():
        func()
    for _ in range(rounds):
        for name, func in contenders.items():
            start = time.perf_counter()
            func()
            times[name].append(time.perf_counter() - start)
    return {name: 1e3 * statistics.median(values) for name, values in times.items()}


def blas_threads() -> str:
    """The BLAS libraries' thread counts now, e.g. ``'openblas 2, openblas 2'``."""
    return ", ".join(f"{i['internal_api']} {i['num_threads']}" for i in threadpool_info()
                     if i["user_api"] == "blas") or "none found"


def pinned_medians(script: str) -> dict:
    """The medians [ms] printed as JSON by ``script --json`` in a process pinned to one thread."""
    done = subprocess.run([sys.executable, script, "--json"], env={**os.environ, **PINNED_ENV},
                          check=True, capture_output=True, text=True)
    return json.loads(done.stdout.splitlines()[-1])

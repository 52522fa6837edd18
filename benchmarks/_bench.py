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


def interleaved_times(contenders: dict[str, Callable[[], object]], rounds: int, *,
                      calls_per_round: int = 1) -> dict[str, list[list[float]]]:
    """Wall times [ms] of each contender, timed in turn round after round (after one warm-up
    call each), so that a changing machine load falls on all alike.

    With ``calls_per_round = k`` each contender runs k times in a row in every round; the result
    holds, per contender, one list of k times per round (the first of each list is the call
    made right after the previous contender's).
    """
    times: dict[str, list[list[float]]] = {name: [] for name in contenders}
    for func in contenders.values():
        func()
    for _ in range(rounds):
        for name, func in contenders.items():
            block = []
            for _ in range(calls_per_round):
                start = time.perf_counter()
                func()
                block.append(1e3 * (time.perf_counter() - start))
            times[name].append(block)
    return times


def interleaved_medians(contenders: dict[str, Callable[[], object]], rounds: int, *,
                        calls_per_round: int = 1) -> dict[str, float]:
    """Median wall time [ms] of each contender over every call of :func:`interleaved_times`."""
    times = interleaved_times(contenders, rounds, calls_per_round=calls_per_round)
    return {name: statistics.median(t for block in blocks for t in block)
            for name, blocks in times.items()}


def blas_threads() -> str:
    """The BLAS libraries' thread counts now, e.g. ``'openblas 2, openblas 2'``."""
    return ", ".join(f"{i['internal_api']} {i['num_threads']}" for i in threadpool_info()
                     if i["user_api"] == "blas") or "none found"


def pinned_medians(script: str) -> dict:
    """The medians [ms] printed as JSON by ``script --json`` in a process pinned to one thread."""
    done = subprocess.run([sys.executable, script, "--json"], env={**os.environ, **PINNED_ENV},
                          check=True, capture_output=True, text=True)
    return json.loads(done.stdout.splitlines()[-1])

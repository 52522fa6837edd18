"""Benchmark: suspension optimisation of the preset coach (German low, 44.4 m/s).

Timed: ``optimise`` over the secondary stiffness (3e5 to 3e6 N/m) and damping (1e4 to 2e5
N s/m) with the default constraints, popsize and maxiter (global search + polish + the final
design check); the one-variable case with an active travel limit; one design evaluation of the
inner loop (model, damped modes, one random response) against the public ``design_check`` of
the same design. Target: the two-variable case in a few seconds. The environment as it is.

Run: ``python benchmarks/bench_optimise.py``
"""

from __future__ import annotations

import json
import time

import numpy as np
from _bench import blas_threads, interleaved_medians

from coach_model import presets
from coach_model.design import design_check
from coach_model.optimise import optimise
from coach_model.optimise._evaluate import Evaluator
from coach_model.track import track_spectrum


def main() -> None:
    coach = presets.modern_coach()
    two = {"secondary_stiffness": (3e5, 3e6), "secondary_damping": (1e4, 2e5)}
    runs = {}
    for name, kwargs in {
        "2 variables, default constraints": {"variables": two},
        "1 variable, travel <= 5 mm": {"variables": {"secondary_damping": (2e4, 2e5)},
                                       "constraints": {"secondary_travel": 0.005}},
    }.items():
        times = []
        for _ in range(3):
            start = time.perf_counter()
            result = optimise(coach, **kwargs)
            times.append(time.perf_counter() - start)
        runs[name] = {"median_s": float(np.median(times)),
                      "n_evaluations": result.n_evaluations,
                      "ms_per_evaluation": 1e3 * float(np.median(times)) / result.n_evaluations,
                      "variables": result.variables, "value": result.value,
                      "baseline_value": result.baseline_value, "active": list(result.active),
                      "at_bounds": list(result.at_bounds)}
    evaluator = Evaluator(coach, tuple(two), objective="n_mv_z", aggregate="worst",
                          places=("floor over pivot 1", "floor at centre", "floor over pivot 2"),
                          constraints={"first_bending": 10.0, "secondary_travel": 0.04,
                                       "primary_travel": 0.02, "wheel_load_ratio": 0.6},
                          spectra=[track_spectrum("german_low")], speeds=(44.4,), body="beam",
                          n_elements=7, seat=True, cache_size=1)
    rng = np.random.default_rng(0)

    def one() -> None:
        evaluator(np.array([7e5, 3e4]) * (1.0 + 1e-6 * rng.random()))  # never a cache hit

    per = interleaved_medians({"inner evaluation": one,
                               "design_check": lambda: design_check(coach)}, rounds=30)
    print(json.dumps({"blas": blas_threads(), "runs": runs, "single_ms": per}, indent=2))


if __name__ == "__main__":
    main()

"""Benchmark: every comfort index of the 25-DOF coach at one speed, as a notebook slider does.

Timed: ``ride_comfort`` with modes computed inside (``build_model`` too): the floor over both
pivots and at the centre, the seat, and a 51-point profile along the body; all six measures
(r.m.s., a_w Wb and Wk, N_MV,z estimates, Sperling Wz). Target: < 10 ms (median). Peers in the
same run: the same model's ``random_response`` of the four standard outputs (the response the
indices need, at its smallest), and the loop a user would write without the package's batching:
the pure-array index functions (``coach_model.comfort.weighted_rms_from_psd`` ...) called output
by output on the same PSD. Interleaved rounds, medians; the environment as it is (nothing pinned
by this script); ``--no-pinned`` skips the labelled pinned column.

Run: ``python benchmarks/bench_comfort.py [--no-pinned]``
"""

from __future__ import annotations

import argparse
import json

from _bench import blas_threads, interleaved_medians, pinned_medians

from coach_model import build_model, presets
from coach_model.comfort import (
    mean_comfort_vertical_from_psd,
    ride_comfort,
    sperling_from_psd,
    weighted_rms_from_psd,
)
from coach_model.response import random_response
from coach_model.track import track_spectrum

SPEED = 44.4  # [m/s], 160 km/h
ROUNDS = 25
TRACKS = ("german_low", "FRA4")


def measure() -> dict[str, float]:
    """Median [ms] of each row, in this process's environment."""
    params = presets.modern_coach()
    comfort = ride_comfort(build_model(params), "german_low", speed=SPEED)
    f, psd = comfort.frequencies_hz, comfort.psd_per_hz

    def loop_over_outputs():
        for k in range(psd.shape[1]):
            g = psd[:, k]
            weighted_rms_from_psd(f, g, weighting="Wb")
            weighted_rms_from_psd(f, g, weighting="Wk")
            mean_comfort_vertical_from_psd(f, g, method="gaussian_p95")
            sperling_from_psd(f, g)

    contenders = {f"comfort {t}": (lambda t=t: ride_comfort(build_model(params), t, speed=SPEED))
                  for t in TRACKS}
    contenders["random_response, 4 outputs"] = lambda: random_response(
        build_model(params), track_spectrum("german_low"), speed=SPEED)
    contenders["index functions per output (4 outputs)"] = loop_over_outputs
    return interleaved_medians(contenders, ROUNDS)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--no-pinned", action="store_true", help="skip the pinned column")
    parser.add_argument("--json", action="store_true", help=argparse.SUPPRESS)  # the child
    args = parser.parse_args()
    if args.json:
        print(json.dumps(measure()))
        return
    threads = blas_threads()
    t = measure()
    pinned = None if args.no_pinned else pinned_medians(__file__)
    print(f"ride comfort, 25-DOF beam coach at {SPEED} m/s: 4 standard places + 51-point "
          f"profile, 6 measures, model and modes inside; medians of {ROUNDS} interleaved rounds "
          "(target < 10 ms)")
    print(f"default: environment as is, BLAS threads {threads}")
    if pinned:
        print("pinned: OPENBLAS_NUM_THREADS=1, separate process run after")
    print(f"{'call':<44}{'default [ms]':>13}" + (f"{'pinned [ms]':>13}" if pinned else ""))
    for key, value in t.items():
        print(f"{key:<44}{value:>13.3f}" + (f"{pinned[key]:>13.3f}" if pinned else ""))


if __name__ == "__main__":
    main()

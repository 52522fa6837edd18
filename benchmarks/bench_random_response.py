"""Benchmark: random response r.m.s. of the 25-DOF beam coach for one speed and one spectrum.

Timed: the whole ``random_response`` call (modes computed inside), for the exact method and
the thesis's modal method, on FRA class 4 at 30 m/s (coloured: quadrature on the automatic
grid) and on white-noise wheel-rail forces (exact residues). Peer for the white-noise force
case: the Lyapunov equation of the same first-order system (scipy.linalg.
solve_continuous_lyapunov), the textbook route a user would pick; plain, and with a diagonal
state scaling (needed for accuracy: the body's variances are 1e-8 of the axles'). For the
coloured case the accuracy of the automatic grid is shown against a dense 200001-point
trapezoid. Timed in interleaved rounds (every contender once per round), medians.

The headline column is measured as a user runs it: the environment as it is, BLAS threads as
numpy leaves them (nothing pinned by this script). The "pinned" column, beside it and labelled,
repeats the same measurement in a separate process started with ``OPENBLAS_NUM_THREADS=1``
(``OMP_NUM_THREADS``, ``MKL_NUM_THREADS`` too), after the headline run; ``--no-pinned`` skips it.

Run: ``python benchmarks/bench_random_response.py [--no-pinned]``
"""

from __future__ import annotations

import argparse
import json

import numpy as np
import scipy.linalg
from _bench import blas_threads, interleaved_medians, pinned_medians

from coach_model import build_model, presets
from coach_model.modal import state_matrix
from coach_model.response import output_set
from coach_model.response.frequency import frequency_response, wheel_force_input
from coach_model.response.random import random_response
from coach_model.track.spectra import FRASpectrum, WhiteNoiseSpectrum

SPEED = 30.0  # [m/s]
NAMES = ["body_acceleration@0", "body_acceleration@12.5", "body_acceleration@25",
         "seat_acceleration", "secondary_deflection_1"]
ROUNDS = 15


ROWS = [
    ("exact, FRA class 4 (coloured, quadrature)", "exact"),
    ("modal (thesis), FRA class 4", "modal"),
    ("exact, white-noise wheel forces (residues)", "white"),
    ("peer: scipy Lyapunov, white-noise wheel forces", "lyapunov"),
    ("peer: scipy Lyapunov, scaled states (accurate)", "lyapunov_scaled"),
]


def measure(model, fra, force) -> dict[str, float]:
    """Median [ms] of each row, in this process's environment."""
    return interleaved_medians({
        "exact": lambda: random_response(model, fra, outputs=NAMES, speed=SPEED),
        "modal": lambda: random_response(model, fra, outputs=NAMES, speed=SPEED,
                                         method="modal"),
        "white": lambda: random_response(model, force, outputs=NAMES, speed=SPEED),
        "lyapunov": lambda: lyapunov_force(model, force.level),
        "lyapunov_scaled": lambda: lyapunov_force(model, force.level, scaled=True),
    }, ROUNDS)


def lyapunov_force(model, level, *, scaled=False):
    """Mean squares by the Lyapunov equation (white, independent wheel forces)."""
    n = model.n_dof
    A = state_matrix(model)
    B = np.vstack([np.zeros((n, 4)), np.linalg.solve(model.M, wheel_force_input(model))])
    Q = np.pi * level * B @ B.T
    P = scipy.linalg.solve_continuous_lyapunov(A, -Q)
    if scaled:
        for _ in range(2):
            t = 1.0 / np.sqrt(np.abs(np.diag(P)))
            Ps = scipy.linalg.solve_continuous_lyapunov(t[:, None] * A / t[None, :],
                                                        -(t[:, None] * Q * t[None, :]))
            P = Ps / t[:, None] / t[None, :]
    rows = []
    for o in output_set(model, NAMES).outputs:
        d = o.dof_weights
        rows.append({0: np.concatenate([d, 0 * d]), 1: np.concatenate([0 * d, d]),
                     2: d @ A[n:]}[o.derivative])
    rows = np.array(rows)
    return np.einsum("oi,ij,oj->o", rows, P, rows)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--no-pinned", action="store_true", help="skip the pinned column")
    parser.add_argument("--json", action="store_true", help=argparse.SUPPRESS)  # the child
    args = parser.parse_args()
    model = build_model(presets.modern_coach())
    fra = FRASpectrum(4)
    force = WhiteNoiseSpectrum(1e4, kind="force")
    if args.json:
        print(json.dumps({**measure(model, fra, force), "threads": blas_threads()}))
        return

    exact = random_response(model, fra, outputs=NAMES, speed=SPEED)
    modal = random_response(model, fra, outputs=NAMES, speed=SPEED, method="modal")
    lo, hi = exact.band_hz
    fine = np.geomspace(lo, hi, 200001)
    H = frequency_response(model, fine, outputs=NAMES, speed=SPEED).values
    w = 2 * np.pi * fine
    dense = np.trapezoid(np.abs(H) ** 2 * fra.temporal_psd(w, speed=SPEED)[:, None], w, axis=0)

    threads = blas_threads()
    t = measure(model, fra, force)
    pinned = None if args.no_pinned else pinned_medians(__file__)
    print(f"random response: {model.n_dof}-DOF beam coach, {len(NAMES)} outputs, "
          f"{SPEED} m/s; medians of {ROUNDS} interleaved rounds (target < 5 ms)")
    print(f"default: environment as is, BLAS threads {threads}")
    if pinned:
        print(f"pinned: OPENBLAS_NUM_THREADS=1, separate process run after (BLAS threads "
              f"{pinned['threads']})")
    print(f"{'case':<50}{'default [ms]':>13}" + (f"{'pinned [ms]':>13}" if pinned else ""))
    for label, key in ROWS:
        print(f"{label:<50}{t[key]:>13.3f}" + (f"{pinned[key]:>13.3f}" if pinned else ""))
    print(f"automatic grid: {exact.frequencies_hz.size} points over {lo:.3g} to {hi:.4g} Hz")
    print("r.m.s., FRA 4 at 30 m/s:")
    print(f"{'output':<28}{'exact':>12}{'modal':>12}{'modal/exact-1':>15}{'grid vs dense':>15}")
    for k, name in enumerate(NAMES):
        print(f"{name:<28}{exact.rms[k]:>12.5g}{modal.rms[k]:>12.5g}"
              f"{modal.rms[k] / exact.rms[k] - 1:>15.2e}"
              f"{exact.mean_square[k] / dense[k] - 1:>15.2e}")
    white = random_response(model, force, outputs=NAMES, speed=SPEED)
    for scaled in (False, True):
        reference = lyapunov_force(model, force.level, scaled=scaled)
        label = "scaled" if scaled else "plain"
        print(f"white-noise forces, residues vs {label} Lyapunov (mean square, relative): "
              + ", ".join(f"{e:.1e}" for e in white.mean_square / reference - 1))
    print(f"modal coupling of the preset's damping (max |D_rs| / sqrt(D_rr D_ss)): "
          f"{modal.modal_coupling:.3f}")


if __name__ == "__main__":
    main()

"""Benchmark: random response r.m.s. of the 25-DOF beam coach for one speed and one spectrum.

Timed: the whole ``random_response`` call (modes computed inside), for the exact method and
the thesis's modal method, on FRA class 4 at 30 m/s (coloured: quadrature on the automatic
grid) and on white-noise wheel-rail forces (exact residues). Peer for the white-noise force
case: the Lyapunov equation of the same first-order system (scipy.linalg.
solve_continuous_lyapunov), the textbook route a user would pick; plain, and with a diagonal
state scaling (needed for accuracy: the body's variances are 1e-8 of the axles'). For the
coloured case the accuracy of the automatic grid is shown against a dense 200001-point
trapezoid. Medians of repeated runs, one run.

Run: ``/work/venv/bin/python benchmarks/bench_random_response.py``
"""

from __future__ import annotations

import os

# The dense problems here (25 DOF, 50 states) are too small to gain from BLAS threads; on a small
# shared machine the threads only contend (seen here: 2 cores, 2x slower threaded). Every
# contender in this script runs under the same setting, so the ratios compare algorithms. Set the
# variable yourself to override.
for _var in ("OPENBLAS_NUM_THREADS", "OMP_NUM_THREADS", "MKL_NUM_THREADS"):
    os.environ.setdefault(_var, "1")

import statistics
import timeit

import numpy as np
import scipy.linalg

from coach_model import build_model, presets
from coach_model.modal import state_matrix
from coach_model.response import output_set
from coach_model.response.frequency import frequency_response, wheel_force_input
from coach_model.response.random import random_response
from coach_model.track.spectra import FRASpectrum, WhiteNoiseSpectrum

SPEED = 30.0  # [m/s]
NAMES = ["body_acceleration@0", "body_acceleration@12.5", "body_acceleration@25",
         "seat_acceleration", "secondary_deflection_1"]
REPEATS = 15


def median_ms(function):
    function()
    return 1e3 * statistics.median(timeit.repeat(function, number=1, repeat=REPEATS))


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
    model = build_model(presets.modern_coach())
    fra = FRASpectrum(4)
    force = WhiteNoiseSpectrum(1e4, kind="force")

    exact = random_response(model, fra, NAMES, speed=SPEED)
    modal = random_response(model, fra, NAMES, speed=SPEED, method="modal")
    lo, hi = exact.band_hz
    fine = np.geomspace(lo, hi, 200001)
    H = frequency_response(model, fine, NAMES, speed=SPEED).values
    w = 2 * np.pi * fine
    dense = np.trapezoid(np.abs(H) ** 2 * fra.temporal_psd(w, speed=SPEED)[:, None], w, axis=0)

    rows = [
        ("exact, FRA class 4 (coloured, quadrature)",
         median_ms(lambda: random_response(model, fra, NAMES, speed=SPEED))),
        ("modal (thesis), FRA class 4",
         median_ms(lambda: random_response(model, fra, NAMES, speed=SPEED, method="modal"))),
        ("exact, white-noise wheel forces (residues)",
         median_ms(lambda: random_response(model, force, NAMES, speed=SPEED))),
        ("peer: scipy Lyapunov, white-noise wheel forces",
         median_ms(lambda: lyapunov_force(model, force.level))),
        ("peer: scipy Lyapunov, scaled states (accurate)",
         median_ms(lambda: lyapunov_force(model, force.level, scaled=True))),
    ]
    print(f"random response: {model.n_dof}-DOF beam coach, {len(NAMES)} outputs, "
          f"{SPEED} m/s; median of {REPEATS} runs (target < 5 ms)")
    print(f"{'case':<50}{'median [ms]':>12}")
    for label, t in rows:
        print(f"{label:<50}{t:>12.3f}")
    print(f"automatic grid: {exact.frequencies_hz.size} points over {lo:.3g} to {hi:.4g} Hz")
    print("r.m.s., FRA 4 at 30 m/s:")
    print(f"{'output':<28}{'exact':>12}{'modal':>12}{'modal/exact-1':>15}{'grid vs dense':>15}")
    for k, name in enumerate(NAMES):
        print(f"{name:<28}{exact.rms[k]:>12.5g}{modal.rms[k]:>12.5g}"
              f"{modal.rms[k] / exact.rms[k] - 1:>15.2e}"
              f"{exact.mean_square[k] / dense[k] - 1:>15.2e}")
    white = random_response(model, force, NAMES, speed=SPEED)
    for scaled in (False, True):
        reference = lyapunov_force(model, force.level, scaled=scaled)
        label = "scaled" if scaled else "plain"
        print(f"white-noise forces, residues vs {label} Lyapunov (mean square, relative): "
              + ", ".join(f"{e:.1e}" for e in white.mean_square / reference - 1))
    print(f"modal coupling of the preset's damping (max |D_rs| / sqrt(D_rr D_ss)): "
          f"{modal.modal_coupling:.3f}")


if __name__ == "__main__":
    main()

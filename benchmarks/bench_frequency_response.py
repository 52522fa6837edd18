"""Benchmark: frequency response of the 25-DOF beam coach, 2000 frequencies, 5 outputs.

Peer: python-control (``control.ss`` + ``control.frequency_response``) on the SAME first-order
system: state ``q = [z, z']``, inputs the track profile and its rate under the four axles
(8 inputs), the five outputs as ``y = C q + D [u; u']``; its (5 x 8) FRFs are then combined
with the axle delays ``exp(-j w tau_i)`` and ``(Ku + j w Cu)`` into the same five transfer
functions. Timed: the whole call (python-control: building the system and its response; ours:
with the modes computed inside, and with precomputed modes). Medians of repeated runs, one run.

Run: ``/work/venv/bin/python benchmarks/bench_frequency_response.py``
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

import control
import numpy as np

from coach_model import build_model, damped_modes, presets
from coach_model.modal import state_matrix
from coach_model.response import axle_phase_factors, output_set
from coach_model.response.frequency import frequency_response

SPEED = 30.0  # [m/s]
NAMES = ["body_acceleration@0", "body_acceleration@12.5", "body_acceleration@25",
         "seat_acceleration", "secondary_deflection_1"]
FREQUENCIES_HZ = np.linspace(0.1, 100.0, 2000)
REPEATS = 7


def peer_system(model):
    """A, B, C, D of the first-order system with inputs [u1..u4, u1'..u4']."""
    n = model.n_dof
    A = state_matrix(model)
    accel = np.linalg.solve(model.M, np.hstack([model.track_displacement_input,
                                                model.track_velocity_input]))
    B = np.vstack([np.zeros((n, 8)), accel])
    outs = output_set(model, NAMES)
    C = np.zeros((len(NAMES), 2 * n))
    D = np.zeros((len(NAMES), 8))
    for k, o in enumerate(outs.outputs):
        d = o.dof_weights
        if o.derivative == 0:
            C[k, :n] = d
            D[k, :4] = o.track_weights
        elif o.derivative == 1:
            C[k, n:] = d
        else:  # d z'' = d (A_lower q + M^-1 (Ku u + Cu u'))
            C[k] = d @ A[n:]
            D[k] = d @ accel
    return A, B, C, D


def peer(model):
    A, B, C, D = peer_system(model)
    omega = 2 * np.pi * FREQUENCIES_HZ
    response = control.frequency_response(control.ss(A, B, C, D), omega)
    G = response.magnitude * np.exp(1j * response.phase)  # (n_out, 8, n_freq)
    phase = axle_phase_factors(model, omega, SPEED)  # (n_freq, 4)
    drive = G[:, :4, :] + 1j * omega * G[:, 4:, :]
    return np.einsum("oif,fi->fo", drive, phase)


def median_ms(function):
    times = timeit.repeat(function, number=1, repeat=REPEATS)
    return 1e3 * statistics.median(times)


def main() -> None:
    model = build_model(presets.modern_coach())
    assert model.n_dof == 25
    modes = damped_modes(model)
    _ = modes.left_shapes
    ours = frequency_response(model, FREQUENCIES_HZ, NAMES, speed=SPEED).values
    reference = peer(model)
    error = np.max(np.abs(ours - reference), axis=0) / np.max(np.abs(reference), axis=0)

    t_peer = median_ms(lambda: peer(model))
    t_ours = median_ms(lambda: frequency_response(model, FREQUENCIES_HZ, NAMES, speed=SPEED))
    t_reuse = median_ms(lambda: frequency_response(model, FREQUENCIES_HZ, NAMES, speed=SPEED,
                                                   modes=modes))
    t_phase = median_ms(lambda: frequency_response(model, FREQUENCIES_HZ, NAMES))
    print(f"frequency response: {model.n_dof}-DOF beam coach, {FREQUENCIES_HZ.size} "
          f"frequencies, {len(NAMES)} outputs, speed {SPEED} m/s; median of {REPEATS} runs")
    print(f"{'method':<52}{'median [ms]':>12}{'speed-up':>10}")
    rows = [("python-control 0.10 (ss + frequency_response)", t_peer),
            ("coach_model frequency_response (modes inside)", t_ours),
            ("coach_model frequency_response (modes precomputed)", t_reuse),
            ("coach_model frequency_response (in phase, modes in)", t_phase)]
    for label, t in rows:
        print(f"{label:<52}{t:>12.3f}{t_peer / t:>9.1f}x")
    print(f"agreement with python-control, per output (max error / peak): "
          f"{', '.join(f'{e:.1e}' for e in error)}")


if __name__ == "__main__":
    main()

"""Benchmark: frequency response of the 25-DOF beam coach, 2000 frequencies, 5 outputs.

Peer: python-control (``control.ss`` + ``control.frequency_response``) on the SAME first-order
system: state ``q = [z, z']``, inputs the track profile and its rate under the four axles
(8 inputs), the five outputs as ``y = C q + D [u; u']``; its (5 x 8) FRFs are then combined
with the axle delays ``exp(-j w tau_i)`` and ``(Ku + j w Cu)`` into the same five transfer
functions. Timed: the whole call (python-control: building the system and its response; ours:
with the modes computed inside, and with precomputed modes), in interleaved rounds so that a
drifting machine load falls on all alike; medians over every call.

Each round runs every contender 5 times in a row (as a slider or a loop over designs calls it),
not once: python-control's call runs multi-threaded BLAS, whose worker threads keep spinning on
both cores for a while after it returns and slow whatever runs next on this 2-core machine. Run
once per round, our call would always be the one right after python-control's and pay for its
threads; the median of those first calls is printed too, so that the effect stays visible.

The headline columns are measured as a user runs it: the environment as it is, BLAS threads as
numpy leaves them (nothing pinned by this script). The "pinned" columns, beside them and labelled,
repeat the same measurement in a separate process started with ``OPENBLAS_NUM_THREADS=1``
(``OMP_NUM_THREADS``, ``MKL_NUM_THREADS`` too), after the headline run; ``--no-pinned`` skips it.

Run: ``python benchmarks/bench_frequency_response.py [--no-pinned]``
"""

from __future__ import annotations

import argparse
import inspect
import json
import statistics

import control
import numpy as np
from _bench import blas_threads, interleaved_times, pinned_medians

from coach_model import build_model, damped_modes, presets
from coach_model.modal import state_matrix
from coach_model.response import axle_phase_factors, output_set
from coach_model.response.frequency import frequency_response

SPEED = 30.0  # [m/s]
NAMES = ["body_acceleration@0", "body_acceleration@12.5", "body_acceleration@25",
         "seat_acceleration", "secondary_deflection_1"]
FREQUENCIES_HZ = np.linspace(0.1, 100.0, 2000)
ROUNDS = 15
CALLS = 5  # calls of each contender in a row per round
# all axles in phase: ``in_phase=True`` where the API has it, else ``speed=None``
IN_PHASE = ({"in_phase": True}
            if "in_phase" in inspect.signature(frequency_response).parameters else {})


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


def measure(model, modes) -> dict[str, float]:
    """Median [ms] of each row, in this process's environment.

    Every round runs each contender ``CALLS`` times in a row; the medians are over all calls.
    ``"ours_first"`` is the median of the first call of each of our blocks, the one made right
    after python-control's (whose BLAS worker threads are then still spinning on both cores).
    """
    times = interleaved_times({
        "peer": lambda: peer(model),
        "ours": lambda: frequency_response(model, FREQUENCIES_HZ, outputs=NAMES, speed=SPEED),
        "reuse": lambda: frequency_response(model, FREQUENCIES_HZ, outputs=NAMES, speed=SPEED,
                                            modes=modes),
        "phase": lambda: frequency_response(model, FREQUENCIES_HZ, outputs=NAMES, **IN_PHASE),
    }, ROUNDS, calls_per_round=CALLS)
    medians = {name: statistics.median(t for block in blocks for t in block)
               for name, blocks in times.items()}
    medians["ours_first"] = statistics.median(block[0] for block in times["ours"])
    return medians


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--no-pinned", action="store_true", help="skip the pinned columns")
    parser.add_argument("--json", action="store_true", help=argparse.SUPPRESS)  # the child
    args = parser.parse_args()
    model = build_model(presets.modern_coach())
    assert model.n_dof == 25
    modes = damped_modes(model)
    _ = modes.left_shapes
    if args.json:
        print(json.dumps({**measure(model, modes), "threads": blas_threads()}))
        return
    ours = frequency_response(model, FREQUENCIES_HZ, outputs=NAMES, speed=SPEED).values
    reference = peer(model)
    error = np.max(np.abs(ours - reference), axis=0) / np.max(np.abs(reference), axis=0)

    threads = blas_threads()
    t = measure(model, modes)
    pinned = None if args.no_pinned else pinned_medians(__file__)
    print(f"frequency response: {model.n_dof}-DOF beam coach, {FREQUENCIES_HZ.size} "
          f"frequencies, {len(NAMES)} outputs, speed {SPEED} m/s; medians of {ROUNDS} "
          f"interleaved rounds of {CALLS} calls of each")
    print(f"default: environment as is, BLAS threads {threads}")
    if pinned:
        print(f"pinned: OPENBLAS_NUM_THREADS=1, separate process run after (BLAS threads "
              f"{pinned['threads']})")
    print(f"{'method':<52}{'default [ms]':>13}{'speed-up':>10}"
          + (f"{'pinned [ms]':>13}{'speed-up':>10}" if pinned else ""))
    rows = [("python-control 0.10 (ss + frequency_response)", "peer"),
            ("coach_model frequency_response (modes inside)", "ours"),
            ("coach_model frequency_response (modes precomputed)", "reuse"),
            ("coach_model frequency_response (in phase, modes in)", "phase")]
    for label, key in rows:
        line = f"{label:<52}{t[key]:>13.3f}{t['peer'] / t[key]:>9.1f}x"
        if pinned:
            line += f"{pinned[key]:>13.3f}{pinned['peer'] / pinned[key]:>9.1f}x"
        print(line)
    first = (f"{t['ours_first']:.3f} ms"
             + (f" (pinned {pinned['ours_first']:.3f} ms)" if pinned else ""))
    print(f"first call of each of our blocks (right after python-control's): {first}")
    print(f"agreement with python-control, per output (max error / peak): "
          f"{', '.join(f'{e:.1e}' for e in error)}")

if __name__ == "__main__":
    main()

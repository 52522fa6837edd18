"""Benchmark: the kernel-side update of a live slider panel on the 25-DOF coach.

Timed: one slider move of :func:`coach_model.widgets.comfort_panel` (beam body, 7 elements,
seat; German low-interference track, 160 km/h), exactly the callback a drag runs: the slider's
observer, the coalescer, the model (``build_model``), the undamped modes (first bending and its
check), the damped modes, ``ride_comfort`` (pivots, centre, seat and a 26-point profile, all six
indices) and the in-place ``batch_update`` of the FigureWidget's trace data, the text and the
HTML table. The same for :func:`coach_model.widgets.modes_panel` (modes, damped modes table,
five mode shapes). Headless (no frontend: the widget messages go nowhere, their serialisation is
done). Target: < 30 ms median. The environment as it is: nothing is pinned by this script.

Run: ``python benchmarks/bench_live_update.py [--rounds N]``
"""

from __future__ import annotations

import argparse
import statistics
import time

import numpy as np
from _bench import blas_threads

from coach_model import presets
from coach_model.widgets import comfort_panel, modes_panel

TARGET_MS = 30.0


def _moves(panel, key: str, values) -> list[float]:
    times = []
    slider = panel.sliders[key]
    for value in values:
        start = time.perf_counter()
        slider.value = float(value)
        times.append(time.perf_counter() - start)
    return times


def main() -> None:
    """Print the medians [ms] of each panel's update, for several sliders."""
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--rounds", type=int, default=40)
    rounds = parser.parse_args().rounds
    params = presets.modern_coach()
    print(f"BLAS threads: {blas_threads()}")
    for name, build in (("comfort_panel", comfort_panel), ("modes_panel", modes_panel)):
        panel = build(params)
        assert panel.figure.__class__.__name__ == "FigureWidget"
        for key in ("body_bending_stiffness", "secondary_stiffness", "primary_damping",
                    *(("speed",) if "speed" in panel.sliders else ())):
            slider = panel.sliders[key]
            start = slider.value
            low, high = (0.7 * start, 1.3 * start) if start > 0 else (0.0, 1.0)
            values = np.linspace(low, high, rounds + 1)
            _moves(panel, key, values[:1])  # warm-up
            times = _moves(panel, key, values[1:])
            slider.value = start
            median = 1e3 * statistics.median(times)
            verdict = "ok" if median < TARGET_MS else "OVER"
            print(f"{name:14s} {key:24s} median {median:6.2f} ms  "
                  f"(min {1e3 * min(times):6.2f}, max {1e3 * max(times):6.2f}; "
                  f"target < {TARGET_MS:g} ms: {verdict})")
        counts = panel.coalescer
        print(f"{name:14s} coalescer: {counts.submitted} submitted, {counts.computed} computed, "
              f"{counts.rendered} rendered, {counts.dropped} dropped")


if __name__ == "__main__":
    main()

"""Benchmark: start-up cost of ``import coach_model`` and of the ``coach-model modes`` command.

Run: ``python benchmarks/bench_import.py [--rounds N]``. Each figure is the wall time of a whole
new Python process, in the environment as it is (nothing pinned or preloaded), timed in
interleaved rounds (A, B, C, ... then again) so that a drifting machine load falls on all alike;
medians are printed, and the ratio of ``import coach_model`` to ``import numpy, scipy.linalg``
(the floor: the package needs both) as the median of the per-round ratios. Target: at most 1.5x.

Also printed:

- ``python -m coach_model modes FILE`` (FILE written once by ``python -m coach_model preset -o``),
  the whole command a user types, against the same floor;
- when ``PYTHONDONTWRITEBYTECODE`` is set (so the package's own modules are compiled from source
  at every start), the same import with a bytecode cache in a temporary directory
  (``PYTHONPYCACHEPREFIX``), as an installed package would have it, labelled as such;
- the cumulative import times (``python -X importtime``) of coach_model, numpy, scipy.linalg
  and of any heavy optional module it pulls in: scipy.integrate, scipy.signal, scipy.optimize,
  scipy.interpolate, scipy.sparse, scipy.stats, plotly, matplotlib, pandas, threadpoolctl.
"""

from __future__ import annotations

import argparse
import os
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
HEAVY = ("scipy.integrate", "scipy.signal", "scipy.optimize", "scipy.interpolate",
         "scipy.sparse", "scipy.stats", "plotly", "matplotlib", "pandas", "threadpoolctl")


def run_seconds(command: list[str], env: dict[str, str]) -> float:
    """Wall time [s] of one run of ``command`` (output discarded; a failure raises)."""
    start = time.perf_counter()
    subprocess.run(command, env=env, cwd=ROOT, check=True, stdout=subprocess.DEVNULL,
                   stderr=subprocess.PIPE)
    return time.perf_counter() - start


def interleaved(commands: dict[str, tuple[list[str], dict[str, str]]], rounds: int
                ) -> dict[str, list[float]]:
    """Wall times [s] of each command, one run of each per round, after one warm-up each."""
    times: dict[str, list[float]] = {name: [] for name in commands}
    for command, env in commands.values():
        run_seconds(command, env)
    for _ in range(rounds):
        for name, (command, env) in commands.items():
            times[name].append(run_seconds(command, env))
    return times


def import_times(env: dict[str, str]) -> tuple[list[tuple[str, float, float]], list[str]]:
    """``import coach_model`` by ``-X importtime``: [(module, self [ms], cumulative [ms])], and
    which of the ``HEAVY`` modules are in ``sys.modules`` afterwards."""
    code = ("import sys, coach_model; "
            f"print(' '.join(m for m in {HEAVY!r} if m in sys.modules))")
    done = subprocess.run([sys.executable, "-X", "importtime", "-c", code],
                          env=env, cwd=ROOT, check=True, capture_output=True, text=True)
    rows = []
    for line in done.stderr.splitlines():
        if not line.startswith("import time:") or "self [us]" in line:
            continue
        self_us, cumulative_us, name = line[len("import time:"):].split("|")
        rows.append((name.rstrip(), int(self_us) / 1e3, int(cumulative_us) / 1e3))
    return rows, done.stdout.split()


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--rounds", type=int, default=15, help="interleaved rounds (15)")
    rounds = parser.parse_args().rounds
    env = dict(os.environ)
    python = sys.executable
    with tempfile.TemporaryDirectory() as tmp:
        params = str(Path(tmp) / "coach.json")
        subprocess.run([python, "-m", "coach_model", "preset", "-o", params], env=env,
                       cwd=ROOT, check=True, capture_output=True)
        commands = {
            "python -c pass": ([python, "-c", "pass"], env),
            "import numpy, scipy.linalg": ([python, "-c", "import numpy, scipy.linalg"], env),
            "import coach_model": ([python, "-c", "import coach_model"], env),
            "python -m coach_model modes FILE": ([python, "-m", "coach_model", "modes", params],
                                                 env),
        }
        cached = None
        if env.get("PYTHONDONTWRITEBYTECODE"):
            cached = {key: value for key, value in env.items()
                      if key != "PYTHONDONTWRITEBYTECODE"}
            cached["PYTHONPYCACHEPREFIX"] = str(Path(tmp) / "pycache")
            commands["import coach_model (bytecode cached)"] = (
                [python, "-c", "import coach_model"], cached)
        times = interleaved(commands, rounds)
        heavy_rows, heavy = import_times(env)

    floor = times["import numpy, scipy.linalg"]
    print(f"start-up: whole processes, {rounds} interleaved rounds, medians "
          f"({Path(python).name} {sys.version.split()[0]}, environment as is)")
    print(f"{'command':<40}{'median [ms]':>12}{'min [ms]':>10}{'ratio to floor':>16}")
    for name, values in times.items():
        ratio = statistics.median(a / b for a, b in zip(values, floor, strict=True))
        print(f"{name:<40}{1e3 * statistics.median(values):>12.1f}{1e3 * min(values):>10.1f}"
              f"{ratio:>15.2f}x")
    ratio = statistics.median(a / b for a, b in zip(times["import coach_model"], floor,
                                                    strict=True))
    print(f"target: import coach_model / import numpy, scipy.linalg = {ratio:.2f}x (<= 1.5x)")
    if cached is not None:
        print("(PYTHONDONTWRITEBYTECODE is set here: the package's modules are compiled at every "
              "start; the 'bytecode cached' row is what an installed package gets)")

    found: dict[str, float] = {}
    for name, _self_ms, cumulative in heavy_rows:
        name = name.strip()
        found.setdefault(name, cumulative)  # the first (outermost) import of each
        for package in HEAVY:  # a package whose own line is missing: its largest submodule
            if name.startswith(package + ".") and package not in found:
                found[f"{package} (largest part)"] = max(
                    cumulative, found.get(f"{package} (largest part)", 0.0))
    print("\nimport coach_model, cumulative import times (python -X importtime, one run):")
    for name in ("coach_model", "numpy", "scipy.linalg", *HEAVY):
        for key in (name, f"{name} (largest part)"):
            if key in found and (key == name or name in heavy):
                print(f"  {key:<36}{found[key]:>9.1f} ms")
    print("heavy optional modules in sys.modules after import coach_model: "
          + (", ".join(heavy) if heavy else "none"))

if __name__ == "__main__":
    main()

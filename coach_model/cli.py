"""The ``coach-model`` command line.

``coach-model modes PARAMS.json [--body beam|lumped] [--elements N] [--no-seat] [--damped]
[--json]`` prints the coach's natural modes as a table, or as one JSON object with ``--json``.
``coach-model ride PARAMS.json --speed V [--track NAME] [--outputs ...] [--method exact|modal]
[--body ...] [--elements N] [--no-seat] [--json]`` prints the r.m.s. response on a random track.
``coach-model preset [NAME] [--output FILE]`` writes a preset coach as a parameters file.

Bad input (a missing file, invalid JSON, a parameter out of range, a bad option) exits with
status 2 and a one-line message on standard error, never a traceback.
"""

from __future__ import annotations

import argparse
import json
import sys
from collections.abc import Sequence
from typing import Any, NoReturn

from .design import check_first_bending
from .errors import CoachModelError
from .modal import damped_modes, undamped_modes
from .model import build_model
from .parameters import CoachParameters
from .presets import PRESETS, preset
from .response.random import random_response
from .track.spectra import track_spectrum

__all__ = ["main"]


class _Parser(argparse.ArgumentParser):
    def error(self, message: str) -> NoReturn:  # one line, status 2
        self.exit(2, f"{self.prog}: error: {message}\n")


def _parser() -> argparse.ArgumentParser:
    parser = _Parser(prog="coach-model",
                     description="Vertical dynamics of a railway passenger coach.")
    sub = parser.add_subparsers(dest="command", required=True, parser_class=_Parser)
    modes = sub.add_parser("modes", help="natural modes of a coach")
    modes.add_argument("params", metavar="PARAMS.json", help="coach parameters file (SI units)")
    modes.add_argument("--body", choices=("beam", "lumped"), default="beam",
                       help="flexible finite-element or rigid car body (default: beam)")
    modes.add_argument("--elements", type=int, default=7, metavar="N",
                       help="number of beam elements, 1 to 500 (default: 7)")
    modes.add_argument("--no-seat", action="store_true", help="leave out the seat oscillator")
    modes.add_argument("--damped", action="store_true",
                       help="complex modes of the damped coach (first-order form)")
    modes.add_argument("--json", action="store_true", help="print one JSON object")
    ride = sub.add_parser("ride", help="r.m.s. response of a coach on a random track")
    ride.add_argument("params", metavar="PARAMS.json", help="coach parameters file (SI units)")
    ride.add_argument("--speed", type=float, required=True, metavar="V",
                      help="running speed [m/s], > 0")
    ride.add_argument("--track", default="german_low", metavar="NAME",
                      help="track spectrum: FRA1 .. FRA6, german_low, german_high "
                           "(default: german_low)")
    ride.add_argument("--outputs", nargs="+", metavar="NAME", default=None,
                      help="output names (default: body acceleration at the leading end, "
                           "centre and trailing end, seat acceleration)")
    ride.add_argument("--method", choices=("exact", "modal"), default="exact",
                      help="exact (complex modes) or the thesis's modal method")
    ride.add_argument("--body", choices=("beam", "lumped"), default="beam",
                      help="flexible finite-element or rigid car body (default: beam)")
    ride.add_argument("--elements", type=int, default=7, metavar="N",
                      help="number of beam elements, 1 to 500 (default: 7)")
    ride.add_argument("--no-seat", action="store_true", help="leave out the seat oscillator")
    ride.add_argument("--json", action="store_true", help="print one JSON object")
    pre = sub.add_parser("preset", help="write a preset coach as a parameters file")
    pre.add_argument("name", nargs="?", default="modern_coach", choices=sorted(PRESETS),
                     help="preset name (default: modern_coach)")
    pre.add_argument("--output", "-o", metavar="FILE",
                     help="file to write (default: standard output)")
    return parser


def _modes_result(args: argparse.Namespace) -> dict[str, Any]:
    params = CoachParameters.from_json(args.params)
    model = build_model(params, body=args.body, n_elements=args.elements,
                        seat=not args.no_seat)
    result: dict[str, Any] = {"body": model.body, "n_elements": model.n_elements,
                              "seat": model.has_seat, "n_dof": model.n_dof}
    if args.damped:
        modes = damped_modes(model)
        result["frequencies_hz"] = modes.natural_frequencies_hz.tolist()
        result["damped_frequencies_hz"] = modes.damped_frequencies_hz.tolist()
        result["damping_ratios"] = modes.damping_ratios.tolist()
    else:
        modes = undamped_modes(model)
        result["frequencies_hz"] = modes.frequencies_hz.tolist()
    result["labels"] = list(modes.labels)
    check = check_first_bending(modes)
    result["first_bending_hz"] = check.frequency_hz
    result["first_bending_minimum_hz"] = check.minimum_hz
    result["first_bending_passed"] = check.passed
    result["_check"] = str(check)
    return result


def _ride_result(args: argparse.Namespace) -> dict[str, Any]:
    params = CoachParameters.from_json(args.params)
    model = build_model(params, body=args.body, n_elements=args.elements,
                        seat=not args.no_seat)
    outputs = args.outputs
    if outputs is None:
        L = params.body_length
        outputs = [f"body_acceleration@{x:g}" for x in (0.0, L / 2, L)]
        if model.has_seat:
            outputs.append("seat_acceleration")
    response = random_response(model, track_spectrum(args.track), outputs, speed=args.speed,
                               method=args.method)
    return {"body": model.body, "n_dof": model.n_dof, "speed": response.speed,
            "track": response.spectrum_name, "method": response.method,
            "band_hz": list(response.band_hz), "names": list(response.names),
            "units": list(response.units), "rms": response.rms.tolist()}


def _ride_table(result: dict[str, Any]) -> str:
    low, high = result["band_hz"]
    lines = [f"r.m.s. response of the {result['body']} model ({result['n_dof']} DOF) at "
             f"{result['speed']:g} m/s on {result['track']}, {result['method']} method, "
             f"{low:.3g} to {high:.3g} Hz (unweighted)"]
    width = max(len(name) for name in result["names"])
    for name, unit, rms in zip(result["names"], result["units"], result["rms"], strict=True):
        lines.append(f"  {name:<{width}}  {rms:.6g} {unit}")
    return "\n".join(lines)


def _table(result: dict[str, Any]) -> str:
    damped = "damping_ratios" in result
    kind = "damped" if damped else "undamped"
    mesh = f", {result['n_elements']} elements" if result["n_elements"] else ""
    lines = [f"{kind} modes of the {result['body']} model{mesh}, {result['n_dof']} DOF"]
    if damped:
        lines.append(f"{'mode':>4}  {'f_n [Hz]':>10}  {'f_d [Hz]':>10}  {'zeta [-]':>8}  shape")
        rows = zip(result["frequencies_hz"], result["damped_frequencies_hz"],
                   result["damping_ratios"], result["labels"], strict=True)
        for i, (fn, fd, zeta, label) in enumerate(rows, 1):
            lines.append(f"{i:>4}  {fn:>10.3f}  {fd:>10.3f}  {zeta:>8.4f}  {label}")
    else:
        lines.append(f"{'mode':>4}  {'f [Hz]':>10}  shape")
        rows = zip(result["frequencies_hz"], result["labels"], strict=True)
        for i, (f, label) in enumerate(rows, 1):
            lines.append(f"{i:>4}  {f:>10.3f}  {label}")
    lines.append(result["_check"])
    return "\n".join(lines)


def main(argv: Sequence[str] | None = None) -> int:
    """Run the command line.

    Parameters
    ----------
    argv : sequence of str, optional
        Arguments without the program name (default: ``sys.argv[1:]``).

    Returns
    -------
    int
        Exit status: 0 on success (and for ``--help``), 2 on bad input (the one-line message
        goes to standard error).
    """
    parser = _parser()
    try:
        args = parser.parse_args(argv)
    except SystemExit as exc:  # argparse: --help (0) or a usage error (2, message printed)
        return int(exc.code or 0)
    try:
        if args.command == "preset":
            params = preset(args.name)
            text = json.dumps(params.to_dict(), indent=2) + "\n"
            if args.output:
                params.to_json(args.output)
            else:
                sys.stdout.write(text)
            return 0
        if args.command == "ride":
            result = _ride_result(args)
            if args.json:
                sys.stdout.write(json.dumps(result) + "\n")
            else:
                sys.stdout.write(_ride_table(result) + "\n")
            return 0
        result = _modes_result(args)
    except (CoachModelError, OSError) as exc:
        message = str(exc).splitlines()[0] if str(exc) else type(exc).__name__
        if isinstance(exc, OSError):
            message = f"cannot read {exc.filename}: {exc.strerror}"
        sys.stderr.write(f"coach-model: error: {message}\n")
        return 2
    if args.json:
        result.pop("_check")
        sys.stdout.write(json.dumps(result) + "\n")
    else:
        sys.stdout.write(_table(result) + "\n")
    return 0


if __name__ == "__main__":  # pragma: no cover
    raise SystemExit(main())

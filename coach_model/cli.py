"""The ``coach-model`` command line.

``coach-model modes PARAMS.json [--body beam|lumped] [--elements N] [--no-seat] [--damped]
[--json]`` prints the coach's natural modes as a table, or as one JSON object with ``--json``.
``coach-model ride PARAMS.json --speed V [--track NAME] [--outputs ...] [--method exact|modal]
[--body ...] [--elements N] [--no-seat] [--json]`` prints the r.m.s. response on a random track.
``coach-model preset [NAME] [--output FILE]`` writes a preset coach as a parameters file.

Bad input (a missing file, invalid JSON, a parameter out of range, a bad option) exits with
status 2 and a one-line message on standard error naming the option or key as the user wrote it
(``--speed``, ``--track``, ``--elements``, ``body_mass``), never a traceback. ``coach-model``
without arguments prints the help (usage and commands) on standard error and exits with status 2.
``preset --output FILE`` reports on standard error what it wrote and whether it replaced an
existing file (standard output stays for data).
"""

from __future__ import annotations

import argparse
import json
import os
import sys
from collections.abc import Sequence
from typing import Any, NoReturn

from .design import check_first_bending
from .errors import CoachModelError, ParameterError
from .modal import damped_modes, undamped_modes
from .model import build_model
from .model.assembly import MAX_ELEMENTS
from .parameters import CoachParameters
from .presets import PRESETS, preset
from .response.random import random_response
from .track.spectra import TRACK_SPECTRUM_NAMES, WHITE_NOISE_NAMES, track_spectrum
from .validation import MAX_SPEED, MIN_SPEED, check_int, check_speed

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
                       help=f"number of beam elements, 1 to {MAX_ELEMENTS} (default: 7)")
    modes.add_argument("--no-seat", action="store_true", help="leave out the seat oscillator")
    modes.add_argument("--damped", action="store_true",
                       help="complex modes of the damped coach (first-order form)")
    modes.add_argument("--json", action="store_true", help="print one JSON object")
    ride = sub.add_parser("ride", help="r.m.s. response of a coach on a random track")
    ride.add_argument("params", metavar="PARAMS.json", help="coach parameters file (SI units)")
    ride.add_argument("--speed", type=float, required=True, metavar="V",
                      help=f"running speed [m/s], {MIN_SPEED:g} to {MAX_SPEED:g}")
    ride.add_argument("--track", default="german_low", metavar="NAME",
                      help="track spectrum: "
                           f"{', '.join(TRACK_SPECTRUM_NAMES + WHITE_NOISE_NAMES)} "
                           "(default: german_low)")
    ride.add_argument("--outputs", nargs="+", metavar="NAME", default=None,
                      help="output names (default: body acceleration at the leading end, "
                           "centre and trailing end, seat acceleration)")
    ride.add_argument("--method", choices=("exact", "modal"), default="exact",
                      help="exact (complex modes) or the thesis's modal method")
    ride.add_argument("--body", choices=("beam", "lumped"), default="beam",
                      help="flexible finite-element or rigid car body (default: beam)")
    ride.add_argument("--elements", type=int, default=7, metavar="N",
                      help=f"number of beam elements, 1 to {MAX_ELEMENTS} (default: 7)")
    ride.add_argument("--no-seat", action="store_true", help="leave out the seat oscillator")
    ride.add_argument("--json", action="store_true", help="print one JSON object")
    pre = sub.add_parser("preset", help="write a preset coach as a parameters file")
    pre.add_argument("name", nargs="?", default="modern_coach", choices=sorted(PRESETS),
                     help="preset name (default: modern_coach)")
    pre.add_argument("--output", "-o", metavar="FILE",
                     help="file to write (default: standard output)")
    return parser


def _check_options(args: argparse.Namespace) -> None:
    """Check the options by the names the user typed, before any file is read."""
    if args.command in ("modes", "ride"):
        check_int("--elements", args.elements, minimum=1, maximum=MAX_ELEMENTS)
    if args.command == "ride":
        check_speed(args.speed, name="--speed")
        try:
            args.spectrum = track_spectrum(args.track)
        except ParameterError as exc:
            raise ParameterError("--track", args.track, exc.allowed) from None


def _write_preset(args: argparse.Namespace) -> None:
    params = preset(args.name)
    if not args.output:
        sys.stdout.write(json.dumps(params.to_dict(), indent=2) + "\n")
        return
    existed = os.path.lexists(args.output)
    try:
        params.to_json(args.output)
    except OSError as exc:
        raise _WriteError(args.output, exc) from None
    action = "replaced the existing file" if existed else "new file"
    sys.stderr.write(f"coach-model: wrote preset {args.name} to {args.output} ({action})\n")


class _WriteError(Exception):
    """A file could not be written (worded "cannot write", unlike a file that cannot be read)."""

    def __init__(self, path: str, error: OSError) -> None:
        reason = error.strerror or type(error).__name__
        super().__init__(f"cannot write {path}: {reason}")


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
    response = random_response(model, args.spectrum, outputs=outputs, speed=args.speed,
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
        goes to standard error) and when no arguments are given (the help goes to standard
        error).
    """
    parser = _parser()
    argv = sys.argv[1:] if argv is None else list(argv)
    if not argv:  # no command at all: show what there is
        sys.stderr.write(parser.format_help())
        return 2
    try:
        args = parser.parse_args(argv)
    except SystemExit as exc:  # argparse: --help (0) or a usage error (2, message printed)
        return int(exc.code or 0)
    try:
        _check_options(args)
        if args.command == "preset":
            _write_preset(args)
            return 0
        if args.command == "ride":
            result = _ride_result(args)
            if args.json:
                sys.stdout.write(json.dumps(result) + "\n")
            else:
                sys.stdout.write(_ride_table(result) + "\n")
            return 0
        result = _modes_result(args)
    except (CoachModelError, OSError, _WriteError) as exc:
        if isinstance(exc, OSError):
            reason = exc.strerror or type(exc).__name__
            message = f"cannot read {exc.filename}: {reason}"
        else:
            message = str(exc).splitlines()[0] if str(exc) else type(exc).__name__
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

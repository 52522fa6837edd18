"""Response outputs: what a response analysis reports, as linear maps of the DOFs and the track.

Every output is ``y(t) = d^k/dt^k (dof_weights @ z(t) + track_weights @ u(t))`` with ``z`` the
model's DOFs, ``u`` the track profile under axles 1 to 4 (positive up) and ``k`` the derivative
order (0 displacement [m], 1 velocity [m/s], 2 acceleration [m/s^2]). Track weights are non-zero
only for a deflection measured against the rail.

Outputs are named by strings, so that notebooks and the command line can ask for them:

==============================  =====================================================  ======
name                            meaning                                                unit
==============================  =====================================================  ======
``body_displacement@X``         body's vertical displacement at X metres from the      m
                                leading end (likewise ``body_velocity@X``,
                                ``body_acceleration@X``)
``seat_displacement``           seat + passenger bounce (``seat_velocity``,            m
                                ``seat_acceleration``)
``secondary_deflection_J``      body at pivot J minus bogie J frame centre (J = 1, 2)  m
``primary_deflection_I``        bogie frame above axle I minus axle I (or minus the    m
                                rail when contact is rigid), I = 1..4
``contact_deflection_I``        axle I minus the rail (elastic contact only)           m
``dof:LABEL``                   the DOF with that label in ``model.dofs`` (or          m, rad
                                ``dof:INDEX``); ``dof_velocity:``, ``dof_acceleration:``
==============================  =====================================================  ======

Deflections are positive in extension (upper end above its static position more than the lower).
"""

from __future__ import annotations

import re
from collections.abc import Sequence
from dataclasses import dataclass, field

import numpy as np
from numpy.typing import NDArray

from ..errors import ParameterError
from ..model.assembly import CoachModel

__all__ = ["Output", "OutputSet", "output", "output_set"]

_KINDS = {"displacement": 0, "velocity": 1, "acceleration": 2}
_UNITS = {0: "m", 1: "m/s", 2: "m/s^2"}


@dataclass(frozen=True, eq=False)
class Output:
    """One response output: ``y = d^k/dt^k (dof_weights @ z + track_weights @ u)``.

    Attributes
    ----------
    name : str
        The output's name (see the module docstring).
    unit : str
        Unit of the output.
    dof_weights : ndarray, shape (n_dof,)
        Weights of the DOFs [-].
    track_weights : ndarray, shape (4,)
        Weights of the track profile under axles 1 to 4 [-].
    derivative : int
        Time derivative order k: 0, 1 or 2.
    """

    name: str
    unit: str
    dof_weights: NDArray[np.float64] = field(repr=False)
    track_weights: NDArray[np.float64] = field(repr=False)
    derivative: int


@dataclass(frozen=True, eq=False)
class OutputSet:
    """Several outputs stacked, for vectorised response computations.

    Attributes
    ----------
    outputs : tuple of Output
    dof_weights : ndarray, shape (n_out, n_dof)
    track_weights : ndarray, shape (n_out, 4)
    derivatives : ndarray of int, shape (n_out,)
    """

    outputs: tuple[Output, ...]
    dof_weights: NDArray[np.float64] = field(repr=False)
    track_weights: NDArray[np.float64] = field(repr=False)
    derivatives: NDArray[np.intp] = field(repr=False)

    @property
    def names(self) -> tuple[str, ...]:
        """Output names, in order."""
        return tuple(o.name for o in self.outputs)

    @property
    def units(self) -> tuple[str, ...]:
        """Output units, in order."""
        return tuple(o.unit for o in self.outputs)

    def __len__(self) -> int:
        return len(self.outputs)


_PATTERNS = [
    (re.compile(r"body_(displacement|velocity|acceleration)@(.+)"), "body"),
    (re.compile(r"seat_(displacement|velocity|acceleration)"), "seat"),
    (re.compile(r"secondary_deflection_([12])"), "secondary"),
    (re.compile(r"primary_deflection_([1-4])"), "primary"),
    (re.compile(r"contact_deflection_([1-4])"), "contact"),
    (re.compile(r"dof(?:_(velocity|acceleration))?:(.+)"), "dof"),
]

_ALLOWED = ("body_displacement@X, body_velocity@X, body_acceleration@X (X in m), "
            "seat_displacement, seat_velocity, seat_acceleration, secondary_deflection_1|2, "
            "primary_deflection_1..4, contact_deflection_1..4, dof:LABEL or dof:INDEX, "
            "dof_velocity:..., dof_acceleration:...")


def _unit_vector(n: int, index: int) -> NDArray[np.float64]:
    e = np.zeros(n)
    e[index] = 1.0
    return e


def output(model: CoachModel, name: str) -> Output:
    """The output of ``model`` with the given name.

    Parameters
    ----------
    model : CoachModel
        The model whose DOFs the output reads.
    name : str
        Output name, as in the module docstring (e.g. ``"body_acceleration@12.5"``,
        ``"seat_acceleration"``, ``"secondary_deflection_1"``, ``"dof:bogie 1 pitch"``).

    Returns
    -------
    Output

    Raises
    ------
    ParameterError
        For an unknown name, a position outside the body, a seat output of a model without seat,
        a contact deflection with rigid contact, or an unknown DOF.
    """
    if not isinstance(name, str):
        raise ParameterError("output", name, f"an output name: {_ALLOWED}")
    n = model.n_dof
    no_track = np.zeros(4)
    for pattern, kind in _PATTERNS:
        match = pattern.fullmatch(name.strip())
        if match is None:
            continue
        if kind == "body":
            try:
                x = float(match.group(2))
            except ValueError:
                raise ParameterError("output", name,
                                     "body_...@X with X a position in metres") from None
            L = model.params.body_length
            if not 0.0 <= x <= L:
                raise ParameterError("output", name,
                                     f"a position on the body, 0 <= X <= {L:g} m")
            weights = model.body_displacement_matrix(x)[0]
            order = _KINDS[match.group(1)]
            return Output(name, _UNITS[order], weights, no_track, order)
        if kind == "seat":
            if model.seat_dof is None:
                raise ParameterError("output", name, "a seat output needs a model with seat")
            order = _KINDS[match.group(1)]
            return Output(name, _UNITS[order], _unit_vector(n, model.seat_dof), no_track, order)
        if kind == "secondary":
            j = int(match.group(1)) - 1
            pivot = model.params.bogie_positions[j]
            weights = model.body_displacement_matrix(pivot)[0]
            weights[model.bogie_dofs[j, 0]] -= 1.0
            return Output(name, "m", weights, no_track, 0)
        if kind == "primary":
            i = int(match.group(1)) - 1
            j = i // 2
            weights = np.zeros(n)
            weights[model.bogie_dofs[j, 0]] = 1.0
            weights[model.bogie_dofs[j, 1]] = (model.axle_positions[i]
                                               - model.params.bogie_positions[j])
            track = np.zeros(4)
            if model.axle_dofs.size:
                weights[model.axle_dofs[i]] -= 1.0
            else:
                track[i] = -1.0
            return Output(name, "m", weights, track, 0)
        if kind == "contact":
            if not model.axle_dofs.size:
                raise ParameterError("output", name,
                                     "a contact deflection needs elastic contact "
                                     "(contact_stiffness is None: the contact is rigid)")
            i = int(match.group(1)) - 1
            track = np.zeros(4)
            track[i] = -1.0
            return Output(name, "m", _unit_vector(n, model.axle_dofs[i]), track, 0)
        # a DOF by label or index
        order = _KINDS[match.group(1)] if match.group(1) else 0
        key = match.group(2).strip()
        if key in model.dofs:
            index = model.dofs.index(key)
        elif key.lstrip("-").isdigit() and 0 <= int(key) < n:
            index = int(key)
        else:
            raise ParameterError("output", name,
                                 f"dof:LABEL with a label of model.dofs, or dof:INDEX with "
                                 f"0 <= INDEX < {n}")
        label = model.dofs[index]
        unit = "rad" if ("pitch" in label or "theta" in label) else "m"
        unit = {0: unit, 1: f"{unit}/s", 2: f"{unit}/s^2"}[order]
        return Output(name, unit, _unit_vector(n, index), no_track, order)
    raise ParameterError("output", name, f"an output name: {_ALLOWED}")


def _batched_body_outputs(model: CoachModel, names: list[str]) -> dict[int, Output]:
    """The valid ``body_...@X`` outputs among ``names``, from one interpolation call.

    A profile of 50 positions along the body is one matrix evaluation instead of 50; anything
    that does not parse here is left to :func:`output` (which also words its errors).
    """
    pattern = _PATTERNS[0][0]
    found: dict[int, tuple[float, int]] = {}
    L = model.params.body_length
    for i, name in enumerate(names):
        match = pattern.fullmatch(name.strip()) if isinstance(name, str) else None
        if match is None:
            continue
        try:
            x = float(match.group(2))
        except ValueError:
            continue
        if 0.0 <= x <= L:
            found[i] = (x, _KINDS[match.group(1)])
    if not found:
        return {}
    rows = model.body_displacement_matrix([x for x, _ in found.values()])
    no_track = np.zeros(4)
    return {i: Output(names[i], _UNITS[order], rows[j], no_track, order)
            for j, (i, (_x, order)) in enumerate(found.items())}


def output_set(model: CoachModel, outputs: str | Sequence[str]) -> OutputSet:
    """Several outputs of ``model`` by name, stacked.

    Parameters
    ----------
    model : CoachModel
        The model.
    outputs : str or sequence of str
        Output names (see :func:`output`); at least one, each once.

    Returns
    -------
    OutputSet
    """
    if isinstance(outputs, str):
        outputs = [outputs]
    try:
        names = list(outputs)
    except TypeError:
        raise ParameterError("outputs", outputs, "an output name or a sequence of them") from None
    if not names:
        raise ParameterError("outputs", names, "at least one output name")
    repeated = sorted({name for name in names if names.count(name) > 1})
    if repeated:
        raise ParameterError("outputs", repeated[0], "each output name once")
    outs = _batched_body_outputs(model, names)
    outs = tuple(outs.get(i) or output(model, name) for i, name in enumerate(names))
    weights = np.stack([o.dof_weights for o in outs])
    track = np.stack([o.track_weights for o in outs])
    derivatives = np.array([o.derivative for o in outs], dtype=np.intp)
    for array in (weights, track, derivatives):
        array.setflags(write=False)
    return OutputSet(outs, weights, track, derivatives)

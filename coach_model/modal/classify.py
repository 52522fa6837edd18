"""Names for the coach's modes, from where their kinetic energy lies and from their shape.

A mode is first assigned to the part holding most of its kinetic energy (``phi^T M phi`` split by
DOF group: body, bogies, axles, seat). Then:

- body: the body's displacement is split, orthogonally in the body's mass matrix, into rigid
  bounce, rigid pitch (about the body centre) and a flexible rest. The largest of the three names
  the mode; a flexible mode is the n-th bending mode where n + 1 is the number of nodes (sign
  changes along the body) of its flexible part, so a free-free-like first bending has 2 nodes,
  the second 3.
- bogies: bounce or pitch by which carries more energy; "in phase" / "out of phase" by the sign
  of the two bogies' motions, or "leading" / "trailing" when one bogie holds more than 90 % of it.
- axles: "axle hop" with the sign pattern of the four axles (``0`` below 10 % of the largest).
- seat: "seat bounce".
"""

from __future__ import annotations

import functools

import numpy as np
from numpy.typing import NDArray

from ..model.assembly import CoachModel
from ..model.elements import beam_interpolation_matrix
from ..model.rigid import rigid_point_vectors

__all__ = ["ENERGY_GROUPS", "energy_fractions", "mode_labels"]

#: The DOF groups kinetic energy is split into, in this order.
ENERGY_GROUPS = ("body", "bogies", "axles", "seat")

_ORDINALS = ("first", "second", "third", "fourth", "fifth", "sixth", "seventh", "eighth")
_SHAPE_SAMPLES = 201


def _group_indices(model: CoachModel) -> dict[str, NDArray[np.intp]]:
    seat = np.array([model.seat_dof] if model.seat_dof is not None else [], dtype=np.intp)
    return {"body": model.body_dofs, "bogies": model.bogie_dofs.ravel(),
            "axles": model.axle_dofs, "seat": seat}


def energy_fractions(model: CoachModel, shapes: NDArray) -> dict[str, NDArray[np.float64]]:
    """Share of each mode's kinetic energy held by the body, the bogies, the axles and the seat.

    Parameters
    ----------
    model : CoachModel
        The model the shapes belong to.
    shapes : ndarray, shape (n_dof, n_modes)
        Mode shapes as columns (real, or complex displacement parts).

    Returns
    -------
    dict of str to ndarray, shape (n_modes,)
        Fractions in [0, 1] summing to 1 per mode, keyed by ``ENERGY_GROUPS``.
    """
    # M has no coupling between the groups, so the energy splits exactly by rows.
    density = np.real(shapes.conj() * (model.M @ shapes))
    total = density.sum(axis=0)
    return {name: density[idx].sum(axis=0) / total
            for name, idx in _group_indices(model).items()}


@functools.lru_cache(maxsize=64)
def _body_geometry(body: str, n_elements: int | None, length: float):
    """Rigid basis (bounce, pitch about the centre) and shape samples of the body's DOFs."""
    x = np.linspace(0.0, length, _SHAPE_SAMPLES)
    if body == "lumped":
        basis = np.eye(2)
        samples = rigid_point_vectors(x - 0.5 * length)
    else:
        assert n_elements is not None
        nodes = np.linspace(0.0, length, n_elements + 1)
        basis = np.zeros((2 * (n_elements + 1), 2))
        basis[0::2, 0] = 1.0
        basis[0::2, 1] = nodes - 0.5 * length
        basis[1::2, 1] = 1.0
        samples = beam_interpolation_matrix(x, length=length, n_elements=n_elements)
    return basis, samples


def _ordinal(n: int) -> str:
    """'first' ... 'eighth', then '9th', '21st', '22nd', '23rd', '111th'."""
    if n <= len(_ORDINALS):
        return _ORDINALS[n - 1]
    suffix = "th" if 11 <= n % 100 <= 13 else {1: "st", 2: "nd", 3: "rd"}.get(n % 10, "th")
    return f"{n}{suffix}"


def _count_nodes(w: NDArray[np.float64]) -> NDArray[np.intp]:
    """Sign changes along axis 0 of each column, ignoring near-zero samples."""
    out = np.empty(w.shape[1], dtype=np.intp)
    for m in range(w.shape[1]):
        col = w[:, m]
        signs = np.sign(col[np.abs(col) > 1e-3 * np.max(np.abs(col))])
        out[m] = np.count_nonzero(signs[1:] != signs[:-1])
    return out


def _body_labels(model: CoachModel, phi: NDArray[np.float64]) -> list[str]:
    """Names of body-dominated modes, ``phi`` holding their shapes as columns."""
    idx = model.body_dofs
    Mb = model.M[np.ix_(idx, idx)]
    R, samples = _body_geometry(model.body, model.n_elements, model.params.body_length)
    phi_b = phi[idx]
    gram = R.T @ Mb @ R
    coeff = np.linalg.solve(gram, R.T @ Mb @ phi_b)
    # Energies in the M-orthogonal split: bounce, pitch (decoupled by the Gram matrix), rest.
    flexible = phi_b - R @ coeff
    e_bounce = coeff[0] ** 2 * gram[0, 0]
    e_pitch = coeff[1] ** 2 * gram[1, 1]
    e_flex = np.einsum("im,im->m", flexible, Mb @ flexible)
    bending = e_flex > np.maximum(e_bounce, e_pitch)
    orders = np.ones(phi.shape[1], dtype=np.intp)
    if np.any(bending):
        orders[bending] = np.maximum(_count_nodes(samples @ flexible[:, bending]) - 1, 1)
    labels = []
    for m in range(phi.shape[1]):
        if bending[m]:
            labels.append(f"{_ordinal(int(orders[m]))} body bending")
        else:
            labels.append("body bounce" if e_bounce[m] >= e_pitch[m] else "body pitch")
    return labels


def _bogie_label(model: CoachModel, phi: NDArray[np.float64]) -> str:
    b = model.bogie_dofs
    p = model.params
    z = phi[b[:, 0]]
    a = phi[b[:, 1]]
    e_bounce = p.bogie_mass * z**2
    e_pitch = p.bogie_pitch_inertia * a**2
    if e_bounce.sum() >= e_pitch.sum():
        motion, coord, energy = "bounce", z, e_bounce
    else:
        motion, coord, energy = "pitch", a, e_pitch
    share = energy / energy.sum()
    if share[0] > 0.9:
        return f"leading bogie {motion}"
    if share[1] > 0.9:
        return f"trailing bogie {motion}"
    phase = "in phase" if coord[0] * coord[1] > 0 else "out of phase"
    return f"bogie {motion}, {phase}"


def _axle_label(model: CoachModel, phi: NDArray[np.float64]) -> str:
    z = phi[model.axle_dofs]
    big = np.abs(z) >= 0.1 * np.max(np.abs(z))
    lead = z[np.argmax(big)]
    signs = ["0" if not s else ("+" if v * lead > 0 else "-") for v, s in zip(z, big, strict=True)]
    return f"axle hop ({' '.join(signs)})"


def mode_labels(model: CoachModel, shapes: NDArray[np.float64]) -> tuple[str, ...]:
    """A readable name for each (real) mode shape.

    Parameters
    ----------
    model : CoachModel
        The model the shapes belong to.
    shapes : ndarray, shape (n_dof, n_modes)
        Real mode shapes as columns.

    Returns
    -------
    tuple of str
        E.g. ``"body bounce"``, ``"first body bending"``, ``"bogie pitch, out of phase"``,
        ``"axle hop (+ + - -)"``, ``"seat bounce"``.
    """
    fractions = energy_fractions(model, shapes)
    names = list(fractions)
    dominant = np.argmax(np.stack([fractions[k] for k in names]), axis=0)
    labels = [""] * shapes.shape[1]
    body = np.flatnonzero(dominant == names.index("body"))
    if body.size:
        for m, label in zip(body, _body_labels(model, shapes[:, body]), strict=True):
            labels[m] = label
    for m in range(shapes.shape[1]):
        group = names[dominant[m]]
        if group == "bogies":
            labels[m] = _bogie_label(model, shapes[:, m])
        elif group == "axles":
            labels[m] = _axle_label(model, shapes[:, m])
        elif group == "seat":
            labels[m] = "seat bounce"
    return tuple(labels)

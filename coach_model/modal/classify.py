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

import numpy as np
from numpy.typing import NDArray

from ..model.assembly import CoachModel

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
    M = model.M
    out = {}
    total = np.zeros(shapes.shape[1])
    for name, idx in _group_indices(model).items():
        part = shapes[idx]
        energy = np.real(np.einsum("im,ij,jm->m", part.conj(), M[np.ix_(idx, idx)], part))
        out[name] = energy
        total += energy
    return {name: value / total for name, value in out.items()}


def _rigid_basis(model: CoachModel) -> NDArray[np.float64]:
    if model.body == "lumped":
        return np.eye(2)
    L = model.params.body_length
    n = model.n_elements
    assert n is not None
    x = np.linspace(0.0, L, n + 1)
    basis = np.zeros((2 * (n + 1), 2))
    basis[0::2, 0] = 1.0
    basis[0::2, 1] = x - 0.5 * L
    basis[1::2, 1] = 1.0
    return basis


def _count_nodes(w: NDArray[np.float64]) -> int:
    significant = np.abs(w) > 1e-3 * np.max(np.abs(w))
    signs = np.sign(w[significant])
    return int(np.count_nonzero(signs[1:] != signs[:-1]))


def _body_label(model: CoachModel, phi: NDArray[np.float64],
                samples: NDArray[np.float64]) -> str:
    idx = model.body_dofs
    Mb = model.M[np.ix_(idx, idx)]
    R = _rigid_basis(model)
    phi_b = phi[idx]
    gram = R.T @ Mb @ R
    coeff = np.linalg.solve(gram, R.T @ Mb @ phi_b)
    # Energies in the M-orthogonal split: bounce, pitch (decoupled by the Gram matrix), rest.
    rigid = R @ coeff
    flexible = phi_b - rigid
    e_bounce = coeff[0] ** 2 * gram[0, 0]
    e_pitch = coeff[1] ** 2 * gram[1, 1]
    e_flex = float(flexible @ Mb @ flexible)
    if e_flex > max(e_bounce, e_pitch):
        w = samples @ flexible
        order = max(_count_nodes(w) - 1, 1)
        name = _ORDINALS[order - 1] if order <= len(_ORDINALS) else f"{order}th"
        return f"{name} body bending"
    return "body bounce" if e_bounce >= e_pitch else "body pitch"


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
    table = np.stack([fractions[k] for k in names])
    dominant = np.argmax(table, axis=0)
    samples = None
    labels = []
    for m in range(shapes.shape[1]):
        group = names[dominant[m]]
        phi = shapes[:, m]
        if group == "body":
            if samples is None:
                L = model.params.body_length
                x = np.linspace(0.0, L, _SHAPE_SAMPLES)
                samples = model.body_displacement_matrix(x)[:, model.body_dofs]
            labels.append(_body_label(model, phi, samples))
        elif group == "bogies":
            labels.append(_bogie_label(model, phi))
        elif group == "axles":
            labels.append(_axle_label(model, phi))
        else:
            labels.append("seat bounce")
    return tuple(labels)

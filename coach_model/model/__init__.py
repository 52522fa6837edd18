"""Model assembly: beam elements, the rigid and flexible car body, suspension and track input."""

from .assembly import CoachModel, build_model, critical_compression
from .elements import (
    assemble_elements,
    assemble_uniform_beam,
    beam_interpolation_matrix,
    element_bending_stiffness,
    element_consistent_mass,
    element_geometric_stiffness,
    element_rotary_inertia,
    hermite_shape_functions,
)
from .rigid import rigid_body_on_supports, rigid_point_vectors

__all__ = [
    "CoachModel",
    "assemble_elements",
    "assemble_uniform_beam",
    "beam_interpolation_matrix",
    "build_model",
    "critical_compression",
    "element_bending_stiffness",
    "element_consistent_mass",
    "element_geometric_stiffness",
    "element_rotary_inertia",
    "hermite_shape_functions",
    "rigid_body_on_supports",
    "rigid_point_vectors",
]

"""Ready-made coaches, every value with its unit and its source.

``modern_coach`` is a modern standard-gauge passenger coach built on the *Manchester benchmark*
passenger vehicle (S. Iwnicki, "Manchester benchmarks for rail vehicle simulation", Vehicle System
Dynamics 30(3-4), 295-313, 1998, DOI 10.1080/00423119808969454), the vehicle most rail-dynamics
codes are compared on. The benchmark is a rigid-body vehicle; where the flexible body, the seat, the
wheel-rail junction or the internal damping needed a value it does not give, the value was
*chosen* here and the table says so and why. The benchmark's per-side values are doubled to the
vertical plane's totals (both sides together), as the parameters require.

Benchmark values as reproduced in the public TTB-2D code (DanielCanteroNTNU/TTB-2D, its
Manchester benchmark vehicle file, which doubles the per-side values as done here); the benchmark
paper itself was not at hand.
"""

from __future__ import annotations

from typing import Any

from .parameters import CoachParameters

__all__ = ["MODERN_COACH_TABLE", "PRESETS", "modern_coach", "preset"]

#: ``key: (value, unit, source)`` of the modern coach preset.
MODERN_COACH_TABLE: dict[str, tuple[Any, str, str]] = {
    "body_mass": (32000.0, "kg", "Manchester benchmark car body mass"),
    "body_length": (25.0, "m",
                    "chosen: 19 m bogie pitch + 3 m overhang at each end (TTB-2D's overhang for "
                    "this vehicle; the benchmark gives no body length)"),
    "body_bending_stiffness": (
        5.0e9, "N m^2",
        "chosen: free-free first bending at 11.3 Hz for 1280 kg/m over 25 m, within the "
        "2e9 to 6e9 N m^2 range of steel and aluminium coach shells; meets f1 >= 10 Hz "
        "with margin"),
    "body_section_rotary_inertia": (
        1280.0, "kg m",
        "chosen: m r^2 with section radius of gyration r = 1.0 m (about 3 m shell height)"),
    "body_damping_alpha": (0.0, "1/s", "chosen: no mass-proportional body damping"),
    "body_damping_beta": (
        2.8e-4, "s", "chosen: about 1 % structural damping of the first bending mode "
        "(zeta = beta omega / 2 at 11 Hz)"),
    "bogie_spacing": (19.0, "m", "Manchester benchmark, 2 x 9.5 m"),
    "bogie_mass": (2615.0, "kg", "Manchester benchmark bogie frame"),
    "bogie_pitch_inertia": (1476.0, "kg m^2", "Manchester benchmark bogie frame pitch inertia"),
    "wheelbase": (2.56, "m", "Manchester benchmark, 2 x 1.28 m"),
    "secondary_stiffness": (8.6e5, "N/m", "Manchester benchmark, 2 x 430 kN/m per bogie"),
    "secondary_damping": (4.0e4, "N s/m", "Manchester benchmark, 2 x 20 kN s/m per bogie"),
    "primary_stiffness": (2.4e6, "N/m", "Manchester benchmark, 2 x 1200 kN/m per axle"),
    "primary_damping": (8.0e3, "N s/m", "Manchester benchmark, 2 x 4 kN s/m per axle"),
    "axle_mass": (1813.0, "kg", "Manchester benchmark wheelset"),
    "contact_stiffness": (
        2.0e9, "N/m",
        "chosen: linearised Hertz contact 3/(2G) P^(1/3) with G = 4.57e-8 R^-0.149 m/N^(2/3) "
        "(Zhai's formula), R = 0.46 m, static wheel load 46 kN: about 1.0e9 N/m per wheel"),
    "contact_damping": (5.0e4, "N s/m",
                        "chosen: about 1.3 % of critical in axle hop (no source value)"),
    "seat_mass": (80.0, "kg", "chosen: 75 kg passenger plus cushion share"),
    "seat_stiffness": (6.4e4, "N/m", "chosen: seated-person vertical resonance at 4.5 Hz "
                       "(ISO 5982 range 4 to 6 Hz)"),
    "seat_damping": (1.6e3, "N s/m", "chosen: 35 % of critical (ISO 5982 range 0.3 to 0.5)"),
    "seat_position": (12.5, "m", "chosen: body centre, where bending contributes most"),
    "axial_force": (0.0, "N", "chosen: no drag at rest; drag studies set it explicitly"),
    "crosswind_added_mass": (0.0, "kg/m", "chosen: still air"),
}


def modern_coach(**changes: Any) -> CoachParameters:
    """The modern passenger coach preset (see the module docstring and ``MODERN_COACH_TABLE``).

    Parameters
    ----------
    **changes
        Parameters to override, keyed and in units as :class:`CoachParameters`. Rigid contact,
        ``contact_stiffness=None``, without a ``contact_damping`` of its own drops the preset's
        wheel-rail damper (rigid contact has none), as :meth:`CoachParameters.replace` does.

    Returns
    -------
    CoachParameters

    Examples
    --------
    >>> modern_coach(contact_stiffness=None).contact_damping is None
    True
    """
    values = {key: value for key, (value, _unit, _source) in MODERN_COACH_TABLE.items()}
    if "contact_stiffness" in changes and changes["contact_stiffness"] is None \
            and "contact_damping" not in changes:
        del values["contact_damping"]
    values.update(changes)
    return CoachParameters.from_dict(values)


#: Presets by name.
PRESETS = {"modern_coach": modern_coach}


def preset(name: str, **changes: Any) -> CoachParameters:
    """A preset coach by name.

    Parameters
    ----------
    name : str
        One of ``PRESETS`` (``"modern_coach"``).
    **changes
        Parameters to override.

    Returns
    -------
    CoachParameters
    """
    from .errors import ParameterError

    if name not in PRESETS:
        raise ParameterError("preset", name, f"one of {', '.join(PRESETS)}")
    return PRESETS[name](**changes)

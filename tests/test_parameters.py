"""CoachParameters: validation of every bad-input rule, derived quantities, JSON, presets."""

from __future__ import annotations

import dataclasses
import json
import math

import pytest

from coach_model import PARAMETER_INFO, CoachParameters, presets
from coach_model.errors import CoachModelError, ParameterError
from coach_model.model import critical_compression

MASS_KEYS = ["body_mass", "bogie_mass", "bogie_pitch_inertia", "axle_mass", "seat_mass"]
STRICT_POSITIVE_KEYS = [
    *MASS_KEYS, "body_length", "body_bending_stiffness", "bogie_spacing", "wheelbase",
    "secondary_stiffness", "primary_stiffness", "seat_stiffness"]
NON_NEGATIVE_KEYS = ["body_section_rotary_inertia", "body_damping_alpha", "body_damping_beta",
                     "secondary_damping", "primary_damping", "contact_damping", "seat_damping",
                     "crosswind_added_mass"]
REQUIRED_KEYS = [k for k, info in PARAMETER_INFO.items() if info["required"]]


def preset_dict():
    return presets.modern_coach().to_dict()


def assert_names(exc: pytest.ExceptionInfo, key: str, value: object) -> None:
    """The error names the key and the value, in its message and its attributes."""
    message = str(exc.value)
    assert key in message
    assert exc.value.key == key
    if isinstance(value, float) and math.isnan(value):
        assert "nan" in message
    else:
        assert repr(value) in message or str(value) in message
    assert exc.value.allowed  # a description of what is allowed


# -- good input ------------------------------------------------------------------------------
def test_preset_validates_and_is_a_parameters_object():
    coach = presets.modern_coach()
    assert isinstance(coach, CoachParameters)
    assert CoachParameters(**coach.to_dict()) == coach


def test_integers_are_accepted_and_stored_as_float():
    coach = presets.modern_coach(body_mass=32000)
    assert isinstance(coach.body_mass, float)
    assert coach.body_mass == 32000.0


@pytest.mark.parametrize("key", ["contact_stiffness", "body_pitch_inertia"])
def test_nullable_keys_accept_none(key):
    assert getattr(presets.modern_coach(**{key: None}), key) is None


def test_frozen():
    coach = presets.modern_coach()
    with pytest.raises(dataclasses.FrozenInstanceError):
        coach.body_mass = 1.0  # type: ignore[misc]


def test_keyword_only():
    values = list(preset_dict().values())
    with pytest.raises(TypeError):
        CoachParameters(*values)  # type: ignore[misc]


@pytest.mark.parametrize("x", [0.0, 25.0])
def test_seat_at_the_body_ends_is_allowed(x):
    assert presets.modern_coach(seat_position=x).seat_position == x


def test_outer_axles_exactly_at_the_body_ends_are_allowed():
    coach = presets.modern_coach(bogie_spacing=22.0, wheelbase=3.0)
    assert coach.axle_positions[0] == pytest.approx(0.0, abs=1e-12)
    assert coach.axle_positions[-1] == pytest.approx(25.0, abs=1e-12)


def test_replace_changes_one_key_and_validates():
    coach = presets.modern_coach()
    other = coach.replace(bogie_mass=3000.0)
    assert other.bogie_mass == 3000.0
    assert {k: v for k, v in other.to_dict().items() if k != "bogie_mass"} == \
        {k: v for k, v in coach.to_dict().items() if k != "bogie_mass"}
    with pytest.raises(ParameterError):
        coach.replace(bogie_mass=-1.0)


# -- derived quantities (from their definitions) ------------------------------------------------
def test_derived_quantities():
    c = presets.modern_coach(crosswind_added_mass=40.0, body_section_rotary_inertia=500.0)
    L = c.body_length
    assert c.body_mass_per_length == pytest.approx(c.body_mass / L + 40.0, rel=1e-15)
    # Uniform Rayleigh beam about its centre: m L^2 / 12 + rho_I L, plus the added mass's a L^3/12.
    assert c.lumped_pitch_inertia == pytest.approx(
        c.body_mass * L**2 / 12 + 500.0 * L + 40.0 * L**3 / 12, rel=1e-14)
    explicit = c.replace(body_pitch_inertia=1.5e6)
    assert explicit.lumped_pitch_inertia == pytest.approx(1.5e6 + 40.0 * L**3 / 12, rel=1e-14)
    b1, b2 = c.bogie_positions
    assert b2 - b1 == pytest.approx(c.bogie_spacing)
    assert 0.5 * (b1 + b2) == pytest.approx(L / 2)
    a = c.axle_positions
    assert a[1] - a[0] == pytest.approx(c.wheelbase)
    assert a[3] - a[2] == pytest.approx(c.wheelbase)
    assert 0.5 * (a[0] + a[1]) == pytest.approx(b1)
    assert list(a) == sorted(a)
    assert not c.rigid_contact
    assert c.replace(contact_stiffness=None).rigid_contact


# -- JSON and dicts ------------------------------------------------------------------------------
@pytest.mark.parametrize("changes", [{}, {"contact_stiffness": None},
                                     {"body_pitch_inertia": 1.7e6, "axial_force": -1e4},
                                     {"seat_position": 3.3, "crosswind_added_mass": 12.5}])
def test_json_round_trip(tmp_path, changes):
    coach = presets.modern_coach(**changes)
    path = tmp_path / "coach.json"
    coach.to_json(path)
    again = CoachParameters.from_json(path)
    assert again == coach
    assert again.to_dict() == coach.to_dict()
    # The file holds one flat object with every key.
    data = json.loads(path.read_text(encoding="utf-8"))
    assert set(data) == set(PARAMETER_INFO)


def test_from_dict_round_trip():
    coach = presets.modern_coach()
    assert CoachParameters.from_dict(coach.to_dict()) == coach


def test_from_json_invalid_json(tmp_path):
    path = tmp_path / "bad.json"
    path.write_text("{ not json", encoding="utf-8")
    with pytest.raises(ParameterError) as exc:
        CoachParameters.from_json(path)
    assert str(path) in str(exc.value)


@pytest.mark.parametrize("text", ["[1, 2, 3]", "42", '"a string"', "null"])
def test_from_json_non_object(tmp_path, text):
    path = tmp_path / "bad.json"
    path.write_text(text, encoding="utf-8")
    with pytest.raises(ParameterError) as exc:
        CoachParameters.from_json(path)
    assert "object" in str(exc.value)


def test_from_dict_refuses_non_mapping():
    with pytest.raises(ParameterError):
        CoachParameters.from_dict([("body_mass", 1.0)])


def test_parameter_error_is_a_value_error():
    assert issubclass(ParameterError, CoachModelError)
    assert issubclass(ParameterError, ValueError)


# -- presets -------------------------------------------------------------------------------------
def test_every_preset_value_has_unit_and_source():
    table = presets.MODERN_COACH_TABLE
    assert set(table) <= set(PARAMETER_INFO)
    assert set(REQUIRED_KEYS) <= set(table)
    for key, (value, unit, source) in table.items():
        assert isinstance(unit, str) and unit.strip(), key
        assert isinstance(source, str) and len(source.strip()) > 5, key
        assert unit == PARAMETER_INFO[key]["unit"], key
        assert getattr(presets.modern_coach(), key) == value


@pytest.mark.parametrize("name", sorted(presets.PRESETS))
def test_presets_validate(name):
    assert isinstance(presets.preset(name), CoachParameters)


def test_unknown_preset():
    with pytest.raises(ParameterError) as exc:
        presets.preset("tgv")
    assert_names(exc, "preset", "tgv")


def test_parameter_info_has_unit_and_meaning():
    for key, info in PARAMETER_INFO.items():
        assert info["unit"], key
        assert info["meaning"], key


# -- every bad-input rule ----------------------------------------------------------------------
def test_unknown_key():
    with pytest.raises(ParameterError) as exc:
        CoachParameters(**preset_dict(), body_colour=3.0)
    assert_names(exc, "body_colour", 3.0)


@pytest.mark.parametrize("key", REQUIRED_KEYS)
def test_missing_required_key(key):
    data = preset_dict()
    del data[key]
    with pytest.raises(ParameterError) as exc:
        CoachParameters.from_dict(data)
    assert key in str(exc.value)
    assert exc.value.key == key


@pytest.mark.parametrize("key", ["body_mass", "wheelbase", "contact_stiffness", "seat_position",
                                 "axial_force", "body_pitch_inertia"])
@pytest.mark.parametrize("value", ["32000", True, False, [1.0], {"v": 1.0}])
def test_wrong_type(key, value):
    with pytest.raises(ParameterError) as exc:
        presets.modern_coach(**{key: value})
    assert_names(exc, key, value)


@pytest.mark.parametrize("key", ["body_mass", "body_bending_stiffness", "secondary_damping",
                                 "seat_position", "axial_force", "contact_stiffness",
                                 "crosswind_added_mass"])
@pytest.mark.parametrize("value", [math.nan, math.inf, -math.inf])
def test_non_finite(key, value):
    with pytest.raises(ParameterError) as exc:
        presets.modern_coach(**{key: value})
    assert_names(exc, key, value)


@pytest.mark.parametrize("key", [*STRICT_POSITIVE_KEYS, "contact_stiffness", "body_pitch_inertia"])
@pytest.mark.parametrize("value", [0.0, -1.0])
def test_not_positive(key, value):
    with pytest.raises(ParameterError) as exc:
        presets.modern_coach(**{key: value})
    assert_names(exc, key, value)


@pytest.mark.parametrize("key", NON_NEGATIVE_KEYS)
def test_negative_damping_and_inertia_terms(key):
    with pytest.raises(ParameterError) as exc:
        presets.modern_coach(**{key: -1e-3})
    assert_names(exc, key, -1e-3)
    assert getattr(presets.modern_coach(**{key: 0.0}), key) == 0.0


@pytest.mark.parametrize("x", [-0.1, 25.1, -1e-9])
def test_seat_outside_the_body(x):
    with pytest.raises(ParameterError) as exc:
        presets.modern_coach(seat_position=x)
    assert_names(exc, "seat_position", x)


@pytest.mark.parametrize(("changes", "key"), [
    ({"bogie_spacing": 25.0}, "bogie_spacing"),          # spacing == length
    ({"bogie_spacing": 30.0}, "bogie_spacing"),          # spacing > length
    ({"wheelbase": 19.0}, "wheelbase"),                  # wheelbase == spacing
    ({"wheelbase": 20.0, "body_length": 50.0}, "wheelbase"),  # wheelbase > spacing
    ({"wheelbase": 6.5}, "wheelbase"),                   # spacing + wheelbase > length
    ({"bogie_spacing": 23.0, "wheelbase": 2.5}, "wheelbase"),
])
def test_bogies_that_do_not_fit(changes, key):
    with pytest.raises(ParameterError) as exc:
        presets.modern_coach(**changes)
    assert_names(exc, key, changes[key])


def test_too_much_compression_is_refused_and_just_below_is_accepted():
    coach = presets.modern_coach()
    limit = critical_compression(coach)
    assert limit > 0
    with pytest.raises(ParameterError) as exc:
        coach.replace(axial_force=-1.0001 * limit)
    assert_names(exc, "axial_force", -1.0001 * limit)
    with pytest.raises(ParameterError):
        coach.replace(axial_force=-10.0 * limit)
    assert coach.replace(axial_force=-0.999 * limit).axial_force == -0.999 * limit
    # Tension of any size is fine.
    assert coach.replace(axial_force=10.0 * limit).axial_force == 10.0 * limit

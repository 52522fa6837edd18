"""Track irregularity spectra and converters, against hand-typed formulas and quadrature.

Oracles: the spectra's formulas and constants typed in here from the reference tables (US FRA,
TTB-2D A04_Options.m citing Berawi; German ORE B176 / DB form), scipy quadrature of those
formulas, the reference order-of-magnitude standard deviations (wavelengths 1 to 80 m), and
variance preservation of every change of variable.
"""

from __future__ import annotations

import math

import numpy as np
import pytest
import scipy.integrate
from hypothesis import given, settings
from hypothesis import strategies as st

from coach_model.errors import ParameterError
from coach_model.track import (
    FRASpectrum,
    GermanSpectrum,
    TabulatedSpectrum,
    TrackSpectrum,
    WhiteNoiseSpectrum,
    cycles_per_metre_to_rad_per_metre,
    hertz_to_rad_per_second,
    one_sided_to_two_sided,
    rad_per_metre_to_cycles_per_metre,
    rad_per_second_to_hertz,
    spatial_to_hertz,
    spatial_to_temporal,
    temporal_to_spatial,
    track_spectrum,
    two_sided_to_one_sided,
    wavelength_to_wavenumber,
    wavenumber_to_wavelength,
)

# Typed in from the reference tables (m^2 rad/m), independent of the package's constants.
FRA_A = {1: 1.2107e-4, 2: 1.0181e-4, 3: 0.6816e-4, 4: 0.5376e-4, 5: 0.2095e-4, 6: 0.0339e-4}
GERMAN_A = {"low": 4.032e-7, "high": 1.080e-6}


def fra_by_hand(omega: float, cls: int) -> float:
    k, oc = 0.25, 0.8245
    return k * FRA_A[cls] * oc**2 / (omega**2 * (omega**2 + oc**2))


def german_by_hand(omega: float, level: str) -> float:
    oc, orr = 0.8246, 0.0206
    return GERMAN_A[level] * oc**2 / ((omega**2 + orr**2) * (omega**2 + oc**2))


def quad_band(f, omega_lo: float, omega_hi: float) -> float:
    """Integral of f over [omega_lo, omega_hi] by quadrature in log space."""
    return scipy.integrate.quad(lambda u: f(math.exp(u)) * math.exp(u), math.log(omega_lo),
                                math.log(omega_hi), epsabs=0.0, epsrel=1e-12, limit=200)[0]


WAVENUMBERS = (0.01, 0.1, 0.8245, 2.0, 4.0)


@pytest.mark.parametrize("cls", range(1, 7))
def test_fra_values_match_the_formula(cls):
    spectrum = FRASpectrum(cls)
    for omega in WAVENUMBERS:
        assert spectrum.spatial_psd(omega) == pytest.approx(fra_by_hand(omega, cls), rel=1e-13)


@pytest.mark.parametrize("level", ["low", "high"])
def test_german_values_match_the_formula(level):
    spectrum = GermanSpectrum(level)
    for omega in WAVENUMBERS:
        assert spectrum.spatial_psd(omega) == pytest.approx(german_by_hand(omega, level),
                                                            rel=1e-13)


def test_fra_at_the_cutoff_is_half_the_low_frequency_asymptote():
    # At Omega = Omega_c: S = k A / (2 Omega_c^2), a closed form of the formula.
    s = FRASpectrum(3).spatial_psd(0.8245)
    assert s == pytest.approx(0.25 * 0.6816e-4 / (2 * 0.8245**2), rel=1e-13)


def test_fra_ordering_and_ratios():
    omega = np.geomspace(0.02, 6.0, 17)
    values = np.array([FRASpectrum(c).spatial_psd(omega) for c in range(1, 7)])
    assert np.all(np.diff(values, axis=0) < 0.0)  # class 1 worst > ... > class 6 best
    np.testing.assert_allclose(values[0] / values[3], 1.2107 / 0.5376, rtol=1e-13)


def test_german_high_over_low_is_the_roughness_ratio():
    omega = np.geomspace(0.005, 10.0, 11)
    ratio = GermanSpectrum("high").spatial_psd(omega) / GermanSpectrum("low").spatial_psd(omega)
    np.testing.assert_allclose(ratio, 1.080e-6 / 4.032e-7, rtol=1e-13)


@pytest.mark.parametrize(("name", "sigma_mm"), [
    ("FRA1", 18.2), ("FRA4", 12.1), ("FRA6", 3.05), ("german_low", 2.07), ("german_high", 3.39),
])
def test_reference_standard_deviations_1_to_80_m(name, sigma_mm):
    sigma = track_spectrum(name).standard_deviation(wavelength_range=(1.0, 80.0))
    assert sigma * 1e3 == pytest.approx(sigma_mm, rel=0.01)


@pytest.mark.parametrize(("lam_min", "lam_max"), [(1.0, 80.0), (1.524, 304.8), (3.0, 3.5),
                                                  (0.2, 2000.0)])
def test_closed_form_variance_against_quadrature(lam_min, lam_max):
    lo, hi = 2 * math.pi / lam_max, 2 * math.pi / lam_min
    for cls in (1, 5):
        assert FRASpectrum(cls).variance(wavelength_range=(lam_min, lam_max)) == \
            pytest.approx(quad_band(lambda o, c=cls: fra_by_hand(o, c), lo, hi), rel=1e-10)
    for level in ("low", "high"):
        assert GermanSpectrum(level).variance(wavelength_range=(lam_min, lam_max)) \
            == pytest.approx(quad_band(lambda o, lv=level: german_by_hand(o, lv), lo, hi),
                             rel=1e-10)


def test_band_integrals_closed_form_agree_with_the_generic_quadrature():
    # Second method: the base class's numerical integral against the subclasses' closed forms.
    edges = np.geomspace(0.05, 8.0, 9)
    for spectrum in (FRASpectrum(2), GermanSpectrum("low")):
        numeric = TrackSpectrum._band_integrals(spectrum, edges)
        np.testing.assert_allclose(spectrum.band_integrals(edges), numeric, rtol=1e-10)
        assert spectrum.band_integrals(edges).sum() == pytest.approx(
            spectrum.variance(wavelength_range=(2 * math.pi / 8.0, 2 * math.pi / 0.05)), rel=1e-12)


def test_german_total_variance_is_finite_and_matches_quadrature():
    expected = scipy.integrate.quad(lambda o: german_by_hand(o, "high"), 0.0, 2 * math.pi,
                                    points=[0.0206, 0.8246], epsrel=1e-12, limit=200)[0]
    got = GermanSpectrum("high").variance(wavelength_range=(1.0, math.inf))
    assert got == pytest.approx(expected, rel=1e-10)


def test_fra_variance_to_infinite_wavelength_is_refused():
    with pytest.raises(ParameterError) as info:
        FRASpectrum(1).variance(wavelength_range=(1.0, math.inf))
    assert info.value.key == "wavelength_range"


@pytest.mark.parametrize("speed", [10.0, 83.3])
def test_temporal_psd_preserves_the_variance(speed):
    spectrum = FRASpectrum(4)
    lo, hi = 2 * math.pi / 80.0, 2 * math.pi / 1.0
    spatial = quad_band(lambda o: fra_by_hand(o, 4), lo, hi)
    temporal = quad_band(lambda w: spectrum.temporal_psd(w, speed=speed), speed * lo, speed * hi)
    assert temporal == pytest.approx(spatial, rel=1e-10)
    # and pointwise S(omega) = S(omega / v) / v
    assert spectrum.temporal_psd(3.0, speed=speed) == pytest.approx(
        fra_by_hand(3.0 / speed, 4) / speed, rel=1e-13)


@pytest.mark.parametrize("speed", [20.0, 55.0])
def test_per_hertz_preserves_the_variance(speed):
    lo, hi = 2 * math.pi / 80.0, 2 * math.pi / 1.0

    def g_of_f(f):
        _, g = spatial_to_hertz(np.array([2 * math.pi * f / speed]),
                                np.array([german_by_hand(2 * math.pi * f / speed, "low")]),
                                speed=speed)
        return float(g[0])

    f_lo, f_hi = speed * lo / (2 * math.pi), speed * hi / (2 * math.pi)
    assert quad_band(g_of_f, f_lo, f_hi) == pytest.approx(
        quad_band(lambda o: german_by_hand(o, "low"), lo, hi), rel=1e-10)
    f, g = spatial_to_hertz(np.array([0.5]), np.array([2.0e-6]), speed=speed)
    assert f[0] == pytest.approx(speed * 0.5 / (2 * math.pi))
    assert g[0] == pytest.approx(2 * math.pi / speed * 2.0e-6)


def test_spatial_temporal_round_trip():
    omega_s = np.array([0.1, 1.0, 3.0])
    s = np.array([1e-4, 2e-6, 3e-8])
    w, sw = spatial_to_temporal(omega_s, s, speed=40.0)
    np.testing.assert_allclose(w, 40.0 * omega_s)
    np.testing.assert_allclose(sw, s / 40.0)
    back_o, back_s = temporal_to_spatial(w, sw, speed=40.0)
    np.testing.assert_allclose(back_o, omega_s, rtol=1e-15)
    np.testing.assert_allclose(back_s, s, rtol=1e-15)


def test_cycles_per_metre_round_trip_and_variance():
    n = np.array([0.01, 0.2, 0.9])
    g = np.array([3e-3, 4e-6, 5e-9])
    omega_s, s = cycles_per_metre_to_rad_per_metre(n, g)
    np.testing.assert_allclose(omega_s, 2 * math.pi * n)
    np.testing.assert_allclose(s, g / (2 * math.pi))
    n2, g2 = rad_per_metre_to_cycles_per_metre(omega_s, s)
    np.testing.assert_allclose(n2, n, rtol=1e-15)
    np.testing.assert_allclose(g2, g, rtol=1e-15)

    # Variance: integral over n of G(n) = integral over Omega of S(Omega).
    def g_of_n(x):
        omega = 2 * math.pi * x
        return float(rad_per_metre_to_cycles_per_metre(omega, fra_by_hand(omega, 2))[1])

    lo, hi = 2 * math.pi / 80.0, 2 * math.pi / 1.0
    assert quad_band(g_of_n, 1 / 80.0, 1.0) == pytest.approx(
        quad_band(lambda o: fra_by_hand(o, 2), lo, hi), rel=1e-10)


def test_hertz_round_trip():
    f = np.array([0.5, 2.0, 30.0])
    g = np.array([1.0, 2.0, 3.0])
    w, s = hertz_to_rad_per_second(f, g)
    np.testing.assert_allclose(w, 2 * math.pi * f)
    np.testing.assert_allclose(s, g / (2 * math.pi))
    f2, g2 = rad_per_second_to_hertz(w, s)
    np.testing.assert_allclose(f2, f, rtol=1e-15)
    np.testing.assert_allclose(g2, g, rtol=1e-15)


def test_two_sided_integral_over_the_whole_axis_equals_the_one_sided():
    lo, hi = 0.1, 5.0
    one = quad_band(lambda o: fra_by_hand(o, 1), lo, hi)

    def two_sided(o):
        return float(one_sided_to_two_sided(fra_by_hand(abs(o), 1)))

    whole = (scipy.integrate.quad(two_sided, -hi, -lo, epsrel=1e-12, limit=200)[0]
             + scipy.integrate.quad(two_sided, lo, hi, epsrel=1e-12, limit=200)[0])
    assert whole == pytest.approx(one, rel=1e-9)
    np.testing.assert_allclose(two_sided_to_one_sided(one_sided_to_two_sided([1.0, 3.0])),
                               [1.0, 3.0])
    assert float(one_sided_to_two_sided(4.0)) == 2.0


def test_wavelength_wavenumber():
    assert wavelength_to_wavenumber(2 * math.pi) == pytest.approx(1.0)
    np.testing.assert_allclose(wavenumber_to_wavelength([1.0, 2 * math.pi]), [2 * math.pi, 1.0])
    with pytest.raises(ParameterError) as info:
        wavelength_to_wavenumber(0.0)
    assert info.value.key == "wavelength"


def test_array_in_array_out():
    spectrum = GermanSpectrum("low")
    omega = np.array([[0.1, 0.2], [0.3, 0.4]])
    out = spectrum.spatial_psd(omega)
    assert out.shape == (2, 2)
    assert out[1, 0] == pytest.approx(german_by_hand(0.3, "low"), rel=1e-13)
    assert isinstance(spectrum.spatial_psd(0.3), float)
    assert spectrum.temporal_psd(omega, speed=30.0).shape == (2, 2)


@settings(max_examples=30, deadline=None)
@given(st.floats(0.01, 20.0), st.floats(1.0, 120.0), st.integers(1, 6))
def test_temporal_times_speed_is_spatial(omega_s, speed, cls):
    spectrum = FRASpectrum(cls)
    assert spectrum.temporal_psd(speed * omega_s, speed=speed) * speed == pytest.approx(
        spectrum.spatial_psd(omega_s), rel=1e-12)


@pytest.mark.parametrize("bad", [0.0, -1.0, math.nan, math.inf, [1.0, 0.0], "x"])
def test_bad_wavenumber(bad):
    with pytest.raises(ParameterError) as info:
        FRASpectrum(1).spatial_psd(bad)
    assert info.value.key == "wavenumber"


@pytest.mark.parametrize("bad", [0.0, -3.0, math.nan, math.inf, "fast", True, None])
def test_bad_speed(bad):
    with pytest.raises(ParameterError) as info:
        GermanSpectrum("high").temporal_psd(1.0, speed=bad)
    assert info.value.key == "speed"


def test_bad_omega():
    with pytest.raises(ParameterError) as info:
        GermanSpectrum("high").temporal_psd([1.0, -1.0], speed=10.0)
    assert info.value.key == "omega"


@pytest.mark.parametrize("bad", [0, 7, 1.5, True, "1"])
def test_bad_fra_class(bad):
    with pytest.raises(ParameterError) as info:
        FRASpectrum(bad)
    assert info.value.key == "track_class"


def test_bad_german_level():
    with pytest.raises(ParameterError) as info:
        GermanSpectrum("medium")
    assert info.value.key == "level"


def test_bad_variance_band():
    with pytest.raises(ParameterError) as info:
        FRASpectrum(1).variance(wavelength_range=(10.0, 5.0))
    assert info.value.key == "wavelength_range"
    with pytest.raises(ParameterError) as info:
        FRASpectrum(1).variance(wavelength_range=(0.0, 5.0))
    assert info.value.key == "wavelength_range"


def test_factory_names():
    for cls in range(1, 7):
        spectrum = track_spectrum(f"FRA{cls}")
        assert isinstance(spectrum, FRASpectrum)
        assert spectrum.track_class == cls
    assert track_spectrum("fra 4") == FRASpectrum(4)
    assert track_spectrum("German-High") == GermanSpectrum("high")
    assert track_spectrum("german_low").level == "low"
    assert FRASpectrum(1).wavelength_range == (1.524, 304.8)
    assert "FRA" in FRASpectrum(1).name and FRASpectrum(1).description
    for bad in ("FRA7", "sncf", 3, None, "FRA class 0", "german_medium", "white_noise"):
        with pytest.raises(ParameterError, match="allowed") as info:
            track_spectrum(bad)
        assert info.value.key == "name"


EVERY_KIND_OF_SPECTRUM = [
    *(FRASpectrum(c) for c in range(1, 7)),
    GermanSpectrum("low"), GermanSpectrum("high"),
    WhiteNoiseSpectrum(2.5e-7), WhiteNoiseSpectrum(1.0e4, kind="force"),
    WhiteNoiseSpectrum(0.1), WhiteNoiseSpectrum(np.float32(0.1)),  # a level with 17 digits
    WhiteNoiseSpectrum(1e-300), WhiteNoiseSpectrum(3, kind="displacement"),
]


@pytest.mark.parametrize("spectrum", EVERY_KIND_OF_SPECTRUM, ids=lambda s: s.name)
def test_names_round_trip(spectrum):
    again = track_spectrum(spectrum.name)
    assert again == spectrum
    assert type(again) is type(spectrum)
    # The same spectrum, not just an equal label: same values.
    if getattr(spectrum, "kind", "displacement") == "displacement":
        assert again.spatial_psd(0.7) == spectrum.spatial_psd(0.7)
    assert again.temporal_psd(5.0, speed=30.0) == spectrum.temporal_psd(5.0, speed=30.0)


def test_spectrum_names_are_distinct():
    names = [s.name for s in EVERY_KIND_OF_SPECTRUM]
    assert len(set(names)) == len(names)


@pytest.mark.parametrize(("name", "expected"), [
    ("FRA class 4", FRASpectrum(4)), ("fra_class_6", FRASpectrum(6)), ("FRA-1", FRASpectrum(1)),
    ("German low interference", GermanSpectrum("low")), ("GERMAN HIGH", GermanSpectrum("high")),
    ("white_displacement:1e-6", WhiteNoiseSpectrum(1e-6)),
    ("White Force: 1e4", WhiteNoiseSpectrum(1e4, kind="force")),
    ("white noise displacement:2.5e-07", WhiteNoiseSpectrum(2.5e-7)),
])
def test_names_in_other_spellings(name, expected):
    assert track_spectrum(name) == expected


def test_white_noise_names_carry_kind_and_exact_level():
    assert WhiteNoiseSpectrum(2.5e-7).name == "white_displacement:2.5e-07"
    assert WhiteNoiseSpectrum(1.0e4, kind="force").name == "white_force:10000.0"
    assert track_spectrum("white_force:10000").level == 1.0e4


@pytest.mark.parametrize("name", ["white_force:0", "white_displacement:-1e-6",
                                  "white_force:nan", "white_force:inf", "white_force:",
                                  "white_displacement:abc", "white_force:1e-6 m"])
def test_white_noise_names_with_a_bad_level(name):
    with pytest.raises(ParameterError) as info:
        track_spectrum(name)
    assert info.value.key == "name"
    assert "LEVEL" in info.value.allowed and "> 0" in info.value.allowed


def test_tabulated_spectrum_cannot_be_looked_up_by_name():
    table = TabulatedSpectrum([1.0, 10.0, 100.0], [1e-8, 1e-6, 1e-4])
    assert table.name == "tabulated"
    with pytest.raises(ParameterError) as info:
        track_spectrum(table.name)
    assert info.value.key == "name"
    assert "TabulatedSpectrum" in info.value.allowed


@pytest.mark.parametrize("name", ["FRA4", "FRA class 4", "german_high", "white_force:1.0"])
def test_tabulated_spectrum_may_not_take_a_standard_name(name):
    with pytest.raises(ParameterError) as info:
        TabulatedSpectrum([1.0, 10.0], [1e-8, 1e-6], name=name)
    assert info.value.key == "name"


@pytest.mark.parametrize("name", ["", "  ", 3, None])
def test_tabulated_spectrum_needs_a_label(name):
    with pytest.raises(ParameterError) as info:
        TabulatedSpectrum([1.0, 10.0], [1e-8, 1e-6], name=name)
    assert info.value.key == "name"


def test_tabulated_spectrum_keeps_a_free_label():
    assert TabulatedSpectrum([1.0, 10.0], [1e-8, 1e-6], name="measured, line 4").name == \
        "measured, line 4"


def test_white_noise_displacement():
    spectrum = WhiteNoiseSpectrum(2.5e-7)
    np.testing.assert_allclose(spectrum.spatial_psd([0.1, 7.0]), 2.5e-7)
    np.testing.assert_allclose(spectrum.temporal_psd([1.0, 100.0], speed=50.0), 2.5e-7 / 50.0)
    assert spectrum.variance(wavelength_range=(1.0, 10.0)) == pytest.approx(
        2.5e-7 * (2 * math.pi / 1.0 - 2 * math.pi / 10.0), rel=1e-13)


def test_white_noise_force_is_temporal_only():
    spectrum = WhiteNoiseSpectrum(1.0e4, kind="force")
    np.testing.assert_allclose(spectrum.temporal_psd([1.0, 9.0], speed=10.0), 1.0e4)
    np.testing.assert_allclose(spectrum.temporal_psd([1.0, 9.0], speed=80.0), 1.0e4)
    with pytest.raises(ParameterError) as info:
        spectrum.spatial_psd(1.0)
    assert info.value.key == "kind"
    with pytest.raises(ParameterError):
        spectrum.variance(wavelength_range=(1.0, 10.0))
    for bad in ({"level": 0.0}, {"level": 1.0, "kind": "velocity"}):
        with pytest.raises(ParameterError):
            WhiteNoiseSpectrum(**bad)


# --- tabulated -------------------------------------------------------------------------------

def test_tabulated_reproduces_an_analytic_spectrum_at_its_points():
    wavelengths = np.geomspace(1.0, 100.0, 25)
    omega = 2 * math.pi / wavelengths
    values = np.array([fra_by_hand(o, 4) for o in omega])
    table = TabulatedSpectrum(wavelengths, values)
    np.testing.assert_allclose(table.spatial_psd(omega), values, rtol=1e-12)
    assert table.wavelength_range == pytest.approx((1.0, 100.0))
    # between points, log-log interpolation of a smooth spectrum is close (not exact)
    mid = np.sqrt(omega[:-1] * omega[1:])
    np.testing.assert_allclose(table.spatial_psd(mid), [fra_by_hand(o, 4) for o in mid],
                               rtol=0.02)


def test_tabulated_power_law_is_exact_between_points_and_in_its_variance():
    c, p = 3.0e-6, -3.0
    wavelengths = np.array([50.0, 20.0, 5.0, 2.0])  # decreasing order accepted
    omega = 2 * math.pi / wavelengths
    table = TabulatedSpectrum(wavelengths, c * omega**p)
    q = np.geomspace(omega.min(), omega.max(), 13)
    np.testing.assert_allclose(table.spatial_psd(q), c * q**p, rtol=1e-12)
    lo, hi = 2 * math.pi / 40.0, 2 * math.pi / 3.0
    exact = c * (lo ** (p + 1) - hi ** (p + 1)) / -(p + 1)
    assert table.variance(wavelength_range=(3.0, 40.0)) == pytest.approx(exact,
                                                                                    rel=1e-12)
    # a slope of -1 (the logarithmic case)
    table1 = TabulatedSpectrum(wavelengths, c / omega)
    assert table1.variance(wavelength_range=(3.0, 40.0)) == pytest.approx(
        c * math.log(hi / lo), rel=1e-12)


def test_tabulated_cycles_per_metre_input_is_converted_once():
    wavelengths = np.geomspace(2.0, 60.0, 8)
    n = 1.0 / wavelengths
    g = np.array([2 * math.pi * german_by_hand(2 * math.pi * x, "high") for x in n])
    table = TabulatedSpectrum(wavelengths, g, convention="cycles/m one-sided")
    omega = 2 * math.pi / wavelengths
    np.testing.assert_allclose(table.spatial_psd(omega),
                               [german_by_hand(o, "high") for o in omega], rtol=1e-12)
    two = TabulatedSpectrum(wavelengths, g / 2, convention="cycles/m two-sided")
    np.testing.assert_allclose(two.psd, table.psd, rtol=1e-14)
    two_rad = TabulatedSpectrum(wavelengths, table.psd[::-1] / 2, convention="rad/m two-sided")
    np.testing.assert_allclose(two_rad.psd, table.psd, rtol=1e-14)


def test_tabulated_refuses_extrapolation_unless_asked():
    wavelengths = np.array([2.0, 10.0, 50.0])
    omega = 2 * math.pi / wavelengths
    values = 1e-6 * omega**-2.0
    table = TabulatedSpectrum(wavelengths, values)
    with pytest.raises(ParameterError, match="tabulated range") as info:
        table.spatial_psd(2 * math.pi / 1.0)
    assert info.value.key == "wavenumber"
    with pytest.raises(ParameterError):
        table.variance(wavelength_range=(1.0, 10.0))
    with pytest.raises(ParameterError):
        table.variance(wavelength_range=(2.0, math.inf))
    extended = TabulatedSpectrum(wavelengths, values, extrapolate=True)
    q = np.array([2 * math.pi / 200.0, 2 * math.pi / 0.5])
    np.testing.assert_allclose(extended.spatial_psd(q), 1e-6 * q**-2.0, rtol=1e-12)


@pytest.mark.parametrize(("wavelengths", "values", "key"), [
    ([1.0], [1.0], "wavelengths"),
    ([1.0, 2.0, 2.0], [1.0, 1.0, 1.0], "wavelengths"),
    ([1.0, 3.0, 2.0], [1.0, 1.0, 1.0], "wavelengths"),
    ([0.0, 2.0], [1.0, 1.0], "wavelengths"),
    ([1.0, 2.0], [1.0, 0.0], "values"),
    ([1.0, 2.0], [1.0, math.nan], "values"),
    ([1.0, 2.0], [1.0, 1.0, 1.0], "values"),
    ([[1.0, 2.0]], [[1.0, 1.0]], "wavelengths"),
])
def test_tabulated_bad_input(wavelengths, values, key):
    with pytest.raises(ParameterError) as info:
        TabulatedSpectrum(wavelengths, values)
    assert info.value.key == key


def test_tabulated_bad_convention_and_immutability():
    with pytest.raises(ParameterError) as info:
        TabulatedSpectrum([1.0, 2.0], [1.0, 1.0], convention="per Hz")
    assert info.value.key == "convention"
    table = TabulatedSpectrum([1.0, 2.0], [1.0, 1.0])
    with pytest.raises(ValueError):
        table.psd[0] = 3.0

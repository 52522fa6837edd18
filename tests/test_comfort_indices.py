"""Comfort indices (ISO 2631-1, EN 12299, Sperling) against closed forms and second methods.

Oracles: scipy.integrate.quad of an independently coded weighting (the analog formulas of
ISO 8041-1, written out again here) times an analytic PSD; narrow-band PSDs whose answer is
|W(f0)| times the r.m.s.; closed forms of sinusoids (r.m.s. A/sqrt 2, crest factor sqrt 2, VDV
(3 A^4 T / 8)^(1/4) over whole periods); records built with a known 95th percentile; a simulated
Gaussian process against the chi-square model (scipy.stats.chi2); Sperling's worked value.
"""

from __future__ import annotations

import math
import time

import numpy as np
import pytest

from coach_model import comfort
from coach_model.comfort import en12299, iso2631, sperling
from coach_model.errors import ParameterError

TWO_PI = 2.0 * math.pi


def _wk_independent(f: float) -> float:
    """|Wk(j 2 pi f)| from the ISO 8041-1 formulas, coded again (not the package's)."""
    s = 1j * TWO_PI * f
    w = {i: TWO_PI * fi for i, fi in {1: 0.4, 2: 100.0, 3: 12.5, 4: 12.5, 5: 2.37,
                                      6: 3.35}.items()}
    q = 1 / math.sqrt(2)
    hh = 1 / (1 + w[1] / (q * s) + (w[1] / s) ** 2)
    hl = 1 / (1 + s / (q * w[2]) + (s / w[2]) ** 2)
    ht = (1 + s / w[3]) / (1 + s / (0.63 * w[4]) + (s / w[4]) ** 2)
    hs = (1 + s / (0.91 * w[5]) + (s / w[5]) ** 2) / (1 + s / (0.91 * w[6]) + (s / w[6]) ** 2)
    return abs(hh * hl * ht * hs * (w[5] / w[6]) ** 2)


def _narrow_band(f0: float, variance: float, f: np.ndarray, width: float = 0.02) -> np.ndarray:
    """A Gaussian-shaped narrow-band PSD centred on f0 with the given integral over f."""
    g = np.exp(-0.5 * ((f - f0) / width) ** 2)
    return g * variance / np.trapezoid(g, f)


# --- ISO 2631-1 -----------------------------------------------------------------------------

def test_weighted_rms_from_psd_against_quad_of_an_independent_weighting():
    import scipy.integrate

    def g(f):
        return 0.02 / (1.0 + (f / 3.0) ** 2)  # (m/s^2)^2/Hz

    exact, _ = scipy.integrate.quad(lambda f: _wk_independent(f) ** 2 * g(f), 0.1, 50.0,
                                    limit=200, epsabs=0, epsrel=1e-10)
    f = np.linspace(0.1, 50.0, 2001)
    got = iso2631.weighted_rms_from_psd(f, g(f), weighting="Wk")
    assert got == pytest.approx(math.sqrt(exact), rel=1e-6)
    trapezoid = iso2631.weighted_rms_from_psd(f, g(f), weighting="Wk", integration="trapezoid")
    assert trapezoid == pytest.approx(math.sqrt(exact), rel=1e-4)


@pytest.mark.parametrize(("name", "f0"), [("Wb", 1.0), ("Wb", 6.0), ("Wd", 2.0), ("Wk", 10.0)])
def test_narrow_band_psd_gives_weighting_factor_times_rms(name, f0):
    f = np.linspace(0.0, 40.0, 8001)
    got = iso2631.weighted_rms_from_psd(f, _narrow_band(f0, 0.25, f), weighting=name)
    expected = comfort.weighting_magnitude(name, [f0])[0] * 0.5
    assert got == pytest.approx(expected, rel=2e-3)


def test_psd_functions_are_vectorised_over_outputs():
    f = np.linspace(0.0, 40.0, 1000)
    g = np.stack([_narrow_band(f0, 0.1 * (k + 1), f) for k, f0 in enumerate((1, 2, 4))], axis=1)
    a = iso2631.weighted_rms_from_psd(f, g, weighting="Wb")
    assert a.shape == (3,)
    for k in range(3):
        assert a[k] == pytest.approx(iso2631.weighted_rms_from_psd(f, g[:, k], weighting="Wb"))
    s = sperling.sperling_from_psd(f, g)
    assert s.value.shape == (3,) and len(s.ride_quality) == 3
    n = en12299.mean_comfort_vertical_from_psd(f, g)
    assert n.value.shape == (3,) and len(n.label) == 3


def test_weighted_rms_of_a_sinusoid_record_matches_the_spectral_value():
    fs, f0, amplitude = 250.0, 4.0, 0.3
    t = np.arange(0.0, 60.0, 1.0 / fs)
    x = amplitude * np.sin(TWO_PI * f0 * t)
    got = iso2631.weighted_rms(x, fs, weighting="Wb", discard_s=10.0)
    f = np.linspace(0.0, 20.0, 4001)
    spectral = iso2631.weighted_rms_from_psd(f, _narrow_band(f0, amplitude**2 / 2, f, 0.01),
                                             weighting="Wb")
    assert got == pytest.approx(spectral, rel=6e-3)


def test_weighted_rms_of_filtered_noise_matches_the_spectral_value():
    fs, sigma = 400.0, 0.5
    rng = np.random.default_rng(20261216)
    x = sigma * rng.standard_normal((int(600 * fs), 2))  # white: G = 2 sigma^2 / fs to fs/2
    got = iso2631.weighted_rms(x, fs, weighting="Wk", discard_s=5.0)
    f = np.linspace(0.0, fs / 2.0, 4001)
    spectral = iso2631.weighted_rms_from_psd(f, np.full(f.size, 2.0 * sigma**2 / fs),
                                             weighting="Wk")
    # statistical error of a 600 s estimate of a ~10 Hz-wide process: about 1 % (1/(2 sqrt BT))
    np.testing.assert_allclose(got, spectral, rtol=0.03)


def test_vdv_of_a_sinusoid_in_closed_form():
    fs, f0, amplitude = 500.0, 2.0, 0.7
    t = np.arange(0.0, 10.0, 1.0 / fs)  # 20 whole periods
    x = amplitude * np.sin(TWO_PI * f0 * t)
    closed = (3.0 * amplitude**4 * 10.0 / 8.0) ** 0.25
    assert iso2631.vibration_dose_value(x, fs, weighting=None) == pytest.approx(closed, rel=1e-9)
    # through Wk: the weighted amplitude, over the kept whole periods
    t = np.arange(0.0, 40.0, 1.0 / fs)
    weighted = iso2631.vibration_dose_value(amplitude * np.sin(TWO_PI * f0 * t), fs,
                                            weighting="Wk", discard_s=10.0)
    a_w = amplitude * comfort.weighting_magnitude("Wk", [f0])[0]
    assert weighted == pytest.approx((3.0 * a_w**4 * 30.0 / 8.0) ** 0.25, rel=5e-3)


def test_crest_factor_of_a_sinusoid_is_sqrt_two():
    fs = 400.0
    t = np.arange(0.0, 30.0, 1.0 / fs)
    x = 0.2 * np.sin(TWO_PI * 5.0 * t + 0.3)
    # the sampled peak misses the true one by at most 1 - cos(pi f0 / fs) = 7.7e-4
    assert iso2631.crest_factor(x, fs, weighting=None) == pytest.approx(math.sqrt(2), rel=1e-3)
    weighted = iso2631.crest_factor(x, fs, weighting="Wk", discard_s=10.0)
    assert weighted == pytest.approx(math.sqrt(2), rel=2e-3)


@pytest.mark.parametrize(("a_w", "label"), [
    (0.1, "not uncomfortable"),
    (0.315, "a little uncomfortable"),
    (0.55, "a little uncomfortable to fairly uncomfortable"),
    (0.7, "fairly uncomfortable"),
    (0.9, "fairly uncomfortable to uncomfortable"),
    (1.1, "uncomfortable"),
    (1.3, "uncomfortable to very uncomfortable"),
    (2.2, "very uncomfortable to extremely uncomfortable"),
    (3.0, "extremely uncomfortable"),
])
def test_comfort_reaction_labels_with_overlaps(a_w, label):
    assert iso2631.comfort_reaction(a_w) == label


# --- EN 12299 -------------------------------------------------------------------------------

def _stepped_record(amplitudes, fs=250.0, f0=4.0):
    """Consecutive 5 s windows of a sinusoid with the given peak amplitudes (whole periods)."""
    t = np.arange(0.0, 5.0, 1.0 / fs)
    return np.concatenate([a * np.sin(TWO_PI * f0 * t) for a in amplitudes]), fs, f0


def test_mean_comfort_nearest_rank_on_a_record_with_a_known_answer():
    # 2 settling windows, then 18 windows of 0.2 m/s^2, one of 0.5, one of 1.0: 20 windows
    amplitudes = [0.2, 0.2] + [0.2] * 16 + [0.5, 1.0]
    rng = np.random.default_rng(3)
    order = np.concatenate([[0, 1], 2 + rng.permutation(18)])
    x, fs, f0 = _stepped_record(np.array(amplitudes)[order], fs=250.0)
    result = en12299.mean_comfort_vertical(x, fs)
    factor = comfort.weighting_magnitude("Wb", [f0])[0] / math.sqrt(2)
    assert result.n_windows == 20
    # nearest rank: the ceil(0.95 * 20) = 19th smallest window, the 0.5 m/s^2 one
    assert result.a_p95 == pytest.approx(0.5 * factor, rel=0.01)
    assert result.value == pytest.approx(6 * 0.5 * factor, rel=0.01)
    assert result.label == en12299.mean_comfort_label(result.value)
    linear = en12299.mean_comfort_vertical(x, fs, percentile_rule="linear")
    # numpy linear: position 0.95 * 19 = 18.05 between the 19th and 20th smallest
    assert linear.a_p95 == pytest.approx((0.5 + 0.05 * 0.5) * factor, rel=0.01)


def test_mean_comfort_drops_the_incomplete_trailing_window_and_handles_channels():
    x, fs, _ = _stepped_record([0.3] * 4)
    x = np.concatenate([x, np.full(int(2.5 * fs), 5.0)])  # 2.5 s tail: left out
    both = en12299.mean_comfort_vertical(np.stack([x, 2 * x], axis=1), fs)
    assert both.window_rms.shape == (4, 2)
    assert both.value[1] == pytest.approx(2 * both.value[0])
    assert len(both.label) == 2


def test_continuous_comfort_of_a_stationary_sinusoid_is_constant_at_the_weighted_rms():
    fs, f0, amplitude = 200.0, 3.0, 0.4
    t = np.arange(0.0, 30.0, 1.0 / fs)
    cc = en12299.continuous_comfort_vertical(amplitude * np.sin(TWO_PI * f0 * t), fs)
    np.testing.assert_allclose(cc.time_s, np.arange(5.0, 30.0 + 1e-9, 1.0))
    expected = amplitude * comfort.weighting_magnitude("Wb", [f0])[0] / math.sqrt(2)
    np.testing.assert_allclose(cc.values[3:], expected, rtol=6e-3)
    assert np.ptp(cc.values[3:]) < 1e-3 * expected
    assert cc.unit == "m/s^2"


def test_spectral_mean_comfort_estimates_against_a_simulated_gaussian_process():
    import scipy.signal

    fs = 200.0
    sos = scipy.signal.butter(2, [0.8, 3.0], btype="bandpass", fs=fs, output="sos")
    rng = np.random.default_rng(12299)
    x = scipy.signal.sosfilt(sos, rng.standard_normal(int(3000 * fs)))  # 600 windows
    f = np.linspace(0.0, fs / 2, 20001)
    _, h = scipy.signal.sosfreqz(sos, worN=f, fs=fs)
    g = 2.0 / fs * np.abs(h) ** 2  # one-sided PSD of the filtered unit white noise
    measured = en12299.mean_comfort_vertical(x, fs).value
    simple = en12299.mean_comfort_vertical_from_psd(f, g)
    chi2 = en12299.mean_comfort_vertical_from_psd(f, g, method="gaussian_p95")
    assert simple.a_wb == pytest.approx(chi2.a_wb)
    assert "estimate" in simple.method and "estimate" in chi2.method
    # the chi-square model lands within the sampling error of a 600-window percentile
    assert chi2.value == pytest.approx(measured, rel=0.04)
    # the simple 6 a_wb reads clearly low for this ~2 Hz-wide response
    assert simple.value < 0.9 * measured


def test_wilson_hilferty_factor_against_scipy_chi2():
    from scipy.stats import chi2

    nu = np.array([1.0, 2.0, 5.0, 10.0, 40.0, 300.0])
    exact = np.sqrt(chi2.ppf(0.95, nu) / nu)
    np.testing.assert_allclose(en12299.gaussian_p95_factor(nu), exact, rtol=0.013)
    assert en12299.gaussian_p95_factor(np.inf) == 1.0


@pytest.mark.parametrize(("n", "label"), [(0.5, "very comfortable"), (1.0, "comfortable"),
                                          (3.9, "medium"), (4.0, "uncomfortable"),
                                          (5.0, "very uncomfortable")])
def test_mean_comfort_scale(n, label):
    assert en12299.mean_comfort_label(n) == label


# --- Sperling -------------------------------------------------------------------------------

def test_sperling_worked_value():
    result = sperling.sperling_from_harmonics(0.1, 2.0)
    assert result.value == pytest.approx(1.712, abs=5e-4)
    assert "harmonic" in result.formula and "F(f)" in result.formula
    assert result.ride_quality == "good"


def test_sperling_sum_of_two_components():
    one = sperling.sperling_from_harmonics(0.1, 2.0).value
    other = sperling.sperling_from_harmonics(0.3, 8.0).value
    # by hand: 8 Hz vertical, F = 400 / 64 = 6.25, a = 30 cm/s^2
    assert other == pytest.approx(0.896 * (30.0**3 / 8.0 * 6.25) ** 0.1, rel=1e-12)
    both = sperling.sperling_from_harmonics([0.1, 0.3], [2.0, 8.0])
    assert both.value == pytest.approx((one**10 + other**10) ** 0.1, rel=1e-12)
    np.testing.assert_allclose(both.components, [one, other])


def test_sperling_lateral_factor():
    assert sperling.sperling_frequency_factor(2.0, direction="lateral") == pytest.approx(3.2)
    assert sperling.sperling_frequency_factor(10.0, direction="lateral") == pytest.approx(6.5)
    assert sperling.sperling_frequency_factor(30.0, direction="lateral") == 1.0
    assert sperling.sperling_frequency_factor(20.0) == 1.0


@pytest.mark.parametrize(("f0", "tolerance"), [(1.0, 0.01), (2.0, 0.01), (4.0, 0.01),
                                               (8.0, 0.01), (6.0, 0.025), (20.0, 0.06)])
def test_spectral_wz_of_a_narrow_band_against_the_single_component_formula(f0, tolerance):
    amplitude = 0.2
    f = np.linspace(0.0, 40.0, 8001)
    spectral = sperling.sperling_from_psd(f, _narrow_band(f0, amplitude**2 / 2, f))
    harmonic = sperling.sperling_from_harmonics(amplitude, f0)
    assert "analytic B" in spectral.formula and spectral.components is None
    # within the stated difference of the analytic B and the piecewise F (module docstring)
    assert spectral.value == pytest.approx(harmonic.value, rel=tolerance)


@pytest.mark.parametrize(("wz", "quality", "perception"), [
    (0.9, "very good", "just noticeable"),
    (1.712, "good", "clearly noticeable"),
    (2.4, "satisfactory", "more pronounced but not unpleasant"),
    (3.1, "acceptable for running", "very irregular"),
    (4.2, "not acceptable for running", "extremely unpleasant (beyond the scale)"),
    (4.8, "dangerous", "extremely unpleasant (beyond the scale)"),
])
def test_sperling_scales(wz, quality, perception):
    assert sperling.sperling_ride_quality(wz) == quality
    assert sperling.sperling_perception(wz) == perception


# --- refusals -------------------------------------------------------------------------------

def _key(call):
    with pytest.raises(ParameterError) as info:
        call()
    return info.value.key


def test_bad_inputs_are_refused_by_name():
    f = np.linspace(0.0, 10.0, 11)
    g = np.ones(11)
    assert _key(lambda: iso2631.weighted_rms_from_psd(f, g, weighting="Wx")) == "weighting"
    assert _key(lambda: iso2631.weighted_rms_from_psd(f, g[:-1], weighting="Wb")) == "psd"
    assert _key(lambda: iso2631.weighted_rms_from_psd(f, -g, weighting="Wb")) == "psd"
    bad = g.copy()
    bad[3] = np.nan
    assert _key(lambda: iso2631.weighted_rms_from_psd(f, bad, weighting="Wb")) == "psd"
    assert _key(lambda: iso2631.weighted_rms_from_psd(f[::-1], g, weighting="Wb")) == \
        "frequencies_hz"
    assert _key(lambda: iso2631.weighted_rms_from_psd(f, g, weighting="Wb",
                                                      integration="romberg")) == "integration"
    assert _key(lambda: sperling.sperling_from_psd(f, np.ones((11, 2, 2)))) == "psd"
    x = np.zeros(2000)
    assert _key(lambda: iso2631.weighted_rms(x, 100.0, weighting="Wb")) == "sampling_rate_hz"
    assert _key(lambda: iso2631.weighted_rms(x, 0.0, weighting=None)) == "sampling_rate_hz"
    assert _key(lambda: iso2631.weighted_rms(x, 200.0, weighting="Wb",
                                             discard_s=20.0)) == "discard_s"
    assert _key(lambda: iso2631.crest_factor(x, 200.0, weighting="Wb")) == "signal"
    assert _key(lambda: en12299.mean_comfort_vertical(np.ones(999), 200.0)) == "signal"
    assert _key(lambda: en12299.continuous_comfort_vertical(np.ones(999), 200.0)) == "signal"
    assert _key(lambda: en12299.mean_comfort_vertical(np.ones(2000), 200.0,
                                                      percentile_rule="p95")) == \
        "percentile_rule"
    assert _key(lambda: en12299.mean_comfort_vertical_from_psd(f, g, method="max")) == "method"
    assert _key(lambda: sperling.sperling_from_harmonics(0.1, 0.4)) == "frequencies_hz"
    assert _key(lambda: sperling.sperling_frequency_factor([1.0, 0.2])) == "frequencies_hz"
    assert _key(lambda: sperling.sperling_from_harmonics([0.1, 0.2], [2.0])) == "amplitudes"
    assert _key(lambda: sperling.sperling_from_harmonics(-0.1, 2.0)) == "amplitudes"
    assert _key(lambda: sperling.sperling_from_psd(f, g, direction="up")) == "direction"
    assert _key(lambda: iso2631.comfort_reaction(np.nan)) == "a_w"
    assert _key(lambda: sperling.sperling_ride_quality(-1.0)) == "wz"
    assert _key(lambda: en12299.mean_comfort_label(math.inf)) == "n_mv"


# --- speed ----------------------------------------------------------------------------------

def test_psd_functions_on_1000_frequencies_by_55_outputs_are_fast():
    f = np.linspace(0.0, 100.0, 1000)
    g = np.random.default_rng(0).random((1000, 55))
    calls = [
        lambda: iso2631.weighted_rms_from_psd(f, g, weighting="Wb"),
        lambda: en12299.mean_comfort_vertical_from_psd(f, g, method="gaussian_p95"),
        lambda: sperling.sperling_from_psd(f, g),
    ]
    for call in calls:
        call()
        times = []
        for _ in range(20):
            start = time.perf_counter()
            call()
            times.append(time.perf_counter() - start)
        assert np.median(times) < 5e-3

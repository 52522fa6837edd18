"""Frequency weightings: tabulated factors, digital filters against the analog curve.

Oracles (independent of the code):
- ISO 8041-1:2017 Table 1 factors at the reference frequency 100 rad/s, and Annex B design-goal
  factors at the 1/3-octave centres 10^(n/10) Hz (four figures), as given in the project's
  comfort reference note and in the tests of jmrplens/phonometry
  (tests/vibration/human/test_human_vibration.py, citing ISO 8041-1 Tables B.1 to B.9).
- The analog definition itself for the digital filters (scipy.signal.sosfreqz of the sections),
  and a sinusoid through the filter (steady-state amplitude = |H(f0)| * amplitude).
"""

from __future__ import annotations

import math
import subprocess
import sys

import numpy as np
import pytest

from coach_model.comfort import weightings as wt
from coach_model.errors import ParameterError

REFERENCE_100_RAD_S = {"Wb": 0.8126, "Wc": 0.5145, "Wd": 0.1261, "Wk": 0.7718}

# (name, n, factor): ISO 8041-1 Annex B at f = 10^(n/10) Hz.
ANNEX_B = [
    ("Wk", 0, 0.4825), ("Wk", 8, 1.054), ("Wk", 20, 0.08873), ("Wk", -10, 0.03121),
    ("Wb", 8, 1.054), ("Wb", 0, 0.3853), ("Wb", 20, 0.1154),
    ("Wd", 0, 1.011), ("Wd", 13, 0.1004), ("Wd", 26, 0.0003164),
    ("Wc", 1, 1.000), ("Wc", 8, 0.9739), ("Wc", 20, 0.05665),
]


@pytest.mark.parametrize(("name", "factor"), REFERENCE_100_RAD_S.items())
def test_reference_factor_at_100_rad_per_s(name, factor):
    got = wt.weighting_magnitude(name, [100.0 / (2.0 * math.pi)])[0]
    assert got == pytest.approx(factor, rel=5e-3)
    assert got == pytest.approx(factor, abs=6e-5)  # four printed figures


@pytest.mark.parametrize(("name", "n", "factor"), ANNEX_B)
def test_annex_b_design_goal_factors(name, n, factor):
    got = wt.weighting_magnitude(name, [10.0 ** (n / 10.0)])[0]
    assert got == pytest.approx(factor, rel=5e-3)


def test_weighting_is_blocked_at_dc_and_complex():
    h = wt.weighting("Wk", [0.0, 1.0, 10.0])
    assert h.dtype == complex and h[0] == 0.0
    assert np.abs(h[1]) > 0.0


def test_variant_is_not_the_iso_wb_and_says_so():
    variant = wt.WEIGHTINGS["Wb_en12299_variant"]
    assert "NOT" in variant.use
    f = np.geomspace(0.5, 80.0, 400)
    ratio = wt.weighting_magnitude("Wb_en12299_variant", f) / wt.weighting_magnitude("Wb", f)
    # comfort.md: "up to 13 % apart near 16 Hz"
    assert 0.10 < np.max(np.abs(ratio - 1.0)) < 0.16
    assert 10.0 < f[np.argmax(np.abs(ratio - 1.0))] < 25.0
    # K = 0.4 without (w5/w6)^2 is K = 1.024 with it: same high-frequency asymptote of the step
    assert variant.k == pytest.approx(1.024)


def test_constants_carry_their_source():
    for w in wt.WEIGHTINGS.values():
        assert w.source and w.use


# --- digital filters ------------------------------------------------------------------------

ISO = ("Wb", "Wc", "Wd", "Wk")
# (fraction of Nyquist, stated tolerance on |H_d| / |H_a| - 1), band from 0.1 Hz; the top of
# the last band is capped at 160 Hz (the fit band).
BANDS = ((0.25, 0.006), (0.5, 0.015), (0.8, 0.05))


@pytest.mark.parametrize("fs", [200.0, 400.0, 1000.0])
@pytest.mark.parametrize("name", ISO)
def test_digital_magnitude_within_stated_tolerance(name, fs):
    import scipy.signal

    sos = wt.weighting_filter(name, fs)
    for fraction, tolerance in BANDS:
        top = fraction * fs / 2.0
        if fraction == 0.8:
            top = min(top, 160.0)
        f = np.geomspace(0.1, top, 600)
        _, h_d = scipy.signal.sosfreqz(sos, worN=f, fs=fs)
        error = np.max(np.abs(np.abs(h_d) / wt.weighting_magnitude(name, f) - 1.0))
        assert error <= tolerance, (name, fs, fraction, error)


def test_digital_filter_is_stable_and_blocks_dc():
    sos = wt.weighting_filter("Wb", 200.0)
    for section in sos:
        assert np.all(np.abs(np.roots(section[3:])) < 1.0)
    assert np.sum(sos[0, :3]) == pytest.approx(0.0, abs=1e-15)


@pytest.mark.parametrize(("name", "fs", "f0"), [("Wb", 200.0, 4.0), ("Wk", 400.0, 10.0),
                                                ("Wd", 1000.0, 1.0), ("Wb", 200.0, 30.0)])
def test_sinusoid_through_filter_has_analog_weighted_amplitude(name, fs, f0):
    t = np.arange(0.0, 40.0, 1.0 / fs)
    y = wt.apply_weighting(name, 0.5 * np.sin(2.0 * math.pi * f0 * t), fs)
    steady = y[t >= 20.0]
    amplitude = math.sqrt(2.0) * np.sqrt(np.mean(steady**2))  # 20 s: whole periods
    expected = 0.5 * wt.weighting_magnitude(name, [f0])[0]
    assert amplitude == pytest.approx(expected, rel=0.006)


def test_apply_weighting_along_an_axis():
    fs = 250.0
    t = np.arange(0.0, 10.0, 1.0 / fs)
    x = np.stack([np.sin(2 * math.pi * 2 * t), np.cos(2 * math.pi * 5 * t)])
    y0 = wt.apply_weighting("Wk", x.T, fs, axis=0)
    y1 = wt.apply_weighting("Wk", x, fs, axis=1)
    np.testing.assert_allclose(y0.T, y1)


# --- refusals -------------------------------------------------------------------------------

def test_unknown_name_lists_the_allowed_names():
    with pytest.raises(ParameterError) as info:
        wt.weighting("Wz", [1.0])
    assert info.value.key == "name"
    for allowed in wt.WEIGHTING_NAMES:
        assert allowed in info.value.allowed


@pytest.mark.parametrize("bad", [[1.0, np.nan], [2.0, 1.0], [-1.0, 1.0], [[1.0, 2.0]],
                                 [1.0, np.inf], [1.0, 1.0], "abc"])
def test_bad_frequencies_are_refused_by_name(bad):
    with pytest.raises(ParameterError) as info:
        wt.weighting("Wb", bad)
    assert info.value.key == "frequencies_hz"


@pytest.mark.parametrize("fs", [0.0, -10.0, 199.9, np.nan, np.inf, True, "200"])
def test_bad_sampling_rates_are_refused_by_name(fs):
    with pytest.raises(ParameterError) as info:
        wt.weighting_filter("Wb", fs)
    assert info.value.key == "sampling_rate_hz"
    assert wt.minimum_sampling_rate("Wb") == 200.0


def test_bad_signal_and_axis_are_refused_by_name():
    with pytest.raises(ParameterError) as info:
        wt.apply_weighting("Wb", [0.0, np.nan, 1.0], 200.0)
    assert info.value.key == "signal"
    with pytest.raises(ParameterError) as info:
        wt.apply_weighting("Wb", np.zeros((4, 3)), 200.0, axis=2)
    assert info.value.key == "axis"


def test_importing_the_package_does_not_import_scipy_signal_or_integrate_for_comfort():
    code = ("import sys; import coach_model.comfort; "
            "print(any(m.startswith(('scipy.signal', 'scipy.integrate')) for m in sys.modules))")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                         check=True)
    assert out.stdout.strip() == "False"


def test_weighting_on_a_1000_point_grid_is_fast():
    import time

    f = np.linspace(0.0, 100.0, 1000)
    wt.weighting("Wb", f)
    start = time.perf_counter()
    for _ in range(50):
        wt.weighting("Wb", f)
    assert (time.perf_counter() - start) / 50 < 1e-3


@pytest.mark.parametrize("fs", [200.0, 400.0, 1000.0])
@pytest.mark.parametrize("name", ISO)
def test_digital_phase_follows_the_analog_within_a_fraction_of_a_sample(name, fs):
    import scipy.signal

    f = np.geomspace(0.5, 0.1 * fs / 2.0, 100)
    _, h_d = scipy.signal.sosfreqz(wt.weighting_filter(name, fs), worN=f, fs=fs)
    time_difference = np.angle(h_d / wt.weighting(name, f)) / (2.0 * math.pi * f) * fs
    assert np.max(np.abs(time_difference)) < 0.3  # [samples]

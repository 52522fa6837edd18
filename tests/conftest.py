"""Shared fixtures and small independent oracles for the coach_model test suite.

Every oracle here is built from first principles (closed forms, hand-written matrices), never from
a value the package computed.
"""

from __future__ import annotations

import os

import numpy as np
import pytest
from hypothesis import settings
from scipy.integrate import quad
from scipy.optimize import brentq

from coach_model import build_model, presets, undamped_modes

# Property-based tests draw the same examples on every run (reproducible CI); set
# HYPOTHESIS_PROFILE=explore to draw fresh ones.
settings.register_profile("reproducible", derandomize=True, database=None)
settings.register_profile("explore", derandomize=False)
settings.load_profile(os.environ.get("HYPOTHESIS_PROFILE", "reproducible"))

#: Free-free Euler-Bernoulli beam roots of cos(bL) cosh(bL) = 1 (textbook, e.g. Blevins,
#: *Formulas for natural frequency and mode shape*, table 8-1).
FREE_FREE_BETA_L = np.array([4.730041, 7.853205, 10.995608, 14.137165, 17.278760])

#: Nodes of the first free-free bending mode, x / L (same source).
FIRST_MODE_NODES = (0.224158, 0.775842)


def free_free_frequencies_hz(*, length: float, bending_stiffness: float,
                             mass_per_length: float, count: int = 3) -> np.ndarray:
    """Closed-form free-free Euler-Bernoulli bending frequencies [Hz]."""
    bl = FREE_FREE_BETA_L[:count]
    return bl**2 / (2.0 * np.pi * length**2) * np.sqrt(bending_stiffness / mass_per_length)


def exact_free_free_mode(beta_l: float):
    """Exact free-free Euler-Bernoulli mode shape w and slope w' on [0, 1] (textbook form)."""
    b = brentq(lambda t: np.cos(t) * np.cosh(t) - 1.0, beta_l - 0.01, beta_l + 0.01, xtol=1e-14)
    s = (np.cosh(b) - np.cos(b)) / (np.sinh(b) - np.sin(b))

    def w(x):
        return np.cosh(b * x) + np.cos(b * x) - s * (np.sinh(b * x) + np.sin(b * x))

    def dw(x):
        return b * (np.sinh(b * x) - np.sin(b * x) - s * (np.cosh(b * x) + np.cos(b * x)))

    return w, dw


def slope_ratio(beta_l: float) -> float:
    """int_0^1 w'^2 / int_0^1 w^2 of the exact free-free mode (unit length) [-]."""
    w, dw = exact_free_free_mode(beta_l)
    return quad(lambda x: dw(x) ** 2, 0, 1)[0] / quad(lambda x: w(x) ** 2, 0, 1)[0]


@pytest.fixture(scope="session")
def preset():
    """The modern coach preset parameters."""
    return presets.modern_coach()


@pytest.fixture(scope="session")
def beam_model(preset):
    """The default 25-DOF beam model (7 elements, seat)."""
    return build_model(preset)


@pytest.fixture(scope="session")
def lumped_model(preset):
    """The lumped (rigid body) model with seat."""
    return build_model(preset, body="lumped")


@pytest.fixture(scope="session")
def beam_modes(beam_model):
    """Undamped modes of the default beam model."""
    return undamped_modes(beam_model)


@pytest.fixture(scope="session")
def lumped_modes(lumped_model):
    """Undamped modes of the lumped model."""
    return undamped_modes(lumped_model)


@pytest.fixture(scope="session")
def undamped_preset(preset):
    """The preset with every damping coefficient set to zero."""
    return preset.replace(body_damping_alpha=0.0, body_damping_beta=0.0, secondary_damping=0.0,
                          primary_damping=0.0, contact_damping=0.0, seat_damping=0.0)


@pytest.fixture(scope="session")
def soft_suspension(preset):
    """The preset body on a secondary suspension 1e-6 times the preset: a free-free beam."""
    return preset.replace(secondary_stiffness=1e-6 * preset.secondary_stiffness,
                          secondary_damping=0.0)

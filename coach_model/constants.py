"""Physical and mathematical constants, each defined once for the whole package.

Attributes
----------
TWO_PI : float
    2 pi [rad per cycle]: angular frequency [rad/s] = TWO_PI x frequency [Hz].
STANDARD_GRAVITY : float
    Standard acceleration of gravity g_n = 9.80665 m/s^2 (exact by definition: CGPM 1901, ISO
    80000-3), for static loads.
"""

from __future__ import annotations

import math

__all__ = ["STANDARD_GRAVITY", "TWO_PI"]

#: 2 pi [rad per cycle].
TWO_PI = 2.0 * math.pi

#: Standard acceleration of gravity [m/s^2] (exact by definition).
STANDARD_GRAVITY = 9.80665

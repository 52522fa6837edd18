"""Plotly figures and tables of coach_model results (figures are returned, never shown).

Needs the optional ``notebooks`` dependencies (plotly): ``pip install coach_model[notebooks]``.
"""

from ..tables import (
    mode_table,
    mode_table_html,
    mode_table_text,
    rms_table,
    rms_table_html,
    rms_table_text,
)
from .comfort import (
    comfort_profile_plot,
    comfort_record_plot,
    comfort_speed_plot,
    weighted_spectrum_plot,
)
from .modes import (
    DEFAULT_MODE_COUNT,
    X_AXIS_TITLE,
    Y_AXIS_TITLE,
    frequency_comparison_plot,
    frequency_table_figure,
    mode_shape_plot,
    normalised_body_shapes,
    refresh_mode_shape_figure,
)
from .response import (
    KMH_PER_MS,
    frequency_response_plot,
    psd_plot,
    refresh_figure,
    rms_plot,
    rms_vs_speed_plot,
    squared_unit,
    time_history_plot,
    track_spectrum_plot,
)

__all__ = [
    "DEFAULT_MODE_COUNT",
    "KMH_PER_MS",
    "X_AXIS_TITLE",
    "Y_AXIS_TITLE",
    "comfort_profile_plot",
    "comfort_record_plot",
    "comfort_speed_plot",
    "frequency_comparison_plot",
    "frequency_response_plot",
    "frequency_table_figure",
    "mode_shape_plot",
    "mode_table",
    "mode_table_html",
    "mode_table_text",
    "normalised_body_shapes",
    "psd_plot",
    "refresh_figure",
    "refresh_mode_shape_figure",
    "rms_plot",
    "rms_table",
    "rms_table_html",
    "rms_table_text",
    "rms_vs_speed_plot",
    "squared_unit",
    "time_history_plot",
    "track_spectrum_plot",
    "weighted_spectrum_plot",
]

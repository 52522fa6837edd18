"""Plotly figures and tables of coach_model results (figures are returned, never shown).

Needs the optional ``notebooks`` dependencies (plotly): ``pip install coach_model[notebooks]``.
"""

from .modes import (
    DEFAULT_MODE_COUNT,
    X_AXIS_TITLE,
    Y_AXIS_TITLE,
    frequency_comparison_plot,
    frequency_table_figure,
    mode_shape_plot,
    mode_table,
    mode_table_html,
    mode_table_text,
    normalised_body_shapes,
    refresh_mode_shape_figure,
)

__all__ = [
    "DEFAULT_MODE_COUNT",
    "X_AXIS_TITLE",
    "Y_AXIS_TITLE",
    "frequency_comparison_plot",
    "frequency_table_figure",
    "mode_shape_plot",
    "mode_table",
    "mode_table_html",
    "mode_table_text",
    "normalised_body_shapes",
    "refresh_mode_shape_figure",
]

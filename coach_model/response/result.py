"""The one shape every response result shares: named outputs, their units and their values.

Every analysis (:func:`~coach_model.response.frequency_response`,
:func:`~coach_model.response.random_response`, :func:`~coach_model.response.time_response`,
:func:`~coach_model.response.harmonic_response`, :func:`~coach_model.response.track_run_response`,
and the comfort results built on them) returns a subclass of :class:`ResponseResult`:

- ``names``: the output names, in order (see :mod:`coach_model.response.outputs`);
- ``units``: the unit of each output's value;
- ``values``: an array whose LAST axis runs over the outputs;
- ``result[name]``: the values of one output (``values[..., k]``);
- ``result.plot(**kw)``: the result's standard figure, drawn by :mod:`coach_model.plots`, which is
  imported only then (the core needs no plotly).
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any, ClassVar

import numpy as np
from numpy.typing import NDArray

from ..errors import ParameterError

__all__ = ["ResponseResult"]


@dataclass(frozen=True, eq=False)
class ResponseResult:
    """Base of every response result: names, units, values, ``[name]`` and ``.plot()``.

    Attributes
    ----------
    names : tuple of str
        Output names, in the order of the last axis of ``values``.
    units : tuple of str
        Unit of each output's value.
    values : ndarray
        The result's values, outputs along the last axis [units].
    """

    names: tuple[str, ...]
    units: tuple[str, ...]
    values: NDArray[Any] = field(repr=False)

    #: Name of the function of :mod:`coach_model.plots` that draws this kind of result.
    _plot_function: ClassVar[str] = ""

    def index(self, name: str) -> int:
        """Position of one output along the last axis of ``values``.

        Parameters
        ----------
        name : str
            One of ``names``.

        Returns
        -------
        int
        """
        if not isinstance(name, str) or name not in self.names:
            raise ParameterError("name", name, f"one of the outputs computed: "
                                               f"{', '.join(self.names)}")
        return self.names.index(name)

    def unit(self, name: str) -> str:
        """The unit of one output's value.

        Parameters
        ----------
        name : str
            One of ``names``.

        Returns
        -------
        str
        """
        return self.units[self.index(name)]

    def __getitem__(self, name: str) -> Any:
        """The values of one output, ``values[..., k]``.

        Parameters
        ----------
        name : str
            One of ``names``.

        Returns
        -------
        ndarray or float
            Shape ``values.shape[:-1]`` (a plain float when that is a scalar) [its unit].
        """
        value = self.values[..., self.index(name)]
        return float(value) if np.ndim(value) == 0 and not np.iscomplexobj(value) else value

    def plot(self, **kwargs: Any) -> Any:
        """The standard figure of this result (plotly, returned, never shown).

        Parameters
        ----------
        **kwargs
            Passed to the plot function of :mod:`coach_model.plots` for this kind of result
            (e.g. ``outputs=[...]`` to draw some outputs only).

        Returns
        -------
        plotly.graph_objects.Figure
        """
        from .. import plots  # lazy: plotly is an optional dependency

        return getattr(plots, self._plot_function)(self, **kwargs)

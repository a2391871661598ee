"""Interactive explorers (ipywidgets) for geodesics of polygons.

:class:`GeodesicExplorer` shoots a geodesic from an initial condition, with sliders for
the time, a scale of the initial velocity, and the number of subdivision points; it
recomputes by :func:`curvelib.shoot` when the velocity or the subdivision changes and
only redraws when the time moves.  It works without a browser: set the sliders' values
and read the figure's artists (this is how the tests drive it).
"""

from __future__ import annotations

import numpy as np
import ipywidgets as widgets
from IPython.display import display
from matplotlib.figure import Figure

from .examples import subdivide
from .geodesic import shoot
from .plotting import _limits, plot_polygon, update_polygon

__all__ = ["GeodesicExplorer"]


class GeodesicExplorer:
    """Explore the geodesic from ``(c0, u0)`` (both ``(n, 2)``) over ``[0, t_max]``.

    Parameters
    ----------
    c0, u0 : array_like, shape (n, d)
        Initial polygon and velocity (only the first two coordinates are drawn).
    t_max : float
        Length of the time interval.
    n_times : int
        Number of sampled times (the time slider snaps to them).
    subdivisions : sequence of int
        Offered values of ``k`` for :func:`curvelib.subdivide` (points = ``n * k``).
    reference : callable, optional
        ``reference(t, scale, k) -> (n * k, d)``: a polygon drawn dashed for comparison (e.g.
        a closed form), given the time, the velocity scale and the subdivision.

    Attributes
    ----------
    time, scale, points : ipywidgets sliders
    figure : matplotlib.figure.Figure
    geodesic : curvelib.GeodesicResult
        The current geodesic (recomputed when ``scale`` or ``points`` change).
    """

    def __init__(self, c0, u0, *, t_max=2 * np.pi, n_times=161, subdivisions=(1, 2, 3, 4), reference=None,
                 scale_range=(0.0, 2.0)):
        self.c0, self.u0 = np.asarray(c0, dtype=float), np.asarray(u0, dtype=float)
        n = len(self.c0)
        self.times = np.linspace(0.0, float(t_max), int(n_times))
        self.reference = reference
        self.time = widgets.FloatSlider(value=0.0, min=0.0, max=float(t_max), step=self.times[1] - self.times[0],
                                        description="time t", continuous_update=True, readout_format=".2f")
        self.scale = widgets.FloatSlider(value=1.0, min=scale_range[0], max=scale_range[1], step=0.05,
                                         description="velocity ×", continuous_update=False)
        self.points = widgets.SelectionSlider(options=[(str(n * k), k) for k in subdivisions], value=subdivisions[0],
                                              description="points", continuous_update=False)
        self.status = widgets.HTML()
        self.output = widgets.Output()
        self.figure = Figure(figsize=(4.2, 4.2), dpi=90, layout="constrained")
        self.ax = self.figure.add_subplot()
        self.recompute()
        xlim, ylim = _limits(self.geodesic.c)
        self.ax.set(xlim=xlim, ylim=ylim)
        self._ref_line = None
        if reference is not None:
            (self._ref_line,) = self.ax.plot([], [], "--", color="0.5", lw=1, label="reference")
        self.art = plot_polygon(self.geodesic.c[0], self.ax)
        self.time.observe(lambda _change: self.redraw(), names="value")
        self.scale.observe(lambda _change: self._recompute_and_redraw(), names="value")
        self.points.observe(lambda _change: self._recompute_and_redraw(), names="value")
        self.redraw()

    @property
    def widget(self):
        """The explorer as one ipywidgets box (sliders above the figure)."""
        return widgets.VBox([widgets.HBox([self.time, self.scale, self.points]), self.status, self.output])

    def _ipython_display_(self):
        display(self.widget)

    def recompute(self):
        """Shoot the geodesic for the current velocity scale and subdivision."""
        k = self.points.value
        self.geodesic = shoot(subdivide(self.c0, k), self.scale.value * subdivide(self.u0, k), self.times)

    def _recompute_and_redraw(self):
        self.recompute()
        self.redraw()

    def current_polygon(self):
        """The polygon drawn now: the sample of the geodesic nearest to the time slider."""
        g = self.geodesic
        i = int(np.abs(g.t - self.time.value).argmin())
        return g.t[i], g.c[i]

    def redraw(self):
        """Move the artists to the current time and refresh the output."""
        t, c = self.current_polygon()
        update_polygon(self.art, c)
        if self._ref_line is not None:
            ref = np.asarray(self.reference(t, self.scale.value, self.points.value))[:, :2]
            self._ref_line.set_data(*np.vstack([ref, ref[:1]]).T)
        g = self.geodesic
        note = "" if g.success else f" — stopped: {g.message}"
        self.status.value = f"n = {len(c)} points, t = {t:.2f}, energy = {g.energy[0]:.4g}{note}"
        self.output.clear_output(wait=True)
        with self.output:
            display(self.figure)

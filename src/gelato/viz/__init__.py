"""Figures of reshaped trajectories: scenes as their real shapes, paths, speeds, closest points.

Drawing uses matplotlib's Agg canvas only: no display is needed and no pyplot state is touched.
"""

from gelato.viz.draw import ClosestMarkers, PlotStyle, closest_markers
from gelato.viz.figures import plot_agents, plot_closest, plot_reshape

__all__ = ["ClosestMarkers", "PlotStyle", "closest_markers", "plot_agents", "plot_closest", "plot_reshape"]

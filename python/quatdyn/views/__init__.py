"""Views of results: static plots, 3-D scenes and animations, HTML reports.

>>> from quatdyn.views import plotting, viz
>>> plotting.__all__, "write_animation" in viz.__all__
(['plot_attitude', 'plot_kinematics_accuracy'], True)
"""

__all__: list[str] = []

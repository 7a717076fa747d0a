"""quatdyn.plotting: static plots (matplotlib, Agg backend, PNG) at their stable path — the dynamics'
(:mod:`quatdyn.views.plotting`) and the flights' (:mod:`quatdyn.studies.flight_plots`). matplotlib is an optional
dependency: ``pip install quatdyn[plot]``.

Examples
--------
>>> import pathlib, tempfile
>>> import quatdyn.dynamics as dyn
>>> from quatdyn import plotting
>>> with tempfile.TemporaryDirectory() as d:
...     png = plotting.plot_kinematics_accuracy(dyn.kinematics_accuracy(t_end=5.0), pathlib.Path(d) / "k.png")
...     print(png.suffix)
.png
"""

from quatdyn.studies import flight_plots as _fv
from quatdyn.studies.flight_plots import plot_flight, plot_reentry
from quatdyn.views.plotting import plot_attitude, plot_kinematics_accuracy

__all__ = ["REENTRY_FIGURES", "plot_attitude", "plot_flight", "plot_kinematics_accuracy", "plot_reentry"]

#: the overlay figures of :func:`plot_reentry`: file stem → its panels
REENTRY_FIGURES = _fv.REENTRY_FIGURES

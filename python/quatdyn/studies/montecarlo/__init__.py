"""quatdyn.montecarlo: dispersion studies on Dask (the engine, its spec, distributions, statistics
and report); :mod:`quatdyn.montecarlo` is this package."""

from quatdyn.studies.montecarlo import engine as _engine
from quatdyn.studies.montecarlo.engine import *  # noqa: F401,F403

__all__ = list(_engine.__all__)
__doc__ = _engine.__doc__

#: the study directory's format, written into its manifest.json
FORMAT = _engine.FORMAT
#: the flight study's figures of merit given a summary row (and a footprint) by default
MAIN_FIGURES = _engine.MAIN_FIGURES

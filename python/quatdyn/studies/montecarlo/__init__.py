"""quatdyn.montecarlo: dispersion studies on Dask (the engine, its spec, distributions, statistics
and report); :mod:`quatdyn.montecarlo` is this package."""

from quatdyn.studies.montecarlo import engine as _engine
from quatdyn.studies.montecarlo import results as _results
from quatdyn.studies.montecarlo import store as _store
from quatdyn.studies.montecarlo.engine import StudyInterrupted, run
from quatdyn.studies.montecarlo.results import MonteCarloResult, read, rerun
from quatdyn.studies.montecarlo.spec import Dispersion, SpecError, Study, load
from quatdyn.studies.montecarlo.store import StudyError, scenario_of

__all__ = sorted(["Dispersion", "SpecError", "Study", "load", *_engine.__all__, *_results.__all__, *_store.__all__])
__doc__ = _engine.__doc__

#: the study directory's format, written into its manifest.json
FORMAT = _store.FORMAT
#: the flight study's figures of merit given a summary row (and a footprint) by default
MAIN_FIGURES = _store.MAIN_FIGURES

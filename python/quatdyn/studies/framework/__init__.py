"""The study framework: what a study is, and the machinery every study runs on (docs/architecture.md).

A study is a :class:`StudyType`: a scenario schema (:meth:`~StudyType.load`, errors as
:class:`quatdyn.ScenarioError` naming key and line), a run (:meth:`~StudyType.run`), the columns of its result
with units and descriptions (its interface control document, :data:`~StudyType.columns`), a summary, the figures
of merit of one run for Monte Carlo, and its views (plots and a report section). Given one, the framework gives it
the command line (``quatdyn run --study NAME SCENARIO``, its own verb, ``--show-scenario``, ``--report``), Monte
Carlo on Dask (``quatdyn montecarlo``: sampling, chunks, resume, streamed statistics, report), result files that
carry their ICD (:class:`StudyResult`: Parquet and CSV with units, descriptions, conventions and the resolved
scenario) and ``quatdyn view``.

A study in Python whose scenario is a TOML table of numbers subclasses :class:`TableStudy`: it names its
columns and figures, reads its configuration from the table, and runs it; listing, setting and dispersing its
numbers come with the base. ``examples/toy_study`` is one, run by ``quatdyn`` with no change here.

Examples
--------
>>> from quatdyn.studies import framework
>>> {"flight", "reentry"} <= set(framework.names())      # the built-in studies
True
>>> framework.get("reentry").verb, framework.get("flight").verb
('reentry', 'fly')
"""

from quatdyn.studies.framework.contract import (Nominal, StudyType, ViewOptions, get, load_study, names, read_result,
                                                register)
from quatdyn.studies.framework.results import Column, StudyResult, file_stem, read_columns, read_scenario
from quatdyn.studies.framework.table import TableStudy

__all__ = ["Column", "Nominal", "StudyResult", "StudyType", "TableStudy", "ViewOptions", "get", "load_study",
           "names", "read_result", "register"]

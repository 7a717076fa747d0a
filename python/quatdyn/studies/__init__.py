"""The studies: the framework every study runs on (:mod:`quatdyn.studies.framework`, docs/architecture.md), the
flight engine and its study (:mod:`quatdyn.flight`), the re-entry study on it (:mod:`quatdyn.reentry`), Monte
Carlo dispersions (:mod:`quatdyn.montecarlo`), NASA's NESC check cases and the command line's demonstrations.

Examples
--------
>>> from quatdyn import studies
>>> studies.get("reentry").verb, studies.get("flight").verb
('reentry', 'fly')
"""

from quatdyn.studies.framework import (Column, Nominal, StudyResult, StudyType, TableStudy, ViewOptions, get,
                                       load_study, names, read_result, register)

__all__ = ["Column", "Nominal", "StudyResult", "StudyType", "TableStudy", "ViewOptions", "get", "load_study", "names",
           "read_result", "register"]

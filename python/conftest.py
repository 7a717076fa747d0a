"""Doctest collection of the package (``pytest --doctest-modules python/quatdyn``): a stable import path that is
an alias of its module's new home (``quatdyn.reentry`` is ``quatdyn.studies.reentry``) is collected there, once."""

import pathlib

collect_ignore = [str(p.relative_to(pathlib.Path(__file__).parent))
                  for p in (pathlib.Path(__file__).parent / "quatdyn").glob("*.py")
                  if "_sys.modules[__name__] = _module" in p.read_text(encoding="utf-8")]

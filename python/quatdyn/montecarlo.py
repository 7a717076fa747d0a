"""``quatdyn.montecarlo``, the stable import path of :mod:`quatdyn.studies.montecarlo`: the same module object."""

import sys as _sys

from quatdyn.studies import montecarlo as _module
from quatdyn.studies.montecarlo import *  # noqa: F401,F403

_sys.modules[__name__] = _module

"""``quatdyn.flight``, the stable import path of :mod:`quatdyn.studies.flight`: the same module object."""

import sys as _sys

from quatdyn.studies import flight as _module
from quatdyn.studies.flight import *  # noqa: F401,F403

_sys.modules[__name__] = _module

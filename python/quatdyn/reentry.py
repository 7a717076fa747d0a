"""``quatdyn.reentry``, the stable import path of :mod:`quatdyn.studies.reentry`: the same module object."""

import sys as _sys

from quatdyn.studies import reentry as _module
from quatdyn.studies.reentry import *  # noqa: F401,F403

_sys.modules[__name__] = _module

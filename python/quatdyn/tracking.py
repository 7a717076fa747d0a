"""``quatdyn.tracking``, the stable import path of :mod:`quatdyn.estimation.tracking`: the same module object."""

import sys as _sys

from quatdyn.estimation import tracking as _module
from quatdyn.estimation.tracking import *  # noqa: F401,F403

_sys.modules[__name__] = _module

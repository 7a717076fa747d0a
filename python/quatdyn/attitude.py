"""``quatdyn.attitude``, the stable import path of :mod:`quatdyn.estimation.attitude`: the same module object."""

import sys as _sys

from quatdyn.estimation import attitude as _module
from quatdyn.estimation.attitude import *  # noqa: F401,F403

_sys.modules[__name__] = _module

"""``quatdyn.sensors``, the stable import path of :mod:`quatdyn.frames.sensors`: the same module object."""

import sys as _sys

from quatdyn.frames import sensors as _module
from quatdyn.frames.sensors import *  # noqa: F401,F403

_sys.modules[__name__] = _module

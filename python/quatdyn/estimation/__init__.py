"""Estimation: the tracking filters, attitude determination and the MEKF, the Bingham distribution.

>>> from quatdyn.estimation import attitude, tracking
>>> attitude.METHODS[:2], tracking.__name__
(('triad', 'davenport'), 'quatdyn.estimation.tracking')
"""

__all__: list[str] = []

"""Shared by the Monte Carlo tests: the warhead scenario made fast (50 ms output samples, tolerances 1e-6; about
17 ms a run), to which each test adds its [montecarlo] and [dispersion.NAME] tables."""

FAST = """
[vehicle]
preset = "warhead"
[output]
interval = "0.05 s"
[integrator]
rtol = 1e-6
atol = 1e-6
"""

import os

from hypothesis import HealthCheck, settings

# Seeded and bounded so the suite is fast and repeatable (override with HYPOTHESIS_PROFILE=thorough).
settings.register_profile(
    "ci", max_examples=60, derandomize=True, deadline=None, suppress_health_check=[HealthCheck.too_slow]
)
settings.register_profile("thorough", max_examples=2000, deadline=None)
settings.load_profile(os.environ.get("HYPOTHESIS_PROFILE", "ci"))

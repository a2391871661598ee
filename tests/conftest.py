"""Shared fixtures and the Hypothesis profiles (helpers live in ``support.py``)."""

import numpy as np
import pytest
from hypothesis import HealthCheck, settings

# Reproducible property tests in CI; `pytest --hypothesis-profile=explore` searches wider.
settings.register_profile("default", derandomize=True, max_examples=40, deadline=None,
                          suppress_health_check=[HealthCheck.too_slow])
settings.register_profile("explore", max_examples=500, deadline=None)
settings.load_profile("default")


@pytest.fixture
def rng():
    return np.random.default_rng(20170214)

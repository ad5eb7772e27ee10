from __future__ import annotations

import numpy as np
import pytest

from shcsnake.config import load_config


@pytest.fixture(scope="session")
def cfg():
    """The paper configuration (validated); tests must copy before mutating."""
    return load_config()


@pytest.fixture
def rng():
    return np.random.default_rng(20250101)

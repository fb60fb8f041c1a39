"""Shared fixtures. Simulations run on the coarse mesh unless a test says otherwise;
the inflated-ball cache lives in a per-session folder unless TENNIS_CACHE_DIR is set."""

import os
import tempfile

import pytest

os.environ.setdefault("TENNIS_CACHE_DIR", os.path.join(tempfile.gettempdir(), "tennis-fe-test-cache"))


@pytest.fixture(scope="session")
def tennis():
    import tennis as t

    return t
